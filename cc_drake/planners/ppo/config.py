"""The settings of a PPO search, and its named presets; no torch, no pydrake.

:class:`PPOConfig` is plain data, so that an experiment config can hold it without
importing torch, and it reads and writes with Drake's typed YAML::

    from pydrake.common.yaml import yaml_dump_typed, yaml_load_typed
    text = yaml_dump_typed(PPO_PRESETS["paper"])
    config = yaml_load_typed(schema=PPOConfig, data=text)
    config.validate()  # yaml_load_typed sets the fields after construction

(this module has no ``from __future__ import annotations``: Drake's typed YAML reads the
field types, and can not resolve them from strings.)

:data:`PPO_PRESETS`: ``"paper"``, the paper's exact settings (docs/design.md#planners), and
``"default"``, the configuration that learns at our budget (docs/ppo.md says what
each change buys, measured). ``PPOConfig()`` is the ``"default"`` preset.
"""

import copy
import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any

from cc_drake.checks import is_int, is_number
from cc_drake.episode import HORIZON

__all__ = ["OBSERVATIONS", "PPO_PRESETS", "REPORTS", "PPOConfig", "ppo_preset"]

OBSERVATIONS = ("batch", "knot")
"""What the policy sees (:class:`cc_drake.rl.CausalCuriosityEnv`): the batch's cube
statistics and the knot (36 numbers), or the knot only (7: an open-loop policy)."""
REPORTS = ("policy", "best")
"""Which plan a search reports: the deterministic policy's plan on the training batch,
or the best of it and every training episode's plan, by reward on the training batch."""


def _check(condition: bool, name: str, value: Any, requirement: str) -> None:
    if not condition:
        raise ValueError(f"PPOConfig.{name} must be {requirement}, got {value!r}")


@dataclass
class PPOConfig:
    """Settings of one PPO search. The defaults are the ``"default"`` preset.

    Budget and schedule:
        n_iterations: batch episodes in all (one episode = every fit and eval object
            simulated once, as one CEM plan); the budget parity with CEM is
            ``n_iterations = CEM plans x CEM iterations`` (:meth:`matching_cem`).
        episodes_per_update: batch episodes per PPO update (SB3's ``n_steps`` is 6 x
            this); n_iterations must be a multiple of it.
        n_epochs: passes over each update's episodes, one minibatch (all of them) each.
        checkpoint_every: updates between checkpoints of :meth:`PPO.train`.
    PPO (as in SB3's ``PPO``): learning_rate, gamma, gae_lambda, clip_range, ent_coef,
        vf_coef, max_grad_norm, normalize_advantage (over the update's 6 x
        episodes_per_update advantages).
    Policy:
        net_arch: hidden sizes of the policy and of the value network (tanh).
        init_std: the policy's initial action std (SB3 ``log_std_init = ln(init_std)``).
        observation: "batch" or "knot" (:data:`OBSERVATIONS`).
    Result:
        report: "policy" or "best" (:data:`REPORTS`); both are open-loop (6, 9) plans
            chosen on the fit and eval objects only.
    seed: SB3's ``seed`` (Python, numpy and torch generators, the spaces).
    """

    n_iterations: int = 50
    episodes_per_update: int = 5
    n_epochs: int = 10
    learning_rate: float = 1e-3
    gamma: float = 0.9995
    gae_lambda: float = 1.0
    clip_range: float = 0.2
    ent_coef: float = 0.0
    vf_coef: float = 0.5
    max_grad_norm: float = 10.0
    normalize_advantage: bool = True
    net_arch: list[int] = field(default_factory=lambda: [256, 128])
    init_std: float = 1.0
    observation: str = "knot"
    report: str = "best"
    checkpoint_every: int = 10
    seed: int = 0

    def __post_init__(self) -> None:
        self.validate()

    def validate(self) -> None:
        """ValueError naming the first invalid field (call it after ``yaml_load_typed``)."""
        for name in ("n_iterations", "episodes_per_update", "n_epochs", "checkpoint_every"):
            value = getattr(self, name)
            _check(is_int(value) and value >= 1, name, value, "an int >= 1")
        _check(is_int(self.seed) and self.seed >= 0, "seed", self.seed, "an int >= 0")
        _check(self.n_iterations % self.episodes_per_update == 0, "n_iterations",
               self.n_iterations,
               f"a multiple of episodes_per_update = {self.episodes_per_update}")
        positive = ("learning_rate", "gamma", "clip_range", "max_grad_norm", "init_std")
        for name in (*positive, "gae_lambda", "ent_coef", "vf_coef"):
            value = getattr(self, name)
            _check(is_number(value), name, value, "a finite number")
            _check(value > 0 if name in positive else value >= 0, name, value,
                   "> 0" if name in positive else ">= 0")
        _check(0 < self.gamma <= 1, "gamma", self.gamma, "in (0, 1]")
        _check(self.gae_lambda <= 1, "gae_lambda", self.gae_lambda, "in [0, 1]")
        _check(isinstance(self.normalize_advantage, bool), "normalize_advantage",
               self.normalize_advantage, "a bool")
        arch = self.net_arch
        _check(isinstance(arch, list) and len(arch) > 0
               and all(is_int(n) and n >= 1 for n in arch),
               "net_arch", arch, "a non-empty list of ints >= 1")
        _check(self.observation in OBSERVATIONS, "observation", self.observation,
               f"one of {', '.join(OBSERVATIONS)}")
        _check(self.report in REPORTS, "report", self.report, f"one of {', '.join(REPORTS)}")

    @property
    def n_updates(self) -> int:
        """PPO updates in the whole search: n_iterations / episodes_per_update."""
        return self.n_iterations // self.episodes_per_update

    @classmethod
    def matching_cem(cls, cem_config, base: "PPOConfig | None" = None, **changes) -> "PPOConfig":
        """``base`` (default ``PPOConfig()``) with CEM's simulation budget and seed:
        n_iterations = CEM iterations x plans, updated every ``base.episodes_per_update``
        episodes or the largest divisor of the budget below it (so that every update
        sees as many episodes).

        >>> from cc_drake.planners import CEMConfig
        >>> PPOConfig.matching_cem(CEMConfig(n_plans=5, n_iterations=100)).n_iterations
        500
        >>> PPOConfig.matching_cem(CEMConfig(n_plans=2, n_iterations=3)).episodes_per_update
        3
        """
        n_iterations = int(cem_config.n_iterations) * int(cem_config.n_plans)
        base = cls() if base is None else base
        per_update = max(d for d in range(1, min(base.episodes_per_update, n_iterations) + 1)
                         if n_iterations % d == 0)
        return dataclasses.replace(base, **{"n_iterations": n_iterations,
                                            "episodes_per_update": per_update,
                                            "seed": int(cem_config.seed), **changes})

    def sb3_kwargs(self) -> dict[str, Any]:
        """Keyword arguments of ``stable_baselines3.PPO`` (besides policy and env)."""
        steps = HORIZON * self.episodes_per_update
        arch = list(self.net_arch)
        return dict(
            n_steps=steps, batch_size=steps, n_epochs=self.n_epochs, gamma=self.gamma,
            gae_lambda=self.gae_lambda, learning_rate=self.learning_rate,
            ent_coef=self.ent_coef, vf_coef=self.vf_coef, max_grad_norm=self.max_grad_norm,
            clip_range=self.clip_range, normalize_advantage=self.normalize_advantage,
            seed=self.seed, device="cpu", verbose=0,
            policy_kwargs=dict(net_arch=dict(pi=arch, vf=list(arch)),
                               log_std_init=math.log(self.init_std)),
        )


PPO_PRESETS: dict[str, PPOConfig] = {
    "paper": PPOConfig(
        n_iterations=500, episodes_per_update=1, n_epochs=4, learning_rate=5e-5,
        gamma=0.9995, gae_lambda=0.95, clip_range=0.2, ent_coef=0.0, vf_coef=0.5,
        max_grad_norm=10.0, normalize_advantage=False, net_arch=[256, 128], init_std=1.0,
        observation="batch", report="policy",
    ),
    "default": PPOConfig(),
}
"""Named configurations. A PPOConfig is mutable: take a copy with :func:`ppo_preset`."""


def ppo_preset(name: str, **changes) -> PPOConfig:
    """A copy of the preset ``name`` with ``changes`` (validated).

    >>> ppo_preset("paper", n_iterations=50).learning_rate
    5e-05
    >>> ppo_preset("fast")
    Traceback (most recent call last):
    ...
    ValueError: PPO preset 'fast' is unknown; choose one of paper, default
    """
    if name not in PPO_PRESETS:
        raise ValueError(f"PPO preset {name!r} is unknown; choose one of {', '.join(PPO_PRESETS)}")
    return dataclasses.replace(copy.deepcopy(PPO_PRESETS[name]), **changes)
