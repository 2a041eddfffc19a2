"""The γ study: how γ, downsampling and the unit of length change the clustering F1 and
the silhouette; the numbers behind ``DEFAULT_GAMMA`` (docs/scoring.md).

``python -m cc_drake.studies.gamma`` prints its tables (a few minutes).
"""

from __future__ import annotations

import time

import numpy as np

from cc_drake.scoring.config import DEFAULT_RESOLUTION, ScorerConfig
from cc_drake.scoring.divergence import DEFAULT_GAMMA, soft_dtw_matrix
from cc_drake.scoring.scorer import Scorer
from cc_drake.scoring.synthetic import draw_fit_and_eval

__all__ = ["STUDY_VARIANTS", "format_gamma_study", "run_gamma_study"]

STUDY_GAMMAS = (1e-6, 1e-5, 1e-4, 3e-4, 1e-3, 3e-3, 1e-2, 3e-2, 0.1, 0.5)
STUDY_DOWNSAMPLES = (1, 2, 3, 6)
STUDY_VARIANTS = {
    # name: keyword arguments of synthetic_trajectories
    "amplitude": {},
    "timing nuisance": {"amplitudes_mm": ((30.0, 80.0), (10.0, 40.0)),
                        "onsets_s": ((0.05, 0.45), (0.05, 0.45))},
    "timing signal": {"amplitudes_mm": ((20.0, 60.0), (20.0, 60.0)),
                      "onsets_s": ((0.05, 0.15), (0.30, 0.40))},
    "null": {"same_groups": True},
}
"""Study data: groups differing in distance moved (the default data), in distance with
onsets spread so widely that timing is a nuisance, only in onset (timing is the signal),
and not at all (two draws from one distribution)."""


def _scores(scorer: Scorer, seeds, variant, scale: float = 1.0) -> dict:
    """Mean and standard error of the F1 and the silhouette over seeds, and the mean ms
    per reward.

    variant: keyword arguments of synthetic_trajectories, or a function of the seed
    returning (fit_x, fit_z, eval_x, eval_z), e.g. simulator rollouts.
    """
    rows = []
    for seed in seeds:
        draw = variant(seed) if callable(variant) else draw_fit_and_eval(seed, **variant)
        fit_x, fit_z, eval_x, eval_z = draw
        start = time.perf_counter()
        result = scorer.score(scale * fit_x, fit_z, scale * eval_x, eval_z)
        rows.append((result.f1, result.silhouette, 1e3 * (time.perf_counter() - start)))
    rows = np.array(rows)
    sem = rows.std(axis=0) / np.sqrt(max(1, len(rows) - 1))
    return {"f1": rows[:, 0].mean(), "f1_sem": sem[0], "silhouette": rows[:, 1].mean(),
            "silhouette_sem": sem[1], "ms": rows[:, 2].mean(),
            "degenerate": sum(scorer.degenerate_counts.values())}


def _regime(gammas, seed: int = 0) -> list:
    """What D measures at each γ, on 20 trajectories of the default data.

    Compared with the hard-DTW cost (the γ → 0 limit) and with the lockstep sum
    Σ_t |x_t - y_t|² (what a very large γ approaches), by Spearman rank correlation.
    """
    from scipy.stats import spearmanr
    from tslearn.metrics import cdist_dtw

    trajectories = draw_fit_and_eval(seed)[0]
    upper = np.triu_indices(trajectories.shape[0], 1)
    hard = (cdist_dtw(trajectories) ** 2)[upper]
    lockstep = ((trajectories[:, None] - trajectories[None]) ** 2).sum(axis=(2, 3))[upper]
    rows = []
    for gamma in gammas:
        sdtw = soft_dtw_matrix(trajectories, gamma=gamma)
        self_sdtw = np.diag(sdtw)
        divergence = (sdtw - 0.5 * (self_sdtw[:, None] + self_sdtw[None, :]))[upper]
        rows.append({
            "gamma": gamma,
            "self_sdtw": float(np.median(self_sdtw)),
            "median_d": float(np.median(divergence)),
            "excess_over_dtw": float(np.median(divergence / hard - 1.0)),
            "rho_dtw": float(spearmanr(divergence, hard)[0]),
            "rho_lockstep": float(spearmanr(divergence, lockstep)[0]),
        })
    return rows


def run_gamma_study(
    *,
    seeds=range(40),
    gammas=STUDY_GAMMAS,
    variants=STUDY_VARIANTS,
    downsamples=STUDY_DOWNSAMPLES,
    original_seeds=range(5),
) -> dict:
    """The γ study (a few minutes at the defaults; docs/scoring.md has its output).

    - "scores": per γ (m²) and variant, mean ± s.e. of F1 and silhouette over seeds (10 + 10 fit
      and 10 + 10 eval trajectories per seed), k-medoids, divergence silhouette.
      ``variants`` maps names to synthetic_trajectories arguments or to functions of
      the seed giving (fit_x, fit_z, eval_x, eval_z), to rerun the study on real data.
    - "regime": what the divergence measures at each γ (:func:`_regime`).
    - "downsample": per factor, on each variant at DEFAULT_GAMMA, with ms per reward.
    - "units": the default data in metres (γ) and in millimetres (γ·1e6 mm²).
    - "original": the original recipe on ``original_seeds`` per variant (slow).
    """
    Scorer().score(*draw_fit_and_eval(0, 3))  # warm-up: numba
    study = {"seeds": len(seeds), "variants": list(variants), "scores": [], "downsample": []}
    for gamma in gammas:
        row = {"gamma": gamma}
        for name, variant in variants.items():
            row[name] = _scores(Scorer(ScorerConfig(gamma=gamma)), seeds, variant)
        study["scores"].append(row)
    study["regime"] = _regime(gammas)
    for factor in downsamples:
        row = {"downsample": factor}
        for name, variant in variants.items():
            row[name] = _scores(Scorer(ScorerConfig(downsample=factor)), seeds, variant)
        study["downsample"].append(row)
    study["units"] = {
        "metres": _scores(Scorer(), seeds, {}),
        "millimetres": _scores(
            Scorer(ScorerConfig(gamma=DEFAULT_GAMMA * 1e6, resolution=DEFAULT_RESOLUTION * 1e3)),
            seeds, {}, scale=1e3,
        ),
    }
    study["original"] = {"seeds": len(original_seeds)}
    if len(original_seeds):
        for name, variant in variants.items():
            study["original"][name] = _scores(Scorer(ScorerConfig.original()), original_seeds,
                                              variant)
    return study


def _cell(entry: dict, key: str) -> str:
    return f"{entry[key]:.3f} ± {entry[key + '_sem']:.3f}"


def format_gamma_study(study: dict) -> str:
    """Markdown tables of :func:`run_gamma_study`'s result."""
    names = study["variants"]
    header = "| γ (m²) | " + " | ".join(f"f1 {n}" for n in names) + " | "
    header += " | ".join(f"silhouette {n}" for n in names) + " |"
    lines = [f"Means ± standard errors over {study['seeds']} seeds.", "", header,
             "|" + "---|" * (1 + 2 * len(names))]
    for row in study["scores"]:
        cells = [_cell(row[n], "f1") for n in names] + [_cell(row[n], "silhouette") for n in names]
        lines.append(f"| {row['gamma']:g} | " + " | ".join(cells) + " |")
    lines += ["", "| γ (m²) | median sdtw(x, x) | median D | D / DTW cost - 1 | "
              "ρ with DTW cost | ρ with lockstep sum |", "|---|---|---|---|---|---|"]
    for row in study["regime"]:
        lines.append(
            f"| {row['gamma']:g} | {row['self_sdtw']:.3g} | {row['median_d']:.3g} | "
            f"{row['excess_over_dtw']:.3f} | {row['rho_dtw']:.4f} | {row['rho_lockstep']:.4f} |"
        )
    lines += ["", f"Downsampling at γ = {DEFAULT_GAMMA:g} m² (means of consecutive frames):",
              "", "| factor | " + " | ".join(f"f1 {n}" for n in names) + " | ms per reward |",
              "|" + "---|" * (2 + len(names))]
    for row in study["downsample"]:
        cells = [_cell(row[n], "f1") for n in names]
        lines.append(f"| {row['downsample']} | " + " | ".join(cells)
                     + f" | {row[names[0]]['ms']:.1f} |")
    metres, millimetres = study["units"]["metres"], study["units"]["millimetres"]
    lines += ["", f"Units: metres with γ = {DEFAULT_GAMMA:g} m²: f1 {metres['f1']:.6f}, "
              f"silhouette {metres['silhouette']:.6f}; millimetres with γ = "
              f"{DEFAULT_GAMMA * 1e6:g} mm²: f1 {millimetres['f1']:.6f}, silhouette "
              f"{millimetres['silhouette']:.6f}."]
    original = study["original"]
    if original["seeds"]:
        lines += ["", f"Original recipe (tslearn k-means γ = 0.5, hard-DTW silhouette), "
                  f"{original['seeds']} seeds: "
                  + "; ".join(f"{n}: f1 {_cell(original[n], 'f1')}, "
                              f"silhouette {_cell(original[n], 'silhouette')}" for n in names)
                  + f"; {original[names[0]]['ms']:.0f} ms per reward."]
    return "\n".join(lines)


if __name__ == "__main__":
    print(format_gamma_study(run_gamma_study()))
