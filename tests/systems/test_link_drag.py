"""Bullet's link drag: -m v (d + d|v|), -I w (d + d|w|) per link, as joint torques."""

import numpy as np
import pytest

from cc_drake import Factors
from cc_drake.episode import START_POSITIONS
from cc_drake.scene import SceneConfig, Variation
from cc_drake.systems.link_drag import LinkDrag


@pytest.fixture(scope="module")
def scene():
    variation = Variation(Factors(), SceneConfig(link_drag="exact"))
    drag = LinkDrag(variation.plant, variation.robot)
    return variation, drag, drag.CreateDefaultContext()


def _Drag(scene, q, v):
    variation, drag, context = scene
    drag.get_input_port().FixValue(context, np.r_[q, v])
    return drag.get_output_port().Eval(context)


def test_slow_motion_drag_is_d_times_the_mass_matrix(scene):
    """For small speeds the quadratic terms vanish: tau = -d M(q) v exactly (the mass
    matrix is the sum of J^T M_i J over the links)."""
    variation = scene[0]
    plant = variation.plant
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, variation.robot, START_POSITIONS)
    rows = np.flatnonzero(plant.MakeActuationMatrix().any(axis=1))
    mass = plant.CalcMassMatrix(context)[np.ix_(rows, rows)]
    v = 1e-6 * np.random.default_rng(0).uniform(-1, 1, 9)
    tau = _Drag(scene, START_POSITIONS, v)[rows]
    np.testing.assert_allclose(tau, -0.5 * mass @ v, rtol=1e-4, atol=1e-14)


def test_the_drag_grows_faster_than_linearly_and_opposes_the_motion(scene):
    v = np.zeros(9)
    v[0] = 1.0
    slow = _Drag(scene, START_POSITIONS, v)
    fast = _Drag(scene, START_POSITIONS, 4 * v)
    rows = np.flatnonzero(scene[0].plant.MakeActuationMatrix().any(axis=1))
    assert slow[rows][0] < 0
    assert abs(fast[rows][0]) > 4 * abs(slow[rows][0])  # the |v| and |w| terms
    assert np.all(_Drag(scene, START_POSITIONS, np.zeros(9)) == 0)
