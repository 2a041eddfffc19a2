"""A tiny finished RQ1 run shared by the experiment tests that damage, resume or rerun it."""

import pytest
from test_damage import TINY  # RQ1 mass, 2 iterations x 2 plans, 2 + 2 objects, one seed

from cc_drake.cli import main


@pytest.fixture(scope="session")
def finished(tmp_path_factory):
    """The folder of one uninterrupted TINY run (threads backend, 2 workers)."""
    out = tmp_path_factory.mktemp("finished") / "run"
    assert main([*TINY, "--out", str(out)]) == 0
    return out
