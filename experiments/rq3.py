"""RQ3, gap (the paper's Table 4): two groups separated by a small gap, level 4.

A thin script over the experiment runner, the same as ``cc-drake experiment rq3 ...``::

    python experiments/rq3.py --profile quick --out results/rq3_quick
    python experiments/rq3.py --help

All logic lives in :mod:`cc_drake.experiment`; see docs/experiments.md.
"""

import sys

from cc_drake.cli.experiment import script_main

if __name__ == "__main__":
    sys.exit(script_main("rq3"))
