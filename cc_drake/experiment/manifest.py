"""Manifests: a finished folder lists every file it holds with its size and SHA-256.

A finished seed (``cells/<cell>/seed_<k>/``), a finished plan-tree node
(``nodes/<id>/``) and a fidelity run's folder each end with ``manifest.json``, written
last (atomically), after every file it lists::

    {"format": "cc-drake-manifest/1",
     "files": {"best_plan.npy": {"size": 560, "sha256": "9f2c..."}, ...}}

The folder counts as finished only while its manifest holds: :func:`check_manifest`
returns what is missing, truncated or rewritten, so a rerun recomputes (or refuses)
what was damaged instead of passing over it, and :func:`verify_folder` (``cc-drake
verify DIR``) checks every manifest below a folder. Hidden files (a lock, a temporary
file of a killed write) are not listed.
"""

from __future__ import annotations

import hashlib
import json
import os
from dataclasses import dataclass, field
from pathlib import Path

from cc_drake.experiment.layout import SeedPaths
from cc_drake.files import write_json_atomic

__all__ = ["FINISHED_MARKERS", "MANIFEST_FORMAT", "MANIFEST_NAME", "Damage", "FolderCheck",
           "check_manifest", "file_sha256", "listed_files", "remove_manifest",
           "verify_folder", "write_manifest"]

MANIFEST_NAME = "manifest.json"
MANIFEST_FORMAT = "cc-drake-manifest/1"
FINISHED_MARKERS = (SeedPaths.TEST_SCORES, "node.json", "fidelity.json")
"""Files that mark a seed, a tree node or a fidelity run as finished (written just
before the manifest): one without a manifest beside it cannot be verified."""


@dataclass(frozen=True)
class Damage:
    """One damaged file of a manifest's folder: its name (relative) and what is wrong."""

    name: str
    problem: str

    def __str__(self) -> str:
        return f"{self.name}: {self.problem}"


def file_sha256(path: Path) -> str:
    """The SHA-256 of a file's bytes, hex."""
    with open(path, "rb") as stream:
        return hashlib.file_digest(stream, "sha256").hexdigest()


def listed_files(directory: Path) -> list[str]:
    """The files a manifest of ``directory`` lists: every regular, non-hidden file below
    it (no hidden folder either), relative POSIX names, sorted; the manifest itself not."""
    directory = Path(directory)
    names = []
    for root, folders, files in os.walk(directory):
        folders[:] = sorted(f for f in folders if not f.startswith("."))
        for name in files:
            path = Path(root) / name
            relative = path.relative_to(directory).as_posix()
            if name.startswith(".") or relative == MANIFEST_NAME or not path.is_file():
                continue
            names.append(relative)
    return sorted(names)


def write_manifest(directory: Path) -> Path:
    """Write ``directory/manifest.json`` over every file of :func:`listed_files`."""
    directory = Path(directory)
    files = {name: {"size": (directory / name).stat().st_size,
                    "sha256": file_sha256(directory / name)}
             for name in listed_files(directory)}
    return write_json_atomic(directory / MANIFEST_NAME,
                             {"format": MANIFEST_FORMAT, "files": files})


def remove_manifest(directory: Path) -> None:
    """Remove the manifest first whenever a finished folder is about to change."""
    (Path(directory) / MANIFEST_NAME).unlink(missing_ok=True)


def check_manifest(directory: Path) -> list[Damage] | None:
    """None if ``directory`` has no manifest; else the damaged files ([] if intact).

    A file is damaged if it is missing, of another size or of another SHA-256 than
    listed; an unreadable manifest is itself the one damage reported.
    """
    directory = Path(directory)
    path = directory / MANIFEST_NAME
    if not path.exists():
        return None
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
        if data["format"] != MANIFEST_FORMAT:
            raise ValueError(f"format {data['format']!r}, not {MANIFEST_FORMAT!r}")
        files = {str(name): (int(entry["size"]), str(entry["sha256"]))
                 for name, entry in data["files"].items()}
    except (OSError, UnicodeDecodeError, json.JSONDecodeError, KeyError, TypeError,
            ValueError, AttributeError) as error:
        return [Damage(MANIFEST_NAME, f"unreadable ({type(error).__name__}: {error})")]
    damages = []
    for name, (size, digest) in sorted(files.items()):
        target = directory / name
        if not target.is_file():
            damages.append(Damage(name, "missing"))
        elif target.stat().st_size != size:
            damages.append(Damage(name, f"{target.stat().st_size} bytes, the manifest "
                                        f"lists {size}"))
        elif file_sha256(target) != digest:
            damages.append(Damage(name, "its SHA-256 differs from the manifest's "
                                        "(the file was rewritten)"))
    return damages


@dataclass
class FolderCheck:
    """What :func:`verify_folder` found below a folder.

    intact: folders whose manifest holds; damaged: folder -> its damaged files;
    unverified: folders with a finished marker (:data:`FINISHED_MARKERS`) but no manifest.
    """

    root: Path
    intact: list[Path] = field(default_factory=list)
    damaged: dict[Path, list[Damage]] = field(default_factory=dict)
    unverified: list[Path] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return not self.damaged and not self.unverified

    def lines(self) -> list[str]:
        """The report, one line per damaged file or unverified folder, then a summary."""
        out = []
        for folder, damages in self.damaged.items():
            out += [f"damaged: {_relative(folder, self.root)}/{d}" for d in damages]
        out += [f"unverified: {_relative(folder, self.root)} is finished but has no "
                f"{MANIFEST_NAME} (written before manifests existed, or killed just before "
                "writing it); rerun its command to check and adopt it" for folder in
                self.unverified]
        out.append(f"{self.root}: {len(self.intact)} intact, {len(self.damaged)} damaged, "
                   f"{len(self.unverified)} unverified")
        return out


def _relative(folder: Path, root: Path) -> str:
    relative = folder.relative_to(root).as_posix()
    return "." if relative == "." else relative


def verify_folder(root: str | os.PathLike) -> FolderCheck:
    """Check every manifest below ``root`` (a results folder, a tree folder, a fidelity
    folder, or one seed or node); ValueError if it holds neither a manifest nor a
    finished marker, FileNotFoundError if it does not exist."""
    root = Path(root)
    if not root.is_dir():
        raise FileNotFoundError(f"folder {root} does not exist")
    report = FolderCheck(root=root)
    folders = sorted({path.parent for marker in (MANIFEST_NAME, *FINISHED_MARKERS)
                      for path in root.rglob(marker)
                      if not any(part.startswith(".") for part in path.relative_to(root).parts)})
    for folder in folders:
        damages = check_manifest(folder)
        if damages is None:
            report.unverified.append(folder)
        elif damages:
            report.damaged[folder] = damages
        else:
            report.intact.append(folder)
    if not folders:
        raise ValueError(f"{root} holds no {MANIFEST_NAME} and no finished result "
                         f"({', '.join(FINISHED_MARKERS)}): not a results folder of cc-drake")
    return report
