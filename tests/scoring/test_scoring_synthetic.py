"""The synthetic cube trajectories of the scoring's tests, benchmark and γ study."""

import numpy as np

from cc_drake.scoring.synthetic import draw_fit_and_eval, synthetic_trajectories


def test_synthetic_trajectories_are_reproducible_cube_paths_in_metres():
    X, z = synthetic_trajectories(4, rng=np.random.default_rng(0))
    again, _ = synthetic_trajectories(4, rng=np.random.default_rng(0))
    np.testing.assert_array_equal(X, again)
    assert X.shape == (8, 198, 3) and z.tolist() == [0] * 4 + [1] * 4
    moved = np.linalg.norm(X[:, -10:].mean(axis=1) - X[:, :10].mean(axis=1), axis=1)
    assert np.all((moved[:4] > 0.035) & (moved[:4] < 0.155))  # light: 40-150 mm
    assert np.all((moved[4:] > 0.003) & (moved[4:] < 0.045))  # heavy: 5-40 mm
    np.testing.assert_allclose(X[:, 0, 2], 0.0325, atol=3e-3)  # resting on the table


def test_null_case_draws_both_halves_from_one_group():
    X, _ = synthetic_trajectories(20, rng=np.random.default_rng(1), same_groups=True)
    moved = np.linalg.norm(X[:, -1] - X[:, 0], axis=1)
    assert np.all(moved > 0.035)


def test_fit_and_eval_are_two_independent_draws_of_one_seed():
    fit_x, fit_z, eval_x, eval_z = draw_fit_and_eval(3, 4)
    np.testing.assert_array_equal(draw_fit_and_eval(3, 4)[2], eval_x)
    assert fit_x.shape == eval_x.shape == (8, 198, 3)
    assert fit_z.tolist() == eval_z.tolist() == [0] * 4 + [1] * 4
    assert not np.allclose(fit_x, eval_x)
