"""Friction as the paper's system defines it: Bullet's pair rules, met in Drake exactly.

In the original (CausalWorld on PyBullet) the ``lateral_friction`` and
``spinning_friction`` factors are the *cube's own* Bullet coefficients. Bullet combines
two bodies' coefficients per contact (``btManifoldResult``):

- lateral: the product, mu_AB = mu_A · mu_B;
- spinning: mu_spin,AB = mu_spin,A · mu_B + mu_A · mu_spin,B.

The partners' coefficients in CausalWorld 1.2 are Bullet's defaults, lateral 0.5 and
spinning 0, for the table, the arena *and the finger links* (:data:`BULLET`).
CausalWorld asks for lateral 0.1, spinning 0.1, restitution 0.8 and a soft contact on
the finger links, but pybullet applies that ``changeDynamics`` call to the robot's
base link, which has no collision geometry (read in pybullet 3.2.6's source and
confirmed against the recording: docs/fidelity.md). So every partner of the cube
gives the pair 0.5·mu (lateral) and 0.5·mu_spin (spinning), and a finger on the table
0.25.

Drake combines two surfaces' Coulomb coefficients as 2·mu_A·mu_B / (mu_A + mu_B), one
coefficient per geometry. Every variation is its own diagram, so the coefficients can
be chosen per variation; one coefficient per geometry can not meet three pair values
(cube–stage, cube–finger, finger–stage) for every factor value, so each finger
geometry comes twice: a ``cube`` copy that only touches the cube and a ``stage`` copy
that only touches the table and the arena (collision filters), each with its own
coefficient. Then every pair is exact (:func:`drake_coefficients`, tested).

Spinning friction is applied by :class:`cc_drake.systems.spinning_friction.SpinningFriction`
with the Bullet pair value per contact (:func:`spinning_pairs`).
"""

from __future__ import annotations

import dataclasses

BULLET = {
    "stage_lateral": 0.5,
    "stage_spinning": 0.0,
    "finger_lateral": 0.5,
    "finger_spinning": 0.0,
}
"""The partners' own Bullet coefficients in CausalWorld 1.2 (table and arena: the
stage; finger links)."""

STAGE_COEFFICIENT = 1.0
"""The Drake coefficient of the table and the arena wall in every variation."""

from cc_drake.factors import MAX_LATERAL_FRICTION  # noqa: E402 (with its reason there)


@dataclasses.dataclass(frozen=True)
class LateralFriction:
    """Drake coefficients of one variation's geometries and the pair values they give.

    Attributes:
        cube: the cube's coefficient.
        stage: the table's and the arena's.
        finger_cube: the finger geometries that touch only the cube.
        finger_stage: the finger geometries that touch only the stage (and other fingers).
    """

    cube: float
    stage: float
    finger_cube: float
    finger_stage: float


def drake_pair(mu_a: float, mu_b: float) -> float:
    """Drake's combined coefficient of two surfaces.

    >>> drake_pair(1.0, 1.0), drake_pair(0.0, 1.0)
    (1.0, 0.0)
    """
    return 0.0 if mu_a + mu_b == 0 else 2.0 * mu_a * mu_b / (mu_a + mu_b)


def bullet_lateral_pairs(lateral_friction: float) -> dict[str, float]:
    """The original's combined lateral friction of each pair, for the cube's coefficient."""
    return {
        "cube_stage": lateral_friction * BULLET["stage_lateral"],
        "cube_finger": lateral_friction * BULLET["finger_lateral"],
        "finger_stage": BULLET["finger_lateral"] * BULLET["stage_lateral"],
        "finger_finger": BULLET["finger_lateral"] ** 2,
    }


def _Partner(pair: float, known: float) -> float:
    """The coefficient x with drake_pair(known, x) = pair (pair < 2·known)."""
    if pair == 0.0:
        return 0.0
    return 1.0 / (2.0 / pair - 1.0 / known)


def drake_coefficients(lateral_friction: float) -> LateralFriction:
    """Drake coefficients that give every pair Bullet's combined value.

    >>> c = drake_coefficients(1.0)
    >>> round(drake_pair(c.cube, c.stage), 12), round(drake_pair(c.cube, c.finger_cube), 12)
    (0.5, 0.5)
    >>> round(drake_pair(c.finger_stage, c.stage), 12)
    0.25
    """
    mu = float(lateral_friction)
    if not 0.0 <= mu < MAX_LATERAL_FRICTION:
        raise ValueError(
            f"lateral_friction = {mu!r} can not be represented: must be in "
            f"[0, {MAX_LATERAL_FRICTION:g})"
        )
    pairs = bullet_lateral_pairs(mu)
    cube = _Partner(pairs["cube_stage"], STAGE_COEFFICIENT)
    finger_cube = _Partner(pairs["cube_finger"], cube) if cube > 0 else 0.0
    finger_stage = _Partner(pairs["finger_stage"], STAGE_COEFFICIENT)
    return LateralFriction(cube=cube, stage=STAGE_COEFFICIENT, finger_cube=finger_cube,
                           finger_stage=finger_stage)


def spinning_pairs(*, lateral_friction: float, spinning_friction: float) -> dict[str, float]:
    """The original's combined spinning-friction coefficient (m) of the cube's pairs.

    >>> spinning_pairs(lateral_friction=1.0, spinning_friction=0.001)["cube_stage"]
    0.0005
    """
    mu, spin = float(lateral_friction), float(spinning_friction)
    return {
        "cube_stage": spin * BULLET["stage_lateral"] + mu * BULLET["stage_spinning"],
        "cube_finger": spin * BULLET["finger_lateral"] + mu * BULLET["finger_spinning"],
    }
