"""The paths of a results folder (docs/design.md#interfaces): the one place that spells
its file names.

::

    DIR/config.yaml                 the resolved ExperimentConfig (plain YAML)
    DIR/versions.json               cc_drake, drake, numpy, torch, python, git sha
    DIR/cells/<cell>/seed_<k>/      scenario.yaml, checkpoint.json, iterations.csv,
                                    best_plan.npy, test_scores.json,
                                    test_trajectories.npy, test_labels.npy,
                                    test_factors.npy (and manifest.json, last)
    DIR/results.json, results.csv   one row per cell x seed
    DIR/summary.csv                 per cell: mean ± std over seeds, the paper's values
    DIR/table.md                    the paper's table layout, the paper's value beside ours

:class:`ResultsPaths` is ``DIR``, :class:`SeedPaths` one ``seed_<k>`` folder; both only
name paths (nothing is read or written here). ``<cell>`` is the scenario name with "/"
replaced by "_" (:func:`cell_folder_name`).

>>> seed = ResultsPaths("out").seed("rq1/mass", 2)
>>> seed.test_scores.as_posix(), seed.number
('out/cells/rq1_mass/seed_2/test_scores.json', 2)
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

__all__ = ["ResultsPaths", "SeedPaths", "cell_folder_name"]


def cell_folder_name(cell: str) -> str:
    """The folder of a cell: its scenario name with "/" replaced by "_" (rq1_mass)."""
    return cell.replace("/", "_")


@dataclass(frozen=True)
class _Folder:
    """A folder's path (any path-like, kept as a ``Path``); equal when the paths are."""

    path: Path

    def __init__(self, path: str | os.PathLike):
        object.__setattr__(self, "path", Path(path))


class SeedPaths(_Folder):
    """The files of one ``cells/<cell>/seed_<k>`` folder (``path``); the class attributes
    are their names (for manifests and damage reports, which name files relative to the
    folder)."""

    SCENARIO = "scenario.yaml"
    CHECKPOINT = "checkpoint.json"
    ITERATIONS = "iterations.csv"
    BEST_PLAN = "best_plan.npy"
    TEST_TRAJECTORIES = "test_trajectories.npy"
    TEST_LABELS = "test_labels.npy"
    TEST_FACTORS = "test_factors.npy"
    TEST_SCORES = "test_scores.json"

    @property
    def number(self) -> int:
        """k of ``seed_<k>`` (-1 for another folder name, so that it sorts first)."""
        suffix = self.path.name.removeprefix("seed_")
        return int(suffix) if suffix.isdigit() else -1

    @property
    def cell_folder(self) -> str:
        """The cell's folder name (``rq1_mass``)."""
        return self.path.parent.name

    @property
    def scenario(self) -> Path:
        """The cell's scenario with this seed's objects seed and counts."""
        return self.path / self.SCENARIO

    @property
    def checkpoint(self) -> Path:
        return self.path / self.CHECKPOINT

    @property
    def iterations(self) -> Path:
        return self.path / self.ITERATIONS

    @property
    def best_plan(self) -> Path:
        return self.path / self.BEST_PLAN

    @property
    def test_trajectories(self) -> Path:
        return self.path / self.TEST_TRAJECTORIES

    @property
    def test_labels(self) -> Path:
        return self.path / self.TEST_LABELS

    @property
    def test_factors(self) -> Path:
        return self.path / self.TEST_FACTORS

    @property
    def test_scores(self) -> Path:
        """Written when the seed's test is scored: the seed is finished (its manifest
        follows)."""
        return self.path / self.TEST_SCORES

    def searched_and_tested(self) -> bool:
        """Whether the seed has its best plan and its test scores."""
        return self.best_plan.is_file() and self.test_scores.is_file()


class ResultsPaths(_Folder):
    """The files of a results folder (``path``) and its seed folders."""

    CONFIG = "config.yaml"
    VERSIONS = "versions.json"
    CELLS = "cells"
    RESULTS_JSON = "results.json"
    RESULTS_CSV = "results.csv"
    SUMMARY = "summary.csv"
    TABLE = "table.md"

    @property
    def config(self) -> Path:
        return self.path / self.CONFIG

    @property
    def versions(self) -> Path:
        return self.path / self.VERSIONS

    @property
    def cells(self) -> Path:
        return self.path / self.CELLS

    @property
    def results_json(self) -> Path:
        return self.path / self.RESULTS_JSON

    @property
    def results_csv(self) -> Path:
        return self.path / self.RESULTS_CSV

    @property
    def summary(self) -> Path:
        return self.path / self.SUMMARY

    @property
    def table(self) -> Path:
        return self.path / self.TABLE

    def cell(self, cell: str) -> Path:
        """The folder of a cell (its seed folders inside)."""
        return self.cells / cell_folder_name(cell)

    def seed(self, cell: str, seed: int) -> SeedPaths:
        return SeedPaths(self.cell(cell) / f"seed_{seed}")

    def seed_folders(self) -> list[SeedPaths]:
        """Every ``cells/<cell>/seed_*`` folder, by cell folder name, then seed number."""
        found = [SeedPaths(path) for path in self.cells.glob("*/seed_*") if path.is_dir()]
        return sorted(found, key=lambda seed: (seed.cell_folder, seed.number))
