"""RQ5, causal models (the paper's Table 9): clusterings C1-C6 of the models M1, M2.

A thin script over the experiment runner, the same as ``cc-drake experiment rq5 ...``::

    python experiments/rq5.py --profile quick --out results/rq5_quick
    python experiments/rq5.py --help

All logic lives in :mod:`cc_drake.experiment`; see docs/experiments.md.
"""

import sys

from cc_drake.cli.experiment import script_main

if __name__ == "__main__":
    sys.exit(script_main("rq5"))
