"""The summary of a push: positions, the turn about the vertical, the joints."""

import numpy as np

from cc_drake.identify.summary import FRAMES, JOINT_FRAMES, PUSH_SUMMARY_SIZE, push_summaries


def _episode(turn_per_frame: float, start_turn: float = 0.3):
    """One cube turning at a constant rate about z from a start heading."""
    angle = start_turn + turn_per_frame * np.arange(198)
    quaternion = np.stack([np.cos(angle / 2), 0 * angle, 0 * angle, np.sin(angle / 2)], -1)
    position = np.zeros((198, 3))
    position[:, 0] = np.linspace(0.0, 0.05, 198)
    position[:, 2] = 0.04
    joints = np.tile(np.arange(9.0), (198, 1))
    return position[None], quaternion[None], joints[None]


def test_turn_is_unwrapped_and_relative_to_the_start():
    rate = 0.05  # 9.9 rad over the episode: more than a full turn
    summary = push_summaries(*_episode(rate))
    assert summary.shape == (1, PUSH_SUMMARY_SIZE) == (1, 63)
    turn = summary[0, 27:36]
    np.testing.assert_allclose(turn, rate * FRAMES, atol=1e-9)


def test_positions_in_mm_and_joints_at_knot_ends():
    position, quaternion, joints = _episode(0.0)
    summary = push_summaries(position, quaternion, joints)
    np.testing.assert_allclose(summary[0, 0:27:3], np.round(1e4 * position[0, FRAMES, 0]) / 10)
    np.testing.assert_allclose(summary[0, 2:27:3], 40.0)
    np.testing.assert_allclose(summary[0, 36:], np.tile(np.arange(9.0), len(JOINT_FRAMES)))


def test_non_finite_episode_gives_a_nan_row():
    position, quaternion, joints = _episode(0.01)
    position = np.concatenate([position, position])
    quaternion = np.concatenate([quaternion, quaternion])
    joints = np.concatenate([joints, joints])
    position[1, 100] = np.nan
    summary = push_summaries(position, quaternion, joints)
    assert np.all(np.isfinite(summary[0])) and np.all(np.isnan(summary[1]))
