"""One tiny real RQ1 run (mass: 1 iteration x 2 plans, 2 + 2 objects per set) for the studies."""

import pytest

from cc_drake.cli import main

TINY = ["experiment", "rq1", "--factor", "mass", "--iterations", "1", "--plans", "2",
        "--objects", "2", "--seeds", "1", "--quiet"]


@pytest.fixture(scope="module")
def tiny_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("studies") / "run"
    assert main([*TINY, "--out", str(out)]) == 0
    return out
