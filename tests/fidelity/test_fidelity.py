"""The fidelity benchmark: metrics, recordings, and a small run through the CLI."""

import json

import numpy as np
import pytest

from cc_drake.cli import main
from cc_drake.fidelity import DEFAULT_RECORDING, fidelity_figures, load_recording
from cc_drake.fidelity.metrics import joint_rms, separation_pairs, spearman


def test_a_recording_compared_with_itself_is_perfect():
    recording = load_recording().select(plans=range(12))
    figures = fidelity_figures(recording, recording)
    for s in figures["sets"]:
        assert max(s["joint_rms"].values()) == 0.0
        assert s["displacement_spearman"] == pytest.approx(1.0)
        assert s["max_joint_speed"]["ratio"]["lower"] == pytest.approx(1.0)
    assert figures["passed"]
    assert {name for name, *_ in separation_pairs(recording.factor_sets)} == {
        "mass", "size", "lateral_friction", "spinning_friction", "gravity"}


def test_metrics_on_known_numbers():
    q = np.zeros((2, 4, 9))
    assert joint_rms(q + 0.1, q) == pytest.approx(np.full((2, 3), 0.1))
    assert spearman([1, 2, 3, 4], [10, 20, 30, 40]) == pytest.approx(1.0)
    assert np.isnan(spearman([1, 1, 1], [1, 2, 3]))


@pytest.mark.slow
def test_a_small_fidelity_run_through_the_cli(tmp_path, capsys):
    """Light and heavy cube, 6 plans: our scene follows the original loosely but surely."""
    out = tmp_path / "fidelity"
    code = main(["fidelity", "--sets", "0,2", "--plans", "0,1,2,3,4,5", "--out", str(out),
                 "--backend", "serial", "--plot-plans", "1"])
    assert code == 0
    figures = json.loads((out / "fidelity.json").read_text())
    assert figures["failed_episodes"] == 0
    for s in figures["sets"]:
        assert max(s["joint_rms"].values()) < 0.4
        ratios = s["max_joint_speed"]["ratio"].values()
        assert all(0.7 < r < 1.4 for r in ratios)
    light = figures["sets"][0]["median_max_displacement"]
    heavy = figures["sets"][1]["median_max_displacement"]
    assert light["ours"] > 2 * heavy["ours"]  # the light cube is pushed further, as in the original
    assert "joint RMS" in (out / "fidelity.md").read_text()
    assert (out / "plots" / "paths_set0.png").stat().st_size > 1000
    ours = load_recording(out / "ours.npz")
    assert ours.q.shape == (2, 6, 198, 9)
    assert "fidelity.json" in capsys.readouterr().out


def _write(path, **arrays):
    np.savez(path, **arrays)
    return path


@pytest.fixture()
def shared():
    with np.load(DEFAULT_RECORDING) as data:
        return {key: data[key] for key in data.files}


def test_missing_recording_is_a_clear_error(tmp_path, capsys):
    assert main(["fidelity", "--recording", str(tmp_path / "nope.npz")]) == 2
    assert "nope.npz: no such file" in capsys.readouterr().err


def test_malformed_recordings_name_the_file_and_the_key(tmp_path, shared):
    broken = tmp_path / "broken.npz"
    broken.write_bytes(b"not a zip")
    with pytest.raises(ValueError, match="broken.npz: not a readable"):
        load_recording(broken)
    arrays = dict(shared)
    del arrays["q"]
    with pytest.raises(ValueError, match=r"missing key\(s\) \['q'\]"):
        load_recording(_write(tmp_path / "noq.npz", **arrays))
    arrays = dict(shared, cube_position=shared["cube_position"][:, :, :10])
    with pytest.raises(ValueError, match="key 'cube_position' has shape"):
        load_recording(_write(tmp_path / "short.npz", **arrays))


def test_a_factor_set_the_scene_refuses_is_named(tmp_path, shared):
    arrays = dict(shared, factors=np.array(json.dumps([{"mass": -1.0}] + [{}] * 7)))
    with pytest.raises(ValueError, match=r"factors\[0\]: Factors: mass = -1.0"):
        load_recording(_write(tmp_path / "bad_mass.npz", **arrays))
    arrays = dict(shared, factors=np.array(json.dumps([{"lateral_friction": 5.0}] + [{}] * 7)))
    with pytest.raises(ValueError, match="lateral_friction = 5.0 is invalid"):
        load_recording(_write(tmp_path / "bad_mu.npz", **arrays))
    arrays = dict(shared, factors=np.array(json.dumps([{"colour": 1}] + [{}] * 7)))
    with pytest.raises(ValueError, match=r"unknown factor\(s\) \['colour'\]"):
        load_recording(_write(tmp_path / "bad_key.npz", **arrays))


def test_bad_indices_are_clear_errors(capsys):
    assert main(["fidelity", "--sets", "0,x"]) == 2
    assert "--sets '0,x'" in capsys.readouterr().err
    assert main(["fidelity", "--plans", "99"]) == 2
    assert "plans [99] not in 0..47" in capsys.readouterr().err
