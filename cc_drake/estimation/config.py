"""The settings of a plan tree: factor, depth, interval, nuisance, budget, seed, scene.

A :class:`TreeConfig` is plain data, made of the library's own config types: the CEM
budget (:class:`cc_drake.planners.CEMConfig`; its seed is derived per node), the scorer
(:class:`cc_drake.scoring.ScorerConfig`) and the scene every episode of the tree is
simulated in (:class:`cc_drake.scene.SceneConfig`: its nodes' searches, references and
every estimate). It is written to ``DIR/config.yaml`` with Drake's typed YAML and
compared with the config of a resumed build: everything in it can change the tree, the
scene included. Profiles are the experiment profiles' plans, iterations, objects and
scene (:func:`cc_drake.experiment.profile_config`), so ``--profile quick`` means the same
search in both commands.

Nuisance factors: ``nuisance`` maps other factors to a ``[low, high]`` range they are
drawn from, uniformly and independently for every object (empty: they stay at their
defaults). :func:`default_nuisance` is RQ4's choice: every other factor over its full
range, except the (mass, gravity) pair that RQ4 leaves out.

This module deliberately does not use ``from __future__ import annotations``: Drake's
``yaml_load_typed`` reads the field types from the class.
"""

import copy
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, Optional, Union

from cc_drake.checks import is_int
from cc_drake.experiment.config import PROFILES, profile_config
from cc_drake.factors import FACTOR_NAMES, FACTOR_RANGES, FACTOR_UNITS
from cc_drake.planners.cem.config import CEMConfig
from cc_drake.scene.config import SceneConfig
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


def _check_range(name: str, values: Any, what: str) -> list[float]:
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
    return [low, high]


def check_value(factor: str, value: Any,
                interval: Optional[tuple[float, float]] = None) -> float:  # noqa: UP045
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


@dataclass
class TreeConfig:
    """One plan tree.

    factor: the factor estimated. depth: decisions from root to leaf (2**depth leaf
    intervals, 2**depth - 1 nodes). interval: the root's ``[low, high]``. gap: the
    fraction of a node's width left out between its two halves *during the search*
    (0: adjacent halves, the default; assignment always covers the whole node).
    nuisance: other factors drawn per object from ``[low, high]``. objects: objects per
    half in the fit set and in the eval set of every node's search. references: new
    objects per half the node's plan is run on after the search, added to its
    references (0: only the search's objects). seed: the build's
    seed (node seeds derive from it and the node's id). assignment: how a node assigns
    a new trajectory, "auto" (the default), "nearest", "threshold" or "medoids" (see
    :mod:`cc_drake.estimation.node`). search: CEM's budget per node. scorer: how a
    node's plans are scored and its q_M fitted. scene: how every episode of the tree is
    simulated.
    """

    factor: str = "mass"
    depth: int = 3
    interval: list[float] = field(default_factory=lambda: list(FACTOR_RANGES["mass"]))
    gap: float = 0.0
    nuisance: dict[str, list[float]] = field(default_factory=dict)
    profile: str = "quick"
    objects: int = 5
    references: int = 10
    seed: int = 0
    assignment: str = "auto"
    search: CEMConfig = field(default_factory=CEMConfig)
    scorer: ScorerConfig = field(default_factory=ScorerConfig)
    scene: SceneConfig = field(default_factory=SceneConfig)

    def __post_init__(self) -> None:
        self.validate()

    def validate(self) -> None:
        """ValueError naming the first invalid setting; the interval and the nuisance
        ranges become ``[low, high]`` lists of floats, the nuisance sorted by name (run
        it again after changing fields; a typed-YAML load does)."""
        _check_factor(self.factor)
        if not (is_int(self.depth) and 1 <= self.depth <= MAX_DEPTH):
            _fail(f"depth {self.depth!r} is invalid: must be an integer from 1 to {MAX_DEPTH}")
        self.interval = _check_range(self.factor, self.interval, f"{self.factor} interval")
        if not (isinstance(self.gap, float | int) and 0.0 <= self.gap < 1.0):
            _fail(f"gap {self.gap!r} is invalid: must be in [0, 1)")
        nuisance = {}
        for name in sorted(self.nuisance):
            if name not in FACTOR_NAMES or name == self.factor:
                _fail(f"nuisance factor {name!r} is invalid: must be a factor other than "
                      f"{self.factor} ({', '.join(FACTOR_NAMES)})")
            nuisance[name] = _check_range(name, self.nuisance[name], f"nuisance {name} range")
        self.nuisance = nuisance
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
        for name in ("search", "scorer", "scene"):
            try:
                getattr(self, name).validate()
            except ValueError as error:
                raise ValueError(f"{name}: {error}") from None

    @property
    def n_nodes(self) -> int:
        return 2**self.depth - 1

    def to_yaml(self) -> str:
        """The config as Drake's typed YAML (``config.yaml``)."""
        from pydrake.common.yaml import yaml_dump_typed

        return yaml_dump_typed(self)

    def to_dict(self) -> dict[str, Any]:
        """Plain data (the YAML's mapping), for comparing two configs."""
        import yaml

        return yaml.safe_load(self.to_yaml())


def resolve_tree_config(
    *,
    factor: str,
    depth: int,
    profile: str = "quick",
    nuisance: Union[bool, Mapping[str, tuple[float, float]]] = False,  # noqa: UP007
    interval: Optional[tuple[float, float]] = None,  # noqa: UP045
    gap: float = 0.0,
    seed: int = 0,
    assignment: str = "auto",
    n_iterations: Optional[int] = None,  # noqa: UP045
    n_plans: Optional[int] = None,  # noqa: UP045
    objects: Optional[int] = None,  # noqa: UP045
    references: int = 10,
    scene: Optional[SceneConfig] = None,  # noqa: UP045
) -> TreeConfig:
    """The config of a profile with optional overrides (the command line's options).

    nuisance: True for :func:`default_nuisance`, a mapping for explicit ranges, False
    for none. scene: the scene (a copy is kept; default: the profile's). Raises
    ValueError on any invalid value, naming it.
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
        scene=base.scene if scene is None else copy.deepcopy(scene),
    )
