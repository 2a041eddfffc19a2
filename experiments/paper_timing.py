"""A `cc-drake paper` run's price against its cost, as a JSON beside its results.

Reads what a timed run left: the dry run printed before it (on the fresh folder), a dry
run printed part way (optional), the run's log (its progress lines, and `/usr/bin/time
-v`'s figures when the run was wrapped in it) and the start and end times (ISO, UTC).
Writes the price each dry run gave, the measured time of what it priced, and the
relative error ``(price - measured) / measured``.

    python experiments/paper_timing.py --command "cc-drake paper --out DIR --rq rq4 ..." \\
        --started START.txt --ended END.txt --dry FRESH_DRY.txt --log RUN.log \\
        [--mid-dry MID_DRY.txt --mid-at MID_AT.txt] --machine "what else ran" --out timing.json
"""

from __future__ import annotations

import argparse
import json
import re
from datetime import datetime
from pathlib import Path

PRICE = re.compile(r"(\d+) to run: (\d+) episodes, about ([\d.]+) h at ([\d.]+) s per episode")


def _time(path: Path) -> datetime:
    return datetime.fromisoformat(path.read_text().strip())


def price(path: Path) -> dict:
    """The first programme line of a dry run: cells to run, episodes, hours, s/episode."""
    lines = [line.rstrip() for line in path.read_text().splitlines() if line.strip()]
    for line in lines:
        found = PRICE.search(line)
        if found:
            return {"text": lines, "episodes": int(found[2]), "hours": float(found[3]),
                    "episode_seconds": float(found[4])}
    raise ValueError(f"{path}: no programme price line in it")


def time_figures(log: str) -> dict:
    """`/usr/bin/time -v`'s wall, user seconds and peak memory, where the log holds them."""
    figures = {}
    user = re.search(r"User time \(seconds\): ([\d.]+)", log)
    if user:
        figures["user_seconds"] = float(user[1])
    rss = re.search(r"Maximum resident set size \(kbytes\): (\d+)", log)
    if rss:
        figures["max_rss_mb"] = round(int(rss[1]) / 1024)
    return figures


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--command", required=True)
    parser.add_argument("--code", default="", help="the commit the run used")
    parser.add_argument("--machine", required=True, help="what else ran during the run")
    parser.add_argument("--started", type=Path, required=True)
    parser.add_argument("--ended", type=Path, required=True)
    parser.add_argument("--dry", type=Path, required=True)
    parser.add_argument("--log", type=Path, required=True)
    parser.add_argument("--mid-dry", type=Path)
    parser.add_argument("--mid-at", type=Path)
    parser.add_argument("--out", type=Path, required=True)
    args = parser.parse_args(argv)
    started, ended = _time(args.started), _time(args.ended)
    wall = (ended - started).total_seconds()
    log = args.log.read_text()
    fresh = price(args.dry)
    fresh["measured_hours"] = wall / 3600.0
    fresh["price_over_measured"] = fresh["hours"] / fresh["measured_hours"] - 1.0
    result = {"command": args.command, "code": args.code, "machine": args.machine,
              "started": started.isoformat(), "ended": ended.isoformat(),
              "wall_seconds": wall, **time_figures(log), "fresh_dry_run": fresh}
    if args.mid_dry is not None:
        mid_at = _time(args.mid_at)
        mid = price(args.mid_dry)
        mid["at"] = mid_at.isoformat()
        mid["measured_hours"] = (ended - mid_at).total_seconds() / 3600.0
        mid["price_over_measured"] = mid["hours"] / mid["measured_hours"] - 1.0
        result["half_way_dry_run"] = mid
    result["measured_episode_seconds"] = wall / fresh["episodes"]
    result["progress"] = [line for line in log.splitlines() if line.startswith("paper: ")]
    args.out.write_text(json.dumps(result, indent=1) + "\n")
    print(json.dumps({k: v for k, v in result.items() if k != "progress"}, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
