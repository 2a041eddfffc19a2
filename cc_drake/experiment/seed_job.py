"""One cell x seed of an experiment, searched, tested and written: :func:`run_seed`.

Both executors (:mod:`cc_drake.experiment.executor`) run :func:`run_seed` on each
:class:`WorkItem`; it goes through the three steps of a :class:`SeedJob`:

1. :meth:`SeedJob.start`: the seed folder readied (temporary files of a killed write
   removed), the cell's scenario with this seed's objects seed and counts written to
   ``scenario.yaml``, and the fit, eval and test objects drawn from it;
2. :meth:`SeedJob.search`: one rollout engine over the fit + eval objects, which the
   planner searches with (checkpointing after every iteration, resuming from the last
   one); the best plan is re-run on the fit objects (:class:`Searched`);
3. :meth:`SeedJob.test`: a second engine, built only now, runs the best plan on the test
   objects; q_M fitted on the fit trajectories scores the test set; the best plan, the
   test arrays, ``test_scores.json`` and the manifest are written, in that order, and the
   results row returned. (A run killed before they are written finds its checkpoint
   complete: the search returns at once and only the test is run again.)

The files are :class:`~cc_drake.experiment.layout.SeedPaths`'.
"""

from __future__ import annotations

import dataclasses
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from cc_drake.experiment.checkpoint import CheckpointStore
from cc_drake.experiment.config import ExperimentConfig
from cc_drake.experiment.layout import SeedPaths
from cc_drake.experiment.manifest import write_manifest
from cc_drake.experiment.paper import cell_metadata
from cc_drake.experiment.seeds import results_row
from cc_drake.files import write_json_atomic, write_npy_atomic, write_text_atomic
from cc_drake.planners.protocol import IterationRow, Planner, SearchOutcome, SearchProblem

__all__ = ["SeedJob", "Searched", "WorkItem", "iteration_bar", "run_seed"]


@dataclass(frozen=True)
class WorkItem:
    """One cell and seed: its scenario, seeds and folder ``DIR/cells/<cell>/seed_<k>``."""

    scenario: Any
    seed: int
    objects_seed: int
    planner_seed: int
    directory: Path

    @property
    def cell(self) -> str:
        return self.scenario.name

    @property
    def files(self) -> SeedPaths:
        return SeedPaths(self.directory)

    def identity(self, planner: str) -> dict[str, Any]:
        return {"cell": self.cell, "seed": self.seed, "planner": planner,
                "objects_seed": self.objects_seed, "planner_seed": self.planner_seed}


def run_seed(item: WorkItem, *, config: ExperimentConfig, planner: Planner, backend: str,
             workers: int, quiet: bool = False,
             on_iteration: Callable[[IterationRow], None] | None = None) -> dict[str, Any]:
    """Search one cell and seed, then score its best plan on the test set; the seed's
    results row. backend, workers: the rollout engines'. on_iteration(row): called after
    each iteration's checkpoint (by the Ray executor, to ship the folder's changes)."""
    job = SeedJob.start(item, config=config, planner=planner, backend=backend, workers=workers)
    searched = job.search(quiet=quiet, on_iteration=on_iteration)
    return job.test(searched)


@dataclass(frozen=True)
class Searched:
    """What the search hands the test.

    best_plan: (6, 9) in [-1, 1]. fit_rollout: its rollout on the fit objects (the
    search's engine). outcome: the planner's. timing: seconds of the engine's build, the
    search, its simulation and its scoring. test_start: ``time.perf_counter()`` when the
    fit re-run began (the test's time counts from there).
    """

    best_plan: np.ndarray
    fit_rollout: Any
    outcome: SearchOutcome
    timing: dict[str, float]
    test_start: float


@dataclass(frozen=True)
class SeedJob:
    """A cell x seed being run: the item, how it runs, and its drawn objects.

    sets: the fit, eval and test :class:`~cc_drake.scenarios.ObjectSets`, drawn from the
    seed's ``scenario.yaml``. scorer: the config's; the search and the test use it alike.
    """

    item: WorkItem
    config: ExperimentConfig
    planner: Planner
    backend: str
    workers: int
    sets: Any
    scorer: Any

    @classmethod
    def start(cls, item: WorkItem, *, config: ExperimentConfig, planner: Planner,
              backend: str, workers: int) -> SeedJob:
        """Ready the seed folder, write its ``scenario.yaml`` and draw its objects."""
        from cc_drake.scenarios import sample_object_sets, scenario_to_yaml

        item.directory.mkdir(parents=True, exist_ok=True)
        for stale in item.directory.glob(".*.tmp"):  # left by a run killed mid-write
            stale.unlink()
        scenario = seeded_scenario(item, config)
        write_text_atomic(item.files.scenario, scenario_to_yaml(scenario))
        return cls(item=item, config=config, planner=planner, backend=backend,
                   workers=workers, sets=sample_object_sets(scenario),
                   scorer=config.make_scorer())

    def _Engine(self, factor_sets):
        from cc_drake.rollout import RolloutEngine

        return RolloutEngine(factor_sets, backend=self.backend, workers=self.workers,
                             config=self.config.scene)

    def search(self, *, quiet: bool = False,
               on_iteration: Callable[[IterationRow], None] | None = None) -> Searched:
        """Let the planner search on the fit + eval objects (resuming the checkpoint);
        re-run the best plan on the fit objects."""
        from cc_drake.experiment.objective import PlanObjective

        item, sets = self.item, self.sets
        store = CheckpointStore(item.directory, identity=item.identity(self.planner.name))
        if store.load() is not None:
            store.write_csv()  # in case a kill fell between the checkpoint and the CSV
        start = time.perf_counter()
        with self._Engine(sets.fit.factors + sets.eval.factors) as engine:
            build_seconds = time.perf_counter() - start
            objective = PlanObjective(engine=engine, scorer=self.scorer,
                                      fit_labels=sets.fit.labels, eval_labels=sets.eval.labels)
            problem = SearchProblem(objective=objective, engine=engine, scorer=self.scorer,
                                    fit=sets.fit, eval=sets.eval, seed=item.planner_seed,
                                    cell=item.cell)
            bar, progress = iteration_bar(item, self.planner, store, quiet=quiet)

            def callback(row: IterationRow) -> None:
                progress(row)
                if on_iteration is not None:
                    on_iteration(row)

            with bar:
                outcome = self.planner.search(problem, checkpoint=store, callback=callback)
            best_plan = np.asarray(outcome.best_plan, dtype=float)
            test_start = time.perf_counter()
            fit_rollout = engine.run(best_plan)[0].subset(objective.fit_indices)
        timing = {"build_seconds": build_seconds,
                  "search_seconds": sum(row.seconds for row in store.rows),
                  "sim_seconds": objective.sim_seconds,
                  "score_seconds": objective.score_seconds}
        return Searched(best_plan=best_plan, fit_rollout=fit_rollout, outcome=outcome,
                        timing=timing, test_start=test_start)

    def test(self, searched: Searched) -> dict[str, Any]:
        """Score the best plan on the test set; write the seed's files (the best plan, the
        test arrays, ``test_scores.json``, the manifest last); the results row."""
        files, test = self.item.files, self.sets.test
        with self._Engine(test.factors) as engine:
            test_rollout = engine.run(searched.best_plan)[0]
        score = self.scorer.score(searched.fit_rollout.trajectories, self.sets.fit.labels,
                                  test_rollout.trajectories, test.labels)
        timing = {**searched.timing, "test_seconds": time.perf_counter() - searched.test_start}
        scores = self._TestScores(score, searched, test_rollout, timing)
        write_npy_atomic(files.best_plan, searched.best_plan)
        write_npy_atomic(files.test_trajectories, test_rollout.trajectories)
        write_npy_atomic(files.test_labels, np.asarray(test.labels))
        write_npy_atomic(files.test_factors, test.values())
        write_json_atomic(files.test_scores, scores)
        write_manifest(files.path)
        return results_row(scores)

    def _TestScores(self, score, searched: Searched, test_rollout,
                    timing: dict[str, float]) -> dict[str, Any]:
        """The contents of ``test_scores.json``."""
        item, outcome = self.item, searched.outcome
        seconds = timing["build_seconds"] + timing["search_seconds"] + timing["test_seconds"]
        return {
            "rq": self.config.rq, "cell": item.cell,
            "factor": cell_metadata(item.cell)["factor"], "planner": self.planner.name,
            "seed": item.seed, "f1": score.f1, "silhouette": score.silhouette,
            "reward": score.reward, "degenerate": score.degenerate,
            "n_failed": searched.fit_rollout.num_failed + test_rollout.num_failed,
            "best_search_reward": outcome.best_reward, "best_search_info": outcome.best_info,
            "best_iteration": outcome.best_iteration, "seconds": seconds, "timing": timing,
            "objects_seed": item.objects_seed, "planner_seed": item.planner_seed,
            "test_failures": [f for f in test_rollout.failures if f is not None],
        }


def iteration_bar(item: WorkItem, planner: Planner, store: CheckpointStore, *, quiet: bool):
    """A tqdm bar over the iterations (starting at the resumed one) and its callback,
    which shows the best reward so far and the iteration's reward, f1 and silhouette."""
    from tqdm import tqdm

    bar = tqdm(total=planner.n_iterations, initial=len(store.rows), disable=quiet,
               desc=f"{item.cell} seed {item.seed}", unit="it", file=sys.stderr,
               dynamic_ncols=True)

    def callback(row: IterationRow) -> None:
        bar.update(1)
        bar.set_postfix(best=f"{row.best_so_far:.3f}", reward=f"{row.best_reward:.3f}",
                        f1=f"{row.f1:.2f}", silhouette=f"{row.silhouette:.3f}")

    if store.rows:
        bar.set_postfix(best=f"{store.rows[-1].best_so_far:.3f}")
    return bar, callback


def seeded_scenario(item: WorkItem, config: ExperimentConfig):
    """The cell's scenario with this seed's objects seed and counts, so that
    ``sample_object_sets(read_scenario("scenario.yaml"))`` redraws exactly its objects."""
    from cc_drake.scenarios import ObjectCounts

    counts = ObjectCounts(fit=list(config.objects.fit), eval=list(config.objects.eval),
                          test=list(config.objects.test))
    return dataclasses.replace(item.scenario, seed=item.objects_seed, objects=counts)
