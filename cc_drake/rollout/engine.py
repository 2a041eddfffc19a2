"""The rollout engine: one plan (or a batch of plans) on many factor variations.

Each variation is a :class:`cc_drake.scene.Variation`, built once by the
worker that owns it and reset for every plan. Variation ``i`` belongs to
worker ``i % workers``; a worker runs its variations one after another.
Every episode starts from the same saved Context and a discrete-time plant
is deterministic, so the trajectories are bitwise identical whatever the
backend, the number of workers or the order of the calls (tested).

Backends:

- ``"serial"``: everything in the calling thread.
- ``"threads"``: one thread per worker. pydrake releases the GIL inside
  ``Simulator.AdvanceTo``, so threads scale on a multi-core machine without
  the start-up cost of processes (the spinning-friction system takes the
  GIL back briefly at every step).
- ``"processes"``: one spawned process per worker, each building its own
  diagrams (they can not be pickled); plans go in and arrays come out
  through pipes.
- ``"ray"``: one Ray actor per worker (:mod:`cc_drake.rollout.ray_actors`), on this
  machine or on a cluster; needs ``pip install 'cc-drake[ray]'``. Ray is
  imported only for this backend; without a running Ray the engine starts a
  local one (``ray.init(address=...)`` first to use a cluster).

A worker whose process dies (a "processes" worker or a Ray actor: killed, out of
memory, its node lost) is restarted, its variations rebuilt and its part of the
call rerun (episodes are deterministic, so the result is the same), with a
``RuntimeWarning`` naming the worker and how it died. After
:data:`MAX_DEATHS_IN_A_ROW` deaths of the same worker without a good call in
between, :class:`RolloutWorkerError` says which variations' worker keeps dying.

A failed episode (solver error, NaN state, cube through the table or out of
the arena) is reported in :attr:`RolloutResult.failures` with its reason, its
trajectory is all NaN, and the other episodes are unaffected.
"""

from __future__ import annotations

import dataclasses
import importlib.util
import multiprocessing
import warnings
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from cc_drake.episode import ACTION_DIM, CUBE_POSITION, HORIZON, NUM_FRAMES, validate_plan
from cc_drake.factors import Factors
from cc_drake.rollout.ray_actors import RayWorker, check_ray_capacity
from cc_drake.rollout.ray_session import RAY_MISSING
from cc_drake.rollout.workers import (
    Begin,
    Episodes,
    LocalWorker,
    ProcessWorker,
    Request,
    RunPlans,
    SetFactorSets,
    StepKnot,
    Stopped,
    WarmUp,
    WorkerDied,
)

BACKENDS = ("serial", "threads", "processes", "ray")
DEFAULT_WORKERS = 2
"""Rollout workers when none are given (the "serial" backend has 1): the engine, the
command line and the experiment runner share it (:func:`check_backend`)."""
MAX_DEATHS_IN_A_ROW = 3
"""Deaths of one worker, with no good call in between, before the engine gives up."""


class RolloutWorkerError(RuntimeError):
    """A worker died :data:`MAX_DEATHS_IN_A_ROW` times in a row."""


@dataclasses.dataclass(frozen=True)
class RolloutResult:
    """The episodes of one plan on N variations.

    Attributes:
        trajectories: (N, 198, 3) cube positions p_WC in metres at the end of
            each 4 ms frame (t = 4 ms ... 792 ms); all NaN for a failed episode.
        failures: N entries, ``None`` for a good episode, else the reason.
        cube_states: (N, 198, 13) the full cube state [quaternion wxyz,
            p_WC (m), w_WC (rad/s), v_WC (m/s)], as logged (NaN after a solver
            failure).
        robot_states: (N, 198, 18) joint positions (rad) and velocities (rad/s).
    """

    trajectories: np.ndarray
    failures: tuple
    cube_states: np.ndarray
    robot_states: np.ndarray

    @property
    def failed(self) -> np.ndarray:
        """(N,) bool: which episodes failed."""
        return np.array([reason is not None for reason in self.failures], dtype=bool)

    @property
    def num_failed(self) -> int:
        return int(self.failed.sum())

    def subset(self, indices) -> RolloutResult:
        """The episodes at ``indices`` (e.g. the fit set out of fit + evaluation)."""
        indices = np.asarray(indices, dtype=int)
        return RolloutResult(
            trajectories=self.trajectories[indices],
            failures=tuple(self.failures[i] for i in indices),
            cube_states=self.cube_states[indices],
            robot_states=self.robot_states[indices],
        )


def validate_plans(plans) -> np.ndarray:
    """A (6, 9) plan or a (P, 6, 9) batch -> a validated float (P, 6, 9) array."""
    try:
        array = np.asarray(plans, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"plans: {type(plans).__name__} is not an array of numbers") from None
    if array.ndim == 2:
        array = array[np.newaxis]
    if array.ndim != 3 or array.shape[0] == 0:
        raise ValueError(
            f"plans: shape {array.shape} is invalid: must be ({HORIZON}, {ACTION_DIM}) "
            f"or (P, {HORIZON}, {ACTION_DIM}) with P >= 1"
        )
    for index, plan in enumerate(array):
        validate_plan(plan, name=f"plan {index}" if len(array) > 1 else "plan")
    return array


def _validate_factor_sets(factor_sets) -> tuple[Factors, ...]:
    if isinstance(factor_sets, Factors):
        factor_sets = [factor_sets]
    factor_sets = tuple(factor_sets)
    if not factor_sets:
        raise ValueError("factor_sets: empty; give at least one cc_drake.Factors")
    for index, factors in enumerate(factor_sets):
        if not isinstance(factors, Factors):
            raise ValueError(
                f"factor_sets[{index}]: {type(factors).__name__} is not a cc_drake.Factors"
            )
    return factor_sets


def check_backend(backend: str, workers: int | None = None) -> int:
    """The worker count of ``backend`` with ``workers`` (default :data:`DEFAULT_WORKERS`,
    1 for "serial"); ValueError naming what is wrong, before anything is built.

    For "ray": Ray must be installed, and the cluster (a local Ray is started unless
    one runs) must have a CPU for every worker.

    >>> check_backend("threads"), check_backend("serial"), check_backend("processes", 3)
    (2, 1, 3)
    >>> check_backend("gpu")
    Traceback (most recent call last):
    ...
    ValueError: backend 'gpu' is unknown; choose one of serial, threads, processes, ray
    """
    if backend not in BACKENDS:
        raise ValueError(f"backend {backend!r} is unknown; choose one of {', '.join(BACKENDS)}")
    if backend == "ray" and importlib.util.find_spec("ray") is None:
        raise ValueError(f"backend 'ray': {RAY_MISSING}")
    if workers is None:
        workers = 1 if backend == "serial" else DEFAULT_WORKERS
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise ValueError(f"workers {workers!r} is invalid: must be an integer >= 1")
    if backend == "serial" and workers != 1:
        raise ValueError(f"workers {workers} is invalid for the serial backend: must be 1")
    if backend == "ray":
        check_ray_capacity(workers)
    return workers


class RolloutEngine:
    """Persistent workers holding one diagram per factor variation.

    Args:
        factor_sets: the N variations (``cc_drake.Factors``), in result order.
        backend: ``"serial"``, ``"threads"``, ``"processes"`` or ``"ray"``.
        workers: number of workers (default :data:`DEFAULT_WORKERS`; 1 for serial); at
            most one per variation is started.
        config: a :class:`cc_drake.scene.SceneConfig`, or ``None`` for defaults.

    Use as a context manager (or call :meth:`close`) so worker processes end.
    """

    def __init__(self, factor_sets, *, backend: str = "threads", workers: int | None = None,
                 config=None):
        self.factor_sets = _validate_factor_sets(factor_sets)
        self.backend = backend
        self.workers = min(check_backend(backend, workers), len(self.factor_sets))
        self._config = config
        self._Assign(self.factor_sets)
        self._context = multiprocessing.get_context("spawn") if backend == "processes" else None
        self._workers = [self._NewWorker(w) for w in range(self.workers)]
        self._deaths = [0] * self.workers
        self._replay = [False] * self.workers
        self._knot_requests: list[Request] = []  # since begin(), sent again on a restart
        self._pool = ThreadPoolExecutor(self.workers) if self.workers > 1 else None
        self._closed = False
        self._Map(WarmUp())

    def __enter__(self) -> RolloutEngine:
        return self

    def __exit__(self, exc_type, *exc) -> None:
        self.close(abort=exc_type is not None)

    def __len__(self) -> int:
        return len(self.factor_sets)

    def close(self, *, abort: bool = False) -> None:
        """Ends the workers. With ``abort`` (leaving the ``with`` block on an exception,
        e.g. Ctrl-C or SIGTERM) a call still running in another thread is not waited
        for: a local shard stops before its next episode, a process is terminated."""
        if self._closed:
            return
        self._closed = True
        for worker in self._workers:
            worker.close(abort=abort)
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)

    def set_factor_sets(self, factor_sets) -> int:
        """Gives the engine other variations, reusing its diagrams: each worker's built
        variations become the new cubes in place
        (:meth:`cc_drake.scene.Variation.set_factors`, the episodes bitwise those of a
        new engine, tested); only variations beyond the ones built are built. The
        number of workers stays. Returns how many diagrams had to be built.

        Raises:
            ValueError: an entry is not a ``cc_drake.Factors`` (before anything changes).
            RuntimeError: the engine is closed.
        """
        factor_sets = _validate_factor_sets(factor_sets)
        if self._closed:
            raise RuntimeError("RolloutEngine is closed")
        self._knot_requests = []
        self._Assign(factor_sets)
        requests = [SetFactorSets(tuple(factor_sets[i] for i in self.variations_of(index)))
                    for index in range(self.workers)]
        return sum(self._MapEach(requests))

    def _Assign(self, factor_sets: tuple) -> None:
        """The engine's variations: variation i belongs to worker i mod workers."""
        self.factor_sets = factor_sets
        self._owner = [i % self.workers for i in range(len(factor_sets))]

    def variations_of(self, worker: int) -> list[int]:
        """The indices (into ``factor_sets``) of the variations ``worker`` owns."""
        return list(range(worker, len(self.factor_sets), self.workers))

    def _NewWorker(self, index: int):
        shard = [self.factor_sets[i] for i in self.variations_of(index)]
        if self.backend == "processes":
            return ProcessWorker(shard, self._config, context=self._context)
        if self.backend == "ray":
            return RayWorker(shard, self._config)
        return LocalWorker(shard, self._config)

    def _Call(self, index: int, request: Request):
        """``request``'s answer from worker ``index``, restarting the worker while it dies."""
        while True:
            try:
                if self._replay[index]:  # a restarted worker: redo the knots so far
                    for past in self._knot_requests:
                        self._workers[index].call(past)
                    self._replay[index] = False
                value = self._workers[index].call(request)
            except WorkerDied as death:
                if self._closed:  # ended by close(abort=True): no answer is waited for
                    raise Stopped(f"rollout worker {index} was closed") from None
                self._Restart(index, death.how)
                continue
            self._deaths[index] = 0
            return value

    def _Restart(self, index: int, how: str) -> None:
        """Replace dead worker ``index`` by a new one (its variations are rebuilt lazily)."""
        old = self._workers[index]
        self._deaths[index] += 1
        variations = self.variations_of(index)
        shown = ", ".join(str(i) for i in variations[:8]) + (", ..." if len(variations) > 8 else "")
        if self._deaths[index] >= MAX_DEATHS_IN_A_ROW:
            raise RolloutWorkerError(
                f"rollout worker {index} ({self.backend} backend, {old.where}), which owns "
                f"variations [{shown}] of {len(self)} (first: {self.factor_sets[variations[0]]}), "
                f"died {self._deaths[index]} times in a row, the last time {how}; a process "
                "killed again and again is often the out-of-memory killer (see dmesg) or a "
                "crash in the simulation of one of these variations"
            )
        warnings.warn(
            f"rollout worker {index} ({self.backend} backend, {old.where}) {how}; restarting "
            f"it, rebuilding its {len(variations)} variations [{shown}] and rerunning its part "
            "of the call", RuntimeWarning, stacklevel=4,
        )
        old.close()
        self._workers[index] = self._NewWorker(index)
        self._replay[index] = bool(self._knot_requests)

    def _Map(self, request: Request) -> list:
        """Sends ``request`` to every worker (in parallel); the answers in worker order."""
        return self._MapEach([request] * self.workers)

    def _MapEach(self, requests: list) -> list:
        """Sends ``requests[i]`` to worker i (in parallel); the answers in worker order."""
        if self._closed:
            raise RuntimeError("RolloutEngine is closed")
        indices = range(self.workers)
        if self._pool is None:
            return [self._Call(index, requests[index]) for index in indices]
        return list(self._pool.map(lambda index: self._Call(index, requests[index]), indices))

    def _Gather(self, per_worker: list[list]) -> list:
        """Per-worker lists (in shard order) -> one list in variation order."""
        position = [0] * self.workers
        gathered = []
        for owner in self._owner:
            gathered.append(per_worker[owner][position[owner]])
            position[owner] += 1
        return gathered

    def run(self, plans) -> list[RolloutResult]:
        """Runs each plan on every variation.

        Args:
            plans: a (6, 9) plan or a (P, 6, 9) batch, entries in [-1, 1].
        Returns:
            P results, each over the N variations in ``factor_sets`` order.
        """
        plans = validate_plans(plans)
        self._knot_requests = []
        per_worker = self._Map(RunPlans(plans))
        results = []
        for p in range(len(plans)):
            episodes = self._Gather([worker_result[p] for worker_result in per_worker])
            results.append(_Collect(episodes))
        return results

    def begin(self) -> None:
        """Starts a knot-by-knot episode on every variation (for RL)."""
        self._knot_requests = []
        self._Map(Begin())
        self._knot_requests.append(Begin())

    def step_knot(self, knot: int, action) -> np.ndarray:
        """Applies one 9-D action in [-1, 1] to every variation for knot ``knot``.

        Returns:
            (N, 13) cube states at the end of the knot (NaN-free unless failed).
        """
        if not (isinstance(knot, (int, np.integer)) and 0 <= knot < HORIZON):
            raise ValueError(f"knot: {knot!r} is invalid: must be an integer in [0, {HORIZON})")
        action = np.asarray(action, dtype=float)
        if action.shape != (ACTION_DIM,) or not np.all(np.isfinite(action)):
            raise ValueError(f"action: must be {ACTION_DIM} finite numbers, got {action!r}")
        if np.any(np.abs(action) > 1.0):
            raise ValueError(f"action: {action.tolist()} has entries outside [-1, 1]")
        request = StepKnot(int(knot), action)
        per_worker = self._Map(request)
        self._knot_requests.append(request)
        return np.array(self._Gather([list(states) for states in per_worker]))

    def episodes(self) -> RolloutResult:
        """The episodes run since :meth:`begin`, as a result."""
        return _Collect(self._Gather(self._Map(Episodes())))


def _Collect(episodes: list) -> RolloutResult:
    cube = np.stack([episode.cube_states for episode in episodes])
    robot = np.stack([episode.robot_states for episode in episodes])
    failures = tuple(episode.failure for episode in episodes)
    trajectories = cube[:, :, CUBE_POSITION].copy()
    for index, reason in enumerate(failures):
        if reason is not None:
            trajectories[index] = np.nan
    assert trajectories.shape[1] == NUM_FRAMES
    return RolloutResult(trajectories, failures, cube, robot)


def simulate(plan, factor_sets, *, backend: str = "serial", workers: int | None = None,
             config=None) -> RolloutResult:
    """Runs one (6, 9) plan on each of ``factor_sets``.

    Everything is checked before any diagram is built. For many plans on the
    same variations, keep a :class:`RolloutEngine` instead: it builds each
    diagram once.

    Args:
        plan: (6, 9) actions in [-1, 1] (docs/design.md#episode).
        factor_sets: a list of ``cc_drake.Factors`` (or one).
        backend, workers, config: as for :class:`RolloutEngine`.
    Returns:
        A :class:`RolloutResult` with ``trajectories`` (N, 198, 3).
    """
    plans = validate_plans(plan)
    if plans.shape[0] != 1:
        raise ValueError(
            f"plan: shape {np.shape(plan)} is a batch; simulate takes one (6, 9) plan "
            "(use RolloutEngine.run for batches)"
        )
    factor_sets = _validate_factor_sets(factor_sets)
    with RolloutEngine(factor_sets, backend=backend, workers=workers, config=config) as engine:
        return engine.run(plans)[0]
