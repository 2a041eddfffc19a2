"""Configs as Drake's typed YAML: every key checked first, then loaded and validated.

Every config of the package is a dataclass of plain values, lists, string-keyed maps,
nested config dataclasses and Drake's own config structs (``MultibodyPlantConfig``). It
is written with ``yaml_dump_typed`` and read with :func:`load_typed`, which checks every
key of the text against the schema before Drake's ``yaml_load_typed`` sets the fields, so
an unknown key or a value of the wrong type is named (``scene.plant.time_step: expected a
number, got 'fast'``) rather than reported by Drake deep inside, then runs the config's
own ``validate()``. A profile is such a text shipped as package data
(``<package>/profiles/<name>.yaml``, :func:`load_profile`). :func:`config_differences`
names what differs between two configs (their plain-data dicts), as a resumed run
reports a folder holding another config.

>>> import dataclasses
>>> @dataclasses.dataclass
... class Budget:
...     plans: int = 5
...     def validate(self): assert self.plans >= 2
>>> load_typed("plans: 3", schema=Budget)
Budget(plans=3)
>>> load_typed("plan: 3", schema=Budget)
Traceback (most recent call last):
...
ValueError: plan: unknown key; known keys here: plans
>>> config_differences({"plans": 5}, {"plans": 3})
['plans: 5 (folder) vs 3 (now)']
"""

import copy
import dataclasses
import functools
import math
from collections.abc import Mapping
from importlib import resources
from typing import Any, Union, get_args, get_origin

from cc_drake.checks import is_int

__all__ = ["check_keys", "config_differences", "load_profile", "load_typed"]


def load_typed(text: str, *, schema, defaults=None):
    """The ``schema`` config of YAML ``text``, laid over ``defaults`` (a copy; default
    ``schema()``), validated.

    ValueError naming the first unknown key, wrongly typed value or invalid setting;
    empty text gives the defaults.
    """
    import yaml
    from pydrake.common.yaml import yaml_load_typed

    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as error:
        raise ValueError(f"not valid YAML ({error})") from None
    check_keys({} if data is None else data, schema)
    base = schema() if defaults is None else copy.deepcopy(defaults)
    try:
        config = yaml_load_typed(schema=schema, data=text if data is not None else "{}",
                                 defaults=base)
        config.validate()
    except (TypeError, RuntimeError) as error:
        raise ValueError(str(error)) from None
    return config


def load_profile(package: str, name: str, *, schema):
    """The ``schema`` config of the profile ``name`` of ``package`` (a module name): its
    ``profiles/<name>.yaml`` laid over ``schema()``; ValueError naming the file if it is
    not a valid config (each call returns a new config)."""
    try:
        return load_typed(_profile_text(package, name), schema=schema)
    except ValueError as error:
        raise ValueError(f"profile {name} (profiles/{name}.yaml): {error}") from None


@functools.cache
def _profile_text(package: str, name: str) -> str:
    return (resources.files(package) / "profiles" / f"{name}.yaml").read_text(encoding="utf-8")


def _fields(schema) -> dict[str, Any]:
    """Field name -> type of a dataclass or of a pydrake config struct."""
    if dataclasses.is_dataclass(schema):
        return {f.name: f.type for f in dataclasses.fields(schema)}
    return {f.name: f.type for f in schema.__fields__}


def check_keys(data: Any, schema, where: str = "") -> None:
    """ValueError naming the first unknown key or wrongly typed value of ``data`` (plain
    data read from YAML) for the config class ``schema``."""
    label = where.rstrip(".") or "the file"
    if not isinstance(data, Mapping):
        raise ValueError(f"{label}: expected a mapping of keys, got {data!r}")
    fields = _fields(schema)
    for key, value in data.items():
        name = f"{where}{key}"
        if key not in fields:
            raise ValueError(f"{name}: unknown key; known keys here: {', '.join(fields)}")
        _check_value(value, fields[key], name)


def _check_value(value: Any, kind, name: str) -> None:
    origin, args = get_origin(kind), get_args(kind)
    if origin is Union:
        options = [a for a in args if a is not type(None)]
        if value is None and len(options) < len(args):
            return
        _check_value(value, options[0], name)
        return
    if origin is list:
        if not isinstance(value, list):
            raise ValueError(f"{name}: expected a list, got {value!r}")
        for index, item in enumerate(value):
            _check_value(item, args[0], f"{name}[{index}]")
        return
    if origin is dict:
        if not isinstance(value, Mapping):
            raise ValueError(f"{name}: expected a mapping, got {value!r}")
        for key, item in value.items():
            _check_value(item, args[1], f"{name}.{key}")
        return
    if kind is bool:
        ok, what = isinstance(value, bool), "true or false"
    elif kind is int:
        ok, what = is_int(value), "an integer"
    elif kind is float:
        ok = isinstance(value, int | float) and not isinstance(value, bool)
        what = "a number"
    elif kind is str:
        ok, what = isinstance(value, str), "a string"
    elif dataclasses.is_dataclass(kind) or hasattr(kind, "__fields__"):
        check_keys(value, kind, f"{name}.")
        return
    else:
        return
    if not ok:
        raise ValueError(f"{name}: expected {what}, got {value!r}")


def config_differences(old: Mapping[str, Any], new: Mapping[str, Any],
                       prefix: str = "") -> list[str]:
    """``"key: old (folder) vs new (now)"`` for every leaf where two config dicts differ
    (a key only one has: ``'<missing>'`` on the other side)."""
    out = []
    for key in sorted(set(old) | set(new), key=str):
        a, b = old.get(key, "<missing>"), new.get(key, "<missing>")
        if isinstance(a, Mapping) and isinstance(b, Mapping):
            out += config_differences(a, b, f"{prefix}{key}.")
        elif a != b and not (isinstance(a, float) and isinstance(b, float)
                             and math.isnan(a) and math.isnan(b)):
            out.append(f"{prefix}{key}: {a!r} (folder) vs {b!r} (now)")
    return out
