"""How far the best plans of a results folder slide and turn their test cubes.

Behind the RQ4 and RQ5 paragraphs of docs/results_2ms.md: with spinning friction as the main
factor the plans found split the cubes by the other factors that vary. For every cell and
seed of a results folder, the seed's test objects are drawn again from its
``scenario.yaml`` (the runner's own objects), the best plan is simulated on each with the
folder's scene config, and per cube two numbers are taken from the logged cube state:

- the *displacement*: the distance (m) in the table plane from the first to the last frame;
- the *turn*: the angle (degrees, 0-180) of the rotation that takes the cube's first
  orientation to its last; for a cube that stays flat, its change of heading. It is
  defined for a cube that tips over as well (a heading would not be).

Per cell: the correlation of the displacement with every factor the test set varies, and
the median turn of each group of the main factor. And, without simulating, how densely the
search's eval cubes sample the boundary between the groups of the main factor: the *eval
gap*, the interval between the highest eval cube of the lower group and the lowest of the
upper group (no eval cube tells the search where in it the plan splits the cubes), and how
many test cubes fall in it. A results copy under ``docs/results/``
(no trajectories) is enough: the study needs ``config.yaml``, ``scenario.yaml``,
``best_plan.npy`` and ``test_scores.json``.
"""

from __future__ import annotations

import json

import numpy as np

from cc_drake.episode import CUBE_POSITION, CUBE_QUATERNION
from cc_drake.factors import FACTOR_NAMES


def rotation_radians(q_first: np.ndarray, q_last: np.ndarray) -> np.ndarray:
    """The angle (rad, 0-pi) of the rotation between unit quaternions (wxyz, last axis),
    elementwise over any leading axes (q and -q are the same orientation)."""
    dot = np.abs(np.sum(np.asarray(q_first, dtype=float) * np.asarray(q_last, dtype=float),
                        axis=-1))
    return 2.0 * np.arccos(np.minimum(1.0, dot))


def rotation_degrees(q_first: np.ndarray, q_last: np.ndarray) -> float:
    """The angle (degrees, 0-180) of the rotation between two unit quaternions (wxyz)."""
    return float(np.degrees(rotation_radians(q_first, q_last)))


def run_turning_check(result_dir, *, cells=None) -> list[dict]:
    """Displacement and turn of every finished cell's test cubes under its best plan.

    Args:
        result_dir: a results folder of ``cc-drake experiment`` (or its docs copy).
        cells: cell folder names to check (e.g. ``["rq4_spinning_friction_mass"]``);
            ``None`` for every finished cell. Checked before anything is simulated.
    Returns:
        One row per cell and seed: ``cell``, ``seed``, ``factor`` (the main factor; an
        RQ5 cell's by :func:`clustered_factor`), ``f1`` (the folder's test F1),
        ``displacement_m`` (median over the cubes),
        ``r_displacement`` (factor -> Pearson r of displacement with the factor, for the
        factors the test set varies), ``turn_deg`` ((group 0, group 1) median turn), and
        ``r_turn`` (Pearson r of the turn with the main factor; None for an RQ5 cell that
        clusters by two factors), ``eval_gap`` ((low, high) of :func:`eval_gap` on the
        main factor; None without one) and ``test_in_gap`` (the test cubes inside it).
    """
    from cc_drake.experiment.config import load_config
    from cc_drake.experiment.layout import ResultsPaths
    from cc_drake.experiment.results import finished_seeds
    from cc_drake.scenarios import read_scenario, sample_object_sets
    from cc_drake.scene.variation import Variation

    seeds = finished_seeds(result_dir, cells=cells)
    scene = load_config(ResultsPaths(result_dir).config).scene
    rows = []
    for seed in seeds:
        scores = json.loads(seed.test_scores.read_text())
        scenario = read_scenario(seed.scenario)
        main, clustered = clustered_factor(scenario, scores["factor"])
        sets = sample_object_sets(scenario)
        test = sets.test
        plan = np.load(seed.best_plan)
        displacement, turn = [], []
        for factors in test.factors:
            cube = Variation(factors, scene).run(plan).cube_states
            position = cube[:, CUBE_POSITION]
            displacement.append(float(np.linalg.norm(position[-1, :2] - position[0, :2])))
            turn.append(rotation_degrees(cube[0, CUBE_QUATERNION], cube[-1, CUBE_QUATERNION]))
        values = test.values()  # columns in FACTOR_NAMES order
        displacement, turn = np.asarray(displacement), np.asarray(turn)
        labels = np.asarray(test.labels)
        varied = [name for i, name in enumerate(FACTOR_NAMES) if np.ptp(values[:, i]) > 0]
        gap = None if main is None else eval_gap(sets.eval, main)
        column = None if main is None else values[:, FACTOR_NAMES.index(main)]
        rows.append({
            "cell": seed.cell_folder, "seed": seed.path.name, "factor": clustered,
            "f1": scores["f1"], "displacement_m": float(np.median(displacement)),
            "r_displacement": {name: _pearson(displacement, values[:, FACTOR_NAMES.index(name)])
                               for name in varied},
            "turn_deg": tuple(float(np.median(turn[labels == g])) for g in (0, 1)),
            "r_turn": None if main is None else _pearson(turn, column),
            "eval_gap": gap,
            "test_in_gap": None if gap is None else int(np.sum((column > gap[0])
                                                               & (column < gap[1]))),
        })
    return rows


def eval_gap(objects, factor: str) -> tuple[float, float]:
    """The interval of ``factor`` between the two groups' eval cubes nearest each other.

    ``objects``: a labelled object set (the eval set); the group of the lower median is
    the lower group. Returns (the lower group's highest value, the upper group's lowest);
    low > high when the groups' values overlap. For gravity the values are the signed
    accelerations, so the "lower" group is the one of the stronger pull.
    """
    values = objects.values()[:, FACTOR_NAMES.index(factor)]
    labels = np.asarray(objects.labels)
    groups = sorted((values[labels == g] for g in (0, 1)), key=np.median)
    return float(groups[0].max()), float(groups[1].min())


def clustered_factor(scenario, recorded: str = "") -> tuple[str | None, str]:
    """The factor a cell clusters by: (the one factor or None, its name for a table).

    ``recorded`` is the test scores' ``factor`` (RQ1-RQ4's main factor). An RQ5 cell
    records none: its groups are conditions on a causal model (``when``), and the factors
    it clusters by are those whose range differs between the two groups, one (C6:
    spinning friction) or several (C4: lateral and spinning friction, named "a+b", with
    no single factor to correlate the turn with).
    """
    if recorded:
        return recorded, recorded
    first, second = (group.when for group in scenario.groups)
    names = [name for name in FACTOR_NAMES
             if (name in first or name in second) and first.get(name) != second.get(name)]
    if not names:
        raise ValueError(f"{scenario.name}: no factor tells its two groups apart")
    return (names[0] if len(names) == 1 else None), "+".join(names)


def _pearson(a: np.ndarray, b: np.ndarray) -> float | None:
    """Pearson r, or None when either is constant."""
    if np.ptp(a) == 0 or np.ptp(b) == 0:
        return None
    return float(np.corrcoef(a, b)[0, 1])


def format_turning_rows(rows) -> str:
    """The rows of :func:`run_turning_check` as a markdown table."""
    def r(value):
        return "—" if value is None else f"{value:+.2f}"

    lines = ["| cell | seed | test F1 | median displacement (cm) | r(displacement, factor) "
             "| median turn, group 0 / 1 (deg) | r(turn, main factor) | eval gap "
             "| test cubes in it |",
             "|---|---|---|---|---|---|---|---|---|"]
    for row in rows:
        correlations = ", ".join(f"{name} {r(value)}" for name, value in row["r_displacement"].items())
        low, high = row["turn_deg"]
        lines.append(f"| {row['cell']} | {row['seed']} | {row['f1']:.2f} | "
                     f"{100 * row['displacement_m']:.1f} | {correlations} | "
                     f"{low:.1f} / {high:.1f} | {r(row['r_turn'])} | "
                     f"{_gap(row.get('eval_gap'))} | {_count(row.get('test_in_gap'))} |")
    return "\n".join(lines) + "\n"


def _gap(gap) -> str:
    return "—" if gap is None else f"{gap[0]:.4g} – {gap[1]:.4g}"


def _count(count) -> str:
    return "—" if count is None else str(count)
