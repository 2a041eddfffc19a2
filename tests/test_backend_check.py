"""One check of the rollout backend and its workers (``cc_drake.rollout.check_backend``,
one default), shared by the engine, the experiment runner and every command whose help
lists ``--backend``; "ray" is accepted by each of them."""

import pytest

from cc_drake.cli import main
from cc_drake.rollout import BACKENDS, DEFAULT_WORKERS, check_backend

# Each command that takes --backend, at a size where the options are checked first.
COMMANDS = {
    "experiment": ["experiment", "rq1", "--factor", "mass", "--profile", "quick"],
    "estimate": ["estimate", "build", "--factor", "mass", "--depth", "1"],
    "identify": ["identify", "build", "--profile", "quick"],
}


def test_one_default_and_the_same_errors_for_every_caller():
    assert BACKENDS == ("serial", "threads", "processes", "ray")
    assert [check_backend(b) for b in BACKENDS[:3]] == [1, DEFAULT_WORKERS, DEFAULT_WORKERS]
    assert check_backend("threads", 3) == 3
    for backend, workers, message in [("gpu", None, "backend 'gpu' is unknown"),
                                      ("threads", 0, "workers 0 is invalid"),
                                      ("threads", True, "workers True is invalid"),
                                      ("serial", 2, "invalid for the serial backend")]:
        with pytest.raises(ValueError, match=message):
            check_backend(backend, workers)


@pytest.mark.parametrize("command", COMMANDS)
def test_every_command_refuses_a_bad_backend_before_any_file(command, tmp_path, capsys):
    out = tmp_path / "out"
    assert main([*COMMANDS[command], "--backend", "gpu", "--out", str(out)]) == 2
    assert "backend 'gpu' is unknown; choose one of serial, threads, processes, ray" in (
        capsys.readouterr().err)
    assert not out.exists()


@pytest.mark.parametrize("command", COMMANDS)
def test_every_command_takes_the_ray_backend(command, local_ray, tmp_path, capsys):
    """Ray is a backend of each: it gets as far as asking the cluster for the actors' CPUs
    (64 workers on a 2-CPU Ray are refused, before any file is written)."""
    out = tmp_path / "out"
    assert main([*COMMANDS[command], "--backend", "ray", "--workers", "64",
                 "--out", str(out)]) == 2
    assert "64 Ray actors need 64 CPUs but the Ray cluster has 2" in capsys.readouterr().err
    assert not out.exists()


@pytest.mark.parametrize("command", [["experiment"], ["estimate", "build"],
                                     ["identify", "build"], ["fidelity"], ["paper"]])
def test_the_help_gives_the_one_default(command, capsys):
    with pytest.raises(SystemExit):
        main([*command, "--help"])
    assert f"(default {DEFAULT_WORKERS}; 1 for serial)" in capsys.readouterr().out


@pytest.mark.slow
def test_a_tree_estimates_a_cube_on_ray_actors(local_ray, tmp_path, capsys):
    """A real episode of `estimate cube --backend ray` (the tree is built on the synthetic
    simulator: only the cube's episode is Drake's, in a Ray actor)."""
    import json

    from cc_drake.estimation import build_tree, resolve_tree_config
    from cc_drake.estimation.synthetic import SyntheticEngines

    config = resolve_tree_config(factor="mass", depth=1, n_iterations=1, n_plans=2, objects=2,
                                 references=0)
    build_tree(config=config, out=tmp_path, engines=SyntheticEngines("mass"), quiet=True)
    assert main(["estimate", "cube", str(tmp_path), "--mass", "0.3", "--json", "--backend",
                 "ray", "--workers", "1"]) == 0
    estimate = json.loads(capsys.readouterr().out)
    assert estimate["path"] == ["r"] and estimate["decisions"][0]["half"] in (0, 1)
