"""cc-drake bench --part original: ours against the original's own benchmark, one run."""

import json
import sys

from cc_drake.cli import main

FAKE_ORIGINAL = '''
import argparse, json
ap = argparse.ArgumentParser()
ap.add_argument("--episodes", type=int)
ap.add_argument("--seed", type=int)
a = ap.parse_args()
print("pybullet build time: (a line the real one prints first)")
print(json.dumps({"episode_ms_median": 300.0, "episode_ms": [300.0] * a.episodes}))
'''


def test_the_comparison_alternates_the_two_and_reports_the_ratio(tmp_path, capsys):
    (tmp_path / "bench_original.py").write_text(FAKE_ORIGINAL)
    out = tmp_path / "bench.json"
    code = main(["bench", "--part", "original", "--original-python", sys.executable,
                 "--original-tools", str(tmp_path), "--rounds", "2", "--plans", "1",
                 "--json", str(out)])
    assert code == 0
    figures = json.loads(out.read_text())["original"]
    assert len(figures["original_episode_ms"]) == len(figures["ours_episode_ms"]) == 4
    assert figures["speed_up"] == 300.0 / figures["ours_episode_ms_median"]
    assert "spheres" in figures["scene"]
    assert "faster (target >= 3x)" in capsys.readouterr().out


def test_the_comparison_names_what_is_missing(tmp_path, capsys):
    assert main(["bench", "--part", "original"]) == 2
    assert "--original-python" in capsys.readouterr().err
    assert main(["bench", "--part", "original", "--original-python", sys.executable,
                 "--original-tools", str(tmp_path)]) == 2
    assert "bench_original.py: no such file" in capsys.readouterr().err
