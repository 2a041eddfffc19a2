"""Copy the light files of evaluated identifier folders into docs/identify/.

    python experiments/publish_identify.py results/id_random results/id_cem --dest docs/identify

An identifier folder (``cc-drake identify build`` then ``identify evaluate``) holds the
simulated chunks and the trained posterior beside the few files a reader of the docs
needs. This keeps those: config.yaml, versions.json, build.json, plans.npy, the design's
choice (design/info.json, design/<factor>/search.json), and the evaluation's
results.json, table.md, per_cube.csv (what ``cc-drake identify compare`` reads) and its
plots. An existing copy is replaced. The copy's evaluation/results.json names the copy
as its directory and the recording by its file name (the paths of the machine it ran on
are not published).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from cc_drake.files import copy_files

PATTERNS = ("config.yaml", "versions.json", "build.json", "plans.npy", "design/info.json",
            "design/*/search.json", "evaluation/results.json", "evaluation/table.md",
            "evaluation/per_cube.csv", "evaluation/coverage.png", "evaluation/sbc.png",
            "evaluation/posteriors.png")


def light_files(folder: Path) -> list[Path]:
    """The files of an evaluated identifier folder to publish, relative to it."""
    if not (folder / "build.json").is_file() or not (folder / "evaluation" /
                                                     "per_cube.csv").is_file():
        raise ValueError(f"{folder} is not an evaluated identifier folder (no build.json or "
                         "evaluation/per_cube.csv): run cc-drake identify build and evaluate")
    return sorted(path.relative_to(folder) for pattern in PATTERNS
                  for path in folder.glob(pattern))


def publish(folder: Path, dest: Path) -> Path:
    target = copy_files(folder, dest / folder.name, light_files(folder))
    results = target / "evaluation" / "results.json"
    if results.is_file():
        data = json.loads(results.read_text())
        data["directory"] = str(target)
        if isinstance(data.get("recording"), dict) and data["recording"].get("source"):
            data["recording"]["source"] = Path(data["recording"]["source"]).name
        results.write_text(json.dumps(data, indent=1) + "\n")
    return target


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("folders", nargs="+", type=Path, metavar="DIR")
    parser.add_argument("--dest", type=Path, default=Path("docs/identify"))
    args = parser.parse_args(argv)
    try:
        for folder in args.folders:
            target = publish(folder, args.dest)
            print(f"{folder} -> {target} ({len(light_files(target))} files)")
    except ValueError as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
