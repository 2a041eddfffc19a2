"""cc-drake: Causal Curiosity on the Drake robotics toolbox.

The public entry points:

- :class:`cc_drake.Factors`: the five causal factors of one cube.
- :func:`cc_drake.simulate`: run one (6, 9) plan on many factor variations.
- :mod:`cc_drake.scoring`: soft-DTW divergence, clustering and the reward.
- :mod:`cc_drake.scenarios`: scenarios (YAML), sampling and causal DAGs.
- :mod:`cc_drake.planners`: CEM, PPO and random search, each with its settings and its
  adapter for the experiment runner.
- :func:`cc_drake.scene.add_cube_scene`: the scene in one's own Drake diagram.
- :mod:`cc_drake.rl`: the gymnasium environment, registered as
  ``cc_drake/CausalCuriosity-v0`` when imported.
"""

from cc_drake.factors import FACTOR_NAMES, FACTOR_RANGES, Factors

__version__ = "0.1.0"

__all__ = ["FACTOR_NAMES", "FACTOR_RANGES", "Factors", "simulate", "__version__"]


def __getattr__(name: str):
    # Lazy: importing cc_drake (e.g. for the scorer) must not import pydrake.
    if name == "simulate":
        from cc_drake.rollout import simulate

        return simulate
    raise AttributeError(f"module 'cc_drake' has no attribute {name!r}")
