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
the median turn of each group of the main factor. A results copy under ``docs/results/``
(no trajectories) is enough: the study needs ``config.yaml``, ``scenario.yaml``,
``best_plan.npy`` and ``test_scores.json``.
"""

from __future__ import annotations

import json

import numpy as np

from cc_drake.episode import CUBE_POSITION, CUBE_QUATERNION
from cc_drake.factors import FACTOR_NAMES


def rotation_degrees(q_first: np.ndarray, q_last: np.ndarray) -> float:
    """The angle (degrees, 0-180) of the rotation between two unit quaternions (wxyz)."""
    dot = abs(float(np.dot(np.asarray(q_first, dtype=float), np.asarray(q_last, dtype=float))))
    return float(np.degrees(2.0 * np.arccos(min(1.0, dot))))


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
        clusters by two factors).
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
        test = sample_object_sets(scenario).test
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
        rows.append({
            "cell": seed.cell_folder, "seed": seed.path.name, "factor": clustered,
            "f1": scores["f1"], "displacement_m": float(np.median(displacement)),
            "r_displacement": {name: _pearson(displacement, values[:, FACTOR_NAMES.index(name)])
                               for name in varied},
            "turn_deg": tuple(float(np.median(turn[labels == g])) for g in (0, 1)),
            "r_turn": None if main is None else _pearson(turn, values[:, FACTOR_NAMES.index(main)]),
        })
    return rows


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
             "| median turn, group 0 / 1 (deg) | r(turn, main factor) |",
             "|---|---|---|---|---|---|---|"]
    for row in rows:
        correlations = ", ".join(f"{name} {r(value)}" for name, value in row["r_displacement"].items())
        low, high = row["turn_deg"]
        lines.append(f"| {row['cell']} | {row['seed']} | {row['f1']:.2f} | "
                     f"{100 * row['displacement_m']:.1f} | {correlations} | "
                     f"{low:.1f} / {high:.1f} | {r(row['r_turn'])} |")
    return "\n".join(lines) + "\n"
