"""Every config value checked before any file is written: Drake's plant enums and
numbers in `--config` of `cc-drake experiment` and `cc-drake fidelity`, unreadable
config files, and the messages of the issue's unclear cases (no simulation)."""

import pytest

from cc_drake import rollout
from cc_drake.cli import main


def _refuse_engine(*args, **kwargs):
    raise AssertionError("a rollout engine was built")


@pytest.fixture(autouse=True)
def no_simulation(monkeypatch):
    monkeypatch.setattr(rollout, "RolloutEngine", _refuse_engine)


BAD_PLANT = [
    ("contact_model", "pint", "scene.plant.contact_model = 'pint' is unknown to Drake; "
     "choose one of 'point', 'hydroelastic', 'hydroelastic_with_fallback'"),
    ("discrete_contact_approximation", "lagd",
     "scene.plant.discrete_contact_approximation = 'lagd' is unknown to Drake"),
    ("contact_surface_representation", "tri",
     "scene.plant.contact_surface_representation = 'tri' is unknown to Drake; choose one "
     "of 'triangle', 'polygon'"),
    ("stiction_tolerance", "-0.001", "scene.plant.stiction_tolerance = -0.001 is invalid"),
    ("penetration_allowance", "0.0", "scene.plant.penetration_allowance = 0.0 is invalid"),
    ("sap_near_rigid_threshold", "-1.0", "scene.plant.sap_near_rigid_threshold = -1.0 is "
     "invalid: must be a number >= 0"),
]


@pytest.mark.parametrize(("key", "value", "message"), BAD_PLANT,
                         ids=[case[0] for case in BAD_PLANT])
@pytest.mark.parametrize("command", ["experiment", "fidelity"])
def test_a_bad_plant_setting_is_refused_before_any_file(key, value, message, command,
                                                        tmp_path, capsys):
    config = tmp_path / "bad.yaml"
    config.write_text(f"scene:\n  plant:\n    {key}: {value}\n")
    out = tmp_path / "out"
    argv = (["experiment", "rq1", "--factor", "mass", "--profile", "quick"] if command ==
            "experiment" else ["fidelity", "--sets", "0", "--plans", "0,1"])
    assert main([*argv, "--config", str(config), "--out", str(out)]) == 2
    error = capsys.readouterr().err
    assert f"config file {config}: " in error and message in error
    assert not out.exists()


def test_the_drake_choices_listed_are_the_ones_drake_accepts():
    from pydrake.multibody.plant import MultibodyPlantConfig

    from cc_drake.scene.config import DRAKE_CHOICES, check_plant_config

    for name, choices in DRAKE_CHOICES.items():
        for value in choices:
            config = MultibodyPlantConfig(time_step=0.002)
            setattr(config, name, value)
            check_plant_config(config)  # Drake builds a plant with it: no error


def test_a_binary_config_file_is_named(tmp_path, capsys):
    config = tmp_path / "config.yaml"
    config.write_bytes(b"\x89PNG\r\n\x1a\n\x00\xff")
    assert main(["experiment", "rq1", "--config", str(config), "--out",
                 str(tmp_path / "out")]) == 2
    error = capsys.readouterr().err
    assert f"config file {config}: not a text file (byte 0 is not UTF-8)" in error
    assert not (tmp_path / "out").exists()


def test_a_text_file_as_a_recording_is_named(tmp_path, capsys):
    recording = tmp_path / "notes.npz"
    recording.write_text("not a recording\n")
    assert main(["fidelity", "--recording", str(recording), "--out",
                 str(tmp_path / "out")]) == 2
    error = capsys.readouterr().err
    assert f"recording {recording}: not an .npz recording (not a zip archive" in error
    assert "allow_pickle" not in error


def test_estimate_on_an_experiment_folder_is_named(tmp_path, capsys):
    from cc_drake.experiment import resolve_config

    (tmp_path / "config.yaml").write_text(resolve_config(rq="rq1", factor="mass").to_yaml())
    assert main(["estimate", "cube", str(tmp_path), "--mass", "0.2"]) == 2
    error = capsys.readouterr().err
    assert "is a results folder of `cc-drake experiment`" in error
    assert "'interval'" not in error


def test_bad_fidelity_options_are_named(tmp_path, capsys):
    assert main(["fidelity", "--plot-plans", "-1", "--out", str(tmp_path / "out")]) == 2
    assert "--plot-plans must be >= 0, got -1" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


def test_an_unknown_cell_is_refused_before_any_file(tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["experiment", "rq5", "--cell", "rq5/C9", "--out", str(out)]) != 0
    assert "cell 'rq5/C9' is not a cell of this run" in capsys.readouterr().err
    assert not out.exists()
