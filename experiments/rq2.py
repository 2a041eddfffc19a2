"""RQ2, granularity (the paper's Table 3): ever finer ranges, level 6 of chains L and R.

A thin script over the experiment runner, the same as ``cc-drake experiment rq2 ...``::

    python experiments/rq2.py --profile quick --out results/rq2_quick
    python experiments/rq2.py --help

All logic lives in :mod:`cc_drake.experiment`; see docs/experiments.md.
"""

import sys

from cc_drake.cli.experiment import script_main

if __name__ == "__main__":
    sys.exit(script_main("rq2"))
