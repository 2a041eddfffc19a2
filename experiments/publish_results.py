"""Copy the light files of results folders into docs/results/ (what the docs link to).

    python experiments/publish_results.py results/rq1_cem_default results/rq1_ppo_default
    python experiments/publish_results.py results/rq4_cem_default --dest docs/results

A results folder of ``cc-drake experiment`` holds large arrays (test trajectories,
checkpoints, PPO snapshots) beside the few files a reader of the docs needs. This keeps
those: the folder's config.yaml, versions.json, results.*, summary.csv, table.md; per
cell and seed scenario.yaml, iterations.csv, test_scores.json, best_plan.npy (and PPO's
learning_curve.csv, ppo_updates.csv, ppo_summary.json; the paper's recipe's scores,
rescored_original.json, of experiments/rescore_original.py); the plots' xy_paths.png and search_curve.png.
``cc-drake report`` reads the copy as it reads the original (the tables are rebuilt from
test_scores.json). An existing copy is replaced, unless ``--merge``: then the folder's
seeds join the copy's (seeds run in separate folders, e.g. seed 0 first and seeds 1-2
later, published as one), the two configs must be equal apart from the selection
(rq, factor, levels, chains, seed, seeds), a seed both hold is taken from the folder,
and the copy's results.json, results.csv, summary.csv and table.md are rewritten from
every seed's test_scores.json (its config.yaml's top-level ``seed`` and ``seeds`` then
say the seeds it holds, when they are consecutive).

    python experiments/publish_results.py results/rq1_seeds_1_2 --merge \
        --into docs/results/rq1_cem_contact

An RQ1 folder merged into an RQ2 or RQ3 copy gives it its F rows, as ``cc-drake
experiment --reuse`` does for full folders (the F row of RQ2 and RQ3 is RQ1's cell of the
same seed): only the RQ1 cells of the copy's factor selection are taken, and level 0
joins the copy's ``levels`` when it names them. This is how a published RQ1 folder (whose
test trajectories are left out, so the runner cannot reuse it) joins the G rows of RQ3:

    python experiments/publish_results.py docs/results/rq1_cem_contact --merge \
        --into docs/results/rq3_cem_contact
"""

from __future__ import annotations

import argparse
import json
import re
import sys
from pathlib import Path

import yaml

from cc_drake.experiment.config import run_differences
from cc_drake.experiment.layout import ResultsPaths, SeedPaths, cell_folder_name
from cc_drake.experiment.rescore import RESCORED_NAME
from cc_drake.experiment.results import write_results
from cc_drake.experiment.runner import SELECTION_KEYS
from cc_drake.experiment.seeds import results_row
from cc_drake.files import copy_files
from cc_drake.scenarios import scenarios_for

TOP_FILES = (ResultsPaths.CONFIG, ResultsPaths.VERSIONS, ResultsPaths.RESULTS_JSON,
             ResultsPaths.RESULTS_CSV, ResultsPaths.SUMMARY, ResultsPaths.TABLE)
SEED_FILES = (SeedPaths.SCENARIO, SeedPaths.ITERATIONS, SeedPaths.TEST_SCORES,
              SeedPaths.BEST_PLAN, "learning_curve.csv", "ppo_updates.csv", "ppo_summary.json",
              RESCORED_NAME)
PLOT_FILES = ("xy_paths.png", "search_curve.png")
F_ROW_QUESTIONS = ("rq2", "rq3")


def light_files(folder: Path) -> list[Path]:
    """The files of ``folder`` to publish, relative to it (a results folder or ValueError)."""
    paths = ResultsPaths(folder)
    if not paths.config.is_file() or not paths.cells.is_dir():
        raise ValueError(f"{folder} is not a results folder of cc-drake experiment "
                         "(no config.yaml or cells/)")
    chosen = [folder / name for name in TOP_FILES if (folder / name).is_file()]
    chosen += [path for name in SEED_FILES for path in folder.glob(f"cells/*/seed_*/{name}")]
    chosen += [path for name in PLOT_FILES for path in folder.glob(f"plots/**/{name}")]
    return sorted(path.relative_to(folder) for path in chosen)


def publish(folder: Path, dest: Path) -> Path:
    """Copy ``folder``'s light files to ``dest/<folder name>``; returns that folder."""
    return copy_files(folder, dest / folder.name, light_files(folder))


def merge(folder: Path, target: Path) -> Path:
    """Add ``folder``'s seeds' light files to the published copy ``target`` and rewrite
    its results files from all its seeds (see the module doc); returns ``target``."""
    files = light_files(folder)
    light_files(target)  # a published results folder, or ValueError
    old, new = (yaml.safe_load(ResultsPaths(f).config.read_text()) for f in (target, folder))
    differences = run_differences(old, new, ignore=SELECTION_KEYS)
    if differences:
        raise ValueError(f"{folder} and {target} ran different configs "
                         f"({'; '.join(differences)}); only {', '.join(SELECTION_KEYS)} may "
                         "differ between folders merged into one")
    cells = [path for path in files if path.parts[0] == "cells"]
    f_rows = new["rq"] == "rq1" and old["rq"] in F_ROW_QUESTIONS
    if f_rows:
        wanted = {cell_folder_name(scenario.name) for scenario in
                  scenarios_for(old["rq"], old.get("factor"), levels=[0])}
        cells = [path for path in cells if path.parts[1] in wanted]
        cells += [path for path in files if path.parts[0] == "plots"
                  and len(path.parts) > 2 and path.parts[1] in wanted]
    elif new["rq"] != old["rq"]:
        raise ValueError(f"{folder} is {new['rq']}'s and {target} {old['rq']}'s: only seeds "
                         "of the same research question, or RQ1's F rows into RQ2 or RQ3, "
                         "merge")
    if not cells:
        raise ValueError(f"{folder} holds no cell that {target} reports")
    copy_files(folder, target, cells, replace=False)
    rows = [results_row(json.loads(seed.test_scores.read_text()))
            for seed in ResultsPaths(target).seed_folders() if seed.test_scores.is_file()]
    rows.sort(key=lambda row: (row["cell"], row["seed"]))
    write_results(target, rows, rq=old["rq"])
    config = ResultsPaths(target).config
    text = config.read_text()
    seeds = sorted({int(row["seed"]) for row in rows})
    if seeds == list(range(seeds[0], seeds[0] + len(seeds))):
        text = re.sub(r"(?m)^seed: \d+$", f"seed: {seeds[0]}", text)
        text = re.sub(r"(?m)^seeds: \d+$", f"seeds: {len(seeds)}", text)
    if f_rows and isinstance(old.get("levels"), list) and 0 not in old["levels"]:
        levels = ", ".join(str(level) for level in sorted({0, *old["levels"]}))
        text = re.sub(r"(?m)^levels: .*$", f"levels: [{levels}]", text)
    config.write_text(text)
    return target


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("folders", nargs="+", type=Path, metavar="DIR")
    parser.add_argument("--dest", type=Path, default=Path("docs/results"))
    parser.add_argument("--merge", action="store_true",
                        help="add the folders' seeds to the published copy --into")
    parser.add_argument("--into", type=Path, default=None,
                        help="with --merge: the published copy (default DEST/<folder name>)")
    args = parser.parse_args(argv)
    try:
        for folder in args.folders:
            if args.merge:
                target = merge(folder, args.into or args.dest / folder.name)
            else:
                target = publish(folder, args.dest)
            print(f"{folder} -> {target} ({len(light_files(target))} files)")
    except ValueError as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
