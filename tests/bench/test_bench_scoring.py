"""The scoring benchmark: ours against the original's recipe, what it writes and prints."""

import pytest

from cc_drake.bench import format_scoring_bench, run_scoring_bench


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
    assert text.splitlines()[1].split()[5:8] == ["f1", "silhouette", "reward"]
    assert "1500.0" in text and "1440.0" in text and "48.0" in text and "30.0x" in text
    assert "690.0" in text and "2.1x cpu faster" in text
    assert text.endswith("met")
    assert "NOT met" in format_scoring_bench({**result, "meets_targets": False})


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
