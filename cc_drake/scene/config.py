"""How a variation is simulated (not what it is: that is :class:`cc_drake.Factors`).

This module deliberately does not use ``from __future__ import annotations``: Drake's
typed YAML (``yaml_load_typed``) reads :class:`SceneConfig`'s field types from the class.
"""


import dataclasses
import math

import numpy as np
from pydrake.multibody.plant import (
    MultibodyPlantConfig,
)

from cc_drake.episode import FRAME_PERIOD

LINK_DRAG_MODELS = ("exact", "joint", "none")
SPINNING_MODELS = ("table", "per_contact")
CUBE_CONTACT_MODELS = ("hydroelastic", "point", "spheres")
FINGER_STAGE_MODELS = ("hulls", "lower", "none")


def default_plant_config() -> MultibodyPlantConfig:
    """The plant settings chosen by the time-step study (docs/time_step_study.md)."""
    return MultibodyPlantConfig(
        time_step=FRAME_PERIOD,
        contact_model="hydroelastic_with_fallback",
        discrete_contact_approximation="lagged",
    )


@dataclasses.dataclass
class SceneConfig:
    """How a variation is simulated.

    Attributes:
        plant: Drake's own plant settings; ``time_step`` must divide the 4 ms frame.
            The torque law runs once per 4 ms frame, as in the original (``hold_torque``).
        spinning_friction: add the spinning-friction system (docs/design.md#factors). Off, the
            ``spinning_friction`` factor has no effect.
        spinning_model: ``"table"`` (the table's spin resistance from the cube's net
            contact force, C++: :mod:`cc_drake.systems.table_spinning_friction`) or
            ``"per_contact"`` (every contact, a Python system:
            :mod:`cc_drake.systems.spinning_friction`).
        link_drag: Bullet's velocity damping of the finger links: ``"exact"`` (the
            :class:`~cc_drake.systems.link_drag.LinkDrag` system), ``"joint"`` (a
            joint damping fitted to it, in the torque law: no Python in the loop) or
            ``"none"`` (docs/fidelity.md measures all three).
        cube_contact: how the cube touches the stage: ``"hydroelastic"`` (a compliant
            hydroelastic box on the rigid table: a pressure patch), ``"point"`` (Drake's
            point contact of the box) or ``"spheres"`` (point contacts of small spheres
            at the corners and face centres: a cube lying flat rests on its face centre
            alone, as Bullet's does). The fingers touch the box by point contact in all.
        cube_stiffness: the point-contact stiffness (N/m) of the cube's ``"spheres"`` on
            the stage: soft, as Bullet's contact of the original is (the original's cube
            sinks ~3.5 mm into the table under a pushing finger; docs/fidelity.md).
        hold_torque: hold the torque law's output for the original's 4 ms control step
            when the plant step is finer (:mod:`cc_drake.systems.torque_hold`); off, the
            law is evaluated at every plant step. At a 4 ms step both are the same.
        finger_stage: the finger geometry that touches the table and the arena: a copy
            of every link hull (``"hulls"``), of the lower links' hulls only
            (``"lower"``: the upper and middle links never reach the table), or none.
    """

    plant: MultibodyPlantConfig = dataclasses.field(default_factory=default_plant_config)
    spinning_friction: bool = True
    spinning_model: str = "table"
    link_drag: str = "joint"
    cube_contact: str = "spheres"
    cube_stiffness: float = 1500.0
    hold_torque: bool = True
    finger_stage: str = "hulls"

    def __post_init__(self) -> None:
        self.validate()

    def __setattr__(self, name: str, value) -> None:
        # Every field is checked as it is set: by the constructor, by a caller and by
        # Drake's typed YAML, which builds the default and then sets the loaded fields
        # (a nested ``plant`` is merged into a copy, then set as a whole).
        check = _CHECKS.get(name)
        if check is not None:
            check(value)
        super().__setattr__(name, value)

    def __reduce__(self):
        # Drake's MultibodyPlantConfig does not pickle; its typed YAML does (process
        # workers and Ray tasks receive the config this way).
        from pydrake.common.yaml import yaml_dump_typed

        return (_scene_config_from_yaml, (yaml_dump_typed(self),))

    def validate(self) -> None:
        """ValueError naming the first invalid setting. Fields are checked as they are
        set; run this again after changing ``plant``'s own fields in place
        (``config.plant.time_step = ...``): the scene runs it before building."""
        for name, check in _CHECKS.items():
            check(getattr(self, name))


DRAKE_CHOICES = {
    "contact_model": ("point", "hydroelastic", "hydroelastic_with_fallback"),
    "discrete_contact_approximation": ("", "tamsi", "sap", "similar", "lagged"),
    "contact_surface_representation": ("triangle", "polygon"),
}
"""The values Drake 1.51 accepts for the plant's string settings (shown in the error)."""
_POSITIVE = ("penetration_allowance", "stiction_tolerance")


def check_plant_config(plant, *, where: str = "plant") -> None:
    """ValueError naming the first setting of a ``MultibodyPlantConfig`` that Drake would
    refuse, before anything is built or written.

    Numbers are checked here first (Drake aborts the process on a non-positive
    ``stiction_tolerance`` or a negative ``sap_near_rigid_threshold``); then an empty
    plant is built with the config (Drake's own ``AddMultibodyPlant``, a millisecond),
    which refuses an unknown ``contact_model``, ``discrete_contact_approximation`` or
    ``contact_surface_representation``.

    >>> from pydrake.multibody.plant import MultibodyPlantConfig
    >>> check_plant_config(MultibodyPlantConfig(time_step=0.002, contact_model="pint"))
    Traceback (most recent call last):
    ...
    ValueError: plant.contact_model = 'pint' is unknown to Drake; choose one of 'point', 'hydroelastic', 'hydroelastic_with_fallback'
    """
    from pydrake.multibody.plant import AddMultibodyPlant
    from pydrake.systems.framework import DiagramBuilder

    for name in _POSITIVE:
        value = getattr(plant, name)
        _Require(isinstance(value, int | float) and math.isfinite(value) and value > 0,
                 f"{where}.{name} = {value!r} is invalid: must be a number > 0")
    value = plant.sap_near_rigid_threshold
    _Require(isinstance(value, int | float) and math.isfinite(value) and value >= 0,
             f"{where}.sap_near_rigid_threshold = {value!r} is invalid: must be a number >= 0")
    value = plant.time_step
    _Require(isinstance(value, int | float) and math.isfinite(value) and value >= 0,
             f"{where}.time_step = {value!r} is invalid: must be a number >= 0")
    for name, choices in DRAKE_CHOICES.items():
        value = getattr(plant, name)
        _Require(value in choices, f"{where}.{name} = {value!r} is unknown to Drake; "
                 f"choose one of {', '.join(map(repr, choices))}")
    try:
        plant_, _ = AddMultibodyPlant(plant, DiagramBuilder())
        plant_.Finalize()
    except RuntimeError as error:
        raise ValueError(f"{where}: Drake refuses it: {error}") from None


def _Require(condition: bool, message: str) -> None:
    if not condition:
        raise ValueError(message)


def _CheckPlant(plant) -> None:
    if not isinstance(plant, MultibodyPlantConfig):
        raise ValueError(f"SceneConfig: plant must be a MultibodyPlantConfig, "
                         f"not {type(plant).__name__}")
    step = plant.time_step
    if not (isinstance(step, int | float) and step > 0 and np.isfinite(step)):
        raise ValueError(f"SceneConfig: plant.time_step = {step!r} must be > 0")
    ratio = FRAME_PERIOD / step
    if abs(ratio - round(ratio)) > 1e-9:
        raise ValueError(
            f"SceneConfig: plant.time_step = {step!r} must divide the "
            f"{FRAME_PERIOD * 1e3:g} ms frame (e.g. 0.004, 0.002, 0.001)"
        )
    # Numbers and Drake's enums first (Drake aborts the process on some bad numbers),
    # then Drake's own check of the rest on an empty plant.
    check_plant_config(plant, where="scene.plant")


def _Choice(name: str, choices: tuple[str, ...]):
    def check(value) -> None:
        if value not in choices:
            raise ValueError(f"SceneConfig: {name} = {value!r} is unknown; "
                             f"choose one of {list(choices)}")
    return check


def _PositiveNumber(name: str, unit: str):
    def check(value) -> None:
        if not (isinstance(value, int | float) and not isinstance(value, bool)
                and np.isfinite(value) and value > 0):
            raise ValueError(f"SceneConfig: {name} = {value!r} must be a finite number > 0 "
                             f"({unit})")
    return check


def _Bool(name: str):
    def check(value) -> None:
        if not isinstance(value, bool | np.bool_):
            raise ValueError(f"SceneConfig: {name} = {value!r} must be true or false")
    return check


_CHECKS = {
    "plant": _CheckPlant,
    "spinning_friction": _Bool("spinning_friction"),
    "spinning_model": _Choice("spinning_model", SPINNING_MODELS),
    "link_drag": _Choice("link_drag", LINK_DRAG_MODELS),
    "cube_contact": _Choice("cube_contact", CUBE_CONTACT_MODELS),
    "cube_stiffness": _PositiveNumber("cube_stiffness", "N/m"),
    "hold_torque": _Bool("hold_torque"),
    "finger_stage": _Choice("finger_stage", FINGER_STAGE_MODELS),
}
"""Field name -> its check (ValueError naming the field)."""


def _scene_config_from_yaml(text: str) -> SceneConfig:
    """The inverse of ``SceneConfig.__reduce__``."""
    from pydrake.common.yaml import yaml_load_typed

    return yaml_load_typed(schema=SceneConfig, data=text)
