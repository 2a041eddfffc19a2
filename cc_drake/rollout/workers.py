"""The workers of the rollout engine: a shard of variations and the ways to run it.

A worker owns a :class:`Shard` (some of the engine's variations, built lazily, once)
and answers ``call(request)`` with what the request asks of the shard. The requests are
small frozen dataclasses, one per thing a shard does (:class:`WarmUp`, :class:`RunPlans`,
:class:`Begin`, :class:`StepKnot`, :class:`Episodes`, :class:`SetFactorSets`); each knows the one ``Shard``
method it calls (``apply``), so no method name travels as a string, and a request goes
as it is through a pipe or to a Ray actor. Arrays in a request are read-only copies: the
engine keeps a knot-by-knot episode's requests and sends them again, unchanged, to a
restarted worker. The workers:

- :class:`LocalWorker`: the shard in this process (the "serial" and "threads" backends);
- :class:`ProcessWorker`: the shard in a spawned process, requests through a pipe;
- :class:`cc_drake.rollout.ray_actors.RayWorker`: the shard in a Ray actor (the "ray"
  backend).

A worker whose process dies raises :class:`WorkerDied` saying how (the signal, the exit
code, or what Ray reports); the engine then restarts it (see
:class:`cc_drake.rollout.engine.RolloutEngine`). An exception inside the shard (a bug, not a
death) is a ``RuntimeError`` and is not retried.
"""

from __future__ import annotations

import dataclasses
import os
import signal
import socket
import threading
from collections.abc import Sequence
from typing import TYPE_CHECKING, Protocol, TypeVar

import numpy as np

from cc_drake.factors import Factors

if TYPE_CHECKING:
    from cc_drake.scene.variation import Episode

__all__ = ["Begin", "Episodes", "LocalWorker", "ProcessWorker", "Request", "RunPlans",
           "SetFactorSets", "Shard", "Stopped", "StepKnot", "WarmUp", "WorkerDied",
           "describe_exit", "this_process"]

Answer = TypeVar("Answer", covariant=True)


class WorkerDied(Exception):
    """A worker's process ended in the middle of a call; ``how`` says how."""

    def __init__(self, how: str):
        super().__init__(how)
        self.how = how


def this_process() -> str:
    """This process, for messages: "pid 4242 on node-3"."""
    return f"pid {os.getpid()} on {socket.gethostname()}"


class Stopped(Exception):
    """A shard's call ended early because its worker was closed (the engine is closing
    after an interruption: nobody waits for the answer)."""


class Shard:
    """The variations one worker owns, built lazily, and their episodes.

    stop: set from another thread, it ends the running call before its next episode
    (:class:`Stopped`), so that a closing engine does not wait for a whole batch.
    """

    def __init__(self, factor_sets: Sequence[Factors], config, *,
                 stop: threading.Event | None = None):
        self._factor_sets = list(factor_sets)
        self._config = config
        self._built = None  # every variation built so far; the first len(factor_sets) run
        self._stop = stop

    def _CheckStop(self) -> None:
        if self._stop is not None and self._stop.is_set():
            raise Stopped("the rollout worker was closed")

    def _Variations(self):
        if self._built is None:
            self._built = []
            try:
                self._Fit()
            except Stopped:  # a closed worker: nothing half-built is kept
                self._built = None
                raise
        return self._built[:len(self._factor_sets)]

    def _Fit(self) -> int:
        """Gives the built variations the shard's cubes in order, building the ones
        missing; returns how many were built."""
        from cc_drake.scene import Variation

        built = 0
        for index, factors in enumerate(self._factor_sets):
            self._CheckStop()
            if index < len(self._built):
                self._built[index].set_factors(factors)
            else:
                self._built.append(Variation(factors, self._config))
                built += 1
        return built

    def warm_up(self) -> int:
        return len(self._Variations())

    def set_factor_sets(self, factor_sets: Sequence[Factors]) -> int:
        """Makes the shard hold ``factor_sets``: its built variations become their cubes
        in place (:meth:`cc_drake.scene.Variation.set_factors`: the episodes of a new
        build, with no diagram built), any more are built; variations left over are kept
        (idle) for a later, larger call. Answers how many diagrams were built."""
        self._factor_sets = list(factor_sets)
        if self._built is None:
            return len(self._Variations())
        return self._Fit()

    def where(self) -> str:
        """The process holding this shard, e.g. "pid 4242 on node-3"."""
        return this_process()

    def run(self, plans: np.ndarray) -> list[list]:
        """Episodes [plan][variation] of this shard."""
        variations = self._Variations()
        episodes = []
        for plan in plans:
            row = []
            for variation in variations:
                self._CheckStop()
                row.append(variation.run(plan))
            episodes.append(row)
        return episodes

    def begin(self) -> None:
        for variation in self._Variations():
            variation.begin()

    def step_knot(self, knot: int, action: np.ndarray) -> np.ndarray:
        """Steps every variation through one knot; returns their cube states (n, 13)."""
        states = []
        for variation in self._Variations():
            self._CheckStop()
            variation.step_knot(knot, action)
            states.append(variation.current_cube_state())
        return np.array(states)

    def episodes(self) -> list[Episode]:
        return [variation.episode() for variation in self._Variations()]

    def serve(self, request: Request[Answer]) -> Answer:
        """What ``request`` asks of this shard (a Ray actor's one remote method)."""
        return request.apply(self)


class Request(Protocol[Answer]):
    """A call on a worker's shard: ``apply(shard)`` runs it there and gives the answer."""

    def apply(self, shard: Shard) -> Answer: ...


def _ReadOnlyCopy(array) -> np.ndarray:
    """A float copy that can not be changed: a request sent again to a restarted worker
    must carry what it carried the first time, whatever the caller did to its array."""
    copy = np.array(array, dtype=float)
    copy.flags.writeable = False
    return copy


@dataclasses.dataclass(frozen=True)
class WarmUp:
    """Build the shard's variations (the engine's first call); answers how many."""

    def apply(self, shard: Shard) -> int:
        return shard.warm_up()


@dataclasses.dataclass(frozen=True, eq=False)  # eq=False: arrays have no single truth value
class RunPlans:
    """Run every plan on every variation of the shard; answers episodes [plan][variation].

    plans: (P, 6, 9) actions in [-1, 1], validated by the engine.
    """

    plans: np.ndarray

    def __post_init__(self):
        object.__setattr__(self, "plans", _ReadOnlyCopy(self.plans))

    def apply(self, shard: Shard) -> list[list[Episode]]:
        return shard.run(self.plans)


@dataclasses.dataclass(frozen=True)
class SetFactorSets:
    """Give the shard other cubes, reusing its diagrams; answers how many were built.

    factor_sets: the shard's new ``cc_drake.Factors`` (validated by the engine).
    """

    factor_sets: tuple

    def apply(self, shard: Shard) -> int:
        return shard.set_factor_sets(self.factor_sets)


@dataclasses.dataclass(frozen=True)
class Begin:
    """Start a knot-by-knot episode on every variation of the shard."""

    def apply(self, shard: Shard) -> None:
        shard.begin()


@dataclasses.dataclass(frozen=True, eq=False)  # eq=False: arrays have no single truth value
class StepKnot:
    """Apply ``action`` (9,) in [-1, 1] for knot ``knot`` (0-5) to every variation of the
    shard; answers their cube states (n, 13) at the end of the knot."""

    knot: int
    action: np.ndarray

    def __post_init__(self):
        object.__setattr__(self, "action", _ReadOnlyCopy(self.action))

    def apply(self, shard: Shard) -> np.ndarray:
        return shard.step_knot(self.knot, self.action)


@dataclasses.dataclass(frozen=True)
class Episodes:
    """The episodes run since :class:`Begin`, one per variation of the shard."""

    def apply(self, shard: Shard) -> list[Episode]:
        return shard.episodes()


class LocalWorker:
    """A shard in the calling process (it can not die apart from the caller); closed
    while a thread runs a call on it, the call ends before its next episode."""

    def __init__(self, factor_sets, config):
        self._stop = threading.Event()
        self._shard = Shard(factor_sets, config, stop=self._stop)
        self.where = "this process"

    def call(self, request: Request[Answer]) -> Answer:
        return self._shard.serve(request)

    def close(self, *, abort: bool = False) -> None:
        self._stop.set()


def describe_exit(exitcode: int | None) -> str:
    """How a process ended, from ``Process.exitcode``: "killed by SIGKILL", ..."""
    if exitcode is None:
        return "stopped answering (its pipe closed; the process was still alive)"
    if exitcode < 0:
        try:
            return f"killed by {signal.Signals(-exitcode).name}"
        except ValueError:
            return f"killed by signal {-exitcode}"
    return f"exited with code {exitcode}"


def _ProcessMain(connection, factor_sets, config) -> None:
    """A worker process: builds its shard, then serves requests until it receives None."""
    shard = Shard(factor_sets, config)
    while True:
        request = connection.recv()
        if request is None:
            break
        try:
            connection.send(("ok", shard.serve(request)))
        except Exception as error:  # noqa: BLE001 (sent back and raised in the parent)
            connection.send(("error", f"{type(error).__name__}: {error}"))
    connection.close()


class ProcessWorker:
    """A shard in a spawned process; plans go in and episodes come out through a pipe."""

    def __init__(self, factor_sets, config, *, context):
        self._connection, child = context.Pipe()
        self._process = context.Process(
            target=_ProcessMain, args=(child, list(factor_sets), config), daemon=True
        )
        self._process.start()
        child.close()
        self._lock = threading.Lock()
        self.pid = self._process.pid
        self.where = f"pid {self.pid}"

    def call(self, request: Request[Answer]) -> Answer:
        with self._lock:
            try:
                self._connection.send(request)
                status, value = self._connection.recv()
            except (EOFError, OSError):
                self._process.join(timeout=5)
                raise WorkerDied(describe_exit(self._process.exitcode)) from None
        if status != "ok":
            raise RuntimeError(f"rollout worker process failed: {value}")
        return value

    def close(self, *, abort: bool = False) -> None:
        """Ends the process: asked to (it finishes the call it is in), or at once with
        ``abort`` (an interrupted engine: the call's answer is not wanted)."""
        if abort:
            self._process.terminate()
        try:
            self._connection.send(None)
        except (BrokenPipeError, OSError):
            pass
        self._process.join(timeout=10)
        if self._process.is_alive():
            self._process.terminate()
            self._process.join(timeout=5)
        self._connection.close()
