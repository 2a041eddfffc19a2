"""The shared command line of the folder studies (turning check, orientation rescore)."""

import json

import pytest

from cc_drake.studies.folder_cli import run_folder_study


def _Study(results, *, cells=None, workers=None):
    if results == "bad":
        raise ValueError("bad is not a results folder")
    return [{"cell": "rq1/mass", "seed": 0, "cells": cells, "workers": workers}]


def _Format(rows):
    return "".join(f"| {row['cell']} | {row['seed']} |\n" for row in rows)


def test_the_rows_are_printed_and_written_with_the_selection(tmp_path, capsys):
    out = tmp_path / "rows.json"
    assert run_folder_study(["folder", "--cells", "rq1_mass", "--json", str(out),
                             "--workers", "1"], description="d", study=_Study,
                            format_rows=_Format, workers=True) == 0
    assert capsys.readouterr().out == "| rq1/mass | 0 |\n"
    written = json.loads(out.read_text())
    assert written["results"] == "folder" and written["cells"] == ["rq1_mass"]
    assert written["rows"][0]["workers"] == 1


def test_a_missing_json_folder_and_the_studys_error_are_refused_by_name(tmp_path, capsys):
    with pytest.raises(SystemExit):
        run_folder_study(["folder", "--json", str(tmp_path / "no" / "rows.json")],
                         description="d", study=_Study, format_rows=_Format)
    assert "its folder does not exist" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        run_folder_study(["bad"], description="d", study=_Study, format_rows=_Format)
    assert "bad is not a results folder" in capsys.readouterr().err
