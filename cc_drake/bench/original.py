"""``cc-drake bench --part original``: one episode on one core, ours against the original's.

The original (CausalWorld 1.2 on PyBullet 3.2.6) runs in its own Python environment,
timed by its own ``bench_original.py``; the two alternate in one run so that both see
the same machine.
"""

from __future__ import annotations

import os
import time

import numpy as np

from cc_drake.factors import Factors

SPEED_UP_TARGET = 3.0
"""One episode on one core: the original's time over ours, measured in one run
(:func:`run_original_comparison`)."""


def time_episodes_ms(config, episodes: int, seed: int) -> list[float]:
    """Milliseconds per episode of ``episodes`` random plans on one core (a warm-up left out)."""
    from cc_drake.scene import Variation

    plans = np.random.default_rng(seed).uniform(-1.0, 1.0, (episodes + 1, 6, 9))
    variation = Variation(Factors(), config)
    times = []
    for plan in plans:
        start = time.perf_counter()
        variation.run(plan)
        times.append(1e3 * (time.perf_counter() - start))
    return times[1:]


def _time_original(python: str, tools, episodes: int, seed: int) -> list[float]:
    """Milliseconds per episode of the original's own benchmark (its warm-up left out)."""
    import json
    import subprocess
    from pathlib import Path

    script = Path(tools) / "bench_original.py"
    if not script.is_file():
        raise FileNotFoundError(f"{script}: no such file (--original-tools names the folder "
                                "holding bench_original.py)")
    env = dict(os.environ, OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1")
    try:
        done = subprocess.run([python, str(script), "--episodes", str(episodes), "--seed",
                               str(seed)], cwd=script.parent, env=env, capture_output=True,
                              text=True, check=False)
    except OSError as error:
        raise FileNotFoundError(f"--original-python {python}: {error.strerror}") from None
    if done.returncode != 0:
        last = (done.stderr.strip().splitlines() or ["?"])[-1]
        raise ValueError(f"the original's benchmark failed ({python} {script}): {last}")
    return json.loads(done.stdout.strip().splitlines()[-1])["episode_ms"]


def run_original_comparison(*, original_python: str, original_tools, rounds: int = 3,
                            episodes: int = 12, seed: int = 0, config=None) -> dict:
    """One episode on one core, ours against the original's, in one run.

    The original (CausalWorld 1.2 on PyBullet 3.2.6, in its own Python environment) is
    timed by its own ``bench_original.py`` (reset + 198 frames of 4 ms); ours by
    :class:`~cc_drake.scene.Variation` episodes of random plans, reset included. The two
    alternate ``rounds`` times so that both see the same machine; the speed-up is the
    ratio of the medians over all rounds.
    """
    ours, original = [], []
    for round_index in range(rounds):
        original += _time_original(original_python, original_tools, episodes, seed + round_index)
        ours += time_episodes_ms(config, episodes, seed + round_index)
    from pydrake.common.yaml import yaml_dump_typed

    from cc_drake.scene import SceneConfig

    return {
        "original_episode_ms_median": float(np.median(original)),
        "ours_episode_ms_median": float(np.median(ours)),
        "speed_up": float(np.median(original) / np.median(ours)),
        "rounds": rounds, "episodes_per_round": episodes,
        "original_episode_ms": [round(t, 1) for t in original],
        "ours_episode_ms": [round(t, 1) for t in ours],
        "load_average": list(os.getloadavg()),
        "scene": yaml_dump_typed(config if config is not None else SceneConfig()),
    }


def format_original_comparison(result: dict) -> str:
    """A readable line of :func:`run_original_comparison`'s figures."""
    return (f"Against the original (one core, {result['rounds']} rounds x "
            f"{result['episodes_per_round']} episodes each, alternating)\n"
            f"  original {result['original_episode_ms_median']:.1f} ms, ours "
            f"{result['ours_episode_ms_median']:.1f} ms an episode: "
            f"{result['speed_up']:.2f}x faster (target >= {SPEED_UP_TARGET:g}x)")
