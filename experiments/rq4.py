"""RQ4, multiple factors (the paper's Tables 5-8): a secondary factor varies at random.

A thin script over the experiment runner, the same as ``cc-drake experiment rq4 ...``::

    python experiments/rq4.py --profile quick --out results/rq4_quick
    python experiments/rq4.py --help

All logic lives in :mod:`cc_drake.experiment`; see docs/experiments.md.
"""

import sys

from cc_drake.cli.experiment import script_main

if __name__ == "__main__":
    sys.exit(script_main("rq4"))
