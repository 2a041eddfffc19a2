"""The original's torque law: clip, safety damping after the clip, clip again."""

import numpy as np
import pytest

from cc_drake import Factors
from cc_drake.episode import FRAME_PERIOD, JOINT_HIGH, JOINT_LOW, START_POSITIONS
from cc_drake.fidelity import load_recording
from cc_drake.scene import Variation
from cc_drake.systems.torque_law import MakeFingerTorqueLaw, TorqueLawGains


def _Torque(q_target, q, v, gains=None):
    law = MakeFingerTorqueLaw(gains or TorqueLawGains(link_drag=(0.0, 0.0, 0.0)))
    context = law.CreateDefaultContext()
    law.GetInputPort("joint_targets").FixValue(context, np.asarray(q_target, dtype=float))
    law.GetInputPort("robot_state").FixValue(context, np.r_[q, v])
    return law.GetOutputPort("torque").Eval(context)


def test_the_law_is_the_originals_formula():
    rng = np.random.default_rng(0)
    kp, kd, ks = 10.0, np.tile([0.1, 0.3, 0.001], 3), np.tile([0.08, 0.08, 0.04], 3)
    for _ in range(20):
        target, q, v = rng.uniform(-1, 1, 9), rng.uniform(-1, 1, 9), rng.uniform(-8, 8, 9)
        expected = np.clip(np.clip(kp * (target - q) - kd * v, -0.36, 0.36) - ks * v, -0.36, 0.36)
        np.testing.assert_allclose(_Torque(target, q, v), expected, atol=1e-12)


def test_safety_damping_still_brakes_a_saturated_motor():
    """PD saturated at +0.36 while moving at 4 rad/s: the safety damping takes 0.32 off."""
    torque = _Torque(np.full(9, 1.0), np.zeros(9), np.full(9, 4.0))
    assert torque[0] == pytest.approx(0.36 - 0.08 * 4.0)
    braking = _Torque(np.full(9, 1.0), np.zeros(9), np.full(9, -4.0))
    assert braking[0] == pytest.approx(0.36)  # the second clip


def _Action(q):
    return 2.0 * (np.asarray(q) - JOINT_LOW) / (JOINT_HIGH - JOINT_LOW) - 1.0


def test_the_pd_reaches_its_target_within_the_torque_limit():
    variation = Variation(Factors())
    target = START_POSITIONS.copy()
    target[0] = 0.3  # finger_0's upper joint, 0.3 rad away; the finger touches nothing
    variation.begin()
    variation.plan_source.set_plan(np.tile(_Action(target), (6, 1)))
    torque_port = variation.scene.GetOutputPort("joint_torques")
    law_context = torque_port.get_system().GetMyContextFromRoot(variation.context)
    torques = [torque_port.Eval(law_context)]
    for frame in range(1, 199):
        variation.simulator.AdvanceTo(frame * FRAME_PERIOD)
        torques.append(torque_port.Eval(law_context))
    torques = np.array(torques)
    q = variation.episode().robot_states[-1, :9]
    assert q[0] == pytest.approx(0.3, abs=0.02)
    assert np.abs(torques).max() <= 0.36 + 1e-9
    assert torques[0, 0] == pytest.approx(0.36, abs=1e-9)  # it starts saturated


def test_a_saturated_joint_settles_at_the_originals_speed():
    """Plan 0 of the shared recording drives finger_0's upper joint at its speed limit
    (frames 20-30): ours settles at the original's speed, not at 0.36/0.08 = 4.5 rad/s."""
    recording = load_recording().select(sets=[1], plans=[0])
    variation = Variation(recording.factor_sets[0])
    episode = variation.run(recording.plans[0])
    ours = episode.robot_states[20:31, 9]
    original = recording.v[0, 0, 20:31, 0]
    assert np.median(original) == pytest.approx(-4.25, abs=0.1)
    np.testing.assert_allclose(ours, original, atol=0.05)
