"""The designs of the K pushes: random plans, causal curiosity's plans (CEM per factor),
or the plans that add the most information.

- ``random``: K plans drawn uniformly in [-1, 1], seeded: no search at all.
- ``cem``: for the k-th push, one CEM search on RQ1's scenario of the k-th factor
  (``rq1/<factor>``: two groups of that factor's range, the others at their defaults),
  through the experiment layer as ``cc-drake experiment rq1`` runs it (the same
  :class:`CEMPlanner`, :class:`PlanObjective` and :class:`CheckpointStore`, R = C + 0.1 S);
  the best plan is the push. Each search checkpoints every iteration in
  ``design/<factor>/``, so a build killed inside a search resumes from its last
  iteration with the same plans.
- ``info``: ``info_candidates`` random plans (seeded apart from ``random``'s) simulated on
  ``info_cubes`` cubes drawn from the prior (``design/info_pool/``, in chunks that a
  rerun reuses), then K of them chosen greedily, each the one adding the most to a
  lower bound on the information about the factors
  (:mod:`cc_drake.identify.information`); the choice and every candidate's bound at
  every step are written to ``design/info.json``.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from cc_drake.episode import ACTION_DIM, HORIZON
from cc_drake.experiment.config import derived_seeds
from cc_drake.files import read_json, write_json_atomic, write_npy_atomic
from cc_drake.identify.config import IdentifyConfig

__all__ = ["design_plans", "info_candidates", "random_plans"]


def _uniform_plans(count: int, seed: int, stream: str) -> np.ndarray:
    rng = np.random.default_rng(derived_seeds(seed, stream)[1])
    return rng.uniform(-1.0, 1.0, (count, HORIZON, ACTION_DIM))


def random_plans(count: int, seed: int) -> np.ndarray:
    """(count, 6, 9) plans uniform in [-1, 1], seeded."""
    return _uniform_plans(count, seed, "identify/random_plans")


def info_candidates(config: IdentifyConfig) -> np.ndarray:
    """(info_candidates, 6, 9) the info design's candidate plans, uniform in [-1, 1]."""
    return _uniform_plans(config.info_candidates, config.seed, "identify/info_candidates")


def _info_design(config: IdentifyConfig, out: Path, engines, quiet: bool):
    """The info design's K plans and what it spent (see the module doc)."""
    from cc_drake.identify.information import select_pushes
    from cc_drake.identify.simulate import sample_cubes, simulate_chunks, to_unit

    candidates = info_candidates(config)
    done = out / "design" / "info.json"
    if done.is_file():
        choice = read_json(done, what="info design")
    else:
        pool = sample_cubes(config.info_cubes, derived_seeds(config.seed, "identify/info_pool")[0])
        summaries, _ = simulate_chunks(out / "design" / "info_pool", pool, candidates, engines,
                                       chunk=config.chunk, desc="info design", quiet=quiet)
        choice = select_pushes(summaries, to_unit(pool), config.pushes,
                               seed=derived_seeds(config.seed, "identify/info_choice")[1])
        write_json_atomic(done, choice)
    plans = candidates[choice["chosen"]]
    return plans, {"episodes": config.design_episodes, "info": choice}


def _search_scenario(config: IdentifyConfig, factor: str):
    from cc_drake.scenarios import ObjectCounts, get_scenario

    counts = [config.cem_objects, config.cem_objects]
    scenario = get_scenario(f"rq1/{factor}")
    return dataclasses.replace(
        scenario, seed=derived_seeds(config.seed, f"identify/cem/{factor}")[0],
        objects=ObjectCounts(fit=counts, eval=counts, test=[1, 1]))


def _search(config: IdentifyConfig, factor: str, folder: Path, engines, bar) -> dict:
    """One CEM search (resumable); writes and returns ``folder/search.json``."""
    from cc_drake.experiment import CheckpointStore, PlanObjective
    from cc_drake.planners import CEMConfig, CEMPlanner, SearchProblem
    from cc_drake.scenarios import sample_object_sets
    from cc_drake.scoring import Scorer

    done = folder / "search.json"
    if done.is_file():
        return read_json(done, what="cem design search")
    scenario = _search_scenario(config, factor)
    planner_seed = derived_seeds(config.seed, f"identify/cem/{factor}")[1]
    store = CheckpointStore(folder / "search", identity={
        "factor": factor, "seed": config.seed, "planner_seed": planner_seed})
    planner = CEMPlanner(CEMConfig(n_plans=config.cem_plans, n_iterations=config.cem_iterations))
    state = store.load()
    if state is not None:
        planner.check_state(state, seed=planner_seed)
        bar.update(len(store.rows) * config.cem_plans * 4 * config.cem_objects)
    sets = sample_object_sets(scenario)
    scorer = Scorer()
    with engines(sets.fit.factors + sets.eval.factors) as engine:
        objective = PlanObjective(engine=engine, scorer=scorer, fit_labels=sets.fit.labels,
                                  eval_labels=sets.eval.labels)
        problem = SearchProblem(objective=objective, engine=engine, scorer=scorer,
                                fit=sets.fit, eval=sets.eval, seed=planner_seed,
                                cell=scenario.name)
        outcome = planner.search(problem, checkpoint=store, callback=lambda row: bar.update(
            config.cem_plans * 4 * config.cem_objects))
        plan = np.asarray(outcome.best_plan, dtype=float)
        engine.run(plan)  # the rerun of the best plan, counted in the budget
    bar.update(4 * config.cem_objects)
    write_npy_atomic(folder / "plan.npy", plan)
    info = {"factor": factor, "scenario": scenario.name, "best_reward": outcome.best_reward,
            "f1": outcome.best_info.get("f1"), "silhouette": outcome.best_info.get("silhouette"),
            "best_iteration": outcome.best_iteration,
            "episodes": config.search_episodes_per_factor,
            "seconds": sum(r.seconds for r in store.rows)}
    write_json_atomic(done, info)
    return info


def design_plans(config: IdentifyConfig, out: Path, engines, *, quiet: bool = False):
    """The K plans (K, 6, 9) of ``config``'s design and what the design spent: a dict
    with ``episodes`` and, for ``cem``, each search's scores."""
    from cc_drake.identify.simulate import progress

    if config.design == "random":
        return random_plans(config.pushes, config.seed), {"episodes": 0}
    if config.design == "info":
        return _info_design(config, out, engines, quiet)
    plans, searches = [], []
    with progress(config.design_episodes, "cem design", quiet) as bar:
        for factor in config.searched_factors:
            folder = out / "design" / factor
            info = _search(config, factor, folder, engines, bar)
            plans.append(np.load(folder / "plan.npy"))
            searches.append(info)
    return np.stack(plans), {"episodes": config.design_episodes, "searches": searches}
