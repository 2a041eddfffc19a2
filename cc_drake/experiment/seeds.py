"""The state of one seed folder of a results folder, read without changing it.

:func:`audit_seed` says what a rerun does with a seed: "finished" (its manifest holds:
skipped), "adopt" (finished without a manifest, every file read and found sound: the
manifest is written), "redo" (damaged: :func:`clear_damaged` makes it unfinished,
keeping an intact, complete ``checkpoint.json`` so that only the test is rerun) or
"todo" (unfinished: resumed from its checkpoint). :func:`finished_row` reads a finished
seed's results row from ``test_scores.json``. ``item`` is the runner's
:class:`~cc_drake.experiment.seed_job.WorkItem` (its ``directory``, ``cell``, ``seed``, ...).
"""

from __future__ import annotations

import shutil
from dataclasses import dataclass
from typing import Any

import numpy as np

from cc_drake.experiment.checkpoint import CheckpointStore
from cc_drake.experiment.config import ExperimentConfig
from cc_drake.experiment.layout import SeedPaths
from cc_drake.experiment.manifest import MANIFEST_NAME, Damage, check_manifest, remove_manifest
from cc_drake.files import read_json
from cc_drake.planners.protocol import Planner

__all__ = ["RECOMPUTABLE", "TEST_SCORE_KEYS", "SeedAudit", "audit_seed", "check_unfinished",
           "clear_damaged", "finished_row", "legacy_problems", "results_row"]

TEST_SCORE_KEYS = ("rq", "cell", "factor", "planner", "seed", "f1", "silhouette", "reward",
                   "best_search_reward", "seconds")


@dataclass(frozen=True)
class SeedAudit:
    """What a seed folder holds: "finished" (its manifest holds), "adopt" (finished
    without a manifest, every file checked), "redo" (damaged: ``damages``; recomputed
    from its intact checkpoint if ``keep_checkpoint``, else from the start) or "todo"."""

    state: str
    damages: tuple = ()
    keep_checkpoint: bool = False


RECOMPUTABLE = (SeedPaths.SCENARIO, SeedPaths.ITERATIONS, SeedPaths.BEST_PLAN,
                SeedPaths.TEST_TRAJECTORIES, SeedPaths.TEST_LABELS, SeedPaths.TEST_FACTORS,
                SeedPaths.TEST_SCORES, "policy.zip", "ppo_summary.json", MANIFEST_NAME)
"""The files of a finished seed that a resume from its finished checkpoint rewrites."""


def audit_seed(item, planner: Planner, config: ExperimentConfig) -> SeedAudit:
    """Check a seed folder, read only (ValueError naming a corrupt checkpoint of an
    unfinished seed)."""
    damages = check_manifest(item.directory)
    if damages == []:
        finished_row(item)
        return SeedAudit("finished")
    if damages is None:
        if not item.files.test_scores.exists():
            check_unfinished(item, planner)
            return SeedAudit("todo")
        damages = legacy_problems(item, config, planner)
        if not damages:
            return SeedAudit("adopt")
    keep = (all(d.name in RECOMPUTABLE for d in damages)
            and not checkpoint_problems(item, planner, complete=True))
    return SeedAudit("redo", damages=tuple(damages), keep_checkpoint=keep)


def clear_damaged(item, audit: SeedAudit) -> None:
    """Make a damaged seed unfinished: manifest and test scores first, then what the
    resume rewrites (everything, without a usable checkpoint)."""
    remove_manifest(item.directory)
    item.files.test_scores.unlink(missing_ok=True)
    if not audit.keep_checkpoint:
        shutil.rmtree(item.directory)
        return
    for name in RECOMPUTABLE:
        (item.directory / name).unlink(missing_ok=True)


def checkpoint_problems(item, planner: Planner | None, *,
                         complete: bool) -> list[Damage]:
    """What is wrong with a seed's checkpoint ([] if usable; ``complete``: it must hold
    every iteration)."""
    if planner is None:
        return []
    store = CheckpointStore(item.directory, identity=item.identity(planner.name))
    try:
        state = store.load()
        if state is None:
            return [Damage(SeedPaths.CHECKPOINT, "missing")]
        planner.check_state(state, seed=item.planner_seed)
    except ValueError as error:
        return [Damage(SeedPaths.CHECKPOINT, str(error))]
    if complete and len(store.rows) != planner.n_iterations:
        return [Damage(SeedPaths.CHECKPOINT, f"{len(store.rows)} iterations of "
                                             f"{planner.n_iterations}")]
    return []


def legacy_problems(item, config: ExperimentConfig,
                     planner: Planner | None = None) -> list[Damage]:
    """The damage of a finished seed without a manifest, found by reading every file:
    test scores, best plan and test arrays (shapes), checkpoint and iterations.csv."""
    problems = []
    try:
        finished_row(item)
    except ValueError as error:
        problems.append(Damage(SeedPaths.TEST_SCORES, str(error)))
    n_test = sum(config.objects.test)
    shapes = {SeedPaths.BEST_PLAN: lambda a: a.shape == (6, 9),
              SeedPaths.TEST_TRAJECTORIES: lambda a: a.ndim == 3 and len(a) == n_test,
              SeedPaths.TEST_LABELS: lambda a: a.shape == (n_test,),
              SeedPaths.TEST_FACTORS: lambda a: a.ndim == 2 and len(a) == n_test}
    for name, fits in shapes.items():
        try:
            array = np.load(item.directory / name, allow_pickle=False)
        except FileNotFoundError:
            problems.append(Damage(name, "missing"))
            continue
        except (OSError, ValueError, EOFError) as error:
            problems.append(Damage(name, f"unreadable ({error})"))
            continue
        if not fits(array):
            problems.append(Damage(name, f"shape {array.shape} does not fit the run"))
    problems += checkpoint_problems(item, planner, complete=True)
    if planner is not None and not problems:
        try:
            lines = item.files.iterations.read_text(encoding="utf-8").splitlines()
        except (OSError, UnicodeDecodeError) as error:
            lines = None
            problems.append(Damage(SeedPaths.ITERATIONS, f"unreadable ({error})"))
        if lines is not None and len(lines) != planner.n_iterations + 1:
            problems.append(Damage(SeedPaths.ITERATIONS, f"{len(lines) - 1} rows of "
                                                         f"{planner.n_iterations}"))
    return problems


def check_unfinished(item, planner: Planner) -> None:
    """ValueError naming the file for a corrupt checkpoint of an unfinished seed."""
    store = CheckpointStore(item.directory, identity=item.identity(planner.name))
    state = store.load()
    if state is not None:
        try:
            planner.check_state(state, seed=item.planner_seed)
        except ValueError as error:
            raise store.fail(str(error)) from None


def finished_row(item) -> dict[str, Any] | None:
    """The results row of a finished seed (from test_scores.json), or None."""
    path = item.files.test_scores
    if not path.exists():
        return None
    scores = read_json(path, what="test scores")
    missing = [key for key in TEST_SCORE_KEYS if not isinstance(scores, dict) or key not in scores]
    if missing or scores["cell"] != item.cell or scores["seed"] != item.seed:
        raise ValueError(f"test scores {path} are corrupt (missing {missing} or another "
                         "cell/seed); delete the file to redo that seed")
    return results_row(scores)


def results_row(scores: dict[str, Any]) -> dict[str, Any]:
    """The results row of a seed's test scores (degenerate and n_failed when recorded)."""
    row = {key: scores[key] for key in TEST_SCORE_KEYS}
    row.update({key: scores[key] for key in ("degenerate", "n_failed") if key in scores})
    return row
