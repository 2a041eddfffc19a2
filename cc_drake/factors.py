"""The five causal factors of the cube scene (docs/design.md#factors).

A :class:`Factors` value is one intervention ``do(h = h')``: the physical
parameters of one copy of the scene. It is validated on construction, so an
invalid value fails here, with the factor's name, and never later inside a
Drake simulation (Drake accepts a zero mass until ``AdvanceTo`` fails, and
silently lets a cube fall through the table under some settings).
"""

from __future__ import annotations

import dataclasses
import math

FACTOR_NAMES: tuple[str, ...] = (
    "mass",
    "size",
    "lateral_friction",
    "spinning_friction",
    "gravity",
)
"""The factor names, in the paper's order."""

FACTOR_RANGES: dict[str, tuple[float, float]] = {
    "mass": (0.01, 0.5),
    "size": (0.05, 0.1),
    "lateral_friction": (0.1, 1.0),
    "spinning_friction": (0.001, 1.0),
    "gravity": (-11.5, -1.0),
}
"""The full range ``(low, high)`` of each factor (docs/design.md#factors), low < high."""

FACTOR_UNITS: dict[str, str] = {
    "mass": "kg",
    "size": "m",
    "lateral_friction": "",
    "spinning_friction": "",
    "gravity": "m/s²",
}

# Physical limits beyond the experiment ranges: what the scene can hold.
# A cube larger than ~0.2 m does not fit under the fingers; a gravity
# stronger than -30 m/s² crushes the 0.36 N·m fingers into the table.
MAX_LATERAL_FRICTION = 4.0
"""The largest cube coefficient the scene can represent (exclusive): Bullet gives the
cube-table pair 0.5·mu, and Drake's pair rule 2·a·b/(a + b) against the table's 1.0
reaches 2 only as the cube's own coefficient goes to infinity (cc_drake.scene.friction)."""

_PHYSICAL_LIMITS: dict[str, tuple[float, float]] = {
    "mass": (0.0, 10.0),  # exclusive low
    "size": (0.0, 0.2),  # exclusive low
    "lateral_friction": (0.0, MAX_LATERAL_FRICTION),  # inclusive low, exclusive high
    "spinning_friction": (0.0, 10.0),  # inclusive low
    "gravity": (-30.0, 0.0),  # exclusive high
}


@dataclasses.dataclass(frozen=True)
class Factors:
    """The causal factors of one cube (docs/design.md#factors), SI units.

    Attributes:
        mass: cube mass in kg, > 0.
        size: cube edge length in m, in (0, 0.2].
        lateral_friction: the cube's own Bullet friction coefficient, as in the
            paper's system, in [0, 4): Bullet multiplies it with the partner's
            (table, arena and finger links: 0.5), so the cube slides on the table
            with 0.5 · ``lateral_friction``.
        spinning_friction: the cube's own Bullet spinning (torsional) friction
            coefficient, in m, >= 0: Bullet combines it as 0.5 · ``spinning_friction``
            with every partner, and the torque about a contact normal is at most
            that times the contact's normal force.
        gravity: z component of gravity in m/s², < 0 (acts on the robot too).

    >>> Factors(mass=0.1).mass
    0.1
    >>> Factors(mass=0.0)
    Traceback (most recent call last):
    ...
    ValueError: Factors: mass = 0.0 is invalid: must be > 0 and <= 10 kg
    """

    mass: float = 0.25
    size: float = 0.075
    lateral_friction: float = 1.0
    spinning_friction: float = 0.001
    gravity: float = -9.81

    def __post_init__(self) -> None:
        for name in FACTOR_NAMES:
            value = getattr(self, name)
            if isinstance(value, bool):
                raise ValueError(f"Factors: {name} = {value!r} is invalid: must be a number")
            if not isinstance(value, (int, float)):
                try:
                    value = float(value)
                except (TypeError, ValueError):
                    raise ValueError(
                        f"Factors: {name} = {value!r} is invalid: must be a number"
                    ) from None
            value = float(value)
            object.__setattr__(self, name, value)
            _check(name, value)

    def replace(self, **changes: float) -> Factors:
        """A copy with some factors changed (validated).

        >>> Factors().replace(size=0.05).size
        0.05
        """
        unknown = set(changes) - set(FACTOR_NAMES)
        if unknown:
            raise ValueError(
                f"Factors: unknown factor(s) {sorted(unknown)}; "
                f"known: {list(FACTOR_NAMES)}"
            )
        return dataclasses.replace(self, **changes)

    def as_dict(self) -> dict[str, float]:
        """The factors as a plain ``{name: value}`` dict."""
        return {name: getattr(self, name) for name in FACTOR_NAMES}


def _check(name: str, value: float) -> None:
    low, high = _PHYSICAL_LIMITS[name]
    unit = FACTOR_UNITS[name]
    unit_text = f" {unit}" if unit else ""
    if not math.isfinite(value):
        raise ValueError(f"Factors: {name} = {value!r} is invalid: must be finite")
    if name in ("mass", "size"):
        ok, rule = low < value <= high, f"> 0 and <= {high:g}{unit_text}"
    elif name == "gravity":
        ok, rule = low <= value < high, f"< 0 and >= {low:g}{unit_text}"
    elif name == "lateral_friction":
        ok, rule = low <= value < high, f">= 0 and < {high:g} (the scene can not represent more)"
    else:
        ok, rule = low <= value <= high, f">= 0 and <= {high:g}"
    if not ok:
        raise ValueError(f"Factors: {name} = {value!r} is invalid: must be {rule}")
