"""experiments/splice_tables.py: the report's sections under the page's heading, the prose kept."""

import importlib.util
from pathlib import Path

import pytest

SCRIPT = Path(__file__).resolve().parents[2] / "experiments" / "splice_tables.py"

REPORT = """# Causal Curiosity on Drake: results

2 results folder(s)

## RQ1, full range

| a | b |
|---|---|
| 1 | 2 |

### Plots

- [x](results/x.png)
"""

PAGE = """# Results

Prose that stays.

## The tables

### RQ1, full range

old table
"""


def _Module():
    spec = importlib.util.spec_from_file_location("splice_tables", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_prose_stays_and_the_old_tables_are_replaced(tmp_path):
    splice = _Module()
    (tmp_path / "tables.md").write_text(REPORT)
    (tmp_path / "results.md").write_text(PAGE)
    assert splice.main([str(tmp_path / "tables.md"), str(tmp_path / "results.md")]) == 0
    text = (tmp_path / "results.md").read_text()
    assert text.startswith("# Results\n\nProse that stays.\n\n## The tables\n\n### RQ1, full range\n")
    assert "old table" not in text and "2 results folder(s)" not in text
    assert "| 1 | 2 |" in text and "#### Plots" in text and "[x](results/x.png)" in text
    # splicing the same report again changes nothing
    assert splice.splice(REPORT, text) == text


def test_a_page_without_the_heading_is_refused(tmp_path, capsys):
    splice = _Module()
    (tmp_path / "tables.md").write_text(REPORT)
    (tmp_path / "results.md").write_text("# Results\n\nno heading\n")
    with pytest.raises(SystemExit):
        splice.main([str(tmp_path / "tables.md"), str(tmp_path / "results.md")])
    assert "## The tables" in capsys.readouterr().err
    assert (tmp_path / "results.md").read_text() == "# Results\n\nno heading\n"


def test_a_report_without_sections_is_refused():
    splice = _Module()
    with pytest.raises(ValueError, match="no '## ' section"):
        splice.splice("just text\n", PAGE)
