"""What an identifier is built from: the design of its pushes, the budget, the seed.

An :class:`IdentifyConfig` is plain data, written as ``config.yaml`` into the build
folder with Drake's typed YAML (:meth:`IdentifyConfig.to_yaml`) and read back with
:func:`cc_drake.typed_yaml.load_typed`; a folder holding another config is refused, naming
the fields that differ. The profiles are data too: ``profiles/<profile>.yaml`` in this
package, the keys each sets laid over the defaults (:func:`resolve_identify_config`).

This module deliberately does not use ``from __future__ import annotations``: Drake's
``yaml_load_typed`` reads the field types from the class.

The simulation budget is counted in episodes and shared by the design and the training
set: a ``cem`` design spends ``design_episodes`` on its searches, an ``info`` design on
its candidates' pool (``info_candidates x info_cubes``), and each trains on
``(budget - design_episodes) // pushes`` cubes; a ``random`` design trains on
``budget // pushes`` cubes. So the designs are compared at equal budget.
"""

import dataclasses
from typing import Any, Optional

from cc_drake.checks import is_int
from cc_drake.factors import FACTOR_NAMES
from cc_drake.typed_yaml import load_profile

__all__ = ["DESIGNS", "ESTIMATORS", "PROFILES", "IdentifyConfig", "resolve_identify_config"]

DESIGNS = ("random", "cem", "info")
"""K random plans; one CEM search per factor (RQ1's); or K of ``info_candidates`` random
plans chosen greedily for the information they add (:mod:`cc_drake.identify.information`)."""
ESTIMATORS = ("nsf", "maf")
"""sbi's density estimators offered (a neural spline flow, a masked autoregressive flow)."""
PROFILES = ("quick", "default")
"""The budget presets, one ``profiles/<name>.yaml`` each: ``quick`` is a smoke build of
seconds of simulation for a random design, ``default`` the measured build of
docs/identify.md."""

MAX_PUSHES = len(FACTOR_NAMES)
"""At most one push per factor: the cem design searches one plan per factor."""


@dataclasses.dataclass
class IdentifyConfig:
    """How an identifier is built.

    Attributes:
        pushes: K, the plans run on every cube (one episode each), 1..5.
        design: ``random`` or ``cem`` (:data:`DESIGNS`).
        profile: the name of the budget preset it came from.
        budget: simulation episodes for the design and the training set together.
        seed: every random draw of the build derives from it.
        cem_plans, cem_iterations, cem_objects: the cem design's search per factor: plans
            per iteration, iterations, objects per group in the fit and in the eval set.
        info_candidates, info_cubes: the info design's candidate plans and the pool of
            cubes (drawn from the prior) each candidate is simulated on.
        estimator: sbi's density estimator, ``nsf`` or ``maf``.
        chunk: training cubes simulated (and saved) together.
    """

    pushes: int = 3
    design: str = "random"
    profile: str = "default"
    budget: int = 900
    seed: int = 0
    cem_plans: int = 3
    cem_iterations: int = 2
    cem_objects: int = 3
    info_candidates: int = 8
    info_cubes: int = 32
    estimator: str = "nsf"
    chunk: int = 50

    def __post_init__(self) -> None:
        self.validate()

    def validate(self) -> None:
        """ValueError naming the first invalid field (run it again after changing fields;
        a typed-YAML load does)."""
        _check_int("pushes", self.pushes, 1, MAX_PUSHES)
        if self.design not in DESIGNS:
            raise ValueError(f"design {self.design!r} is unknown; choose one of "
                             f"{', '.join(DESIGNS)}")
        if self.profile not in PROFILES:
            raise ValueError(f"profile {self.profile!r} is unknown; choose one of "
                             f"{', '.join(PROFILES)}")
        if self.estimator not in ESTIMATORS:
            raise ValueError(f"estimator {self.estimator!r} is unknown; choose one of "
                             f"{', '.join(ESTIMATORS)}")
        _check_int("seed", self.seed, 0)
        for name in ("cem_plans", "cem_iterations", "cem_objects", "chunk"):
            _check_int(name, getattr(self, name), 1)
        _check_int("info_candidates", self.info_candidates, 1)
        _check_int("info_cubes", self.info_cubes, 10)  # 5-fold cross-validation
        if self.design == "info" and self.info_candidates < self.pushes:
            raise ValueError(f"info_candidates {self.info_candidates} is invalid: the info "
                             f"design chooses {self.pushes} pushes among them")
        _check_int("budget", self.budget, 1)
        if self.train_cubes < 20:
            raise ValueError(
                f"budget {self.budget} is too small: the {self.design} design leaves "
                f"{self.train_cubes} training cubes of {self.pushes} pushes (at least 20 "
                f"needed; the design itself spends {self.design_episodes} episodes)")

    @property
    def searched_factors(self) -> tuple[str, ...]:
        """The factors the cem design searches a plan for, one per push, in order."""
        return FACTOR_NAMES[: self.pushes] if self.design == "cem" else ()

    @property
    def search_episodes_per_factor(self) -> int:
        """CEM's plans on 4 x cem_objects objects, plus the best plan's rerun on them."""
        objects = 4 * self.cem_objects
        return self.cem_iterations * self.cem_plans * objects + objects

    @property
    def design_episodes(self) -> int:
        if self.design == "info":
            return self.info_candidates * self.info_cubes
        return len(self.searched_factors) * self.search_episodes_per_factor

    @property
    def train_cubes(self) -> int:
        return (self.budget - self.design_episodes) // self.pushes

    def to_yaml(self) -> str:
        """The config as Drake's typed YAML (``config.yaml``)."""
        from pydrake.common.yaml import yaml_dump_typed

        return yaml_dump_typed(self)

    def to_dict(self) -> dict[str, Any]:
        """Plain data, for comparing two configs and for JSON."""
        return dataclasses.asdict(self)


def _check_int(name: str, value: Any, low: int, high: Optional[int] = None) -> None:  # noqa: UP045
    if not is_int(value) or value < low or (high is not None and value > high):
        bound = f"in {low}..{high}" if high is not None else f">= {low}"
        raise ValueError(f"{name} {value!r} is invalid: must be an integer {bound}")


def resolve_identify_config(*, pushes: int = 3, design: str = "random",
                            profile: str = "default", seed: int = 0,
                            budget: Optional[int] = None,  # noqa: UP045
                            **overrides: Any) -> IdentifyConfig:
    """The config of a profile (``quick`` or ``default``), with optional overrides.

    >>> resolve_identify_config(pushes=3, design="random").train_cubes
    300
    >>> resolve_identify_config(pushes=3, design="cem").train_cubes
    216
    >>> resolve_identify_config(pushes=3, design="info").train_cubes
    214
    """
    if profile not in PROFILES:
        raise ValueError(f"profile {profile!r} is unknown; choose one of {', '.join(PROFILES)}")
    fields = {k: v for k, v in overrides.items() if v is not None}
    if budget is not None:
        fields["budget"] = budget
    base = load_profile("cc_drake.identify", profile, schema=IdentifyConfig)
    return dataclasses.replace(base, pushes=pushes, design=design, profile=profile, seed=seed,
                               **fields)
