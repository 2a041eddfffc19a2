"""`cc-drake experiment --backend ray`: the rollout engine's workers as Ray actors give
the result of the threads backend, bitwise (a real tiny run on a private local Ray)."""

import pytest
from test_damage import SEED_DIR, TINY, assert_same_result

from cc_drake.cli import main


@pytest.mark.slow
def test_backend_ray_through_the_cli_gives_the_threads_result(finished, local_ray, tmp_path):
    out = tmp_path / "ray"
    assert main([*TINY, "--backend", "ray", "--workers", "2", "--out", str(out)]) == 0
    assert_same_result(out.joinpath(*SEED_DIR), finished.joinpath(*SEED_DIR))


def test_backend_ray_with_more_workers_than_cpus_is_refused_before_any_file(
        local_ray, tmp_path, capsys):
    out = tmp_path / "ray"
    assert main([*TINY, "--backend", "ray", "--workers", "64", "--out", str(out)]) == 2
    assert "64 Ray actors need 64 CPUs but the Ray cluster has 2" in capsys.readouterr().err
    assert not out.exists()
