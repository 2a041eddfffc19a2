"""The settings of a plan tree: factor, depth, interval, nuisance, budget, seed.

A :class:`TreeConfig` is plain data written to ``DIR/config.yaml`` and compared with
the config of a resumed build (everything in it can change the tree). The CEM budget
and the scorer are the library's own :class:`cc_drake.planners.CEMConfig` (its seed is
derived per node) and :class:`cc_drake.scoring.ScorerConfig`; profiles are the experiment
profiles' plans, iterations and objects (:func:`cc_drake.experiment.profile_config`), so
``--profile quick`` means the same search in both commands.

Nuisance factors: ``nuisance`` maps other factors to a ``[low, high]`` range they are
drawn from, uniformly and independently for every object (empty: they stay at their
defaults). :func:`default_nuisance` is RQ4's choice: every other factor over its full
range, except the (mass, gravity) pair that RQ4 leaves out.

The YAML is written with ``yaml.safe_dump`` of :meth:`TreeConfig.to_dict`, as the
node scenarios, which are the scenario layer's own dataclasses, are written with Drake's
typed YAML.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from cc_drake.checks import is_int
from cc_drake.experiment.config import PROFILES, profile_config
from cc_drake.factors import FACTOR_NAMES, FACTOR_RANGES, FACTOR_UNITS
from cc_drake.planners.cem.config import CEMConfig
from cc_drake.scoring.config import ScorerConfig

__all__ = ["MAX_DEPTH", "TreeConfig", "check_value", "default_nuisance", "resolve_tree_config"]

MAX_DEPTH = 10
"""The deepest tree accepted (1023 nodes): deeper intervals are below what any
budget here can separate."""


def _fail(message: str) -> None:
    raise ValueError(message)


def _check_factor(factor: Any) -> str:
    if factor not in FACTOR_NAMES:
        _fail(f"factor {factor!r} is unknown; choose one of {', '.join(FACTOR_NAMES)}")
    return factor


def _check_range(name: str, values: Any, what: str) -> tuple[float, float]:
    """``[low, high]`` inside the factor's full range, low < high."""
    full_low, full_high = FACTOR_RANGES[name]
    try:
        low, high = (float(v) for v in values)
    except (TypeError, ValueError):
        _fail(f"{what} {values!r} is invalid: must be two numbers [low, high]")
    if not (math.isfinite(low) and math.isfinite(high) and low < high):
        _fail(f"{what} {[low, high]} is invalid: must be finite with low < high")
    if low < full_low or high > full_high:
        _fail(f"{what} {[low, high]} is outside the full range of {name} "
              f"[{full_low:g}, {full_high:g}]")
    return low, high


def check_value(factor: str, value: Any, interval: tuple[float, float] | None = None) -> float:
    """``value`` as a float inside ``interval`` (default: the factor's full range);
    ValueError naming the factor, the value and the range otherwise.

    >>> check_value("mass", 0.23)
    0.23
    >>> check_value("mass", 0.7)
    Traceback (most recent call last):
    ...
    ValueError: mass = 0.7 kg is outside the range [0.01, 0.5] kg
    """
    low, high = FACTOR_RANGES[_check_factor(factor)] if interval is None else interval
    unit = f" {FACTOR_UNITS[factor]}" if FACTOR_UNITS[factor] else ""
    try:
        number = float(value)
    except (TypeError, ValueError):
        _fail(f"{factor} = {value!r} is invalid: must be a number")
    if not (math.isfinite(number) and low <= number <= high):
        _fail(f"{factor} = {value!r}{unit} is outside the range [{low:g}, {high:g}]{unit}")
    return number


def default_nuisance(factor: str) -> dict[str, tuple[float, float]]:
    """RQ4's nuisance for ``factor``: every other factor over its full range, except
    gravity for mass and mass for gravity (RQ4 leaves that pair out).

    >>> sorted(default_nuisance("mass"))
    ['lateral_friction', 'size', 'spinning_friction']
    """
    from cc_drake.scenarios import RQ4_PAIRS

    _check_factor(factor)
    return {other: FACTOR_RANGES[other] for main, other in RQ4_PAIRS if main == factor}


@dataclass(frozen=True)
class TreeConfig:
    """One plan tree.

    factor: the factor estimated. depth: decisions from root to leaf (2**depth leaf
    intervals, 2**depth - 1 nodes). interval: the root's ``(low, high)``. gap: the
    fraction of a node's width left out between its two halves *during the search*
    (0: adjacent halves, the default; assignment always covers the whole node).
    nuisance: other factors drawn per object from ``(low, high)``. objects: objects per
    half in the fit set and in the eval set of every node's search. references: new
    objects per half the node's plan is run on after the search, added to its
    references (0: only the search's objects). seed: the build's
    seed (node seeds derive from it and the node's id). assignment: how a node assigns
    a new trajectory, "auto" (the default), "nearest", "threshold" or "medoids" (see
    :mod:`cc_drake.estimation.node`).
    """

    factor: str = "mass"
    depth: int = 3
    interval: tuple[float, float] = (0.01, 0.5)
    gap: float = 0.0
    nuisance: dict[str, tuple[float, float]] = field(default_factory=dict)
    profile: str = "quick"
    objects: int = 5
    references: int = 10
    seed: int = 0
    assignment: str = "auto"
    search: CEMConfig = field(default_factory=CEMConfig)
    scorer: ScorerConfig = field(default_factory=ScorerConfig)

    def __post_init__(self) -> None:
        _check_factor(self.factor)
        if not (is_int(self.depth) and 1 <= self.depth <= MAX_DEPTH):
            _fail(f"depth {self.depth!r} is invalid: must be an integer from 1 to {MAX_DEPTH}")
        object.__setattr__(self, "interval",
                           _check_range(self.factor, self.interval, f"{self.factor} interval"))
        if not (isinstance(self.gap, float | int) and 0.0 <= self.gap < 1.0):
            _fail(f"gap {self.gap!r} is invalid: must be in [0, 1)")
        nuisance = {}
        for name in sorted(self.nuisance):
            if name not in FACTOR_NAMES or name == self.factor:
                _fail(f"nuisance factor {name!r} is invalid: must be a factor other than "
                      f"{self.factor} ({', '.join(FACTOR_NAMES)})")
            nuisance[name] = _check_range(name, self.nuisance[name], f"nuisance {name} range")
        object.__setattr__(self, "nuisance", nuisance)
        from cc_drake.estimation.node import ASSIGNMENTS

        if self.assignment not in ASSIGNMENTS:
            _fail(f"assignment {self.assignment!r} is unknown; choose one of "
                  f"{', '.join(ASSIGNMENTS)}")
        if self.profile not in PROFILES:
            _fail(f"profile {self.profile!r} is unknown; choose one of {', '.join(PROFILES)}")
        if not (is_int(self.objects) and self.objects >= 2):
            _fail(f"objects {self.objects!r} is invalid: must be an integer >= 2 per half")
        if not (is_int(self.references) and self.references >= 0):
            _fail(f"references {self.references!r} is invalid: must be an integer >= 0")
        if not (is_int(self.seed) and self.seed >= 0):
            _fail(f"seed {self.seed!r} is invalid: must be an integer >= 0")
        self.search.validate()
        self.scorer.validate()

    @property
    def n_nodes(self) -> int:
        return 2**self.depth - 1

    def to_dict(self) -> dict[str, Any]:
        """Plain data (lists, not tuples) for YAML; :meth:`from_dict` inverts it."""
        data = dataclasses.asdict(self)
        data["interval"] = list(self.interval)
        data["nuisance"] = {k: list(v) for k, v in self.nuisance.items()}
        return data

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> TreeConfig:
        data = dict(data)
        try:
            data["search"] = CEMConfig(**data.get("search", {}))
            data["scorer"] = ScorerConfig(**data.get("scorer", {}))
            data["interval"] = tuple(data["interval"])
            return cls(**data)
        except (TypeError, KeyError) as error:
            raise ValueError(f"tree config: {error}") from None


def resolve_tree_config(
    *,
    factor: str,
    depth: int,
    profile: str = "quick",
    nuisance: bool | Mapping[str, tuple[float, float]] = False,
    interval: tuple[float, float] | None = None,
    gap: float = 0.0,
    seed: int = 0,
    assignment: str = "auto",
    n_iterations: int | None = None,
    n_plans: int | None = None,
    objects: int | None = None,
    references: int = 10,
) -> TreeConfig:
    """The config of a profile with optional overrides (the command line's options).

    nuisance: True for :func:`default_nuisance`, a mapping for explicit ranges, False
    for none. Raises ValueError on any invalid value, naming it.
    """
    if profile not in PROFILES:
        _fail(f"profile {profile!r} is unknown; choose one of {', '.join(PROFILES)}")
    _check_factor(factor)
    base = profile_config(profile)
    for name, value in (("iterations", n_iterations), ("plans", n_plans), ("objects", objects)):
        if value is not None and not (is_int(value) and value >= 1):
            _fail(f"{name} {value!r} is invalid: must be an integer >= 1")
    if nuisance is True:
        nuisance = default_nuisance(factor)
    search = CEMConfig(
        n_plans=base.cem.n_plans if n_plans is None else n_plans,
        n_iterations=base.cem.n_iterations if n_iterations is None else n_iterations,
    )
    return TreeConfig(
        factor=factor, depth=depth, profile=profile, seed=seed, gap=gap, search=search,
        assignment=assignment,
        interval=FACTOR_RANGES[factor] if interval is None else interval,
        nuisance=dict(nuisance or {}),
        objects=base.objects.fit[0] if objects is None else objects, references=references,
    )
