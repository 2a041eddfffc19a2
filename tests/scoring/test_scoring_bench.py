"""The benchmark, the γ study and their synthetic trajectories."""

import numpy as np
import pytest

from cc_drake.scoring.bench import (
    format_gamma_study,
    format_scoring_bench,
    run_gamma_study,
    run_scoring_bench,
    synthetic_trajectories,
)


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


def test_format_scoring_bench_shows_the_recipes_and_the_verdict():
    entry = {"recipe": "r", "median_ms": 50.0, "median_cpu_ms": 48.0, "f1": 1.0,
             "silhouette": 0.5, "reward": 1.05, "degenerate": None}
    result = {"n_fit": 20, "n_eval": 20, "n_frames": 198, "repeats": 1, "seed": 0,
              "ours": entry, "original": {**entry, "median_ms": 1500.0, "median_cpu_ms": 1440.0},
              "original_ours": {**entry, "median_ms": 700.0, "median_cpu_ms": 690.0},
              "speedup": 30.0, "cpu_speedup": 30.0, "kernel_speedup": 2.087,
              "targets": {"ours_ms_at_most": 100.0, "speedup_at_least": 15.0},
              "meets_targets": True}
    text = format_scoring_bench(result)
    assert "1500.0" in text and "1440.0" in text and "48.0" in text and "30.0x" in text
    assert "690.0" in text and "2.1x cpu faster" in text
    assert text.endswith("met")
    assert "NOT met" in format_scoring_bench({**result, "meets_targets": False})


@pytest.mark.slow  # ~9 s, mostly tslearn compiling its DTW (the regime reference)
def test_gamma_study_in_millimetres_equals_the_study_in_metres():
    study = run_gamma_study(seeds=range(2), gammas=(1e-3, 0.5), variants={"amplitude": {}},
                            downsamples=(1, 2), original_seeds=())
    metres, millimetres = study["units"]["metres"], study["units"]["millimetres"]
    assert millimetres["f1"] == pytest.approx(metres["f1"], abs=1e-9)
    assert millimetres["silhouette"] == pytest.approx(metres["silhouette"], abs=1e-9)
    assert [row["gamma"] for row in study["scores"]] == [1e-3, 0.5]
    regime = study["regime"]
    assert regime[0]["rho_dtw"] > regime[1]["rho_dtw"]  # small γ behaves like hard DTW
    assert regime[1]["rho_lockstep"] > 0.99  # γ = 0.5 m²: a lockstep sum
    text = format_gamma_study(study)
    assert "| 0.001 |" in text and "ρ with DTW cost" in text


@pytest.mark.slow  # the original recipe: ~15 s with tslearn's first-use compilation
def test_scoring_bench_runs_both_recipes_on_the_same_data():
    result = run_scoring_bench(repeats=1)
    assert result["n_fit"] == result["n_eval"] == 20 and result["n_frames"] == 198
    for name in ("ours", "original", "original_ours"):
        assert result[name]["degenerate"] is None
        assert 0.0 <= result[name]["f1"] <= 1.0 and result[name]["median_ms"] > 0.0
        assert not {"c", "s", "r"} & result[name].keys()  # the scores by their names
    for key in ("f1", "silhouette", "reward"):  # one recipe, two sets of kernels: the same scores
        assert result["original_ours"][key] == pytest.approx(result["original"][key], abs=1e-12)
    assert result["kernel_speedup"] == pytest.approx(
        result["original"]["median_cpu_ms"] / result["original_ours"]["median_cpu_ms"])
    assert result["speedup"] == pytest.approx(
        result["original"]["median_ms"] / result["ours"]["median_ms"])
    assert result["cpu_speedup"] == pytest.approx(
        result["original"]["median_cpu_ms"] / result["ours"]["median_cpu_ms"])
    assert result["ours"]["median_cpu_ms"] < result["original"]["median_cpu_ms"]
