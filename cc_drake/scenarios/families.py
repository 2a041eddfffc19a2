"""The paper's scenario families RQ1–RQ5 (docs/design.md#scenarios) and a lookup by name.

Built-in names (stable; used by the experiment runner and the CLI):

=====================  ==========================================================
``rq1/F``              factor F over its full range: thirds (RQ1)
``rq2/F/C/K``          granularity chain C in {L, R}, level K >= 0; paper: 0..6
``rq3/F/J``            gap level J >= 0; paper: 0..4
``rq4/M/S``            main factor M as RQ1, secondary S balanced across groups (RQ4)
``rq5/CN``             causal clustering N in 1..6, shipped as ``data/rq5_CN.yaml``
=====================  ==========================================================

What each research question runs (:func:`scenarios_for`, in this order):

- rq1: ``rq1/F`` for every factor F (``FACTOR_NAMES`` order).
- rq2: per factor, the **F cell** ``rq1/F``, then chain L levels 1..6, then
  chain R levels 1..6 (13 cells). Level 0 of either chain has exactly the
  RQ1 ranges, so it is run once, as ``rq1/F``: it is level 0 of both chains
  and the paper's "F" row. ``rq2/F/L/0`` and ``rq2/F/R/0`` remain valid names
  of the same ranges.
- rq3: per factor, the F cell ``rq1/F`` (gap level 0 is also the RQ1 split),
  then gap levels 1..4 (5 cells).
- rq4: the paper's 18 (main, secondary) pairs, row by row.
- rq5: C1..C6.

Orientation: every family is built over a factor's range *as the paper writes
it*, from ``a`` to ``b``: [a, b] = the full range of docs/design.md#factors, except gravity,
which the paper writes from -1.0 (weak) to -11.5 (strong). So gravity's group 0
is [-1.0, -4.5] (stored as the range [-4.5, -1.0]: ranges are always
``[low, high]``), and its chain L refines the weak-gravity end, matching the
paper's tables.
"""

from __future__ import annotations

import functools
import numbers
import re
from collections.abc import Callable, Iterable
from importlib import resources

from cc_drake.factors import FACTOR_NAMES, FACTOR_RANGES
from cc_drake.scenarios.io import scenario_from_yaml
from cc_drake.scenarios.model import Cell, Group, Scenario, Secondary
from cc_drake.scenarios.validation import validate_scenario

RESEARCH_QUESTIONS: tuple[str, ...] = ("rq1", "rq2", "rq3", "rq4", "rq5")

PAPER_ENDS: dict[str, tuple[float, float]] = {
    **{factor: FACTOR_RANGES[factor] for factor in FACTOR_NAMES},
    "gravity": (-1.0, -11.5),
}
"""Each factor's range ``(a, b)`` in the paper's writing order (gravity reversed)."""

CHAINS: tuple[str, ...] = ("L", "R")
"""RQ2's granularity chains: refine the left (L) or the right (R) group."""
RQ2_LEVELS: tuple[int, ...] = tuple(range(7))
"""The granularity levels the paper ran, 0..6; its table reports level 6.
Level 0 (the RQ1 split, the same for both chains) is run as the F cell ``rq1/F``."""
RQ3_LEVELS: tuple[int, ...] = tuple(range(5))
"""The gap levels the paper ran, 0..4; its table reports level 4.
Level 0 (the RQ1 split) is run as the F cell ``rq1/F``."""

RQ4_PAIRS: tuple[tuple[str, str], ...] = tuple(
    (main, secondary)
    for main in FACTOR_NAMES
    for secondary in FACTOR_NAMES
    if main != secondary and {main, secondary} != {"mass", "gravity"}
)
"""(main, secondary) factor pairs of RQ4: the 18 cells of the paper's Tables 5–8,
all ordered pairs of distinct factors except (mass, gravity) and (gravity, mass)."""

RQ5_CLUSTERINGS: tuple[str, ...] = ("C1", "C2", "C3", "C4", "C5", "C6")

Interval = tuple[float, float]
"""An interval ``(start, end)`` in the paper's orientation (start may be > end)."""


def thirds(a: float, b: float) -> tuple[Interval, Interval]:
    """The RQ1 partition of [a, b]: two equal ranges with a gap of their size.

    >>> thirds(0.1, 1.0)
    ((0.1, 0.4), (0.7, 1.0))
    """
    third = (b - a) / 3.0
    return (a, a + third), (b - third, b)


def granularity_intervals(factor: str, chain: str, level: int) -> tuple[Interval, Interval]:
    """RQ2: level 0 is :func:`thirds` of the full range; level k+1 applies it
    to the left (chain "L") or right (chain "R") interval of level k.

    >>> [round(x, 4) for pair in granularity_intervals("mass", "L", 6) for x in pair]
    [0.01, 0.0102, 0.0104, 0.0107]
    """
    if chain not in CHAINS:
        raise ValueError(f"RQ2: chain = {chain!r} is invalid: must be one of {list(CHAINS)}")
    _check_level("RQ2", level)
    pair = thirds(*PAPER_ENDS[factor])
    for _ in range(level):
        pair = thirds(*pair[0 if chain == "L" else 1])
    return pair


def gap_intervals(factor: str, level: int) -> tuple[Interval, Interval]:
    """RQ3: over [a, b] of length l, level j has the gap g_j = l / (3·2^j) and
    the intervals [a, a + c_j], [b - c_j, b] with c_j = (l - g_j) / 2.

    >>> [round(x, 4) for pair in gap_intervals("mass", 4) for x in pair]
    [0.01, 0.2499, 0.2601, 0.5]
    """
    _check_level("RQ3", level)
    a, b = PAPER_ENDS[factor]
    length = b - a  # signed: negative for gravity
    gap = length / (3.0 * 2.0**level)
    half = (length - gap) / 2.0
    return (a, a + half), (b - half, b)


def _check_level(family: str, level: object) -> None:
    if isinstance(level, bool) or not isinstance(level, int) or level < 0:
        raise ValueError(f"{family}: level = {level!r} is invalid: must be an integer >= 0")


def _as_range(interval: Interval) -> list[float]:
    return [min(interval), max(interval)]


def _text(interval: Interval) -> str:
    return f"[{interval[0]:.6g}, {interval[1]:.6g}]"


def _two_group_scenario(
    *, name: str, what: str, factor: str, intervals: tuple[Interval, Interval]
) -> Scenario:
    scenario = Scenario(
        name=name,
        description=(
            f"{what}: {factor} in {_text(intervals[0])} (group 0) "
            f"vs {_text(intervals[1])} (group 1)"
        ),
        groups=[
            Group(cells=[Cell(ranges={factor: _as_range(interval)})]) for interval in intervals
        ],
    )
    validate_scenario(scenario)
    return scenario


def _check_factor(factor: str) -> None:
    if factor not in FACTOR_NAMES:
        raise ValueError(f"unknown factor {factor!r}; known: {list(FACTOR_NAMES)}")


def full_range_scenario(factor: str) -> Scenario:
    """RQ1: ``factor`` over its full range, split in thirds ("rq1/F")."""
    _check_factor(factor)
    return _two_group_scenario(
        name=f"rq1/{factor}",
        what="RQ1 full range",
        factor=factor,
        intervals=thirds(*PAPER_ENDS[factor]),
    )


def granularity_scenario(factor: str, chain: str, level: int) -> Scenario:
    """RQ2: level ``level`` of chain ``chain`` ("rq2/F/C/K")."""
    _check_factor(factor)
    return _two_group_scenario(
        name=f"rq2/{factor}/{chain}/{level}",
        what=f"RQ2 granularity, chain {chain}, level {level}",
        factor=factor,
        intervals=granularity_intervals(factor, chain, level),
    )


def gap_scenario(factor: str, level: int) -> Scenario:
    """RQ3: gap level ``level`` ("rq3/F/J")."""
    _check_factor(factor)
    return _two_group_scenario(
        name=f"rq3/{factor}/{level}",
        what=f"RQ3 gap, level {level}",
        factor=factor,
        intervals=gap_intervals(factor, level),
    )


def multiple_factor_scenario(main: str, secondary: str) -> Scenario:
    """RQ4: ``main`` as in RQ1, plus ``secondary`` from its two RQ1 ranges, split
    evenly within each group, the same values in both groups ("rq4/M/S"; the
    balancing is :func:`cc_drake.scenarios.draw_secondary`)."""
    _check_factor(main)
    _check_factor(secondary)
    if (main, secondary) not in RQ4_PAIRS:
        raise ValueError(
            f"RQ4: (main, secondary) = ({main!r}, {secondary!r}) is not a pair of the paper; "
            "the factors must differ and mass/gravity pairs were not run"
        )
    main_intervals = thirds(*PAPER_ENDS[main])
    secondary_intervals = thirds(*PAPER_ENDS[secondary])
    scenario = Scenario(
        name=f"rq4/{main}/{secondary}",
        description=(
            f"RQ4 multiple factors: {main} in {_text(main_intervals[0])} (group 0) vs "
            f"{_text(main_intervals[1])} (group 1); {secondary} in "
            f"{_text(secondary_intervals[0])} or {_text(secondary_intervals[1])}, "
            "balanced across the groups"
        ),
        groups=[Group(cells=[Cell(ranges={main: _as_range(i)})]) for i in main_intervals],
        secondary=Secondary(
            factor=secondary, ranges=[_as_range(interval) for interval in secondary_intervals]
        ),
    )
    validate_scenario(scenario)
    return scenario


@functools.cache
def _rq5_text(clustering: str) -> str:
    package = resources.files("cc_drake.scenarios") / "data"
    return (package / f"rq5_{clustering}.yaml").read_text(encoding="utf-8")


def causal_scenario(clustering: str) -> Scenario:
    """RQ5: clustering C1–C6 of the causal models M1, M2 ("rq5/CN"), read from
    the YAML file shipped in ``cc_drake/scenarios/data``."""
    if clustering not in RQ5_CLUSTERINGS:
        raise ValueError(f"RQ5: clustering = {clustering!r} is invalid: one of {RQ5_CLUSTERINGS}")
    return scenario_from_yaml(_rq5_text(clustering), source=f"data/rq5_{clustering}.yaml")


_NAME_PATTERNS: tuple[tuple[re.Pattern[str], Callable[..., Scenario]], ...] = (
    (re.compile(r"rq1/(\w+)"), full_range_scenario),
    (re.compile(r"rq2/(\w+)/([LR])/(\d+)"), granularity_scenario),
    (re.compile(r"rq3/(\w+)/(\d+)"), gap_scenario),
    (re.compile(r"rq4/(\w+)/(\w+)"), multiple_factor_scenario),
    (re.compile(r"rq5/(C\d)"), causal_scenario),
)


def is_builtin_name(name: str) -> bool:
    """Whether ``name`` has the form of a built-in scenario name."""
    return any(pattern.fullmatch(name) for pattern, _ in _NAME_PATTERNS)


def get_scenario(name: str) -> Scenario:
    """The built-in scenario called ``name`` (a fresh, validated copy).

    >>> get_scenario("rq1/lateral_friction").groups[1].cells[0].ranges
    {'lateral_friction': [0.7, 1.0]}
    >>> get_scenario("rq2/gravity/L/6").groups[0].cells[0].ranges["gravity"][1]
    -1.0

    Raises:
        ValueError: an unknown name, factor, chain, level or pair.
    """
    for pattern, build in _NAME_PATTERNS:
        match = pattern.fullmatch(name)
        if match:
            arguments = [int(part) if part.isdigit() else part for part in match.groups()]
            return build(*arguments)
    raise ValueError(
        f"unknown scenario name {name!r}; names look like rq1/mass, rq2/mass/L/6, "
        "rq3/mass/4, rq4/mass/size (main/secondary), rq5/C1, or give a YAML file"
    )


def _builtin_names() -> list[str]:
    """Every built-in name at the paper's levels, level-0 aliases included."""
    return [
        *(f"rq1/{f}" for f in FACTOR_NAMES),
        *(f"rq2/{f}/{c}/{k}" for f in FACTOR_NAMES for c in CHAINS for k in RQ2_LEVELS),
        *(f"rq3/{f}/{j}" for f in FACTOR_NAMES for j in RQ3_LEVELS),
        *(f"rq4/{main}/{secondary}" for main, secondary in RQ4_PAIRS),
        *(f"rq5/{clustering}" for clustering in RQ5_CLUSTERINGS),
    ]


def _chosen_levels(rq: str, levels: Iterable[int] | None) -> set[int]:
    allowed = {"rq2": RQ2_LEVELS, "rq3": RQ3_LEVELS}.get(rq)
    if levels is None:
        return set(allowed or ())
    if allowed is None:
        raise ValueError(f"{rq}: levels = {levels!r} is invalid: only rq2 and rq3 have levels")
    if isinstance(levels, (str, bytes)) or not isinstance(levels, Iterable):
        raise ValueError(
            f"{rq}: levels = {levels!r} is invalid: give a list of levels, e.g. [0, 6]"
        )
    chosen = list(levels)
    if not chosen:
        raise ValueError(f"{rq}: levels = {chosen!r} is invalid: give at least one level")
    for level in chosen:
        if isinstance(level, bool) or not isinstance(level, numbers.Integral):
            raise ValueError(f"{rq}: level {level!r} is invalid: levels are integers")
        if level not in allowed:
            raise ValueError(
                f"{rq}: level {level!r} is invalid: the paper ran levels "
                f"{allowed[0]}..{allowed[-1]} (0 is the F cell rq1/<factor>)"
            )
    return {int(level) for level in chosen}


def _chosen_chains(rq: str, chains: Iterable[str] | None) -> set[str]:
    if chains is None:
        return set(CHAINS) if rq == "rq2" else set()
    if rq != "rq2":
        raise ValueError(f"{rq}: chains = {chains!r} is invalid: only rq2 has chains")
    if isinstance(chains, (str, bytes)) or not isinstance(chains, Iterable):
        raise ValueError(f"rq2: chains = {chains!r} is invalid: give a list of chains, e.g. ['L']")
    chosen = list(chains)
    if not chosen:
        raise ValueError(f"rq2: chains = {chosen!r} is invalid: give at least one chain")
    for chain in chosen:
        if chain not in CHAINS:
            raise ValueError(f"rq2: chain {chain!r} is invalid: must be one of {list(CHAINS)}")
    return set(chosen)


def _factor_cells(rq: str, factor: str, levels: set[int], chains: set[str]) -> list[str]:
    """The cells of one factor: the F cell (level 0) first, then the levels."""
    names = [f"rq1/{factor}"] if 0 in levels else []
    if rq == "rq2":
        names += [
            f"rq2/{factor}/{chain}/{level}"
            for chain in CHAINS
            if chain in chains
            for level in RQ2_LEVELS[1:]
            if level in levels
        ]
    else:
        names += [f"rq3/{factor}/{level}" for level in RQ3_LEVELS[1:] if level in levels]
    return names


def scenario_names(
    rq: str | None = None,
    factor: str | None = None,
    *,
    levels: Iterable[int] | None = None,
    chains: Iterable[str] | None = None,
) -> list[str]:
    """The names :func:`scenarios_for` runs, in its order (same arguments).

    Without ``rq``: every built-in name at the paper's levels, for listing
    (``cc-drake dag --list``), including the level-0 names ``rq2/F/C/0`` and
    ``rq3/F/0`` that :func:`scenarios_for` runs as ``rq1/F``.

    >>> scenario_names("rq3", "mass")
    ['rq1/mass', 'rq3/mass/1', 'rq3/mass/2', 'rq3/mass/3', 'rq3/mass/4']
    >>> scenario_names("rq2", "size", levels=[6, 0], chains=["R"])
    ['rq1/size', 'rq2/size/R/6']

    Raises:
        ValueError: an unknown rq, factor, level or chain, or levels/chains
            for a research question without them; the message names the value.
    """
    if rq is None:
        if factor is not None or levels is not None or chains is not None:
            raise ValueError(
                f"scenario_names: factor = {factor!r}, levels = {levels!r}, chains = "
                f"{chains!r} is invalid without rq: give rq too"
            )
        return _builtin_names()
    if rq not in RESEARCH_QUESTIONS:
        raise ValueError(f"rq = {rq!r} is invalid: must be one of {list(RESEARCH_QUESTIONS)}")
    if factor is not None:
        _check_factor(factor)
        if rq == "rq5":
            raise ValueError("rq5: factor is invalid: the clusterings have no single main factor")
    chosen_levels = _chosen_levels(rq, levels)
    chosen_chains = _chosen_chains(rq, chains)
    factors = FACTOR_NAMES if factor is None else (factor,)
    if rq == "rq1":
        return [f"rq1/{f}" for f in factors]
    if rq in ("rq2", "rq3"):
        return [
            name for f in factors for name in _factor_cells(rq, f, chosen_levels, chosen_chains)
        ]
    if rq == "rq4":
        return [f"rq4/{m}/{s}" for m, s in RQ4_PAIRS if m in factors]
    return [f"rq5/{clustering}" for clustering in RQ5_CLUSTERINGS]


def scenarios_for(
    rq: str,
    factor: str | None = None,
    *,
    levels: Iterable[int] | None = None,
    chains: Iterable[str] | None = None,
) -> list[Scenario]:
    """Every cell the paper ran for one research question, for the experiment runner.

    Args:
        rq: "rq1" .. "rq5".
        factor: keep only the cells whose main factor is this one (not for
            rq5, whose clusterings have no single main factor).
        levels: rq2/rq3 only: a subset of the paper's levels (rq2: 0..6,
            rq3: 0..4), in any order; 0 selects the F cell ``rq1/<factor>``.
            Default: all of them.
        chains: rq2 only: a subset of ("L", "R"). Default: both. The F cell
            is level 0 of both chains, so ``levels`` alone decides it.

    Returns:
        Fresh, validated scenarios in the paper's order, as
        :func:`scenario_names` lists them: factor (``FACTOR_NAMES``) first,
        then the F cell, chain L levels 1..6, chain R levels 1..6 (rq2); the
        F cell, gap levels 1..4 (rq3); the secondary factor (rq4).

    >>> [s.name for s in scenarios_for("rq2", "mass", levels=[0, 6])]
    ['rq1/mass', 'rq2/mass/L/6', 'rq2/mass/R/6']

    Raises:
        ValueError: as :func:`scenario_names`.
    """
    if rq is None:
        raise ValueError(
            f"scenarios_for: rq = None is invalid: give one of {list(RESEARCH_QUESTIONS)}"
        )
    names = scenario_names(rq, factor, levels=levels, chains=chains)
    return [get_scenario(name) for name in names]
