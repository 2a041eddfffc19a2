"""Would the scorer separate spinning friction if it saw the cube turn?

The scorer compares the cube's *positions* over time (the paper's method). Spinning friction
acts on how the cube turns, and where other factors vary too (RQ5's C6, RQ4) the plans
found turn the low- and high-μ_spin cubes differently while their positions follow the
other factors as much (cc_drake/studies/turning.py). This study scores a results folder's
best plans again, on the same fit and test cubes, with one more channel beside x, y, z:
the cube's rotation angle from its first orientation times a fixed lever (0.0325 m, half
the default edge: the arc the cube's edge travels; a constant, so that the channel does
not carry the cube's size), and compares F1 and S with the positions alone. It changes
the score of given plans, not the search: what a search with that scorer would find is
not measured here.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from cc_drake.episode import CUBE_POSITION, CUBE_QUATERNION
from cc_drake.studies.turning import rotation_radians

__all__ = ["LEVER", "orientation_rescore", "turn_channel", "with_turn"]

LEVER = 0.0325
"""m: the turn channel is the rotation angle (rad) times this (half the default edge)."""


def turn_channel(cube_states: np.ndarray, lever: float = LEVER) -> np.ndarray:
    """(N, T) rotation angle of each frame's orientation from the first (rad) × ``lever``.

    ``cube_states``: (N, T, 13) cube states (quaternion wxyz first)."""
    q = np.asarray(cube_states, dtype=float)[..., CUBE_QUATERNION]
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    return rotation_radians(q[:, :1], q) * lever


def with_turn(cube_states: np.ndarray, lever: float = LEVER) -> np.ndarray:
    """(N, T, 4): the cube's position and :func:`turn_channel`."""
    states = np.asarray(cube_states, dtype=float)
    return np.concatenate([states[..., CUBE_POSITION],
                           turn_channel(states, lever)[..., None]], axis=-1)


def orientation_rescore(result_dir: str | Path, *, cells: Sequence[str] | None = None,
                        lever: float = LEVER, backend: str = "threads",
                        workers: int = 2) -> list[dict]:
    """Per finished seed: F1 and S of its best plan by positions (must equal the recorded
    test score) and by positions + turn, q_M fitted on the fit cubes as the runner does
    (40 episodes a seed at the default profile: the fit and test cubes simulated again)."""
    from cc_drake.experiment.config import load_config
    from cc_drake.experiment.layout import ResultsPaths
    from cc_drake.experiment.results import finished_seeds
    from cc_drake.files import read_json
    from cc_drake.rollout import RolloutEngine
    from cc_drake.scenarios import read_scenario, sample_object_sets
    from cc_drake.scoring import Scorer

    seeds = finished_seeds(result_dir, cells=cells)
    scene = load_config(ResultsPaths(result_dir).config).scene
    scorer = Scorer()
    rows = []
    for seed in seeds:
        scores = read_json(seed.test_scores, what="test scores")
        sets = sample_object_sets(read_scenario(seed.scenario))
        factors = [*sets.fit.factors, *sets.test.factors]
        with RolloutEngine(factors, backend=backend, workers=workers, config=scene) as engine:
            rollout = engine.run(np.load(seed.best_plan))[0]
        n_fit = len(sets.fit.factors)
        states = rollout.cube_states
        plain = scorer.score(rollout.trajectories[:n_fit], sets.fit.labels,
                             rollout.trajectories[n_fit:], sets.test.labels)
        turned = with_turn(states, lever)
        both = scorer.score(turned[:n_fit], sets.fit.labels, turned[n_fit:], sets.test.labels)
        rows.append({"cell": scores["cell"], "seed": int(scores["seed"]),
                     "recorded": {"f1": scores["f1"], "silhouette": scores["silhouette"]},
                     "positions": {"f1": plain.f1, "silhouette": plain.silhouette},
                     "positions_and_turn": {"f1": both.f1, "silhouette": both.silhouette},
                     "lever_m": lever})
    return rows


def format_orientation_rows(rows: Sequence[dict]) -> str:
    """The rows of :func:`orientation_rescore` as a markdown table."""
    lines = ["| cell | seed | recorded F1 / S | positions F1 / S | positions + turn F1 / S |",
             "|---|---|---|---|---|"]
    for row in rows:
        cells = [f"{row[k]['f1']:.2f} / {row[k]['silhouette']:.3f}"
                 for k in ("recorded", "positions", "positions_and_turn")]
        lines.append(f"| {row['cell']} | {row['seed']} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"
