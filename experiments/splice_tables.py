"""Put a `cc-drake report` page under a heading of a hand-written page (docs/results.md).

    cd docs && cc-drake report results/rq1_cem_default ... --out tables.md
    python ../experiments/splice_tables.py tables.md results.md

Keeps PAGE up to and including its line ``## The tables`` (the prose), drops what
followed, and appends REPORT's sections from its first ``## `` heading on, each heading
one level down (``## RQ1 ...`` becomes ``### RQ1 ...``), so that the report's sections sit
under that heading. Links stay as the report wrote them: write REPORT in PAGE's folder.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

HEADING = "## The tables"


def splice(report: str, page: str, heading: str = HEADING) -> str:
    """``page`` up to ``heading``, then ``report``'s sections one level down (ValueError)."""
    lines = page.splitlines()
    if heading not in lines:
        raise ValueError(f"the page has no line {heading!r} to put the tables under")
    sections = report.splitlines()
    first = next((i for i, line in enumerate(sections) if line.startswith("## ")), None)
    if first is None:
        raise ValueError("the report has no '## ' section (is it a cc-drake report page?)")
    body = ["#" + line if line.startswith("#") else line for line in sections[first:]]
    return "\n".join(lines[:lines.index(heading) + 1] + [""] + body) + "\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("report", type=Path, help="the page cc-drake report wrote")
    parser.add_argument("page", type=Path, help="the page to rewrite below its heading")
    parser.add_argument("--heading", default=HEADING,
                        help=f"the line the tables go under (default {HEADING!r})")
    args = parser.parse_args(argv)
    for path in (args.report, args.page):
        if not path.is_file():
            parser.error(f"{path} is not a file")
    try:
        text = splice(args.report.read_text(), args.page.read_text(), args.heading)
    except ValueError as error:
        parser.error(f"{error} (report {args.report}, page {args.page})")
    args.page.write_text(text)
    print(f"{args.page}: tables of {args.report} under {args.heading!r}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
