"""``cc-drake bench``, the rollout part: how fast episodes run and where the time goes.

Everything is measured in one run, as medians, so that the ratios (2 workers
over 1, with and without spinning friction) hold on a noisy shared machine.
"""

from __future__ import annotations

import os
import time

import numpy as np

from cc_drake.episode import NUM_FRAMES
from cc_drake.factors import Factors

SCALING_TARGET = 1.8
"""Episodes per second with 2 workers over 1."""


def _rss_mb() -> float:
    with open("/proc/self/status") as status:
        for line in status:
            if line.startswith("VmRSS:"):
                return float(line.split()[1]) / 1024.0
    return float("nan")


def bench_factor_sets(count: int) -> list[Factors]:
    """``count`` cubes, masses evenly spaced over 0.01-0.5 kg, the others at their defaults."""
    masses = np.linspace(0.01, 0.5, count)
    return [Factors(mass=float(m)) for m in masses]


def _time_episodes(variation, plans) -> tuple[np.ndarray, np.ndarray]:
    """Per plan: wall time (s) of a whole episode (``Variation.run``), and of its reset."""
    totals, resets = [], []
    for plan in plans:
        start = time.perf_counter()
        variation.begin()
        resets.append(time.perf_counter() - start)
        start = time.perf_counter()
        variation.run(plan)
        totals.append(time.perf_counter() - start)
    return np.array(totals), np.array(resets)


def single_core_figures(plans) -> dict:
    """One variation, serial: the episode cost and the share of its parts (ms, us).

    plans: (P, 6, 9) random plans; each is timed 3 times, interleaved with and
    without spinning friction.
    """
    from cc_drake.scene import SceneConfig, Variation

    start = time.perf_counter()
    variation = Variation(Factors())
    build = time.perf_counter() - start
    bare = Variation(Factors(), SceneConfig(spinning_friction=False))
    _time_episodes(variation, plans[:1])  # warm-up
    _time_episodes(bare, plans[:1])
    full, resets, without_spin = [], [], []
    for _ in range(3):  # interleaved, so both see the same machine
        totals, reset = _time_episodes(variation, plans)
        full.extend(totals)
        resets.extend(reset)
        without_spin.extend(_time_episodes(bare, plans)[0])
    episode = float(np.median(full))
    return {
        "episode_ms": 1e3 * episode,
        "episode_ms_without_spinning_friction": 1e3 * float(np.median(without_spin)),
        "step_us": 1e6 * episode / NUM_FRAMES * (variation.plant.time_step() / 0.004),
        "time_step_ms": 1e3 * variation.plant.time_step(),
        "reset_ms": 1e3 * float(np.median(resets)),
        "build_ms": 1e3 * build,
    }


def _throughput(plans, *, backend: str, workers: int, num_variations: int) -> dict:
    from cc_drake.rollout import RolloutEngine

    factor_sets = bench_factor_sets(num_variations)
    rss_before = _rss_mb()
    with RolloutEngine(factor_sets, backend=backend, workers=workers) as engine:
        rss_after = _rss_mb()
        engine.run(plans[:1])  # warm-up
        start = time.perf_counter()
        results = engine.run(plans)
        seconds = time.perf_counter() - start
    episodes = len(plans) * num_variations
    failed = sum(result.num_failed for result in results)
    return {
        "backend": backend,
        "workers": workers,
        "episodes": episodes,
        "failed": failed,
        "seconds": seconds,
        "episodes_per_second": episodes / seconds,
        "memory_mb_per_variation": (rss_after - rss_before) / num_variations
        if backend not in ("processes", "ray") else float("nan"),
    }


def _ray_throughput(plans, *, workers: int, num_variations: int) -> dict | None:
    """The "ray" backend's row (a local Ray of ``workers`` CPUs started for it, its start
    time apart), or None without Ray installed."""
    import importlib.util

    if importlib.util.find_spec("ray") is None:
        return None
    from cc_drake.rollout import RaySession

    start = time.perf_counter()
    with RaySession(num_cpus=workers):
        ray_start = time.perf_counter() - start
        run = _throughput(plans, backend="ray", workers=workers, num_variations=num_variations)
    run["ray_start_seconds"] = ray_start
    return run


def run_rollout_bench(*, plans: int = 6, variations: int = 8, seed: int = 0) -> dict:
    """Measures the rollout engine at the default settings.

    Args:
        plans: random plans per measurement.
        variations: factor variations for the throughput runs.
        seed: seed of the random plans.
    Returns:
        A dict of figures (see :func:`format_rollout_bench`).
    """
    rng = np.random.default_rng(seed)
    plan_batch = rng.uniform(-1.0, 1.0, (plans, 6, 9))
    single = single_core_figures(plan_batch)
    one = _throughput(plan_batch, backend="serial", workers=1, num_variations=variations)
    runs = [one]
    for backend in ("threads", "processes"):
        runs.append(_throughput(plan_batch, backend=backend, workers=2, num_variations=variations))
    ray_run = _ray_throughput(plan_batch, workers=2, num_variations=variations)
    if ray_run is not None:
        runs.append(ray_run)
    for run in runs:
        run["speed_up"] = run["episodes_per_second"] / one["episodes_per_second"]
    return {"single_core": single, "throughput": runs, "cpu_count": os.cpu_count()}


RAY_TARGET = 0.9
"""Episodes per second of the "ray" backend over "processes", both at 2 workers (issue 13)."""


def _ray_lines(runs: list[dict]) -> list[str]:
    by_backend = {run["backend"]: run for run in runs}
    if "ray" not in by_backend:
        return ["  ray: not installed (pip install 'cc-drake[ray]')"]
    ray, processes = by_backend["ray"], by_backend["processes"]
    ratio = ray["episodes_per_second"] / processes["episodes_per_second"]
    return [f"  ray over processes at {ray['workers']} workers: {ratio:.2f}x (target >= "
            f"{RAY_TARGET}x); starting Ray took {ray['ray_start_seconds']:.1f} s (not counted)"]


def format_rollout_bench(result: dict) -> str:
    """A readable report of :func:`run_rollout_bench`'s figures."""
    single = result["single_core"]
    spin_share = 1.0 - single["episode_ms_without_spinning_friction"] / single["episode_ms"]
    lines = [
        "Rollout (one core, default settings)",
        f"  episode (reset + 198 frames)   {single['episode_ms']:7.1f} ms   "
        "(against the original: cc-drake bench --part original --original-python ...)",
        f"  physics step ({single['time_step_ms']:g} ms)         {single['step_us']:7.1f} us",
        f"  without spinning friction      {single['episode_ms_without_spinning_friction']:7.1f} ms"
        f"   (spinning friction, the scene's configured model, is {100 * spin_share:.0f}% of an episode)",
        f"  reset (state, logs, Initialize){single['reset_ms']:7.2f} ms",
        f"  diagram build                  {single['build_ms']:7.1f} ms",
        "Throughput",
        "  backend    workers  episodes/s  speed-up  MB/variation",
    ]
    for run in result["throughput"]:
        lines.append(
            f"  {run['backend']:10s} {run['workers']:7d}  {run['episodes_per_second']:10.1f}"
            f"  {run['speed_up']:7.2f}x  {run['memory_mb_per_variation']:12.1f}"
        )
    lines.append(f"  target: >= {SCALING_TARGET}x with 2 workers over 1 "
                 f"({result['cpu_count']} CPUs here)")
    lines.extend(_ray_lines(result["throughput"]))
    return "\n".join(lines)
