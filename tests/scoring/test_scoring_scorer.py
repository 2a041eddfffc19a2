"""The reward R = C + k·S: real scores, invariances, degenerate input, input errors."""

import dataclasses

import numpy as np
import pytest
from sklearn.metrics import f1_score, silhouette_score
from tslearn.metrics import cdist_dtw

from cc_drake.scoring import (
    DEFAULT_GAMMA,
    DEGENERATE_REASONS,
    Scorer,
    ScorerConfig,
    ScoreResult,
    soft_dtw_divergence_matrix,
)
from cc_drake.scoring.synthetic import synthetic_trajectories


def _draw(seed, n_per_group=6, every=4, **kwargs):
    """Fit and eval sets from one scenario; every `every`-th of 198 frames (fast)."""
    rng = np.random.default_rng(seed)
    fit_x, fit_z = synthetic_trajectories(n_per_group, rng=rng, **kwargs)
    eval_x, eval_z = synthetic_trajectories(n_per_group, rng=rng, **kwargs)
    return fit_x[:, ::every], fit_z, eval_x[:, ::every], eval_z


SEPARABLE = {"amplitudes_mm": ((120.0, 150.0), (5.0, 10.0)), "heading_spread": 0.02}


@pytest.mark.parametrize("seed", range(3))
def test_well_separated_groups_score_c_one_and_s_near_one(seed):
    result = Scorer().score(*_draw(seed, **SEPARABLE))
    assert result.degenerate is None
    assert result.f1 == 1.0
    assert result.silhouette > 0.9
    assert result.reward == pytest.approx(result.f1 + 0.1 * result.silhouette)


def test_c_and_s_are_sklearns_f1_and_silhouette_of_the_assignment():
    fit_x, fit_z, eval_x, eval_z = _draw(0)
    scorer = Scorer(ScorerConfig(silhouette_weight=0.3, resolution=0.0))
    result = scorer.score(fit_x, fit_z, eval_x, eval_z)
    assert result.f1 == f1_score(eval_z, result.eval_assignment, pos_label=1)
    D = np.maximum(soft_dtw_divergence_matrix(eval_x, gamma=DEFAULT_GAMMA), 0.0)
    assert result.silhouette == pytest.approx(
        silhouette_score(D, result.eval_assignment, metric="precomputed"), rel=1e-12)
    assert result.reward == pytest.approx(result.f1 + 0.3 * result.silhouette)


@pytest.mark.slow  # ~5 s: tslearn compiles its DTW on first use
def test_dtw_silhouette_is_the_originals_hard_dtw_silhouette():
    fit_x, fit_z, eval_x, eval_z = _draw(1)
    scorer = Scorer(ScorerConfig(silhouette="dtw", resolution=0.0))
    result = scorer.score(fit_x, fit_z, eval_x, eval_z)
    expected = silhouette_score(cdist_dtw(eval_x), result.eval_assignment, metric="precomputed")
    assert result.silhouette == pytest.approx(expected, rel=1e-12)


def test_one_distribution_gives_chance_c_and_silhouette_near_zero():
    """Every trajectory the same path plus noise: the labels carry nothing."""
    path = np.linspace(0.0, 1.0, 40)[:, None] * [0.05, 0.02, 0.0]
    labels = np.repeat([0, 1], 6)
    scorer, results = Scorer(), []
    for seed in range(24):
        rng = np.random.default_rng(seed)
        fit_x, eval_x = (path + rng.normal(0.0, 2e-3, (12, 40, 3)) for _ in range(2))
        results.append(scorer.score(fit_x, labels, eval_x, labels))
    real = [r for r in results if r.degenerate is None]
    assert len(real) >= 20
    assert 0.3 < np.mean([r.f1 for r in real]) < 0.7
    assert abs(np.mean([r.silhouette for r in real])) < 0.1


def test_scores_do_not_depend_on_the_order_of_objects():
    fit_x, fit_z, eval_x, eval_z = _draw(2)
    rng = np.random.default_rng(0)
    fit_order, eval_order = rng.permutation(fit_z.size), rng.permutation(eval_z.size)
    result = Scorer().score(fit_x, fit_z, eval_x, eval_z)
    permuted = Scorer().score(fit_x[fit_order], fit_z[fit_order],
                              eval_x[eval_order], eval_z[eval_order])
    assert (permuted.f1, permuted.silhouette) == pytest.approx((result.f1, result.silhouette), rel=1e-12)
    np.testing.assert_array_equal(permuted.eval_assignment, result.eval_assignment[eval_order])
    np.testing.assert_array_equal(permuted.fit_assignment, result.fit_assignment[fit_order])


def test_swapping_the_labels_swaps_the_assignment_and_the_positive_group():
    fit_x, fit_z, eval_x, eval_z = _draw(3)
    result = Scorer().score(fit_x, fit_z, eval_x, eval_z)
    swapped = Scorer().score(fit_x, 1 - fit_z, eval_x, 1 - eval_z)
    np.testing.assert_array_equal(swapped.eval_assignment, 1 - result.eval_assignment)
    assert swapped.silhouette == pytest.approx(result.silhouette, rel=1e-12)
    assert swapped.f1 == f1_score(eval_z, result.eval_assignment, pos_label=0)


def test_downsampling_averages_frames_and_keeps_a_separable_score():
    fit_x, fit_z, eval_x, eval_z = _draw(4, every=1, **SEPARABLE)
    result = Scorer(ScorerConfig(downsample=3)).score(fit_x, fit_z, eval_x, eval_z)
    assert result.f1 == 1.0 and result.silhouette > 0.9
    assert Scorer(ScorerConfig(downsample=3))._downsampled(fit_x).shape == (12, 66, 3)


def test_result_is_frozen_and_its_arrays_read_only():
    result = Scorer().score(*_draw(5))
    with pytest.raises(dataclasses.FrozenInstanceError):
        result.f1 = 1.0
    with pytest.raises(ValueError):
        result.eval_assignment[0] = 1
    assert isinstance(result, ScoreResult)


def _assert_worst(result, reason, k=0.1):
    assert result.degenerate == reason
    assert (result.f1, result.silhouette, result.reward) == (0.0, -1.0, -k)


def _with(x, index, value):
    x = x.copy()
    x[index] = value
    return x


@pytest.mark.parametrize("which", ["fit", "eval"])
@pytest.mark.parametrize(
    "index, value, reason",
    [
        ((2,), np.nan, "failed episode"),
        ((1, 4, 0), np.nan, "non-finite trajectory"),
        ((0, 0, 2), np.inf, "non-finite trajectory"),
        ((3, 9, 1), -np.inf, "non-finite trajectory"),
    ],
)
def test_failed_episodes_and_non_finite_values_give_the_worst_result(which, index, value, reason):
    fit_x, fit_z, eval_x, eval_z = _draw(6)
    if which == "fit":
        fit_x = _with(fit_x, index, value)
    else:
        eval_x = _with(eval_x, index, value)
    scorer = Scorer(ScorerConfig(silhouette_weight=0.2))
    result = scorer.score(fit_x, fit_z, eval_x, eval_z)
    _assert_worst(result, reason, k=0.2)
    assert result.eval_assignment.tolist() == [-1] * 12
    assert scorer.degenerate_counts[reason] == 1 and scorer.n_scored == 1
    assert sum(scorer.degenerate_counts.values()) == 1


@pytest.mark.parametrize("which", ["fit", "eval"])
def test_identical_trajectories_give_the_worst_result(which):
    fit_x, fit_z, eval_x, eval_z = _draw(7)
    if which == "fit":
        fit_x = np.repeat(fit_x[:1], fit_x.shape[0], axis=0)
    else:
        eval_x = np.repeat(eval_x[:1], eval_x.shape[0], axis=0)
    scorer = Scorer()
    _assert_worst(scorer.score(fit_x, fit_z, eval_x, eval_z), "identical trajectories")
    assert scorer.degenerate_counts["identical trajectories"] == 1


def test_everything_assigned_to_one_group_gives_the_worst_result():
    fit_x, fit_z, eval_x, eval_z = _draw(8, **SEPARABLE)
    heavy_only = eval_x[eval_z == 1]  # all near one medoid
    labels = np.repeat([0, 1], 3)
    scorer = Scorer()
    result = scorer.score(fit_x, fit_z, heavy_only, labels)
    _assert_worst(result, "one cluster")
    assert result.eval_assignment.tolist() == [1] * 6  # the assignment is still reported
    assert sorted(set(result.fit_assignment.tolist())) == [0, 1]
    assert scorer.degenerate_counts == {**dict.fromkeys(DEGENERATE_REASONS, 0), "one cluster": 1}


def test_the_worst_result_ranks_below_every_real_result():
    scorer = Scorer()
    real = [scorer.score(*_draw(seed)).reward for seed in range(5)]
    fit_x, fit_z, eval_x, eval_z = _draw(0)
    worst = scorer.score(_with(fit_x, (0,), np.nan), fit_z, eval_x, eval_z).reward
    assert worst <= min(real)


def test_tslearn_clustering_option_also_counts_degenerate_input():
    fit_x, fit_z, eval_x, eval_z = _draw(9)
    scorer = Scorer(ScorerConfig(clustering="tslearn"))
    result = scorer.score(fit_x, fit_z, _with(eval_x, (0,), np.nan), eval_z)
    _assert_worst(result, "failed episode")


@pytest.mark.parametrize(
    "change, message",
    [
        (lambda f, fz, e, ez: (f[0], fz, e, ez), "fit_trajectories must have shape"),
        (lambda f, fz, e, ez: (f, fz, e[..., None], ez), "eval_trajectories must have shape"),
        (lambda f, fz, e, ez: (f[:1], fz[:1], e, ez), "at least 2"),
        (lambda f, fz, e, ez: (f, fz, e[:2], ez[:2]), "at least 3"),
        (lambda f, fz, e, ez: (f, fz[:-1], e, ez), r"fit_labels must have shape \(12,\)"),
        (lambda f, fz, e, ez: (f, fz, e, ez[None]), "eval_labels must have shape"),
        (lambda f, fz, e, ez: (f, 2 * fz, e, ez), "exactly 0/1"),
        (lambda f, fz, e, ez: (f, fz, e, np.zeros_like(ez)), "both groups present"),
        (lambda f, fz, e, ez: (f, fz, e, ez + 0.5), "exactly 0/1"),
        (lambda f, fz, e, ez: (f, fz.astype(str), e, ez), "exactly 0/1"),
        (lambda f, fz, e, ez: (f, fz, e[:, :-1], ez), "differ in shape"),
        (lambda f, fz, e, ez: (f, fz, e[..., :2], ez), "differ in shape"),
        (lambda f, fz, e, ez: ("abc", fz, e, ez), "numeric array"),
    ],
)
def test_wrong_input_raises_value_error_naming_the_problem(change, message):
    scorer = Scorer()
    with pytest.raises(ValueError, match=message):
        scorer.score(*change(*_draw(10)))
    assert scorer.n_scored == 0


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"gamma": 0.0}, "gamma"),
        ({"clustering": "kmeans"}, "clustering"),
        ({"silhouette": "euclidean"}, "silhouette"),
        ({"silhouette_weight": -0.1}, "silhouette_weight"),
        ({"silhouette_weight": np.nan}, "silhouette_weight"),
        ({"downsample": 0}, "downsample"),
        ({"downsample": 1.5}, "downsample"),
        ({"downsample": np.inf}, "downsample"),
    ],
)
def test_bad_scorer_settings_raise(kwargs, message):
    with pytest.raises(ValueError, match=message):
        Scorer(ScorerConfig(**kwargs))
    config = ScorerConfig()  # a config changed after construction is checked too
    for name, value in kwargs.items():
        setattr(config, name, value)
    with pytest.raises(ValueError, match=message):
        Scorer(config)


def test_the_kernels_are_checked_and_the_config_is_a_scorer_config():
    with pytest.raises(ValueError, match="kernels"):
        Scorer(kernels="numpy")
    with pytest.raises(ValueError, match="config must be a ScorerConfig, got dict"):
        Scorer({"gamma": 0.5})


def test_the_scorer_keeps_a_copy_of_its_config():
    config = ScorerConfig.original()
    scorer = Scorer(config, kernels="tslearn")
    assert scorer.config == config and scorer.config is not config
    assert (scorer.config.gamma, scorer.config.clustering, scorer.config.silhouette) == (
        0.5, "tslearn", "dtw")
    assert scorer.kernels == "tslearn"
    config.gamma = 0.1
    assert scorer.config.gamma == 0.5
    assert Scorer().config == ScorerConfig()
    assert isinstance(Scorer(ScorerConfig(gamma=1)).config.gamma, float)


def test_a_scorer_pickles_with_its_counts():
    import pickle

    scorer = Scorer()
    scorer.score(*_draw(5))
    copy = pickle.loads(pickle.dumps(scorer))
    assert copy.n_scored == 1
    copy.score(*_draw(5))
    assert (copy.n_scored, scorer.n_scored) == (2, 1)


def test_micrometre_differences_below_the_resolution_do_not_separate():
    """Resting cubes that differ only by how far they sink (um) give the worst result."""
    rng = np.random.default_rng(0)
    sink = np.concatenate([rng.uniform(0.4e-6, 2.1e-6, 6), rng.uniform(4.9e-6, 5.6e-6, 6)])
    resting = np.zeros((12, 198, 3))
    resting[:, :, 2] = 0.0375 - sink[:, None]
    labels = np.repeat([0, 1], 6)
    scorer = Scorer()
    result = scorer.score(resting[::2], labels[::2], resting[1::2], labels[1::2])
    assert result.degenerate is not None and result.reward == pytest.approx(-0.1)
    # Without the resolution the sinking depth alone separates the groups.
    raw = Scorer(ScorerConfig(resolution=0.0)).score(resting[::2], labels[::2], resting[1::2], labels[1::2])
    assert raw.f1 == 1.0


def test_resolution_must_be_non_negative():
    with pytest.raises(ValueError, match="resolution"):
        Scorer(ScorerConfig(resolution=-1e-4))
