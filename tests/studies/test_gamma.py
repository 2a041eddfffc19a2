"""The γ study behind DEFAULT_GAMMA (docs/scoring.md)."""

import pytest

from cc_drake.studies.gamma import format_gamma_study, run_gamma_study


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
    assert "| f1 amplitude | silhouette amplitude |" in text
