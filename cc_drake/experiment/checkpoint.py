"""The checkpoint of one cell and seed: ``checkpoint.json`` and ``iterations.csv``.

``checkpoint.json`` holds the planner's state after its last finished iteration (CEM:
``CEM.state_dict()``, its generator state included) and every iteration's row; it is
rewritten atomically after each iteration, then ``iterations.csv`` is rewritten from
the same rows, so the two never disagree for longer than one write. A run killed at any
moment resumes from the last finished iteration.

Layout of ``checkpoint.json``::

    {"format": "cc-drake-experiment-checkpoint/1",
     "identity": {"cell": "rq1/mass", "seed": 0, "planner": "cem", ...},
     "state": {...planner state...},
     "rows": [{...IterationRow.to_dict()...}, ...]}
"""

from __future__ import annotations

import copy
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

from cc_drake.experiment.layout import SeedPaths
from cc_drake.files import (
    read_json,
    write_bytes_atomic,
    write_csv_atomic,
    write_json_atomic,
)
from cc_drake.planners.protocol import ITERATION_COLUMNS, IterationRow

__all__ = ["CHECKPOINT_FORMAT", "CheckpointStore"]

CHECKPOINT_FORMAT = "cc-drake-experiment-checkpoint/1"


class CheckpointStore:
    """A planner's persistent state for one cell and seed, in ``directory``: the
    :class:`~cc_drake.planners.protocol.Checkpoint` a planner's search is given.

    identity: what the checkpoint belongs to (cell, seed, planner, derived seeds); a
    file with another identity is refused. ``rows``: the iterations saved so far.
    """

    def __init__(self, directory: Path, *, identity: Mapping[str, Any]):
        self.directory = Path(directory)
        self.path = SeedPaths(directory).checkpoint
        self.csv_path = SeedPaths(directory).iterations
        self.identity = dict(identity)
        self.rows: list[IterationRow] = []
        self._state: dict[str, Any] | None = None
        self._read = False

    def read(self) -> None:
        """Read ``checkpoint.json`` if it exists; ValueError naming the file if it is
        corrupt, of another format or of another cell, seed or planner."""
        self._read = True
        if not self.path.exists():
            return
        data = read_json(self.path, what="checkpoint")
        try:
            if data["format"] != CHECKPOINT_FORMAT:
                raise ValueError(f"format {data['format']!r}, not {CHECKPOINT_FORMAT!r}")
            if dict(data["identity"]) != self.identity:
                raise ValueError(f"it belongs to {data['identity']}, not {self.identity}")
            rows = [IterationRow.from_dict(row) for row in data["rows"]]
            state = data["state"]
            if not isinstance(state, dict):
                raise ValueError("its state is not a mapping")
        except (KeyError, TypeError, ValueError, AttributeError) as error:
            raise ValueError(
                f"checkpoint {self.path} is unusable: {error}; delete it to redo that "
                "cell and seed"
            ) from None
        if [row.iteration for row in rows] != list(range(len(rows))):
            raise ValueError(f"checkpoint {self.path} is unusable: its rows are not 0, 1, ...")
        self.rows, self._state = rows, state

    def load(self) -> dict[str, Any] | None:
        """The planner state last saved (a copy), or None for a fresh start."""
        if not self._read:
            self.read()
        return copy.deepcopy(self._state)

    def save(self, state: Mapping[str, Any], row: IterationRow) -> None:
        """Record a finished iteration: its row and the planner's state after it."""
        if row.iteration != len(self.rows):
            raise ValueError(f"iteration {row.iteration} saved after {len(self.rows)} rows")
        rows, state = [*self.rows, row], copy.deepcopy(dict(state))
        self.directory.mkdir(parents=True, exist_ok=True)
        write_json_atomic(self.path, {
            "format": CHECKPOINT_FORMAT,
            "identity": self.identity,
            "state": state,
            "rows": [r.to_dict() for r in rows],
        }, indent=None)
        self.rows, self._state = rows, state
        self.write_csv()

    def write_csv(self) -> None:
        """Rewrite ``iterations.csv`` from the saved rows."""
        write_csv_atomic(self.csv_path, ITERATION_COLUMNS, [r.csv_values() for r in self.rows])

    def write_bytes(self, name: str, data: bytes) -> Path:
        """Write the planner's own file ``name`` (e.g. a policy snapshot), atomically."""
        return write_bytes_atomic(self.directory / name, data)

    def write_json(self, name: str, data: Any) -> Path:
        """Write the planner's own JSON file ``name``, atomically."""
        return write_json_atomic(self.directory / name, data)

    def write_rows(self, name: str, header: Sequence[str], rows: Iterable[Sequence[Any]]) -> Path:
        """Write the planner's own CSV file ``name``, atomically."""
        return write_csv_atomic(self.directory / name, header, rows)

    def fail(self, message: str) -> ValueError:
        """A ValueError about this checkpoint file (for planners' ``check_state``)."""
        return ValueError(f"checkpoint {self.path} is unusable: {message}; delete it to "
                          "redo that cell and seed")
