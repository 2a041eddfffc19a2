"""The workers of the rollout engine: a shard of variations and the ways to run it.

A worker owns a :class:`Shard` (some of the engine's variations, built lazily, once)
and answers ``call(method, *args)`` with the result of ``Shard.method(*args)``:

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

import os
import signal
import socket
import threading
from collections.abc import Sequence

import numpy as np

from cc_drake.factors import Factors

__all__ = ["LocalWorker", "ProcessWorker", "Shard", "WorkerDied", "describe_exit",
           "this_process"]


class WorkerDied(Exception):
    """A worker's process ended in the middle of a call; ``how`` says how."""

    def __init__(self, how: str):
        super().__init__(how)
        self.how = how


def this_process() -> str:
    """This process, for messages: "pid 4242 on node-3"."""
    return f"pid {os.getpid()} on {socket.gethostname()}"


class Shard:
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

    def where(self) -> str:
        """The process holding this shard, e.g. "pid 4242 on node-3"."""
        return this_process()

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


class LocalWorker:
    """A shard in the calling process (it can not die apart from the caller)."""

    def __init__(self, factor_sets, config):
        self._shard = Shard(factor_sets, config)
        self.where = "this process"

    def call(self, method: str, *args):
        return getattr(self._shard, method)(*args)

    def close(self) -> None:
        pass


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
    """A worker process: builds its shard, then serves (method, args) requests."""
    shard = Shard(factor_sets, config)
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

    def call(self, method: str, *args):
        with self._lock:
            try:
                self._connection.send((method, args))
                status, value = self._connection.recv()
            except (EOFError, OSError):
                self._process.join(timeout=5)
                raise WorkerDied(describe_exit(self._process.exitcode)) from None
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
            self._process.join(timeout=5)
        self._connection.close()
