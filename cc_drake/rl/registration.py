"""The environment under gymnasium's registry: ``cc_drake/CausalCuriosity-v0``.

Importing :mod:`cc_drake.rl` registers it (gymnasium has no plugin discovery: an env
package registers on import)::

    import gymnasium as gym
    import cc_drake.rl

    gym.register_envs(cc_drake.rl)  # keeps the import from looking unused
    env = gym.make("cc_drake/CausalCuriosity-v0", factor="mass")

``gym.make("cc_drake.rl:cc_drake/CausalCuriosity-v0", ...)`` imports the package itself.
The keyword arguments are :func:`make_causal_curiosity_env`'s.

The cost of a rollout in stable-baselines3: one env step is one knot (33 frames) on every
object of the batch, so a batch episode is 6 steps, and SB3's ``PPO`` collects
``n_steps`` steps (default 2048, i.e. 341 batch episodes) before its first update. With
the default 10 + 10 fit and 10 + 10 evaluation objects (40 diagrams) that is 13,653
Drake episodes of 0.792 s. Measured on this 2-core machine under a load of ~12 (the
default scene then: 2 ms step with the torque hold; threads, 2 workers): a batch
episode took 64 s (25 s of process time), so SB3's default rollout would take ~6 hours here; at
the README's 145 ms an episode on one core (today's default scene: 4 ms step) it is
~341 × 40 × 145 ms / 2 ≈ 16 minutes on 2 cores (computed, not measured). Pass ``n_steps`` as a multiple of 6 sized to the budget:
:class:`cc_drake.planners.ppo.algorithm.PPO` sets it to 6 × ``episodes_per_update``
(default 5 batch episodes an update; docs/ppo.md).
"""

from __future__ import annotations

from collections.abc import Sequence

ENV_ID = "cc_drake/CausalCuriosity-v0"
"""The registered id (namespace ``cc_drake``, version 0)."""


def make_causal_curiosity_env(
    *,
    factor: str | None = None,
    scenario=None,
    seed: int = 0,
    fit: Sequence[int] | None = None,
    eval: Sequence[int] | None = None,
    scorer=None,
    backend: str = "threads",
    workers: int | None = None,
    config=None,
    observation: str = "batch",
):
    """A :class:`~cc_drake.rl.CausalCuriosityEnv` over a scenario's fit and evaluation sets.

    Args:
        factor: the RQ1 scenario of this factor (``"mass"``: ``rq1/mass``, the two thirds
            of its full range); or give ``scenario``.
        scenario: a :class:`~cc_drake.scenarios.Scenario`, a built-in name (``"rq3/size/4"``),
            a YAML path or text (:func:`~cc_drake.scenarios.load_scenario`).
        seed: the objects' seed (:func:`~cc_drake.scenarios.sample_object_sets`).
        fit, eval: ``(n0, n1)`` objects per group (default: the scenario's, 10 + 10).
        scorer, observation: as for :class:`~cc_drake.rl.CausalCuriosityEnv`.
        backend, workers, config: as for :class:`cc_drake.rollout.RolloutEngine`
            (``config``: a :class:`cc_drake.scene.SceneConfig`).

    The env owns its engine: ``env.close()`` stops it.

    Raises:
        ValueError: neither or both of ``factor`` and ``scenario``, an unknown factor or
            scenario, bad counts: before any diagram is built.
    """
    from cc_drake.factors import FACTOR_NAMES
    from cc_drake.rl.env import CausalCuriosityEnv
    from cc_drake.scenarios import get_scenario, load_scenario, sample_object_sets

    if (factor is None) == (scenario is None):
        raise ValueError(f"{ENV_ID}: give factor= (one of {', '.join(FACTOR_NAMES)}) "
                         "or scenario=, not both or neither")
    if factor is not None:
        if factor not in FACTOR_NAMES:
            raise ValueError(f"{ENV_ID}: factor {factor!r} is unknown; choose one of "
                             f"{', '.join(FACTOR_NAMES)}")
        scenario = get_scenario(f"rq1/{factor}")
    elif not hasattr(scenario, "groups"):
        scenario = load_scenario(scenario)
    sets = sample_object_sets(scenario, seed=seed, fit=fit, eval=eval)
    return CausalCuriosityEnv.from_objects(sets.fit, sets.eval, scorer, backend=backend,
                                           workers=workers, config=config,
                                           observation=observation)


def register() -> None:
    """Registers :data:`ENV_ID` with gymnasium (once)."""
    import gymnasium as gym

    if ENV_ID not in gym.registry:
        gym.register(id=ENV_ID, entry_point=make_causal_curiosity_env)
