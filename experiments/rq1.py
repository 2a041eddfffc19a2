"""RQ1, full range (the paper's Table 2): can a plan tell the two thirds of each factor's range apart?

A thin script over the experiment runner, the same as ``cc-drake experiment rq1 ...``::

    python experiments/rq1.py --profile quick --out results/rq1_quick
    python experiments/rq1.py --help

All logic lives in :mod:`cc_drake.experiment`; see docs/experiments.md.
"""

import sys

from cc_drake.cli.experiment import script_main

if __name__ == "__main__":
    sys.exit(script_main("rq1"))
