"""Replays and plots of a results folder, on a tiny folder made from a real rollout."""

from __future__ import annotations

import base64
import json
import re
import shutil
import subprocess

import numpy as np
import pytest
from matplotlib.image import imread

from cc_drake import simulate
from cc_drake.cli import main
from cc_drake.scenarios import get_scenario, sample_object_sets, write_scenario
from cc_drake.viz import GROUP_COLOURS, hex_to_rgb
from cc_drake.viz.plots import write_result_plots
from cc_drake.viz.results import find_runs, read_csv_columns, select_run

OBJECTS_PER_GROUP = 2
CHROMIUM = next(
    (path for name in ("chromium", "chromium-browser") if (path := shutil.which(name))), None
)


def _WriteSeed(folder, scenario, plan, test, rollout, seed: int) -> None:
    folder.mkdir(parents=True)
    write_scenario(scenario, folder / "scenario.yaml")
    np.save(folder / "best_plan.npy", plan)
    np.save(folder / "test_trajectories.npy", rollout.trajectories)
    np.save(folder / "test_labels.npy", test.labels)
    (folder / "test_scores.json").write_text(json.dumps({"f1": 1.0, "silhouette": 0.5}))
    (folder / "notes.txt").write_text("an extra file the readers must ignore\n")
    rows = [
        "iteration,best_reward,mean_reward,elite_rewards,c,s,best_so_far,n_failed,seconds,extra"
    ]
    best = -np.inf
    for iteration in range(6):
        reward = 0.4 + 0.1 * ((iteration * 7 + seed) % 5)
        best = max(best, reward)
        rows.append(f'{iteration},{reward},{reward - 0.2},"[{reward}, 0.1]",0.5,0.2,{best},0,1.5,x')
    (folder / "iterations.csv").write_text("\n".join(rows) + "\n")


@pytest.fixture(scope="module")
def result_dir(tmp_path_factory):
    """``DIR/cells/size/seed_{0,1}``: a real rollout of one plan on 2 + 2 test objects."""
    scenario = get_scenario("rq1/size")
    test = sample_object_sets(scenario, test=(OBJECTS_PER_GROUP, OBJECTS_PER_GROUP)).test
    plan = np.zeros((6, 9))
    plan[2:, 1::3] = 0.6  # the middle joints swing out and back: the fingers sweep the table
    plan[4:, 2::3] = -0.5
    rollout = simulate(plan, list(test.factors))
    assert rollout.num_failed == 0
    folder = tmp_path_factory.mktemp("results")
    for seed in (0, 1):
        _WriteSeed(folder / "cells" / "size" / f"seed_{seed}", scenario, plan, test, rollout, seed)
    (folder / "config.yaml").write_text("profile: tiny\n")
    return folder


@pytest.fixture(scope="module")
def replay_html(result_dir):
    out = result_dir / "replay.html"
    assert main(["replay", str(result_dir), "--objects", "5", "--out", str(out)]) == 0
    return out


def _Commands(page: str) -> list[bytes]:
    """The Meshcat commands StaticHtml inlined as base64 data URLs."""
    return [
        base64.b64decode(data)
        for data in re.findall(r'fetch\("data:application/octet-binary;base64,([^"]+)"\)', page)
    ]


def test_reading_tolerates_extra_files_and_columns(result_dir):
    runs = find_runs(result_dir)
    assert [(run.cell, run.seed) for run in runs] == [("size", 0), ("size", 1)]
    columns = read_csv_columns(runs[0].path / "iterations.csv")
    assert columns["best_so_far"].shape == (6,) and columns["extra"] == ["x"] * 6
    assert isinstance(columns["elite_rewards"], list)
    with pytest.raises(ValueError, match="cells: \\['size'\\]"):
        select_run(result_dir, cell="mass")
    with pytest.raises(ValueError, match="seeds: \\[0, 1\\]"):
        select_run(result_dir, seed=7)


def test_replay_html_has_the_recording_and_no_network_dependency(replay_html):
    page = replay_html.read_text(encoding="utf-8")
    commands = _Commands(page)
    animations = [command for command in commands if b"set_animation" in command]
    assert len(animations) == 1
    for index in range(2 * OBJECTS_PER_GROUP):  # --objects 5 but only 2 per group exist
        assert f"/drake/object_{index}/cube/cube".encode() in animations[0]
        assert f"/drake/object_{index}/trifinger".encode() in animations[0]
    assert b"/drake/object_4" not in b"".join(commands)
    loads = re.findall(
        r"""<(?:script|link|img|iframe)\b[^>]*\b(?:src|href)\s*=\s*["']?\s*(?:https?:)?//""",
        page,
        flags=re.IGNORECASE,
    )
    assert loads == []
    assert not re.search(r"""(?:@import|url\()\s*["']?https?://""", page)
    assert not re.search(r"""\bimport\b[^;\n]{0,200}from\s*["']https?://""", page)
    assert "<title>cc-drake replay: rq1/size, cell size, seed 0</title>" in page
    legend = page[page.index('<div id="cc-drake-legend"') :]
    assert "group 0</b> (blue cubes, back row): size in [0.05, 0.0667] m" in legend
    assert "group 1</b> (orange cubes, front row): size in [0.0833, 0.1] m" in legend
    assert "reproduce the recorded test trajectories" in legend


@pytest.mark.skipif(CHROMIUM is None, reason="chromium is not installed (apt-get install chromium)")
def test_replay_opens_offline_in_headless_chromium(replay_html, tmp_path):
    screenshot = tmp_path / "replay.png"
    command = [
        CHROMIUM,
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        f"--user-data-dir={tmp_path / 'profile'}",
        "--use-gl=angle",
        "--use-angle=swiftshader",
        "--enable-unsafe-swiftshader",
        "--host-resolver-rules=MAP * ~NOTFOUND",  # offline: no host name resolves
        "--virtual-time-budget=3000",
        "--window-size=1000,650",
        f"--screenshot={screenshot}",
        replay_html.as_uri(),
    ]
    subprocess.run(command, check=True, capture_output=True, timeout=180)
    image = imread(screenshot)[..., :3]
    assert image.shape[:2] == (650, 1000)
    scene = image[220:]  # below the legend box: only the 3D view
    assert scene.std() > 0.05
    assert len(np.unique((scene * 255).astype(np.uint8).reshape(-1, 3), axis=0)) > 500
    for colour in GROUP_COLOURS:  # both groups' cubes are drawn (lit, so compare hue)
        assert _HueShare(scene, colour) > 2e-4, colour


def _HueShare(image: np.ndarray, colour: str) -> float:
    """Share of saturated pixels whose hue is within 12 degrees of ``colour``'s."""
    from matplotlib.colors import rgb_to_hsv

    hsv = rgb_to_hsv(image)
    target = rgb_to_hsv(np.array(hex_to_rgb(colour)))[0]
    distance = np.abs((hsv[..., 0] - target + 0.5) % 1.0 - 0.5)
    return float(np.mean((distance < 12 / 360) & (hsv[..., 1] > 0.45) & (hsv[..., 2] > 0.3)))


def test_plots_exist_and_are_not_empty(result_dir):
    paths = write_result_plots(result_dir)
    plots = result_dir / "plots" / "size"
    names = {path.relative_to(plots).as_posix() for path in paths}
    expected = {
        f"{stem}.{ext}"
        for stem in ("xy_paths", "displacement", "search_curve")
        for ext in ("png", "svg")
    }
    assert expected | {"dag.dot"} <= names
    if shutil.which("dot"):
        assert {"dag.svg", "dag.png"} <= names
    assert "size" in (plots / "dag.dot").read_text(encoding="utf-8")
    for stem in ("xy_paths", "displacement", "search_curve"):
        image = imread(plots / f"{stem}.png")[..., :3]
        assert image.shape[0] > 300 and image.std() > 0.05, stem
        svg = (plots / f"{stem}.svg").read_text(encoding="utf-8")
        assert svg.count("<path") > 20, stem
    xy = imread(plots / "xy_paths.png")[..., :3]
    for colour in GROUP_COLOURS:
        assert _HueShare(xy, colour) > 1e-4, colour


def test_plots_skip_what_a_seed_lacks(result_dir, tmp_path):
    partial = tmp_path / "partial"
    shutil.copytree(result_dir / "cells", partial / "cells")
    (partial / "cells" / "size" / "seed_1" / "iterations.csv").unlink()
    for name in ("test_trajectories.npy", "scenario.yaml"):
        (partial / "cells" / "size" / "seed_0" / name).unlink()
    names = {path.name for path in write_result_plots(partial)}
    assert {"xy_paths.png", "displacement.svg", "search_curve.png", "dag.dot"} <= names
    with pytest.raises(FileNotFoundError, match="not a results folder"):
        write_result_plots(tmp_path / "nothing")
