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

A failed episode (solver error, NaN state, cube through the table or out of
the arena) is reported in :attr:`RolloutResult.failures` with its reason, its
trajectory is all NaN, and the other episodes are unaffected.
"""

from __future__ import annotations

import dataclasses
import multiprocessing
import os
import threading
from collections.abc import Sequence
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from cc_drake.factors import Factors
from cc_drake.systems.plan_source import ACTION_DIM, HORIZON, NUM_FRAMES, validate_plan

BACKENDS = ("serial", "threads", "processes")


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


def _validate_backend(backend: str, workers: int | None) -> int:
    if backend not in BACKENDS:
        raise ValueError(f"backend: {backend!r} is unknown; choose one of {list(BACKENDS)}")
    if workers is None:
        return 1 if backend == "serial" else max(1, os.cpu_count() or 1)
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise ValueError(f"workers: {workers!r} is invalid: must be an integer >= 1")
    if backend == "serial" and workers != 1:
        raise ValueError(f"workers: {workers} is invalid for the serial backend: must be 1")
    return workers


class _Shard:
    """The variations one worker owns, built lazily, and their episodes."""

    def __init__(self, factor_sets: Sequence[Factors], config):
        self._factor_sets = list(factor_sets)
        self._config = config
        self._variations = None

    def _Variations(self):
        if self._variations is None:
            from cc_drake.scene import Variation

            self._variations = [Variation(f, self._config) for f in self._factor_sets]
        return self._variations

    def warm_up(self) -> int:
        return len(self._Variations())

    def run(self, plans: np.ndarray) -> list[list]:
        """Episodes [plan][variation] of this shard."""
        variations = self._Variations()
        return [[variation.run(plan) for variation in variations] for plan in plans]

    def begin(self) -> None:
        for variation in self._Variations():
            variation.begin()

    def step_knot(self, knot: int, action: np.ndarray) -> np.ndarray:
        """Steps every variation through one knot; returns their cube states (n, 13)."""
        states = []
        for variation in self._Variations():
            variation.step_knot(knot, action)
            states.append(variation.current_cube_state())
        return np.array(states)

    def episodes(self) -> list:
        return [variation.episode() for variation in self._Variations()]


def _ProcessMain(connection, factor_sets, config) -> None:
    """A worker process: builds its shard, then serves (method, args) requests."""
    shard = _Shard(factor_sets, config)
    while True:
        request = connection.recv()
        if request is None:
            break
        method, args = request
        try:
            connection.send(("ok", getattr(shard, method)(*args)))
        except Exception as error:  # noqa: BLE001 (sent back and raised in the parent)
            connection.send(("error", f"{type(error).__name__}: {error}"))
    connection.close()


class _ProcessWorker:
    def __init__(self, context, factor_sets, config):
        self._connection, child = context.Pipe()
        self._process = context.Process(
            target=_ProcessMain, args=(child, list(factor_sets), config), daemon=True
        )
        self._process.start()
        child.close()
        self._lock = threading.Lock()

    def call(self, method: str, *args):
        with self._lock:
            self._connection.send((method, args))
            status, value = self._connection.recv()
        if status != "ok":
            raise RuntimeError(f"rollout worker process failed: {value}")
        return value

    def close(self) -> None:
        try:
            self._connection.send(None)
        except (BrokenPipeError, OSError):
            pass
        self._process.join(timeout=10)
        if self._process.is_alive():
            self._process.terminate()


class RolloutEngine:
    """Persistent workers holding one diagram per factor variation.

    Args:
        factor_sets: the N variations (``cc_drake.Factors``), in result order.
        backend: ``"serial"``, ``"threads"`` or ``"processes"``.
        workers: number of workers (default: 1 for serial, else the CPU count).
        config: a :class:`cc_drake.scene.SceneConfig`, or ``None`` for defaults.

    Use as a context manager (or call :meth:`close`) so worker processes end.
    """

    def __init__(self, factor_sets, *, backend: str = "threads", workers: int | None = None,
                 config=None):
        self.factor_sets = _validate_factor_sets(factor_sets)
        self.backend = backend
        self.workers = min(_validate_backend(backend, workers), len(self.factor_sets))
        self._owner = [i % self.workers for i in range(len(self.factor_sets))]
        shards = [self.factor_sets[w :: self.workers] for w in range(self.workers)]
        if backend == "processes":
            context = multiprocessing.get_context("spawn")
            self._workers = [_ProcessWorker(context, s, config) for s in shards]
        else:
            self._workers = [_Shard(s, config) for s in shards]
        self._pool = ThreadPoolExecutor(self.workers) if self.workers > 1 else None
        self._closed = False
        self._Map("warm_up")

    def __enter__(self) -> RolloutEngine:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def __len__(self) -> int:
        return len(self.factor_sets)

    def close(self) -> None:
        if self._closed:
            return
        self._closed = True
        if self._pool is not None:
            self._pool.shutdown()
        if self.backend == "processes":
            for worker in self._workers:
                worker.close()

    def _Map(self, method: str, *args) -> list:
        """Calls ``method(*args)`` on every worker (in parallel); results in worker order."""
        if self._closed:
            raise RuntimeError("RolloutEngine is closed")
        if self.backend == "processes":
            calls = [lambda w=w: w.call(method, *args) for w in self._workers]
        else:
            calls = [lambda w=w: getattr(w, method)(*args) for w in self._workers]
        if self._pool is None:
            return [call() for call in calls]
        return list(self._pool.map(lambda call: call(), calls))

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
        per_worker = self._Map("run", plans)
        results = []
        for p in range(len(plans)):
            episodes = self._Gather([worker_result[p] for worker_result in per_worker])
            results.append(_Collect(episodes))
        return results

    def begin(self) -> None:
        """Starts a knot-by-knot episode on every variation (for RL)."""
        self._Map("begin")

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
        per_worker = self._Map("step_knot", int(knot), action)
        return np.array(self._Gather([list(states) for states in per_worker]))

    def episodes(self) -> RolloutResult:
        """The episodes run since :meth:`begin`, as a result."""
        return _Collect(self._Gather(self._Map("episodes")))


def _Collect(episodes: list) -> RolloutResult:
    cube = np.stack([episode.cube_states for episode in episodes])
    robot = np.stack([episode.robot_states for episode in episodes])
    failures = tuple(episode.failure for episode in episodes)
    trajectories = cube[:, :, 4:7].copy()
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
        plan: (6, 9) actions in [-1, 1] (SPEC §5).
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
    _validate_backend(backend, workers)
    with RolloutEngine(factor_sets, backend=backend, workers=workers, config=config) as engine:
        return engine.run(plans)[0]
