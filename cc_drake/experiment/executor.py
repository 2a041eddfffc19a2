"""Where the cells x seeds of an experiment run: here, one after another, or as Ray tasks.

Both executors run the same function on each :class:`~cc_drake.experiment.seed_job.WorkItem`
(:func:`~cc_drake.experiment.seed_job.run_seed` with the run's options bound, called as
``run_item(item, *, quiet, on_iteration)``; it searches, checkpoints
through :class:`~cc_drake.experiment.checkpoint.CheckpointStore` and writes the seed's
files) and yield ``(index, row)`` as items finish.

:class:`LocalExecutor` calls it in this process on the item's own folder.

:class:`RayExecutor` (``--executor ray``) submits every item as a Ray task reserving
``cpus_per_cell`` CPUs, with its own rollout engine. The driver owns the results folder,
so a cluster needs no shared file system: a task gets the files of its seed folder
(checkpoint, scenario, a planner's snapshot) as arguments, runs ``run_item`` in a scratch
copy of that folder on its node, and after every iteration sends the files that changed
(a :class:`FolderMirror`) to a queue actor on the driver's node; the driver writes them
with :func:`~cc_drake.files.write_bytes_atomic`, ``checkpoint.json`` after
the files it refers to and ``manifest.json`` last. A task whose worker or node dies is
resubmitted from the files the driver holds, so it loses at most the iteration in flight;
after :data:`MAX_DEATHS_IN_A_ROW` deaths with no iteration between, the run stops with an
error naming the cell and seed.
"""

from __future__ import annotations

import dataclasses
import hashlib
import shutil
import sys
import tempfile
import warnings
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from typing import Any

from cc_drake.experiment.layout import SeedPaths
from cc_drake.experiment.manifest import MANIFEST_NAME
from cc_drake.files import write_bytes_atomic

__all__ = ["EXECUTORS", "MAX_DEATHS_IN_A_ROW", "FolderMirror", "LocalExecutor", "RayExecutor",
           "apply_changes", "make_executor"]

EXECUTORS = ("local", "ray")
MAX_DEATHS_IN_A_ROW = 3
"""Deaths of one cell's task, with no finished iteration between, before the run stops."""
_LAST = (SeedPaths.CHECKPOINT, SeedPaths.ITERATIONS, SeedPaths.TEST_SCORES, MANIFEST_NAME)
"""Written after the other files of a change, in this order (each refers to the ones
before it; manifest.json, listing them all, marks the seed done)."""

RunItem = Callable[..., dict]


def make_executor(executor: str, *, address: str | None, cpus_per_cell: int | None,
                  backend: str, quiet: bool):
    """The executor named ``executor``; ValueError (before any work) for bad options."""
    if executor not in EXECUTORS:
        raise ValueError(f"executor {executor!r} is unknown; choose one of {', '.join(EXECUTORS)}")
    if executor == "local":
        if address is not None or cpus_per_cell is not None:
            raise ValueError("--address and --cpus-per-cell go with --executor ray")
        return LocalExecutor(quiet=quiet)
    if backend == "ray":
        raise ValueError("--backend ray with --executor ray: a cell's engine runs inside its "
                         "Ray task; use --backend threads (default) or processes")
    return RayExecutor(address=address, cpus_per_cell=1 if cpus_per_cell is None
                       else cpus_per_cell, quiet=quiet)


class LocalExecutor:
    """Every item in this process, in order, writing into its own folder."""

    def __init__(self, *, quiet: bool = False):
        self.quiet = quiet

    def __enter__(self) -> LocalExecutor:
        return self

    def __exit__(self, *exc) -> None:
        pass

    def map(self, items: Sequence, run_item: RunItem) -> Iterator[tuple[int, dict]]:
        for index, item in enumerate(items):
            yield index, run_item(item, quiet=self.quiet, on_iteration=None)


class FolderMirror:
    """A folder's files and what changed in it since the last :meth:`changes`.

    ``changes()`` -> {"write": {relative name: bytes}, "delete": [relative names]};
    hidden files (``.x.tmp``, written by a killed run) are ignored.
    """

    def __init__(self, directory: Path):
        self.directory = Path(directory)
        self._hashes = {name: _Hash(data) for name, data in folder_files(directory).items()}

    def changes(self) -> dict[str, Any]:
        files = folder_files(self.directory)
        written = {name: data for name, data in files.items()
                   if self._hashes.get(name) != _Hash(data)}
        deleted = sorted(set(self._hashes) - set(files))
        self._hashes = {name: _Hash(data) for name, data in files.items()}
        return {"write": written, "delete": deleted}


def _Hash(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def folder_files(directory: Path) -> dict[str, bytes]:
    """Every regular, non-hidden file below ``directory`` by relative name ({} if none)."""
    directory = Path(directory)
    if not directory.exists():
        return {}
    return {path.relative_to(directory).as_posix(): path.read_bytes()
            for path in sorted(directory.rglob("*"))
            if path.is_file() and not path.name.startswith(".")}


def apply_changes(directory: Path, changes: dict[str, Any]) -> None:
    """Write a :meth:`FolderMirror.changes` into ``directory`` atomically, file by file:
    the other files first, then those of ``_LAST`` in order, then the deletions."""
    written = changes["write"]
    order = sorted(written, key=lambda name: (name in _LAST, _LAST.index(name)
                                              if name in _LAST else 0, name))
    for name in order:
        path = Path(directory) / name
        path.parent.mkdir(parents=True, exist_ok=True)
        write_bytes_atomic(path, written[name])
    for name in changes["delete"]:
        (Path(directory) / name).unlink(missing_ok=True)


def _RemoteCell(run_item: RunItem, item, files: dict[str, bytes], queue, key) -> tuple:
    """The body of a Ray task: ``run_item`` in a scratch copy of the seed's folder."""
    from cc_drake.rollout import this_process

    queue.put(("start", key, this_process()))
    scratch = Path(tempfile.mkdtemp(prefix="cc-drake-cell-"))
    try:
        apply_changes(scratch, {"write": files, "delete": []})
        mirror = FolderMirror(scratch)

        def on_iteration(_row) -> None:
            queue.put(("files", key, mirror.changes()))

        row = run_item(dataclasses.replace(item, directory=scratch), quiet=True,
                       on_iteration=on_iteration)
        return mirror.changes(), row
    finally:
        shutil.rmtree(scratch, ignore_errors=True)


class RayExecutor:
    """Items as Ray tasks of ``cpus_per_cell`` CPUs; the driver writes every file.

    address: None starts Ray on this machine; "auto" or "HOST:PORT" joins a cluster
    (see :class:`cc_drake.rollout.RaySession`).
    """

    def __init__(self, *, address: str | None = None, cpus_per_cell: int = 1,
                 quiet: bool = False):
        from cc_drake.rollout import RaySession, import_ray

        import_ray()
        if isinstance(cpus_per_cell, bool) or not isinstance(cpus_per_cell, int) \
                or cpus_per_cell < 1:
            raise ValueError(f"cpus_per_cell {cpus_per_cell!r} is invalid: must be an integer >= 1")
        self.cpus_per_cell = cpus_per_cell
        self.quiet = quiet
        self._session = RaySession(address)

    def __enter__(self) -> RayExecutor:
        self._ray = self._session.__enter__()
        try:
            nodes = [n for n in self._ray.nodes() if n.get("Alive")]
            largest = max((int(n["Resources"].get("CPU", 0)) for n in nodes), default=0)
            if largest < self.cpus_per_cell:
                raise ValueError(f"--cpus-per-cell {self.cpus_per_cell}: no node of the Ray "
                                 f"cluster has that many CPUs (the largest has {largest})")
        except BaseException:
            self._session.__exit__()
            raise
        return self

    def __exit__(self, *exc) -> None:
        self._session.__exit__()

    def _Queue(self):
        from ray.util.queue import Queue
        from ray.util.scheduling_strategies import NodeAffinitySchedulingStrategy

        here = self._ray.get_runtime_context().get_node_id()
        return Queue(actor_options={"num_cpus": 0, "scheduling_strategy":
                                    NodeAffinitySchedulingStrategy(here, soft=False)})

    def map(self, items: Sequence, run_item: RunItem) -> Iterator[tuple[int, dict]]:
        run = _RayRun(self, list(items), run_item)
        try:
            yield from run.results()
        finally:
            run.stop()


class _RayRun:
    """One :meth:`RayExecutor.map`: its tasks, the queue, the deaths so far."""

    def __init__(self, executor: RayExecutor, items: list, run_item: RunItem):
        from tqdm import tqdm

        self.ray, self.items, self.run_item = executor._ray, items, run_item
        self.cpus = executor.cpus_per_cell
        self.queue = executor._Queue()
        self.task = self.ray.remote(_RemoteCell)
        self.pending: dict[Any, int] = {}
        self.attempt = [0] * len(items)
        self.deaths = [0] * len(items)
        self.where = ["a Ray worker"] * len(items)
        self.bar = tqdm(total=None, disable=executor.quiet, desc="iterations", unit="it",
                        file=sys.stderr, dynamic_ncols=True)

    def _Submit(self, index: int) -> None:
        item = self.items[index]
        item.directory.mkdir(parents=True, exist_ok=True)
        self.attempt[index] += 1
        ref = self.task.options(num_cpus=self.cpus, max_retries=0).remote(
            self.run_item, item, folder_files(item.directory), self.queue,
            (index, self.attempt[index]))
        self.pending[ref] = index

    def _Drain(self) -> None:
        """Apply the queued messages of every task's current attempt."""
        for kind, (index, attempt), payload in self.queue.get_nowait_batch(self.queue.qsize()):
            if attempt != self.attempt[index]:
                continue  # a dead attempt's message sent after it was given up
            if kind == "start":
                self.where[index] = payload
            else:
                apply_changes(self.items[index].directory, payload)
                self.deaths[index] = 0
                self.bar.update(1)

    def results(self) -> Iterator[tuple[int, dict]]:
        for index in range(len(self.items)):
            self._Submit(index)
        while self.pending:
            ready, _ = self.ray.wait(list(self.pending), num_returns=1, timeout=0.2)
            self._Drain()
            for ref in ready:
                index = self.pending.pop(ref)
                try:
                    changes, row = self.ray.get(ref)
                except self.ray.exceptions.RayTaskError as error:
                    raise error.as_instanceof_cause() from None
                except self.ray.exceptions.RayError as error:
                    self._Died(index, error)
                    continue
                apply_changes(self.items[index].directory, changes)
                item = self.items[index]
                if not self.bar.disable:
                    self.bar.write(f"{item.cell} seed {item.seed}: done (f1 {row['f1']:.2f}, "
                                   f"silhouette {row['silhouette']:.3f})")
                yield index, row

    def _Died(self, index: int, error) -> None:
        from cc_drake.rollout import death_summary

        item, how = self.items[index], death_summary(error)
        self.deaths[index] += 1
        name = f"cell {item.cell} seed {item.seed}"
        if self.deaths[index] >= MAX_DEATHS_IN_A_ROW:
            raise RuntimeError(
                f"{name}: its Ray task died {self.deaths[index]} times in a row without "
                f"finishing an iteration, the last time on {self.where[index]}: {how}; "
                "a worker killed again and again is often the out-of-memory killer (see "
                "dmesg on that node) or a crash in one of the cell's simulations")
        warnings.warn(f"{name}: its Ray worker ({self.where[index]}) {how}; resuming it "
                      "from its last checkpoint on another worker", RuntimeWarning,
                      stacklevel=2)
        self._Submit(index)

    def stop(self) -> None:
        for ref in self.pending:
            self.ray.cancel(ref, force=True)
        self.pending.clear()
        self.bar.close()
        self.ray.kill(self.queue.actor)
