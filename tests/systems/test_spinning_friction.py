"""Spinning friction: a spinning cube spins down as 0.5 mu_spin * f_n * t = I * dw.

The factor is the cube's own Bullet coefficient; Bullet combines it with the table's
(lateral 0.5, spinning 0) to 0.5 mu_spin (cc_drake.scene.friction)."""

import numpy as np
import pytest

from cc_drake import Factors
from cc_drake.episode import FRAME_PERIOD
from cc_drake.scene import SceneConfig, Variation

MODELS = ("table", "per_contact")


def _spin_down(factors: Factors, hold_plan, *, w0: float = 5.0, frames: int = 100,
               spinning: bool = True, model: str = "table") -> np.ndarray:
    """The cube's yaw rate (rad/s) per frame after starting at w0 about z."""
    variation = Variation(factors, SceneConfig(spinning_friction=spinning, spinning_model=model))
    variation.begin()
    variation.plan_source.set_plan(hold_plan)
    plant = variation.plant
    plant_context = plant.GetMyMutableContextFromRoot(variation.context)
    plant.SetVelocities(plant_context, variation.cube, [0.0, 0.0, w0, 0.0, 0.0, 0.0])
    rates = []
    for frame in range(1, frames + 1):
        variation.simulator.AdvanceTo(frame * FRAME_PERIOD)
        rates.append(plant.GetVelocities(plant_context, variation.cube)[2])
    return np.array(rates)


def _stop_time(rates: np.ndarray) -> float:
    stopped = np.flatnonzero(np.abs(rates) < 0.05)
    return (stopped[0] + 1) * FRAME_PERIOD if stopped.size else np.inf


@pytest.mark.parametrize("model", MODELS)
def test_spin_down_matches_the_analytic_time(hold_plan, model):
    """No lateral friction: only spinning friction acts, t = I * w0 / (0.5 mu * m * g)."""
    factors = Factors(lateral_friction=0.0, spinning_friction=0.02)
    rates = _spin_down(factors, hold_plan, model=model)
    inertia = factors.mass * factors.size**2 / 6
    analytic = inertia * 5.0 / (0.5 * factors.spinning_friction * factors.mass * 9.81)
    assert _stop_time(rates) == pytest.approx(analytic, rel=0.25)
    assert np.all(rates > -0.05)  # it stops; it never spins back


@pytest.mark.parametrize("model", MODELS)
def test_larger_spinning_friction_stops_sooner(hold_plan, model):
    times = [_stop_time(_spin_down(Factors(lateral_friction=0.1, spinning_friction=mu), hold_plan,
                                   model=model)) for mu in (0.001, 0.01, 0.1)]
    assert times[0] > times[1] > times[2]


def test_the_yaw_trajectory_follows_the_factor_across_its_range():
    """The original's cube turns less the larger spinning friction is, over the whole
    range (spin_sweep recording: median final |yaw| 0.22 rad at 0.001, 0.004 at 1.0);
    ours too, on the same plans."""
    from cc_drake.fidelity import replay_recording
    from cc_drake.fidelity.metrics import final_yaw
    from cc_drake.fidelity.recording import RECORDINGS_DIR, load_recording

    sweep = load_recording(RECORDINGS_DIR / "spin_sweep.npz").select(sets=[0, 3, 6],
                                                                     plans=range(16))
    ours, failed = replay_recording(sweep, backend="threads", workers=2)
    assert not failed.any()
    yaw_ours = [np.median(final_yaw(ours.cube_quaternion_xyzw[i])) for i in range(3)]
    yaw_original = [np.median(final_yaw(sweep.cube_quaternion_xyzw[i])) for i in range(3)]
    assert yaw_original[0] > yaw_original[1] > yaw_original[2]
    assert yaw_ours[0] > yaw_ours[1] > yaw_ours[2]
    assert yaw_ours[0] > 3 * yaw_ours[2]


def test_without_the_system_the_factor_has_no_effect(hold_plan):
    a = _spin_down(Factors(lateral_friction=0.0, spinning_friction=0.01), hold_plan,
                   frames=20, spinning=False)
    assert a[-1] == pytest.approx(5.0, abs=0.05)  # frictionless: keeps spinning
