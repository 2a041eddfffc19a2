"""``cc-drake bench``: how fast this machine runs cc-drake, one module per part.

- :mod:`cc_drake.bench.rollout`: episodes per second (1 and 2 workers, every backend),
  time per physics step, where an episode's time goes, memory per variation.
- :mod:`cc_drake.bench.scoring`: the whole reward, ours against the original's recipe.
- :mod:`cc_drake.bench.original`: one episode on one core, ours against the original's
  own benchmark, in one run.

Every figure is a median of one run, so that ratios hold on a noisy shared machine.
"""

from cc_drake.bench.original import (
    SPEED_UP_TARGET,
    format_original_comparison,
    run_original_comparison,
    time_episodes_ms,
)
from cc_drake.bench.rollout import (
    RAY_TARGET,
    SCALING_TARGET,
    bench_factor_sets,
    format_rollout_bench,
    run_rollout_bench,
    single_core_figures,
)
from cc_drake.bench.scoring import format_scoring_bench, run_scoring_bench

__all__ = [
    "RAY_TARGET",
    "SCALING_TARGET",
    "SPEED_UP_TARGET",
    "bench_factor_sets",
    "format_original_comparison",
    "format_rollout_bench",
    "format_scoring_bench",
    "run_original_comparison",
    "run_rollout_bench",
    "run_scoring_bench",
    "single_core_figures",
    "time_episodes_ms",
]
