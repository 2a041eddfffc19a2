"""The time-step study: which physics step to use by default (issue 2, docs/design.md#episode).

For candidate steps that divide the 4 ms frame, against a 0.5 ms reference:

1. *Trajectory deviation*: over random plans and the factor extremes (each
   factor at the two ends of its full range, the others at their defaults),
   the cube-position error against the reference, per episode (max and mean
   over the 198 frames), summarised by its median and 90th percentile.
2. *Scores*: for each plan, a light-versus-heavy split (RQ1's mass groups,
   fit and evaluation sets drawn with a fixed seed) scored with the default
   scorer at each step: does F1 or the silhouette change against the reference?
3. *Cost*: median time of one episode (serial, reset included).

Point contact at the default step is included as a contact-model candidate.
"""

from __future__ import annotations

import time

import numpy as np

from cc_drake.factors import FACTOR_NAMES, FACTOR_RANGES, Factors

RQ1_MASS_GROUPS = ((0.01, 0.1733), (0.3367, 0.5))


def _extremes() -> list[Factors]:
    return [Factors(**{name: value}) for name in FACTOR_NAMES for value in FACTOR_RANGES[name]]


def _mass_split(rng, per_group: int) -> tuple[list[Factors], np.ndarray]:
    factors, labels = [], []
    for label, (low, high) in enumerate(RQ1_MASS_GROUPS):
        for mass in rng.uniform(low, high, per_group):
            factors.append(Factors(mass=float(mass)))
            labels.append(label)
    return factors, np.array(labels)


def _config(step: float, contact_model: str, scene=None):
    """``scene`` (default: the default scene) at another step and contact model."""
    import copy

    from cc_drake.scene import SceneConfig

    config = copy.deepcopy(scene) if scene is not None else SceneConfig()
    config.plant.time_step = step
    config.plant.contact_model = contact_model
    config.validate()
    return config


def _simulate(factor_sets, plans, config, workers: int):
    """(P, N, 198, 3) trajectories and failure count, and the serial seconds per episode."""
    from cc_drake.rollout import RolloutEngine
    from cc_drake.scene import Variation

    with RolloutEngine(factor_sets, backend="threads", workers=workers, config=config) as engine:
        results = engine.run(plans)
    variation = Variation(factor_sets[0], config)
    seconds = []
    for plan in plans[:3]:
        start = time.perf_counter()
        variation.run(plan)
        seconds.append(time.perf_counter() - start)
    trajectories = np.stack([result.trajectories for result in results])
    failed = sum(result.num_failed for result in results)
    return trajectories, failed, float(np.median(seconds))


def run_time_step_study(*, steps=(0.004, 0.002, 0.001), reference: float = 0.0005,
                        num_plans: int = 10, per_group: int = 5, seed: int = 0,
                        workers: int = 2, scene=None, point_row: bool = True) -> dict:
    """Runs the study; returns its figures (see :func:`format_time_step_study`).

    ``scene``: the :class:`~cc_drake.scene.SceneConfig` studied (default: the default
    scene), run at each step and at the reference with its own contact model;
    ``point_row`` adds Drake's point contact at the first step."""
    from cc_drake.scoring import Scorer

    rng = np.random.default_rng(seed)
    plans = rng.uniform(-1.0, 1.0, (num_plans, 6, 9))
    fit, fit_labels = _mass_split(rng, per_group)
    evaluation, eval_labels = _mass_split(rng, per_group)
    factor_sets = _extremes() + fit + evaluation
    n_extremes, n_fit = len(_extremes()), len(fit)
    scorer = Scorer()
    from cc_drake.scene import default_plant_config

    own = (scene.plant if scene is not None else default_plant_config()).contact_model
    candidates = [(step, own) for step in steps]
    candidates += [(steps[0], "point")] if point_row else []
    candidates += [(reference, own)]
    runs = {}
    for step, model in candidates:
        trajectories, failed, seconds = _simulate(factor_sets, plans,
                                                  _config(step, model, scene), workers)
        scores = [scorer.score(t[n_extremes:n_extremes + n_fit], fit_labels,
                               t[n_extremes + n_fit:], eval_labels) for t in trajectories]
        runs[(step, model)] = (trajectories, failed, seconds, scores)
    reference_run = runs[(reference, own)]
    rows = [_compare(step, model, runs[(step, model)], reference_run, n_extremes)
            for step, model in candidates]
    return {"reference_ms": reference * 1e3, "num_plans": num_plans,
            "num_extremes": n_extremes, "per_group": per_group, "seed": seed, "rows": rows}


def _compare(step, model, run, reference_run, n_extremes: int) -> dict:
    trajectories, failed, seconds, scores = run
    ref_trajectories, _, _, ref_scores = reference_run
    error = np.linalg.norm(trajectories - ref_trajectories, axis=-1)  # (P, N, 198) m
    # Only episodes where the reference cube moved (> 2 mm): in the others no
    # finger touched the cube and every step agrees exactly.
    travel = np.linalg.norm(ref_trajectories - ref_trajectories[:, :, :1], axis=-1).max(axis=-1)
    moved = travel[:, :n_extremes] > 0.002
    extremes = error[:, :n_extremes][moved]  # (M, 198)
    relative = extremes.max(axis=-1) / travel[:, :n_extremes][moved]
    same_assignment = [np.array_equal(a.eval_assignment, b.eval_assignment)
                       for a, b in zip(scores, ref_scores, strict=True)]
    return {
        "step_ms": step * 1e3,
        "contact_model": model,
        "failed": int(failed),
        "episode_ms": seconds * 1e3,
        "max_error_mm_median": 1e3 * float(np.nanmedian(extremes.max(axis=-1))),
        "max_error_mm_p90": 1e3 * float(np.nanpercentile(extremes.max(axis=-1), 90)),
        "mean_error_mm_median": 1e3 * float(np.nanmedian(extremes.mean(axis=-1))),
        "relative_error_median": float(np.nanmedian(relative)),
        "moved_episodes": int(moved.sum()),
        "f1_mean": float(np.mean([s.f1 for s in scores])),
        "silhouette_mean": float(np.mean([s.silhouette for s in scores])),
        "f1_abs_change_mean": float(np.mean([abs(a.f1 - b.f1) for a, b in
                                             zip(scores, ref_scores, strict=True)])),
        "silhouette_abs_change_mean": float(np.mean([abs(a.silhouette - b.silhouette) for a, b in
                                                     zip(scores, ref_scores, strict=True)])),
        "same_assignment_fraction": float(np.mean(same_assignment)),
    }


def format_time_step_study(study: dict) -> str:
    """The study's table, in Markdown."""
    moved = study["rows"][0]["moved_episodes"]
    lines = [
        f"Deviations over the {moved} episodes (of {study['num_plans'] * study['num_extremes']}) "
        "in which the reference cube moved more than 2 mm.",
        f"Reference: {study['reference_ms']:g} ms hydroelastic. {study['num_plans']} random plans "
        f"x {study['num_extremes']} factor extremes for the deviation; a light-vs-heavy split "
        f"({study['per_group']} + {study['per_group']} fit, the same evaluation) for the scores.",
        "",
        "| step | contact | episode (ms) | failed | max dev. median / p90 (mm) | mean dev. "
        "median (mm) | max dev. / travel | F1 mean | silhouette mean | abs. change of F1 / S "
        "vs ref. | same assignment as ref. |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for row in study["rows"]:
        lines.append(
            f"| {row['step_ms']:g} ms | {row['contact_model']} | {row['episode_ms']:.0f} | "
            f"{row['failed']} | {row['max_error_mm_median']:.1f} / {row['max_error_mm_p90']:.1f} | "
            f"{row['mean_error_mm_median']:.1f} | {row['relative_error_median']:.2f} | "
            f"{row['f1_mean']:.3f} | "
            f"{row['silhouette_mean']:.3f} | {row['f1_abs_change_mean']:.3f} / "
            f"{row['silhouette_abs_change_mean']:.3f} | {100 * row['same_assignment_fraction']:.0f}% |"
        )
    return "\n".join(lines)


def run_transfer_check(result_dir, *, steps=(0.001, 0.0005), seeds=None,
                       workers: int = 2) -> list[dict]:
    """Do the best plans found at the run's step still separate at smaller steps?

    For every cell and seed of a results folder: the seed's objects are drawn again from
    its ``scenario.yaml``, the best plan is simulated on the fit and test objects at each
    step, and the test set is scored as the runner does (q_M fitted on the fit set).

    Args:
        seeds: experiment seeds to check (e.g. ``(0,)``); ``None`` for all.
    Returns:
        One row per cell, seed and step: ``cell, seed, step_ms, f1, silhouette`` and the
        result the run recorded at its own step in ``test_scores.json`` (``recorded_f1,
        recorded_silhouette``).
    Raises:
        ValueError: not a results folder, or no finished cell for those seeds (before
            anything is simulated).
    """
    import json

    from cc_drake.experiment.config import load_config
    from cc_drake.experiment.layout import ResultsPaths
    from cc_drake.experiment.results import finished_seeds
    from cc_drake.rollout import RolloutEngine
    from cc_drake.scenarios import read_scenario, sample_object_sets
    from cc_drake.scoring import Scorer

    finished = finished_seeds(result_dir, seeds=seeds)
    scene = load_config(ResultsPaths(result_dir).config).scene  # the run's own scene
    rows = []
    for seed in finished:
        sets = sample_object_sets(read_scenario(seed.scenario))
        plan = np.load(seed.best_plan)
        recorded = json.loads(seed.test_scores.read_text())
        objects = list(sets.fit.factors) + list(sets.test.factors)
        n_fit = len(sets.fit.factors)
        for step in steps:
            config = _config(step, scene.plant.contact_model, scene)
            with RolloutEngine(objects, backend="threads", workers=workers,
                               config=config) as engine:
                (result,) = engine.run(plan)
            score = Scorer().score(result.trajectories[:n_fit], sets.fit.labels,
                                   result.trajectories[n_fit:], sets.test.labels)
            rows.append({"cell": seed.cell_folder, "seed": seed.path.name,
                         "step_ms": step * 1e3, "f1": score.f1, "silhouette": score.silhouette,
                         "recorded_f1": recorded["f1"],
                         "recorded_silhouette": recorded["silhouette"]})
    return rows


def format_transfer_rows(rows) -> str:
    """The rows of :func:`run_transfer_check` as a markdown table."""
    lines = ["| cell | seed | step | test F1 | test S | at the run's step: F1 | S |",
             "|---|---|---|---|---|---|---|"]
    lines += [f"| {row['cell']} | {row['seed']} | {row['step_ms']:g} ms | {row['f1']:.2f} | "
              f"{row['silhouette']:.3f} | {row['recorded_f1']:.2f} | {row['recorded_silhouette']:.3f} |"
              for row in rows]
    return "\n".join(lines) + "\n"
