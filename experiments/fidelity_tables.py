"""The tables of docs/fidelity.md's contact study, from the committed fidelity folders.

    python experiments/fidelity_tables.py [--docs docs/fidelity]

Reads ``now/NAME/fidelity.json`` and ``before/NAME/fidelity.json`` (``cc-drake fidelity``
results, one folder per recording) and ``contact_study.json``
(``experiments/contact_study.py``) and prints the four Markdown tables.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

RECORDINGS = ("original_runs", "holdout", "mass_split_runs", "size_split_runs",
              "lateral_friction_split_runs", "spinning_friction_split_runs",
              "gravity_split_runs", "spin_sweep", "spin_holdout")
SPLITS = {"mass_split_runs": "mass", "size_split_runs": "size",
          "lateral_friction_split_runs": "lateral friction",
          "spinning_friction_split_runs": "spinning friction",
          "gravity_split_runs": "gravity"}


def _load(path: Path) -> dict | None:
    return json.loads(path.read_text()) if path.is_file() else None


def _row(figures: dict) -> str:
    sets, targets = figures["sets"], figures["targets"]
    rms = "/".join(f"{max(s['joint_rms'][t] for s in sets):.3f}"
                   for t in ("upper", "middle", "lower"))
    ratios = [s["median_max_displacement"]["ours"] / s["median_max_displacement"]["original"]
              for s in sets]
    return (f"{rms} | {targets['moved_fraction_gap']['worst']:.2f} | "
            f"{targets['displacement_spearman']['worst']:.2f} | "
            f"{min(ratios):.2f}–{max(ratios):.2f} | {targets['yaw_ratio']['sets_outside']} of "
            f"{len(sets)} | {figures['failed_episodes']}")


def fidelity_table(docs: Path) -> str:
    lines = ["| recording | scene | joint RMS up/mid/low (rad) | moved-fraction gap | "
             "displacement Spearman | median max displacement, ours / original | sets with "
             "yaw outside x2 and 0.02 rad | failed |", "|---|---|---|---|---|---|---|---|"]
    for name in RECORDINGS:
        for scene in ("before", "now"):
            figures = _load(docs / scene / name / "fidelity.json")
            if figures is not None:
                lines.append(f"| {name} | {scene} | {_row(figures)} |")
    lines.append("| target | | ≤ 0.05 | ≤ 0.15 | ≥ 0.5 | 0.8–1.25 | 0 | 0 |")
    return "\n".join(lines)


def method_table(docs: Path) -> str:
    lines = ["| factor | scene | reward rank agreement | original's reliability | ours | "
             "agreement / original's | target met |", "|---|---|---|---|---|---|---|"]
    for name, factor in SPLITS.items():
        for scene in ("before", "now"):
            figures = _load(docs / scene / name / "fidelity.json")
            if figures is None or "split" not in figures:
                continue
            split = figures["split"]
            met = "yes" if figures["targets"]["split_agreement"]["passed"] else "**no**"
            lines.append(f"| {factor} | {scene} | {split['spearman']:.2f} | "
                         f"{split['original_self_spearman']:.2f} | "
                         f"{split['ours_self_spearman']:.2f} | "
                         f"{split['ratio_to_original_self']:.2f} | {met} |")
    return "\n".join(lines)


def spin_table(docs: Path) -> str:
    lines = []
    for name in ("spin_sweep", "spin_holdout"):
        now, before = (_load(docs / scene / name / "fidelity.json") for scene in ("now", "before"))
        if now is None:
            continue
        values = [s["factors"]["spinning_friction"] for s in now["sets"]]
        lines += [f"`{name}.npz`", "", "| mu_spin | " + " | ".join(f"{v:g}" for v in values) + " |",
                  "|---|" + "---|" * len(values),
                  "| original | " + " | ".join(f"{s['median_final_yaw']['original']:.3f}"
                                              for s in now["sets"]) + " |"]
        if before is not None:
            lines.append("| before | " + " | ".join(f"{s['median_final_yaw']['ours']:.3f}"
                                                  for s in before["sets"]) + " |")
        lines += ["| now | " + " | ".join(f"{s['median_final_yaw']['ours']:.3f}"
                                         for s in now["sets"]) + " |", ""]
    return "\n".join(lines).rstrip()


def variant_table(docs: Path) -> str:
    study = _load(docs / "contact_study.json") or {}
    lines = ["| variant | joint RMS up/mid/low (rad) | moved-fraction gap | displacement "
             "Spearman | median max displacement, ours / original | sets with yaw outside | "
             "failed |", "|---|---|---|---|---|---|---|"]
    for name, run in study.items():
        s = run["summary"]
        rms = "/".join(f"{s['joint_rms_worst'][t]:.3f}" for t in ("upper", "middle", "lower"))
        low, high = s["displacement_ratio_range"]
        lines.append(f"| {name} | {rms} | {s['moved_fraction_gap_worst']:.2f} | "
                     f"{s['displacement_spearman_worst']:.2f} | {low:.2f}–{high:.2f} | "
                     f"{s['yaw_sets_outside']} | {s['failed_episodes']} |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--docs", type=Path, default=Path("docs/fidelity"))
    args = parser.parse_args(argv)
    for title, table in (("FIDELITY_TABLE", fidelity_table), ("METHOD_TABLE", method_table),
                         ("SPIN_TABLE", spin_table), ("VARIANT_TABLE", variant_table)):
        print(f"<!-- {title} -->\n{table(args.docs)}\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
