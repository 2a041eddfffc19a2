"""Designs compared cube by cube: errors as fractions of the range, paired differences
with 95 % intervals, and the verdicts; through `cc-drake identify compare`."""

import csv
import json

import numpy as np
import pytest

from cc_drake.cli import main
from cc_drake.factors import FACTOR_NAMES, FACTOR_RANGES
from cc_drake.identify.compare import compare_designs, read_errors


def _evaluated(folder, errors_by_factor, cubes=50):
    """An evaluated folder whose held-out cube i errs by errors_by_factor[f](i) x range."""
    (folder / "evaluation").mkdir(parents=True)
    columns = ["set", "cube", "failure"]
    for name in FACTOR_NAMES:
        columns += [f"{name}_{k}" for k in ("true", "mean", "low90", "high90")]
    with open(folder / "evaluation" / "per_cube.csv", "w", newline="") as file:
        writer = csv.writer(file)
        writer.writerow(columns)
        for cube in range(cubes):
            row = ["heldout", cube, ""]
            for name in FACTOR_NAMES:
                low, high = FACTOR_RANGES[name]
                error = errors_by_factor.get(name, lambda i: 0.1)(cube)
                row += [low, low + error * (high - low), low, high]
            writer.writerow(row)
    return folder


def test_paired_differences_and_verdicts(tmp_path):
    rng = np.random.default_rng(0)
    noise = rng.uniform(0.06, 0.2, 50)  # errors stay positive when 0.05 is taken off
    base = _evaluated(tmp_path / "random", {n: (lambda i: noise[i]) for n in FACTOR_NAMES})
    other = _evaluated(tmp_path / "cem", {
        "mass": lambda i: noise[i] - 0.05,                     # better on every cube
        "size": lambda i: noise[i] + 0.03,                     # worse on every cube
        "gravity": lambda i: noise[i] + (0.05 if i % 2 else -0.05),  # as often either way
        "lateral_friction": lambda i: noise[i], "spinning_friction": lambda i: noise[i]})
    errors = read_errors(base)
    np.testing.assert_allclose(errors["heldout"]["mass"], noise)
    result = compare_designs({"random": base, "cem": other}, baseline="random")
    rows = {row["factor"]: row["designs"]["cem"]["versus_baseline"]
            for row in result["sets"]["heldout"]["rows"]}
    assert rows["mass"]["verdict"] == "better"
    assert rows["mass"]["difference"] == pytest.approx(-0.05)
    assert rows["size"]["verdict"] == "worse"
    assert rows["gravity"]["verdict"] == "not resolved"
    low, high = rows["gravity"]["interval95"]
    assert low < 0 < high and rows["gravity"]["cubes"] == 50


def test_the_cli_prints_the_table_writes_json_and_refuses_unevaluated_folders(tmp_path,
                                                                               capsys):
    base = _evaluated(tmp_path / "random", {})
    other = _evaluated(tmp_path / "info", {"mass": lambda i: 0.05})
    assert main(["identify", "compare", str(base), str(other), "--json",
                 str(tmp_path / "c.json")]) == 0
    out = capsys.readouterr().out
    assert "| mass | 0.100 ± 0.000 | 0.050 ± 0.000" in out
    assert json.loads((tmp_path / "c.json").read_text())["baseline"] == "random"
    assert main(["identify", "compare", str(base), str(tmp_path / "missing")]) == 2
    assert "run `cc-drake identify evaluate" in capsys.readouterr().err
    fewer = _evaluated(tmp_path / "fewer", {}, cubes=10)
    assert main(["identify", "compare", str(base), str(fewer)]) == 2
    assert "the same cubes" in capsys.readouterr().err
