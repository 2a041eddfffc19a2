"""``cc-drake identify``: refusals before any work, a recording, a tiny real build."""

import json

import numpy as np
import pytest

from cc_drake.cli import main
from cc_drake.factors import FACTOR_NAMES
from cc_drake.fidelity.recording import Recording
from cc_drake.identify import IdentifyConfig, build_identifier
from cc_drake.identify.synthetic import SyntheticEngines

CUBE = ["--mass", "0.2", "--size", "0.07", "--lateral-friction", "0.5",
        "--spinning-friction", "0.3", "--gravity", "-6"]


@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
    """A synthetic identifier of 20 training cubes: enough to load and answer."""
    config = IdentifyConfig(pushes=2, design="random", budget=40, estimator="maf")
    return build_identifier(config=config, out=tmp_path_factory.mktemp("tiny"),
                            engines=SyntheticEngines(), quiet=True)


@pytest.mark.parametrize(("option", "value"), [("--mass", "0.7"), ("--gravity", "-0.5"),
                                               ("--spinning-friction", "nan")])
def test_bad_factor_values_refused_naming_the_factor(tmp_path, capsys, option, value):
    arguments = list(CUBE)
    arguments[arguments.index(option) + 1] = value
    assert main(["identify", "cube", str(tmp_path), *arguments]) == 2
    error = capsys.readouterr().err
    assert option[2:].replace("-", "_") in error and "invalid" in error


def _synthetic_recording(plans, values):
    """The synthetic simulator's episodes as a recording (F cubes x P plans)."""
    from cc_drake import Factors

    cubes = [Factors(**dict(zip(FACTOR_NAMES, row, strict=True))) for row in values]
    with SyntheticEngines()(cubes) as engine:
        results = engine.run(plans)
    cube = np.stack([r.cube_states for r in results], axis=1)
    robot = np.stack([r.robot_states for r in results], axis=1)
    return Recording(plans=plans, factor_sets=tuple(cubes), cube_position=cube[..., 4:7],
                     cube_quaternion_xyzw=cube[..., [1, 2, 3, 0]], q=robot[..., :9])


def test_recording_identified_in_order_and_other_plans_refused(tiny, tmp_path, capsys):
    values = np.array([[0.1, 0.06, 0.3, 0.2, -9.0], [0.4, 0.09, 0.8, 0.7, -2.0]])
    good = _synthetic_recording(tiny.plans, values).save(tmp_path / "good.npz")
    assert main(["identify", "recording", str(tiny.folder), str(good), "--json"]) == 0
    cubes = json.loads(capsys.readouterr().out)["cubes"]
    means = np.array([[c["factors"][n]["mean"] for n in FACTOR_NAMES] for c in cubes])
    assert len(cubes) == 2 and np.all(means[1, :4] > means[0, :4])
    assert means[1, 4] > means[0, 4]  # gravity -2 is above -9
    other = _synthetic_recording(tiny.plans[::-1] * 0.5, values).save(tmp_path / "other.npz")
    assert main(["identify", "recording", str(tiny.folder), str(other)]) == 2
    error = capsys.readouterr().err
    assert "other.npz" in error and "plans.npy" in error


def test_incomplete_folder_refused_naming_the_missing_files(tmp_path, capsys):
    (tmp_path / "config.yaml").write_text("pushes: 2\n")
    assert main(["identify", "evaluate", str(tmp_path)]) == 2
    assert "posterior.pt" in capsys.readouterr().err


@pytest.mark.slow
def test_tiny_real_build_through_the_cli(tmp_path, capsys):
    out = tmp_path / "identifier"
    build = ["identify", "build", "--out", str(out), "--pushes", "1", "--profile", "quick",
             "--budget", "20", "--workers", "1", "--quiet"]
    assert main(build) == 0
    assert np.load(out / "plans.npy").shape == (1, 6, 9)
    built = json.loads((out / "build.json").read_text())
    assert built["train_episodes"] == 20 and built["diagrams_built"] == 20
    assert main(build) == 0  # a finished build: nothing is simulated again
    capsys.readouterr()
    assert main(["identify", "cube", str(out), *CUBE, "--workers", "1", "--json"]) == 0
    answer = json.loads(capsys.readouterr().out)
    for name in FACTOR_NAMES:
        low, high = answer["factors"][name]["interval90"]
        assert low <= answer["factors"][name]["mean"] <= high
    assert main(["identify", "evaluate", str(out), "--cubes", "10", "--workers", "1",
                 "--quiet"]) == 0
    results = json.loads((out / "evaluation" / "results.json").read_text())
    assert [row["factor"] for row in results["heldout"]["rows"]] == list(FACTOR_NAMES)
    assert (out / "evaluation" / "coverage.png").is_file()


@pytest.mark.slow
def test_tiny_real_info_build_through_the_cli(tmp_path):
    """The quick profile's info design: 4 candidate plans on 10 pool cubes (real Drake),
    the most informative one kept as the push."""
    out = tmp_path / "info"
    assert main(["identify", "build", "--out", str(out), "--pushes", "1", "--design", "info",
                 "--profile", "quick", "--budget", "60", "--workers", "2", "--quiet"]) == 0
    choice = json.loads((out / "design" / "info.json").read_text())
    assert len(choice["chosen"]) == 1 and set(choice["steps"][0]["candidates"]) == {
        "0", "1", "2", "3"}
    built = json.loads((out / "build.json").read_text())
    assert built["design_episodes"] == 40 and built["train_cubes"] == 20
    assert np.load(out / "plans.npy").shape == (1, 6, 9)


def test_a_text_file_as_a_recording_is_named(tiny, tmp_path, capsys):
    (tmp_path / "notes.npz").write_text("not a recording\n")
    assert main(["identify", "recording", str(tiny.folder), str(tmp_path / "notes.npz")]) == 2
    error = capsys.readouterr().err
    assert "not an .npz recording (not a zip archive" in error and "allow_pickle" not in error
