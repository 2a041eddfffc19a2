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
    with pytest.raises(ValueError, match="broken.npz: not an .npz recording"):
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


MASS_SPLIT = DEFAULT_RECORDING.parent / "mass_split_runs.npz"


def test_a_split_recording_is_recognised_and_compared_with_itself():
    from cc_drake.fidelity.metrics import split_agreement, split_layout
    from cc_drake.scoring import Scorer

    recording = load_recording(MASS_SPLIT).select(plans=range(8))
    factor, threshold = split_layout(recording.factor_sets)
    assert factor == "mass" and 0.16 < threshold < 0.35
    split = split_agreement(recording, recording, factor=factor, threshold=threshold,
                            scorer=Scorer())
    assert split["spearman"] == pytest.approx(1.0)
    assert split["ours_self_spearman"] == pytest.approx(split["original_self_spearman"])
    assert split["ratio_to_original_self"] == pytest.approx(1.0 / split["original_self_spearman"])


@pytest.mark.parametrize("sets, message", [
    (list(range(10)), "holds 12 factor sets"),
    (list(range(6, 12)) + list(range(6)), "must all have a lower mass"),
])
def test_bad_split_recordings_are_refused_before_any_simulation(tmp_path, capsys, sets, message):
    bad = load_recording(MASS_SPLIT).select(sets=sets, plans=range(2)).save(tmp_path / "bad.npz")
    assert main(["fidelity", "--recording", str(bad), "--split", "--out", str(tmp_path / "o")]) == 2
    assert message in capsys.readouterr().err
    assert not (tmp_path / "o" / "fidelity.json").exists()


def test_a_recording_of_two_varying_factors_is_no_split(shared):
    from cc_drake.fidelity.metrics import split_layout

    recording = load_recording().select(sets=[0, 1, 2, 3, 4, 5, 6, 7, 0, 1, 2, 3])
    with pytest.raises(ValueError, match="differ in one factor alone"):
        split_layout(recording.factor_sets)


@pytest.mark.slow
def test_the_split_agreement_through_the_cli_on_a_small_slice(tmp_path, capsys):
    """Four plans of the mass split on both simulators: the method-level figures land in
    fidelity.json and fidelity.md, and the target is judged."""
    out = tmp_path / "split"
    code = main(["fidelity", "--recording", str(MASS_SPLIT), "--plans", "0,1,2,3", "--split",
                 "--out", str(out), "--backend", "threads", "--plot-plans", "0"])
    assert code == 0
    figures = json.loads((out / "fidelity.json").read_text())
    split = figures["split"]
    assert split["factor"] == "mass" and len(split["rewards"]["ours"]) == 4
    assert -1.0 <= split["spearman"] <= 1.0
    assert figures["targets"]["split_agreement"]["limit"] == 0.8
    assert "split-half reliability" in (out / "fidelity.md").read_text()


def test_displacement_and_yaw_targets_judge_the_medians():
    from cc_drake.fidelity.metrics import _Targets

    def one(d_ours, d_orig, y_ours, y_orig):
        return {"joint_rms": {"upper": 0.0}, "moved_fraction": {"ours": 0.5, "original": 0.5},
                "displacement_spearman": 1.0,
                "median_max_displacement": {"ours": d_ours, "original": d_orig},
                "median_final_yaw": {"ours": y_ours, "original": y_orig}}

    ok = _Targets([one(0.05, 0.06, 0.01, 0.025)], {}, 0)  # x1.2; yaw within 0.02 rad
    assert ok["displacement_ratio"]["passed"] and ok["yaw_ratio"]["passed"]
    bad = _Targets([one(0.03, 0.06, 0.15, 0.008)], {}, 0)  # x2; yaw x18 and 0.14 rad off
    assert not bad["displacement_ratio"]["passed"] and bad["displacement_ratio"]["worst"] == 2.0
    assert not bad["yaw_ratio"]["passed"] and bad["yaw_ratio"]["sets_outside"] == 1


def test_the_sink_is_measured_below_half_the_edge_after_the_drop():
    from cc_drake.fidelity.metrics import max_sink

    z = np.full((2, 198), 0.0325)
    z[0, 10] = 0.020  # a drop before frame 50 does not count
    z[1, 120] = 0.0305  # pressed 2 mm into the table
    position = np.stack([np.zeros_like(z), np.zeros_like(z), z], axis=-1)
    assert max_sink(position, 0.065) == pytest.approx([0.0, 0.002])
