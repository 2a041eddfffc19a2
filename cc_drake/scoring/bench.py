"""Benchmark and γ study of the scoring system, on synthetic cube trajectories.

- :func:`run_scoring_bench` / :func:`format_scoring_bench`: the whole reward for 20 fit +
  20 evaluation trajectories (198, 3), ours against the original's recipe (tslearn
  soft-DTW k-means γ = 0.5 + hard-DTW silhouette) on tslearn's own soft-DTW kernels, as
  the original ran it, and on ours (the ``paper`` profile's), same data, same run, one
  thread.
- :func:`run_gamma_study` / :func:`format_gamma_study`: how γ, downsampling and the unit
  of length change C and S; the numbers behind ``DEFAULT_GAMMA`` (docs/scoring.md).
- :func:`synthetic_trajectories`: the data of both, cube paths like the simulator's.
"""

from __future__ import annotations

import time

import numpy as np

from cc_drake.episode import FRAME_PERIOD, START_HEIGHT
from cc_drake.scoring.config import DEFAULT_RESOLUTION, ScorerConfig
from cc_drake.scoring.divergence import DEFAULT_GAMMA, soft_dtw_matrix
from cc_drake.scoring.scorer import Scorer

__all__ = [
    "STUDY_VARIANTS",
    "format_gamma_study",
    "format_scoring_bench",
    "run_gamma_study",
    "run_scoring_bench",
    "synthetic_trajectories",
]

CUBE_START = np.array([0.0, 0.0, START_HEIGHT])  # m, the default cube's centre on the table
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


def synthetic_trajectories(
    n_per_group: int,
    *,
    rng: np.random.Generator,
    n_frames: int = 198,
    noise: float = 5e-4,
    amplitudes_mm=((40.0, 150.0), (5.0, 40.0)),
    onsets_s=((0.10, 0.25), (0.15, 0.35)),
    heading: float = 0.6,
    heading_spread: float = 0.15,
    same_groups: bool = False,
):
    """Cube paths pushed by one plan: (2n, n_frames, 3) in metres and groups (2n,).

    Every cube starts near CUBE_START (±1 mm) and is pushed in about the same direction,
    ``heading`` (rad from x) with a normal spread ``heading_spread`` (rad; 0.15 ≈ 9°), as
    one plan pushes every cube. Group 0 ("light") slides a log-uniform distance in
    ``amplitudes_mm[0]`` with a smooth ramp of 0.25–0.45 s; group 1 ("heavy") jerks a
    distance in ``amplitudes_mm[1]`` and stops, 1 - exp(-t/τ) with τ 30–80 ms (the
    original's cubes moved 188 mm median at 0.01 kg, 13 mm at 0.34 kg). Motion starts at a uniform time in ``onsets_s[group]``. Gaussian
    noise ``noise`` (m) on every coordinate of every frame. ``same_groups``: both halves
    drawn from group 0, so the labels carry no information (a null case).

    >>> X, z = synthetic_trajectories(3, rng=np.random.default_rng(0))
    >>> X.shape, z.tolist()
    ((6, 198, 3), [0, 0, 0, 1, 1, 1])
    """
    t = np.arange(1, n_frames + 1) * FRAME_PERIOD
    groups = np.repeat([0, 1], n_per_group)
    paths = np.empty((2 * n_per_group, n_frames, 3))
    for index, group in enumerate(groups):
        kind = 0 if same_groups else int(group)
        low, high = amplitudes_mm[kind]
        amplitude = 1e-3 * np.exp(rng.uniform(np.log(low), np.log(high)))
        onset = rng.uniform(*onsets_s[kind])
        if kind == 0:
            phase = np.clip((t - onset) / rng.uniform(0.25, 0.45), 0.0, 1.0)
            profile = phase * phase * (3.0 - 2.0 * phase)
        else:
            profile = 1.0 - np.exp(-np.maximum(t - onset, 0.0) / rng.uniform(0.03, 0.08))
        angle = heading + rng.normal(0.0, heading_spread)
        direction = np.array([np.cos(angle), np.sin(angle), 0.0])
        start = CUBE_START + np.append(rng.normal(0.0, 1e-3, 2), 0.0)
        paths[index] = start + amplitude * profile[:, None] * direction
    paths += rng.normal(0.0, noise, paths.shape)
    return paths, groups


def _draw(seed: int, n_per_group: int = 10, **variant):
    """(fit_x, fit_z, eval_x, eval_z) of one seed: two independent draws."""
    rng = np.random.default_rng(seed)
    fit_x, fit_z = synthetic_trajectories(n_per_group, rng=rng, **variant)
    eval_x, eval_z = synthetic_trajectories(n_per_group, rng=rng, **variant)
    return fit_x, fit_z, eval_x, eval_z


def _timed_once(scorer: Scorer, data):
    """(wall ms, process CPU ms, result) of one scoring."""
    wall, cpu = time.perf_counter(), time.process_time()
    result = scorer.score(*data)
    return 1e3 * (time.perf_counter() - wall), 1e3 * (time.process_time() - cpu), result


def run_scoring_bench(*, repeats: int = 5, seed: int = 0) -> dict:
    """Time the whole reward on 20 + 20 trajectories (198, 3), ours vs the original.

    ``original``: the original's recipe as it ran (tslearn's kernels); ``original_ours``:
    the same recipe on our soft-DTW kernels (what ``--profile paper`` runs), whose scores
    must equal the original's. ``speedup`` is ours against ``original``,
    ``kernel_speedup`` ``original`` against ``original_ours``. All run on one thread (BLAS limited to 1) after a warm-up (numba compilation or
    cache load, tslearn's compilation), alternating so that both see the same machine
    load. Wall and process-CPU medians in ms (CPU time is what one core spends, robust
    to other processes on a shared machine), their ratios, and both scores.
    """
    from threadpoolctl import threadpool_limits

    if repeats < 1:
        raise ValueError(f"repeats must be ≥ 1, got {repeats}")
    data = _draw(seed)
    scorers = {"ours": Scorer(), "original": Scorer(ScorerConfig.original(), kernels="tslearn"),
               "original_ours": Scorer(ScorerConfig.original())}
    timings = {name: {"wall": [], "cpu": []} for name in scorers}
    results = {}
    with threadpool_limits(limits=1):
        for scorer in scorers.values():
            scorer.score(*data)  # warm-up
        for _ in range(repeats):
            for name, scorer in scorers.items():
                wall, cpu, results[name] = _timed_once(scorer, data)
                timings[name]["wall"].append(wall)
                timings[name]["cpu"].append(cpu)
    entries = {
        name: {
            "recipe": _describe(scorers[name]),
            "median_ms": float(np.median(timings[name]["wall"])),
            "median_cpu_ms": float(np.median(timings[name]["cpu"])),
            "times_ms": timings[name]["wall"],
            "cpu_times_ms": timings[name]["cpu"],
            "f1": results[name].f1,
            "silhouette": results[name].silhouette,
            "reward": results[name].reward,
            "degenerate": results[name].degenerate,
        }
        for name in scorers
    }
    speedup = entries["original"]["median_ms"] / entries["ours"]["median_ms"]
    cpu_speedup = entries["original"]["median_cpu_ms"] / entries["ours"]["median_cpu_ms"]
    kernel_speedup = entries["original"]["median_cpu_ms"] / entries["original_ours"]["median_cpu_ms"]
    return {
        "n_fit": int(data[0].shape[0]),
        "n_eval": int(data[2].shape[0]),
        "n_frames": int(data[0].shape[1]),
        "repeats": repeats,
        "seed": seed,
        **entries,
        "speedup": speedup,
        "cpu_speedup": cpu_speedup,
        "kernel_speedup": kernel_speedup,
        "targets": {"ours_ms_at_most": 100.0, "speedup_at_least": 15.0},
        "meets_targets": bool(entries["ours"]["median_cpu_ms"] <= 100.0 and cpu_speedup >= 15.0),
    }


def _describe(scorer: Scorer) -> str:
    return (
        f"{scorer.config.clustering}, γ={scorer.config.gamma:g} m², "
        f"silhouette={scorer.config.silhouette}, k={scorer.config.silhouette_weight:g}"
    )


def format_scoring_bench(result: dict) -> str:
    """A readable table of :func:`run_scoring_bench`'s result."""
    lines = [
        f"scoring: {result['n_fit']} fit + {result['n_eval']} eval trajectories of "
        f"({result['n_frames']}, 3), median of {result['repeats']}, one thread",
        f"{'recipe':<13} {'wall ms':>9} {'cpu ms':>9} {'C':>6} {'S':>7} {'R':>7}  details",
    ]
    for name in ("ours", "original", "original_ours"):
        entry = result[name]
        lines.append(
            f"{name:<13} {entry['median_ms']:>9.1f} {entry['median_cpu_ms']:>9.1f} "
            f"{entry['f1']:>6.3f} {entry['silhouette']:>7.3f} {entry['reward']:>7.3f}  "
            f"{entry['recipe']}"
            + (f" [degenerate: {entry['degenerate']}]" if entry["degenerate"] else "")
        )
    lines.append(
        f"original recipe on our kernels (original_ours, the `paper` profile's scorer): "
        f"{result['kernel_speedup']:.1f}x cpu faster than on tslearn's"
    )
    targets = result["targets"]
    lines.append(
        f"speedup {result['cpu_speedup']:.1f}x cpu, {result['speedup']:.1f}x wall "
        f"(target ≥ {targets['speedup_at_least']:g}x); ours {result['ours']['median_cpu_ms']:.1f}"
        f" ms cpu (target ≤ {targets['ours_ms_at_most']:g} ms): "
        + ("met" if result["meets_targets"] else "NOT met")
    )
    return "\n".join(lines)


def _scores(scorer: Scorer, seeds, variant, scale: float = 1.0) -> dict:
    """Mean and standard error of C and S over seeds, and the mean ms per reward.

    variant: keyword arguments of synthetic_trajectories, or a function of the seed
    returning (fit_x, fit_z, eval_x, eval_z), e.g. simulator rollouts.
    """
    rows = []
    for seed in seeds:
        draw = variant(seed) if callable(variant) else _draw(seed, **variant)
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

    trajectories = _draw(seed)[0]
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

    - "scores": per γ (m²) and variant, mean ± s.e. of C and S over seeds (10 + 10 fit
      and 10 + 10 eval trajectories per seed), k-medoids, divergence silhouette.
      ``variants`` maps names to synthetic_trajectories arguments or to functions of
      the seed giving (fit_x, fit_z, eval_x, eval_z), to rerun the study on real data.
    - "regime": what the divergence measures at each γ (:func:`_regime`).
    - "downsample": per factor, on each variant at DEFAULT_GAMMA, with ms per reward.
    - "units": the default data in metres (γ) and in millimetres (γ·1e6 mm²).
    - "original": the original recipe on ``original_seeds`` per variant (slow).
    """
    Scorer().score(*_draw(0, 3))  # warm-up: numba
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
    header = "| γ (m²) | " + " | ".join(f"C {n}" for n in names) + " | "
    header += " | ".join(f"S {n}" for n in names) + " |"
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
              "", "| factor | " + " | ".join(f"C {n}" for n in names) + " | ms per reward |",
              "|" + "---|" * (2 + len(names))]
    for row in study["downsample"]:
        cells = [_cell(row[n], "f1") for n in names]
        lines.append(f"| {row['downsample']} | " + " | ".join(cells)
                     + f" | {row[names[0]]['ms']:.1f} |")
    metres, millimetres = study["units"]["metres"], study["units"]["millimetres"]
    lines += ["", f"Units: metres with γ = {DEFAULT_GAMMA:g} m²: C {metres['f1']:.6f}, "
              f"S {metres['silhouette']:.6f}; millimetres with γ = {DEFAULT_GAMMA * 1e6:g} mm²: "
              f"C {millimetres['f1']:.6f}, S {millimetres['silhouette']:.6f}."]
    original = study["original"]
    if original["seeds"]:
        lines += ["", f"Original recipe (tslearn k-means γ = 0.5, hard-DTW silhouette), "
                  f"{original['seeds']} seeds: "
                  + "; ".join(f"{n}: C {_cell(original[n], 'f1')}, S {_cell(original[n], 'silhouette')}"
                              for n in names)
                  + f"; {original[names[0]]['ms']:.0f} ms per reward."]
    return "\n".join(lines)


if __name__ == "__main__":
    print(format_scoring_bench(run_scoring_bench()))
    print()
    print(format_gamma_study(run_gamma_study()))
