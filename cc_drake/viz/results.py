"""Reading a results folder written by the experiment runner.

The layout read here (files and columns not listed are ignored, missing
optional files make the plots that need them skip that seed)::

    DIR/cells/<cell>/seed_<k>/
        scenario.yaml            the resolved scenario of the cell
        iterations.csv           iteration, best_reward, mean_reward, best_so_far, ...
        best_plan.npy            (6, 9) the best plan found
        test_scores.json         the final test scores
        test_trajectories.npy    (N, 198, 3) cube positions of the test objects, m
        test_labels.npy          (N,) their true groups, 0 or 1
        test_factors.npy         optional (N, 5) their factors, FACTOR_NAMES order

``<cell>`` may itself be a nested path (``mass/L/6``).

:func:`read_results_folder` reads a whole folder for ``cc-drake report``: its
``config.yaml``, its rows (``results.json``, or every ``test_scores.json`` when
there is none), the cells' scenarios and the ``plots/**/*.png`` files.
"""

from __future__ import annotations

import csv
import dataclasses
import json
import math
import os
import re
from pathlib import Path
from typing import Any

import numpy as np

_SEED_DIR = re.compile(r"^seed_(\d+)$")


@dataclasses.dataclass(frozen=True)
class SeedRun:
    """One seed of one cell of a results folder.

    Attributes:
        cell: the cell's path under ``cells/``, with ``/`` separators.
        seed: ``k`` of ``seed_<k>``.
        path: the ``seed_<k>`` folder.
    """

    cell: str
    seed: int
    path: Path

    @property
    def files(self):
        """The seed folder's :class:`~cc_drake.experiment.layout.SeedPaths`
        (``run.files.test_scores.is_file()``: finished)."""
        from cc_drake.experiment.layout import SeedPaths  # the package's import is heavy

        return SeedPaths(self.path)

    def _Require(self, path: Path) -> Path:
        if not path.is_file():
            raise FileNotFoundError(f"{self.path}: no {path.name}")
        return path

    def scenario(self):
        """The cell's scenario (``scenario.yaml``)."""
        from cc_drake.scenarios import read_scenario

        return read_scenario(self._Require(self.files.scenario))

    def best_plan(self) -> np.ndarray:
        """(6, 9) the best plan, actions in [-1, 1]."""
        return np.load(self._Require(self.files.best_plan))

    def test_trajectories(self) -> np.ndarray:
        """(N, 198, 3) test cube positions in metres (all NaN for a failed episode)."""
        return np.load(self._Require(self.files.test_trajectories))

    def test_labels(self) -> np.ndarray:
        """(N,) int true group of each test object."""
        return np.load(self._Require(self.files.test_labels)).astype(int)

    def test_factors(self) -> np.ndarray:
        """(N, 5) the test objects' factors, FACTOR_NAMES order."""
        return np.load(self._Require(self.files.test_factors))

    def test_scores(self) -> dict:
        return json.loads(self._Require(self.files.test_scores).read_text(encoding="utf-8"))

    def iterations(self) -> dict[str, np.ndarray | list[str]]:
        """``iterations.csv`` by column (see :func:`read_csv_columns`)."""
        return read_csv_columns(self._Require(self.files.iterations))


def read_csv_columns(path: str | os.PathLike) -> dict[str, np.ndarray | list[str]]:
    """A CSV file with a header row -> ``{column: values}``.

    A column whose every cell parses as a number becomes a float array
    (empty cells and ``nan`` become NaN); any other column (e.g. a list of
    elite rewards in one cell) stays a list of strings.
    """
    with open(path, newline="", encoding="utf-8") as file:
        rows = list(csv.DictReader(file))
    columns: dict[str, np.ndarray | list[str]] = {}
    names = list(rows[0].keys()) if rows else []
    for name in names:
        if name is None:
            continue
        raw = [row.get(name) or "" for row in rows]
        try:
            columns[name] = np.array([float(cell) if cell.strip() else math.nan for cell in raw])
        except ValueError:
            columns[name] = raw
    return columns


def find_runs(result_dir: str | os.PathLike) -> list[SeedRun]:
    """Every ``cells/<cell>/seed_<k>`` folder of a results folder, sorted by cell then seed.

    Raises:
        FileNotFoundError: ``result_dir`` has no ``cells`` folder or no seed folder.
    """
    from cc_drake.experiment.layout import ResultsPaths

    cells_dir = ResultsPaths(result_dir).cells
    if not cells_dir.is_dir():
        raise FileNotFoundError(
            f"{result_dir}: not a results folder (no 'cells' folder; run "
            "'cc-drake experiment ... --out DIR' first)"
        )
    runs = []
    for path in cells_dir.rglob("seed_*"):
        match = _SEED_DIR.match(path.name)
        if match and path.is_dir():
            cell = path.parent.relative_to(cells_dir).as_posix()
            runs.append(SeedRun(cell=cell, seed=int(match.group(1)), path=path))
    if not runs:
        raise FileNotFoundError(f"{cells_dir}: no cells/<cell>/seed_<k> folders")
    return sorted(runs, key=lambda run: (run.cell, run.seed))


def runs_by_cell(runs: list[SeedRun]) -> dict[str, list[SeedRun]]:
    """Groups runs by cell, keeping their order."""
    cells: dict[str, list[SeedRun]] = {}
    for run in runs:
        cells.setdefault(run.cell, []).append(run)
    return cells


def select_run(
    result_dir: str | os.PathLike, *, cell: str | None = None, seed: int | None = None
) -> SeedRun:
    """One seed of one cell: by default the first cell and its lowest seed.

    Raises:
        ValueError: the cell or seed does not exist (the message lists those that do).
    """
    cells = runs_by_cell(find_runs(result_dir))
    if cell is None:
        cell = next(iter(cells))
    cell = cell.strip("/")
    if cell not in cells:
        raise ValueError(f"--cell {cell!r}: no such cell in {result_dir}; cells: {list(cells)}")
    runs = cells[cell]
    if seed is None:
        return runs[0]
    for run in runs:
        if run.seed == seed:
            return run
    raise ValueError(
        f"--seed {seed}: cell {cell!r} has no seed_{seed}; seeds: {[run.seed for run in runs]}"
    )


def score_summary(scores: dict) -> str:
    """A short text of the test scores of ``test_scores.json`` (reward, f1, silhouette;
    those it lacks are left out).

    >>> score_summary({"f1": 1.0, "silhouette": 0.52, "other": "x"})
    'f1 = 1, silhouette = 0.52'
    """
    found = []
    for key in ("reward", "f1", "silhouette"):
        value = scores.get(key) if isinstance(scores, dict) else None
        if isinstance(value, (int, float)) and not isinstance(value, bool):
            found.append(f"{key} = {value:.3g}")
    return ", ".join(found)


def group_descriptions(scenario) -> tuple[str, str]:
    """What sets the two groups of a scenario apart, as short text.

    A factor is named for a group when every cell of the group gives it the
    same range (the main factor; RQ4's secondary factor differs between cells
    and is noise).

    >>> from cc_drake.scenarios import get_scenario
    >>> group_descriptions(get_scenario("rq1/mass"))
    ('mass in [0.01, 0.173] kg', 'mass in [0.337, 0.5] kg')
    """
    from cc_drake.factors import FACTOR_NAMES, FACTOR_UNITS
    from cc_drake.scenarios import compiled_groups

    descriptions = []
    for label, cells in enumerate(compiled_groups(scenario)):
        parts = []
        for name in FACTOR_NAMES:
            ranges = [tuple(cell.ranges[name]) for cell in cells if name in cell.ranges]
            if len(ranges) == len(cells) and len(set(ranges)) == 1:
                low, high = ranges[0]
                unit = f" {FACTOR_UNITS[name]}" if FACTOR_UNITS[name] else ""
                parts.append(f"{name.replace('_', ' ')} in [{low:.3g}, {high:.3g}]{unit}")
        descriptions.append(", ".join(parts) if parts else f"group {label}")
    return descriptions[0], descriptions[1]


@dataclasses.dataclass(frozen=True)
class ResultsFolder:
    """A results folder of ``cc-drake experiment``, read for a report.

    Attributes:
        path: the folder.
        config: its ``config.yaml`` (rq, planner, profile, seed, seeds, search, ppo, ...).
        rows: one dict per finished cell x seed, keys of ``RESULT_COLUMNS``
            (``degenerate`` and ``n_failed`` only where the folder records them).
        scenarios: cell name -> its scenario (from ``scenario.yaml``).
    """

    path: Path
    config: dict[str, Any]
    rows: list[dict[str, Any]]
    scenarios: dict[str, Any]

    @property
    def rq(self) -> str:
        return str(self.config["rq"])

    @property
    def planner(self) -> str:
        return str(self.config["planner"])

    def summary(self) -> list[dict[str, Any]]:
        """Per cell: mean ± std over seeds, the paper's values, counts, ranges."""
        from cc_drake.experiment.results import summarize

        return summarize(self.rows, scenarios=self.scenarios)

    def plots(self) -> list[Path]:
        """Every ``plots/**/*.png``, sorted."""
        return sorted((self.path / "plots").glob("**/*.png"))


def _read_config(path: Path) -> dict[str, Any]:
    import yaml

    from cc_drake.experiment.layout import ResultsPaths

    config_path = ResultsPaths(path).config
    if not config_path.is_file():
        raise ValueError(
            f"{path}: not a results folder of 'cc-drake experiment' (no config.yaml)"
        )
    try:
        config = yaml.safe_load(config_path.read_text(encoding="utf-8"))
    except yaml.YAMLError as error:
        raise ValueError(f"{config_path} is corrupt: {error}") from None
    if not isinstance(config, dict) or not {"rq", "planner"} <= set(config):
        raise ValueError(f"{config_path} is not an experiment config (no rq and planner)")
    return config


def _read_rows(path: Path) -> tuple[list[Any], Path]:
    """The raw rows and the file(s) they came from (results.json, else the cells)."""
    from cc_drake.experiment.layout import ResultsPaths, SeedPaths
    from cc_drake.files import read_json

    folder = ResultsPaths(path)
    if folder.results_json.is_file():
        rows = read_json(folder.results_json, what="results")
        if not isinstance(rows, list):
            raise ValueError(f"{folder.results_json} is corrupt: not a list of rows")
        return rows, folder.results_json
    files = sorted(folder.cells.glob(f"**/seed_*/{SeedPaths.TEST_SCORES}"))
    return [read_json(file, what="test scores") for file in files], folder.cells


def read_results_folder(path: str | os.PathLike) -> ResultsFolder:
    """Read a results folder (see :class:`ResultsFolder`); it needs no table.md.

    Raises:
        FileNotFoundError: ``path`` is not a folder.
        ValueError: not a results folder (no config.yaml), a corrupt file, a row
            without the results keys, or no finished cell x seed; the message names
            the path.
    """
    from cc_drake.experiment.results import (
        REQUIRED_KEYS,
        RESULT_COLUMNS,
        attach_seed_details,
        cell_scenarios,
    )

    path = Path(path)
    if not path.is_dir():
        raise FileNotFoundError(f"{path}: no such folder")
    config = _read_config(path)
    raw, source = _read_rows(path)
    if not raw:
        raise ValueError(f"{path}: no finished cell x seed yet ({source} holds no rows)")
    rows = []
    for index, row in enumerate(raw):
        if not isinstance(row, dict):
            raise ValueError(f"row {index} of {source} is not a mapping: {row!r}")
        missing = [key for key in REQUIRED_KEYS if key not in row]
        if missing:
            raise ValueError(f"row {index} of {source} lacks {', '.join(missing)}")
        rows.append({key: row[key] for key in RESULT_COLUMNS if key in row})
    rows = attach_seed_details(path, rows)
    return ResultsFolder(path=path, config=config, rows=rows,
                         scenarios=cell_scenarios(path, [row["cell"] for row in rows]))
