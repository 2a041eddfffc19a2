"""experiments/publish_identify.py: an evaluated identifier's light files, and nothing else."""

import importlib.util
from pathlib import Path

SCRIPT = Path(__file__).resolve().parents[2] / "experiments" / "publish_identify.py"


def _Module():
    spec = importlib.util.spec_from_file_location("publish_identify", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_only_the_light_files_are_copied_and_others_refused(tmp_path, capsys):
    publish = _Module()
    build = tmp_path / "runs" / "id_info"
    kept = ["config.yaml", "build.json", "plans.npy", "design/info.json",
            "evaluation/per_cube.csv", "evaluation/results.json", "evaluation/coverage.png"]
    dropped = ["posterior.pt", "train/chunk_000.npz", "design/info_pool/chunk_000.npz",
               "evaluation/heldout/chunk_000.npz"]
    for name in kept + dropped:
        (build / name).parent.mkdir(parents=True, exist_ok=True)
        (build / name).write_text(name)
    (build / "evaluation" / "results.json").write_text(
        '{"directory": "/somewhere/id_info", "recording": {"source": "/else/rec.npz"}}')
    assert publish.main([str(build), "--dest", str(tmp_path / "docs")]) == 0
    copy = tmp_path / "docs" / "id_info"
    assert sorted(str(p.relative_to(copy)) for p in copy.rglob("*") if p.is_file()) == sorted(kept)
    import json

    results = json.loads((copy / "evaluation" / "results.json").read_text())
    assert results["directory"] == str(copy) and results["recording"]["source"] == "rec.npz"
    assert publish.main([str(tmp_path / "runs"), "--dest", str(tmp_path / "docs")]) == 2
    assert "not an evaluated identifier folder" in capsys.readouterr().err
