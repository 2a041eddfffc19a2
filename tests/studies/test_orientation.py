"""The orientation rescore: the cube's turn as a fourth channel beside its positions."""

import numpy as np
import pytest

from cc_drake.studies.orientation import LEVER, orientation_rescore, turn_channel, with_turn


def _States(angles_about_z):
    """(1, T, 13) cube states turning about z by the given angles (rad), at rest at 0."""
    angles = np.asarray(angles_about_z, dtype=float)
    states = np.zeros((1, len(angles), 13))
    states[0, :, 0] = np.cos(angles / 2)
    states[0, :, 3] = np.sin(angles / 2)
    states[0, :, 6] = 0.0325
    return states


def test_the_turn_channel_is_the_angle_from_the_first_frame_times_the_lever():
    states = _States([0.0, 0.1, 0.5, -0.5, np.pi])
    assert turn_channel(states)[0] == pytest.approx(LEVER * np.array([0, 0.1, 0.5, 0.5, np.pi]))
    assert turn_channel(_States([0.3, 0.3, 0.3]))[0] == pytest.approx(0.0, abs=1e-9)
    features = with_turn(states, lever=2.0)
    assert features.shape == (1, 5, 4)
    assert features[0, :, 2] == pytest.approx(0.0325)
    assert features[0, 2, 3] == pytest.approx(1.0)


@pytest.mark.slow
def test_positions_alone_reproduce_the_recorded_test_score(tiny_run):
    (row,) = orientation_rescore(tiny_run, workers=1)
    assert row["cell"] == "rq1/mass" and row["seed"] == 0
    assert row["positions"]["f1"] == pytest.approx(row["recorded"]["f1"], abs=1e-9)
    assert row["positions"]["silhouette"] == pytest.approx(row["recorded"]["silhouette"],
                                                           abs=1e-9)
    assert -1.0 <= row["positions_and_turn"]["silhouette"] <= 1.0
