"""What the experiment runner gives a planner and what it gets back.

A planner plugs into the runner by satisfying :class:`Planner`::

    class MyPlanner:
        name = "mine"                  # the --planner value
        n_iterations = 100             # for the progress bar
        def check_state(self, state, *, seed): ...      # ValueError if unusable
        def search(self, problem, *, checkpoint, callback=None) -> SearchOutcome: ...

``search`` receives a :class:`SearchProblem` (the objective, the engine, the scorer,
the fit and eval objects and the planner's seed). After every iteration it must call
``checkpoint.save(state, row)`` with its complete state as JSON data and the
iteration's :class:`IterationRow` (the runner's store writes ``checkpoint.json`` and
``iterations.csv`` atomically), then ``callback(row)`` if given. On entry it must call
``checkpoint.load()``: a state (what it last saved) means resume from there, so that a
killed and restarted run ends exactly as an uninterrupted one. Files a planner needs
besides the JSON state (e.g. a policy network) go in ``checkpoint.directory``, written
before the ``save`` that refers to them, through the checkpoint's atomic writers
(:class:`Checkpoint`): the runner hands a planner everything it stores, so a planner
imports nothing of the experiment layer.

The planners themselves live beside this module, one folder each with its config,
algorithm and adapter: :mod:`cc_drake.planners.cem`, :mod:`cc_drake.planners.random`
and :mod:`cc_drake.planners.ppo`; the experiment runner picks one for its config.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol, runtime_checkable

import numpy as np

__all__ = [
    "ITERATION_COLUMNS",
    "Checkpoint",
    "IterationRow",
    "Planner",
    "SearchOutcome",
    "SearchProblem",
]

ITERATION_COLUMNS: tuple[str, ...] = (
    "iteration", "best_reward", "mean_reward", "elite_rewards", "f1", "silhouette", "best_so_far",
    "n_failed", "seconds", "sim_seconds", "score_seconds",
)
"""The columns of ``iterations.csv``; elite_rewards is ";"-joined, best first."""


def encode_float(value: float) -> float | str:
    """A float as JSON data: non-finite values become "nan", "inf", "-inf"."""
    value = float(value)
    return value if math.isfinite(value) else str(value)


@dataclass(frozen=True)
class IterationRow:
    """One search iteration (a row of ``iterations.csv``).

    best_reward, mean_reward: best and mean R of the iteration's batch (NaN if no finite
    one). elite_rewards: the elites' R, best first (empty for PPO). f1, silhouette: F1 and
    silhouette of the batch's best plan. best_so_far: best R of this and every earlier
    iteration. n_failed: failed episodes in the batch (all plans, fit and eval).
    seconds: wall time of the iteration, of which sim_seconds simulating and
    score_seconds scoring.
    """

    iteration: int
    best_reward: float
    mean_reward: float
    elite_rewards: tuple[float, ...]
    f1: float
    silhouette: float
    best_so_far: float
    n_failed: int
    seconds: float
    sim_seconds: float = math.nan
    score_seconds: float = math.nan

    def to_dict(self) -> dict[str, Any]:
        """JSON data; :meth:`from_dict` inverts it exactly."""
        data: dict[str, Any] = {}
        for name in ITERATION_COLUMNS:
            value = getattr(self, name)
            if name == "elite_rewards":
                data[name] = [encode_float(r) for r in value]
            elif name in ("iteration", "n_failed"):
                data[name] = int(value)
            else:
                data[name] = encode_float(value)
        return data

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> IterationRow:
        values: dict[str, Any] = {
            name: float(data[name]) for name in ITERATION_COLUMNS if name != "elite_rewards"
        }
        values["iteration"] = int(data["iteration"])
        values["n_failed"] = int(data["n_failed"])
        values["elite_rewards"] = tuple(float(r) for r in data["elite_rewards"])
        return cls(**values)

    def csv_values(self) -> list[str]:
        """The row as CSV fields (floats in full precision)."""
        out = []
        for name in ITERATION_COLUMNS:
            value = getattr(self, name)
            if name == "elite_rewards":
                out.append(";".join(repr(float(r)) for r in value))
            else:
                out.append(str(value) if isinstance(value, int) else repr(float(value)))
        return out


@dataclass(frozen=True)
class SearchProblem:
    """One cell and seed as a planner sees it.

    objective: :class:`cc_drake.experiment.objective.PlanObjective`, plans (P, 6, 9)
    -> (rewards (P,), info {"f1", "silhouette", "n_failed"}). engine: the
    :class:`cc_drake.rollout.RolloutEngine` behind it, fit objects then eval objects
    (for knot-by-knot planners: ``begin``/``step_knot``/``episodes``, then
    ``objective.score_rollout``). scorer: the :class:`cc_drake.scoring.Scorer`. fit,
    eval: :class:`cc_drake.scenarios.LabelledObjects`. seed: the planner's own seed.
    cell: the scenario name, e.g. "rq1/mass".
    """

    objective: Any
    engine: Any
    scorer: Any
    fit: Any
    eval: Any
    seed: int
    cell: str = ""


@dataclass(frozen=True)
class SearchOutcome:
    """What a search found.

    best_plan: (6, 9) in [-1, 1], the best plan of the whole search. best_reward: its R
    on the eval set; best_info: its {"f1", "silhouette", "n_failed"}; best_iteration: where it was
    found. rows: every iteration's :class:`IterationRow`.
    """

    best_plan: np.ndarray
    best_reward: float
    best_info: dict[str, float]
    best_iteration: int
    rows: list[IterationRow] = field(default_factory=list)


class Checkpoint(Protocol):
    """The ``checkpoint`` a planner's ``search`` is given: the runner's store of one cell
    and seed. ``directory`` is the seed's folder; ``rows`` the iterations saved so far.
    Every write replaces its file atomically (a killed run leaves the old file or the
    new one) and raises an ``OSError`` naming the file if it fails."""

    directory: Path
    rows: list[IterationRow]

    def load(self) -> dict[str, Any] | None:
        """The planner state last saved (a copy), or None for a fresh start."""

    def save(self, state: Mapping[str, Any], row: IterationRow) -> None:
        """Record a finished iteration: its row and the planner's state after it."""

    def fail(self, message: str) -> ValueError:
        """A ValueError naming the checkpoint file, for a state the planner can not use."""

    def write_bytes(self, name: str, data: bytes) -> Path:
        """Write the planner's own file ``directory / name``."""

    def write_json(self, name: str, data: Any) -> Path:
        """Write ``data`` as JSON (non-finite floats as null) to ``directory / name``."""

    def write_rows(self, name: str, header: Sequence[str],
                   rows: Iterable[Sequence[Any]]) -> Path:
        """Write a CSV file, ``header`` then ``rows``, to ``directory / name``."""


@runtime_checkable
class Planner(Protocol):
    """A search over plans that the experiment runner can drive (see the module doc)."""

    name: str
    n_iterations: int

    def check_state(self, state: Mapping[str, Any], *, seed: int) -> None:
        """Raise ValueError if ``state`` (from ``checkpoint.load()``) can not be resumed
        by this planner with this seed. Called for every checkpoint before any
        simulation."""

    def search(
        self,
        problem: SearchProblem,
        *,
        checkpoint: Checkpoint,
        callback: Callable[[IterationRow], None] | None = None,
    ) -> SearchOutcome:
        """Search, resuming from ``checkpoint.load()`` if it holds a state."""
