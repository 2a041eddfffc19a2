"""Atomic file writing and reading with errors that name the file.

Every result file is written to a temporary file in the same folder and moved into
place with ``os.replace``, so a killed run leaves either the old or the new file, never
half of one. A write that fails (disk full, a file-size limit, a read-only disk: any
``OSError``) removes its temporary file and raises :class:`WriteError`, an ``OSError``
naming the file and the cause.
"""

from __future__ import annotations

import csv
import io
import json
import os
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

__all__ = [
    "WriteError",
    "copy_files",
    "read_json",
    "write_bytes_atomic",
    "write_csv_atomic",
    "write_json_atomic",
    "write_npy_atomic",
    "write_text_atomic",
]


class WriteError(OSError):
    """A file could not be written: ``filename`` is the file, ``strerror`` the cause.

    >>> str(WriteError(27, "File too large", "out/best_plan.npy"))
    'could not write out/best_plan.npy: File too large (errno 27)'
    """

    def __str__(self) -> str:
        return f"could not write {self.filename}: {self.strerror} (errno {self.errno})"


def write_bytes_atomic(path: Path, data: bytes) -> Path:
    """Write ``data`` to ``path`` through a temporary file and ``os.replace``
    (:class:`WriteError` if that fails; the old file, if any, is then left as it was)."""
    path = Path(path)
    temporary = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        with open(temporary, "wb") as stream:
            stream.write(data)
            stream.flush()
            os.fsync(stream.fileno())
        os.replace(temporary, path)
    except OSError as error:
        raise WriteError(error.errno, error.strerror or str(error), str(path)) from None
    finally:
        try:
            temporary.unlink(missing_ok=True)
        except OSError:
            pass  # a folder that became unreadable: the WriteError says enough
    return path


def write_text_atomic(path: Path, text: str) -> Path:
    return write_bytes_atomic(path, text.encode("utf-8"))


def _json_safe(value: Any) -> Any:
    """NaN and infinities as null (strict JSON), numpy scalars as Python numbers."""
    if isinstance(value, dict):
        return {str(k): _json_safe(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_json_safe(v) for v in value]
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not np.isfinite(value):
        return None
    return value


def write_json_atomic(path: Path, data: Any, *, indent: int | None = 1) -> Path:
    """JSON with floats in full precision (repr); non-finite floats as null."""
    return write_text_atomic(path, json.dumps(_json_safe(data), indent=indent) + "\n")


def write_npy_atomic(path: Path, array: np.ndarray) -> Path:
    buffer = io.BytesIO()
    np.save(buffer, np.asarray(array), allow_pickle=False)
    return write_bytes_atomic(path, buffer.getvalue())


def write_csv_atomic(path: Path, header: Sequence[str], rows: Iterable[Sequence[Any]]) -> Path:
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(header)
    writer.writerows(rows)
    return write_text_atomic(path, buffer.getvalue())


def read_json(path: Path, *, what: str) -> Any:
    """Parsed JSON; ValueError naming the file (``what`` says what it is) if corrupt."""
    try:
        return json.loads(Path(path).read_text(encoding="utf-8"))
    except (json.JSONDecodeError, UnicodeDecodeError) as error:
        raise ValueError(
            f"{what} {path} is corrupt ({error}); delete it to redo that part of the run"
        ) from None


def copy_files(source: Path, target: Path, relative: Iterable[Path], *,
               replace: bool = True) -> Path:
    """Copy the files ``relative`` (paths below ``source``) to the same paths below
    ``target``; with ``replace`` an existing ``target`` is removed first. Returns target."""
    import shutil

    source, target = Path(source), Path(target)
    if replace and target.exists():
        shutil.rmtree(target)
    for path in relative:
        (target / path).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(source / path, target / path)
    return target
