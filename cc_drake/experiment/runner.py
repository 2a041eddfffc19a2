"""The experiment runner: every cell (scenario) x seed, searched, tested and summarised.

For each cell and seed (:class:`~cc_drake.experiment.seed_job.WorkItem`, its objects and
planner seeded by :func:`~cc_drake.experiment.config.derived_seeds`),
:func:`~cc_drake.experiment.seed_job.run_seed` draws the fit, eval and test objects, lets
the planner search on fit + eval, scores the best plan on the test set and writes the
seed's files; after each seed the folder's results, summary and table are written (the
plots are drawn by :func:`cc_drake.viz.plots.write_result_plots`, which the command line
calls after a run).

Everything is validated before anything is simulated: the config, the backend and
worker count, the planner, the output folder (created, then a probe file written), a
folder holding another config, and every existing checkpoint. One run at a time writes
into a folder (:class:`~cc_drake.experiment.lock.FolderLock`: a second one is refused
naming the first). A seed is finished when its ``manifest.json`` (written last, every
file with its size and SHA-256: :mod:`cc_drake.experiment.manifest`) holds; it is then
skipped. A damaged finished seed (a file missing, truncated or rewritten) is recomputed:
from its checkpoint when that is intact (the same result: the search is not rerun),
else from the start; a finished seed without a manifest (written before manifests, or
killed just before it) is read file by file and then adopted, or recomputed. An
unfinished seed resumes from its checkpoint.

``reuse``: other results folders of the same config, apart from the selection (rq,
factor, levels, chains, cells, seed, seeds) and the unused planner's section. A cell x seed this run needs that one of them has
finished is copied instead of run: the same cell name and seed derive the same objects
and planner seed, so the copy is what this run would compute (RQ2's and RQ3's F rows
are RQ1 cells; seeds run in separate folders join one table). With ``reuse_only`` nothing
is simulated: the folder's results and table hold the cells x seeds that are finished
(copied or already there), and the others stay missing until a run without it.
"""

from __future__ import annotations

import dataclasses
import functools
import os
import shutil
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from cc_drake.experiment.config import ExperimentConfig, derived_seeds, run_differences
from cc_drake.experiment.layout import ResultsPaths
from cc_drake.experiment.lock import FolderLock
from cc_drake.experiment.manifest import (
    MANIFEST_NAME,
    check_manifest,
    write_manifest,
)
from cc_drake.experiment.planner_choice import make_planner
from cc_drake.experiment.results import (
    software_versions,
    write_results,
)
from cc_drake.experiment.seed_job import WorkItem, run_seed
from cc_drake.experiment.seeds import (
    SeedAudit,
    audit_seed,
    clear_damaged,
    finished_row,
    legacy_problems,
)
from cc_drake.files import (
    WriteError,
    read_json,
    write_json_atomic,
    write_text_atomic,
)

__all__ = ["ExperimentReport", "run_experiment", "work_items"]

SELECTION_KEYS = ("rq", "factor", "levels", "chains", "cells", "seed", "seeds")


@dataclass(frozen=True)
class ExperimentReport:
    """A finished run: its folder, one results row per finished cell x seed (every one, unless
    ``reuse_only``), and table.md's text."""

    out: Path
    rows: list[dict[str, Any]]
    table: str


def run_experiment(
    *,
    config: ExperimentConfig,
    out: str | os.PathLike,
    backend: str = "threads",
    workers: int | None = None,
    quiet: bool = False,
    executor: str = "local",
    address: str | None = None,
    cpus_per_cell: int | None = None,
    reuse: Sequence[str | os.PathLike] = (),
    reuse_only: bool = False,
) -> ExperimentReport:
    """Run (or resume) an experiment into the folder ``out``.

    backend, workers: how the rollout engine runs (results do not depend on them);
    workers defaults to :data:`cc_drake.rollout.DEFAULT_WORKERS` (1 for "serial";
    ``cpus_per_cell`` with the ray executor).
    quiet: no progress bars or messages. executor: "local" (the cells one after another
    here) or "ray" (cells x seeds as Ray tasks of ``cpus_per_cell`` CPUs, default 1, on
    the cluster at ``address`` or a local Ray; see :mod:`cc_drake.experiment.executor`).
    reuse: results folders whose finished cells x seeds are copied instead of run (the
    module docstring); reuse_only: copy and tabulate, simulate nothing (the report's rows
    are then the finished cells x seeds only). Raises ValueError / PermissionError before
    any simulation on bad input.
    """
    from cc_drake.experiment.executor import make_executor
    from cc_drake.rollout import check_backend

    runner = make_executor(executor, address=address, cpus_per_cell=cpus_per_cell,
                           backend=backend, quiet=quiet)
    if executor == "ray" and workers is None and backend != "serial":
        workers = runner.cpus_per_cell
    workers = check_backend(backend, workers)
    planner = make_planner(config)
    out = _make_folder(Path(out))
    with FolderLock(out):
        _check_saved_config(out, config)
        items = work_items(config, out)
        audits = [audit_seed(item, planner, config) for item in items]
        copies = _reusable(items, audits, out, config, reuse)
        with runner:
            write_text_atomic(ResultsPaths(out).config, config.to_yaml())
            _write_versions(out)
            rows = _settle(items, audits, copies, quiet=quiet)
            todo = [index for index, row in rows.items() if row is None]
            if reuse_only:
                if todo and not quiet:
                    print(f"--reuse-only: {len(todo)} of {len(items)} cells x seeds are not "
                          "finished in any folder and were not run", file=sys.stderr)
                todo = []
            run_item = functools.partial(run_seed, config=config, planner=planner,
                                         backend=backend, workers=workers)
            done = _finished_rows(rows)
            table = write_results(out, done, rq=config.rq) if done else ""
            for position, row in runner.map([items[index] for index in todo], run_item):
                rows[todo[position]] = row
                table = write_results(out, _finished_rows(rows), rq=config.rq)
    return ExperimentReport(out=out, rows=_finished_rows(rows), table=table)


def _settle(items: list[WorkItem], audits: list[SeedAudit], copies, *, quiet: bool):
    """Act on the audits (adopt, clear what is damaged) and the copies; the results row
    of every finished item, None for the others."""
    say = (lambda text: None) if quiet else (lambda text: print(text, file=sys.stderr))
    for item, audit in zip(items, audits, strict=True):
        name = f"{item.cell} seed {item.seed}"
        if audit.state == "adopt":
            write_manifest(item.directory)
            say(f"{name}: finished before manifests were written; its files check out, "
                f"{MANIFEST_NAME} written")
        elif audit.state == "redo":
            clear_damaged(item, audit)
            how = "from its checkpoint" if audit.keep_checkpoint else "from the start"
            say(f"{name}: damaged ({'; '.join(map(str, audit.damages))}): recomputing it {how}")
    for item, source in copies:
        _copy_seed_folder(source, item.directory)
        say(f"{item.cell} seed {item.seed}: copied from {source}")
    rows = {index: finished_row(item) if audit.state in ("finished", "adopt") else None
            for index, (item, audit) in enumerate(zip(items, audits, strict=True))}
    copied = {item.directory for item, _ in copies}
    for index, item in enumerate(items):
        if item.directory in copied:
            rows[index] = finished_row(item)
        elif rows[index] is not None:
            row = rows[index]
            say(f"{item.cell} seed {item.seed}: already done (f1 {row['f1']:.2f}, "
                f"silhouette {row['silhouette']:.3f})")
    return rows


def _finished_rows(rows: dict[int, dict[str, Any] | None]) -> list[dict[str, Any]]:
    """The results rows of the finished work items, in work-item order."""
    return [row for row in rows.values() if row is not None]


def work_items(config: ExperimentConfig, out: Path) -> list[WorkItem]:
    """The cells x seeds of ``config``, cells in the paper's order, then seeds."""
    items, folder = [], ResultsPaths(out)
    for scenario in config.scenarios():
        for seed in config.experiment_seeds:
            objects_seed, planner_seed = derived_seeds(seed, scenario.name)
            directory = folder.seed(scenario.name, seed).path
            items.append(WorkItem(scenario, seed, objects_seed, planner_seed, directory))
    return items


def _make_folder(out: Path) -> Path:
    """Create ``out`` and prove it writable (PermissionError naming it); its resolved path."""
    try:
        out.mkdir(parents=True, exist_ok=True)
        probe = out / f".write_probe.{os.getpid()}"
        probe.write_bytes(b"")
        probe.unlink()
    except OSError as error:
        raise PermissionError(f"output folder {out} is not writable: {error}") from None
    return out.resolve()


def _check_saved_config(out: Path, config: ExperimentConfig) -> None:
    """Refuse a folder holding another config, or one that is not a results folder."""
    saved = ResultsPaths(out).config
    if saved.exists():
        differences = run_differences(_saved_config(saved), config.to_dict())
        if differences:
            raise ValueError(
                f"{out} holds a run with a different config ({'; '.join(differences)}); "
                "rerun with the same options to resume it, or choose another --out"
            )
    elif ResultsPaths(out).cells.exists():
        raise ValueError(f"{out} has a cells/ folder but no config.yaml: not a results "
                         "folder of this program; choose another --out")


def _saved_config(saved: Path) -> dict[str, Any]:
    """A results folder's config.yaml as a dict (ValueError naming a corrupt file)."""
    try:
        old = yaml.safe_load(saved.read_text(encoding="utf-8"))
    except yaml.YAMLError as error:
        raise ValueError(f"{saved} is corrupt: {error}") from None
    if not isinstance(old, dict):
        raise ValueError(f"{saved} is corrupt: not a mapping")
    return old


def _reusable(items: list[WorkItem], audits: list[SeedAudit], out: Path,
              config: ExperimentConfig,
              folders: Sequence[str | os.PathLike]) -> list[tuple[WorkItem, Path]]:
    """(item, finished seed folder to copy) for each unfinished item that one of
    ``folders`` has finished, the first folder that has it; every folder and every seed
    folder it gives checked first (ValueError naming it, a damaged file included)."""
    checked = []
    for folder in map(Path, folders):
        saved = ResultsPaths(folder).config
        if not saved.is_file():
            raise ValueError(f"reuse folder {folder} has no config.yaml: not a results "
                             "folder of this program")
        if folder.resolve() == out:
            raise ValueError(f"reuse folder {folder} is the output folder")
        differences = run_differences(_saved_config(saved), config.to_dict(),
                                      ignore=SELECTION_KEYS)
        if differences:
            raise ValueError(
                f"reuse folder {folder} was run with a different config "
                f"({'; '.join(differences)}); only {', '.join(SELECTION_KEYS)} may differ")
        checked.append(folder)
    copies = []
    for item, audit in zip(items, audits, strict=True):
        if audit.state in ("finished", "adopt"):
            continue
        relative = item.directory.relative_to(out)
        for folder in checked:
            donor = dataclasses.replace(item, directory=folder / relative)
            source = donor.files.path
            if not donor.files.test_scores.exists():
                continue
            finished_row(donor)  # corrupt or another cell/seed: ValueError
            damages = check_manifest(source)
            if damages is None:
                damages = legacy_problems(donor, config)
            if damages:
                raise ValueError(f"reuse folder {folder}: {relative} is damaged "
                                 f"({'; '.join(map(str, damages))}); it cannot be reused")
            scores = read_json(donor.files.test_scores, what="test scores")
            seeds = {k: scores.get(k) for k in ("objects_seed", "planner_seed")}
            if seeds != {"objects_seed": item.objects_seed, "planner_seed": item.planner_seed}:
                raise ValueError(f"{source} was drawn with other seeds ({seeds}) than this "
                                 f"run's {item.cell} seed {item.seed}; it cannot be reused")
            copies.append((item, source))
            break
    return copies


def _copy_seed_folder(source: Path, target: Path) -> None:
    """Copy a finished seed folder over ``target`` (an unfinished one is replaced);
    through a temporary folder, so that a killed copy leaves no half seed folder; its
    manifest written (again) last."""
    target.parent.mkdir(parents=True, exist_ok=True)
    staging = target.parent / f".{target.name}.reuse.tmp"
    if staging.exists():
        shutil.rmtree(staging)
    try:
        shutil.copytree(source, staging)
    except OSError as error:
        shutil.rmtree(staging, ignore_errors=True)
        filename = getattr(error, "filename", None) or staging
        raise WriteError(getattr(error, "errno", None) or 0,
                         getattr(error, "strerror", None) or str(error), str(filename)) from None
    write_manifest(staging)
    if target.exists():
        shutil.rmtree(target)
    staging.rename(target)


def _write_versions(out: Path) -> None:
    """versions.json of the first session; later sessions with other versions are
    appended under "resumed_with"."""
    path, current = ResultsPaths(out).versions, software_versions()
    if not path.exists():
        write_json_atomic(path, current)
        return
    recorded = read_json(path, what="versions")
    first = {k: v for k, v in recorded.items() if k != "resumed_with"}
    if first != current and current not in recorded.get("resumed_with", []):
        recorded.setdefault("resumed_with", []).append(current)
        write_json_atomic(path, recorded)
