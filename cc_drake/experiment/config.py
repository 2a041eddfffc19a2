"""The settings of one experiment run, its profiles and its seeds (docs/design.md#scoring, #planners, #interfaces).

An :class:`ExperimentConfig` is plain data, made of the library's own config types: what
to run (research question, factor, levels, chains, planner, seeds), the scene
(:class:`cc_drake.scene.SceneConfig`: time step, contact model, spinning friction), the
planners (:class:`cc_drake.planners.CEMConfig`, ``PPOConfig``), the object counts
(:class:`cc_drake.scenarios.ObjectCounts`) and the scorer
(:class:`cc_drake.scoring.ScorerConfig`). It is written to ``DIR/config.yaml`` with
Drake's typed YAML and compared with the config of a resumed run: everything in it can
change a result. How the run is executed (backend, workers, progress bar) can not (the
rollout engine's trajectories are bitwise identical for every backend and worker count),
so it is not part of the config.

Profiles are data, ``profiles/<profile>.yaml`` in this package (the keys each sets, laid
over the defaults; :func:`profile_config`), the object counts per set being group 0 + group 1:

=========  ============================  ===========  ==========  =====  =======================
profile    CEM plans x iterations        fit / eval   test        seeds  scorer
=========  ============================  ===========  ==========  =====  =======================
quick      4 x 4, Gaussian               5+5 / 5+5    5+5         1      k-medoids, γ 1e-2 m²
default    5 x 10, Gaussian              10+10        10+10       3      k-medoids, γ 1e-2 m²
paper      5 x 100, uniform bounds refit 5+5 / 5+5    10+10       5      tslearn k-means, γ 0.5
=========  ============================  ===========  ==========  =====  =======================

The ``paper`` profile is the paper's CEM: 5 plans x 100 iterations with elite ratio 0.4
(2 elites), the original's uniform-bounds refit, 20 environments per plan (here 5 + 5
fit and 5 + 5 eval objects) and the original's scorer (``ScorerConfig.original()``).
The paper reports 100 replications per cell; ``paper`` runs 5 seeds (one seed of one
cell costs about as much as a whole ``default`` cell of 3 seeds x 10 ...: see
docs/experiments.md). PPO's budget follows CEM's: one PPO iteration is one batch
episode on all objects, so PPO gets ``n_plans * n_iterations`` iterations.

This module deliberately does not use ``from __future__ import annotations``: Drake's
``yaml_load_typed`` reads the field types from the class.

Seeds: experiment seed ``k`` of cell ``c`` (e.g. "rq1/mass") draws its objects and seeds
its planner from two independent streams, ``SeedSequence(k, spawn_key=(crc32(c), i))``
for i = 0 (objects) and 1 (planner); see :func:`derived_seeds`. The objects do not
depend on the planner, so CEM and PPO of the same seed see the same cubes. The ``seed``
fields of ``cem`` and ``ppo`` are replaced by the derived planner seed of each cell.
"""

import dataclasses
import os
import zlib
from collections.abc import Mapping
from pathlib import Path
from typing import Any, Optional, Union

import numpy as np

from cc_drake.checks import is_int
from cc_drake.planners.cem.config import CEMConfig
from cc_drake.planners.ppo.config import PPOConfig
from cc_drake.scenarios.families import RESEARCH_QUESTIONS
from cc_drake.scenarios.model import ObjectCounts
from cc_drake.scene.config import SceneConfig, check_plant_config
from cc_drake.scoring.config import ScorerConfig
from cc_drake.typed_yaml import config_differences, load_profile, load_typed

__all__ = [
    "PLANNERS",
    "PROFILES",
    "ExperimentConfig",
    "check_plant_config",
    "derived_seeds",
    "load_config",
    "profile_config",
    "resolve_config",
]

PLANNERS: tuple[str, ...] = ("cem", "ppo", "random", "ppo-frozen")
PLANNER_SECTIONS: dict[str, str] = {"cem": "cem", "ppo": "ppo", "random": "cem",
                                    "ppo-frozen": "ppo"}
"""The config section each planner reads: the controls share their planner's settings
(random search: CEM's budget; PPO without updates: all of PPO's)."""
PROFILES: tuple[str, ...] = ("quick", "default", "paper")
"""The profiles, in the order the help lists them: one ``profiles/<name>.yaml`` each."""


def _require(condition: bool, message: str) -> None:
    if not condition:
        raise ValueError(message)


def _objects(fit: int, eval: int, test: int) -> ObjectCounts:
    return ObjectCounts(fit=[fit, fit], eval=[eval, eval], test=[test, test])


@dataclasses.dataclass
class ExperimentConfig:
    """One experiment: the cells of a research question, each over several seeds.

    Attributes:
        rq: "rq1" .. "rq5".
        planner: "cem" or "ppo", or a control: "random" (uniform plans, CEM's budget:
            ``cem`` applies) or "ppo-frozen" (PPO without updates: ``ppo`` applies);
            see :data:`PLANNER_SECTIONS`.
        profile: the profile the config started from (informative).
        factor: run only this factor's cells (the main factor for rq4), or None for all.
        levels: rq2/rq3 only: run only these levels (0 is the full-range "F" cell), or
            None for all the paper ran.
        chains: rq2 only: run only these chains ("L", "R"), or None for both.
        cells: run only these of the cells the selection above gives (scenario names,
            e.g. ``rq5/C6``), still in the paper's order; None for all of them.
        seed, seeds: experiment seeds ``seed, seed + 1, ..., seed + seeds - 1``.
        scene: how every variation of the run is simulated (search, test, replay).
        cem: CEM's settings; its seed is derived per cell and seed.
        ppo: PPO's settings; its seed is derived per cell and seed.
        objects: objects of group 0 and group 1 in the fit, eval and test sets.
        scorer: how plans are scored.
    """

    rq: str = "rq1"
    planner: str = "cem"
    profile: str = "default"
    factor: Optional[str] = None  # noqa: UP045 (Drake's typed YAML reads Optional)
    levels: Optional[list[int]] = None  # noqa: UP045
    chains: Optional[list[str]] = None  # noqa: UP045
    cells: Optional[list[str]] = None  # noqa: UP045
    seed: int = 0
    seeds: int = 3
    scene: SceneConfig = dataclasses.field(default_factory=SceneConfig)
    cem: CEMConfig = dataclasses.field(default_factory=CEMConfig)
    ppo: PPOConfig = dataclasses.field(default_factory=PPOConfig)
    objects: ObjectCounts = dataclasses.field(default_factory=ObjectCounts)
    scorer: ScorerConfig = dataclasses.field(default_factory=ScorerConfig)

    def __post_init__(self) -> None:
        self.validate()

    def validate(self) -> None:
        """ValueError naming the first invalid setting, before any simulation (run it
        again after changing fields; :func:`load_config` does)."""
        _require(self.rq in RESEARCH_QUESTIONS,
                 f"rq {self.rq!r} is unknown; choose one of {', '.join(RESEARCH_QUESTIONS)}")
        _require(self.planner in PLANNERS,
                 f"planner {self.planner!r} is unknown; choose one of {', '.join(PLANNERS)}")
        _require(self.profile in PROFILES,
                 f"profile {self.profile!r} is unknown; choose one of {', '.join(PROFILES)}")
        _require(is_int(self.seed) and self.seed >= 0,
                 f"seed {self.seed!r} is invalid: must be an integer >= 0")
        _require(is_int(self.seeds) and self.seeds >= 1,
                 f"seeds {self.seeds!r} is invalid: must be an integer >= 1")
        for name in ("scene", "cem", "ppo", "scorer"):
            try:
                getattr(self, name).validate()
            except ValueError as error:
                raise ValueError(f"{name}: {error}") from None
        check_plant_config(self.scene.plant, where="scene.plant")
        for name in ("fit", "eval", "test"):
            counts = getattr(self.objects, name)
            ok = isinstance(counts, list | tuple) and len(counts) == 2
            _require(ok and all(is_int(n) and n >= 1 for n in counts),
                     f"objects.{name} = {counts!r} is invalid: must be two integers >= 1")
        _require(sum(self.objects.eval) >= 3 and sum(self.objects.test) >= 3,
                 "objects: the eval and test sets need at least 3 objects (silhouette)")
        self.scenarios()  # unknown factor, levels, chains or cells

    @property
    def experiment_seeds(self) -> list[int]:
        """The experiment seeds, one ``seed_<k>`` folder each."""
        return list(range(self.seed, self.seed + self.seeds))

    def scenarios(self) -> list:
        """The cells of this run: the research question's scenarios, paper order."""
        from cc_drake.scenarios import scenarios_for

        chosen = scenarios_for(self.rq, self.factor, levels=self.levels, chains=self.chains)
        if self.cells is None:
            return chosen
        _require(len(self.cells) > 0, "cells [] is invalid: give at least one cell, or none")
        names = [scenario.name for scenario in chosen]
        for cell in self.cells:
            _require(cell in names, f"cell {cell!r} is not a cell of this run; choose from "
                     f"{', '.join(names)}")
        return [scenario for scenario in chosen if scenario.name in self.cells]

    def make_scorer(self):
        """A fresh :class:`cc_drake.scoring.Scorer` with these settings."""
        from cc_drake.scoring import Scorer

        return Scorer(self.scorer)

    def to_yaml(self) -> str:
        """The config as Drake's typed YAML (``config.yaml``); :func:`load_config` reads it."""
        from pydrake.common.yaml import yaml_dump_typed

        return yaml_dump_typed(self)

    def to_dict(self) -> dict[str, Any]:
        """Plain data (the YAML's mapping), for comparing two configs."""
        import yaml

        return yaml.safe_load(self.to_yaml())


def profile_config(profile: str, **fields: Any) -> ExperimentConfig:
    """The config of a profile (see the module doc), with ``fields`` replacing its own.

    A profile is data: ``profiles/<profile>.yaml`` in this package, the keys it sets
    laid over :class:`ExperimentConfig`'s defaults (as a ``--config`` file is).

    >>> profile_config("paper", rq="rq1").cem.sampler
    'uniform'
    """
    _require(profile in PROFILES,
             f"profile {profile!r} is unknown; choose one of {', '.join(PROFILES)}")
    config = load_profile("cc_drake.experiment", profile, schema=ExperimentConfig)
    return dataclasses.replace(config, profile=profile, **fields)


def resolve_config(
    *,
    rq: str,
    planner: str = "cem",
    profile: str = "default",
    config_file: Union[str, os.PathLike, None] = None,  # noqa: UP007
    factor: Optional[str] = None,  # noqa: UP045
    levels: Optional[list[int]] = None,  # noqa: UP045
    chains: Optional[list[str]] = None,  # noqa: UP045
    cells: Optional[list[str]] = None,  # noqa: UP045
    seed: Optional[int] = None,  # noqa: UP045
    seeds: Optional[int] = None,  # noqa: UP045
    n_iterations: Optional[int] = None,  # noqa: UP045
    n_plans: Optional[int] = None,  # noqa: UP045
    objects: Optional[int] = None,  # noqa: UP045
) -> ExperimentConfig:
    """The command line's config: a profile, a YAML file laid over it, then the options.

    config_file: an ``ExperimentConfig`` YAML file (any subset of its keys) overlaid on
    the profile; ``rq`` and ``planner`` from the command line win over the file's.
    objects: objects per group in every set (fit, eval and test get ``objects`` +
    ``objects``). n_iterations / n_plans override CEM's budget; PPO's iterations follow
    as ``n_plans * n_iterations``. Raises ValueError on any invalid value, naming it.
    """
    for name, value in (("n_iterations", n_iterations), ("n_plans", n_plans),
                        ("objects", objects), ("seeds", seeds)):
        if value is not None and not (is_int(value) and value >= 1):
            raise ValueError(f"{name} {value!r} is invalid: must be an integer >= 1")
    if seed is not None and not (is_int(seed) and seed >= 0):
        raise ValueError(f"seed {seed!r} is invalid: must be an integer >= 0")
    config = profile_config(profile, rq=rq, planner=planner)
    if config_file is not None:
        config = load_config(config_file, defaults=config)
        config.rq, config.planner = rq, planner
    for name, value in (("factor", factor), ("levels", levels), ("chains", chains),
                        ("cells", cells), ("seed", seed), ("seeds", seeds)):
        if value is not None:
            listed = name in ("levels", "chains", "cells")
            setattr(config, name, list(value) if listed else value)
    if n_plans is not None or n_iterations is not None:
        config.cem = dataclasses.replace(
            config.cem,
            n_plans=config.cem.n_plans if n_plans is None else n_plans,
            n_iterations=config.cem.n_iterations if n_iterations is None else n_iterations)
        config.ppo = PPOConfig.matching_cem(config.cem, config.ppo)
    if objects is not None:
        config.objects = _objects(objects, objects, objects)
    config.validate()
    return config


def load_config(path: Union[str, os.PathLike],  # noqa: UP007
                defaults: Optional[ExperimentConfig] = None) -> ExperimentConfig:  # noqa: UP045
    """An :class:`ExperimentConfig` from a YAML file, laid over ``defaults``.

    Every key is checked before anything is built: an unknown key, a value of the wrong
    type or an invalid value is a ValueError naming the file and the key
    (``config.yaml: scene.plant.time_step: expected a number, got 'fast'``).
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as error:
        raise ValueError(f"config file {path}: cannot be read ({error.strerror})") from None
    except UnicodeDecodeError as error:
        raise ValueError(f"config file {path}: not a text file (byte {error.start} is not "
                         "UTF-8); give a YAML file such as a results folder's config.yaml"
                         ) from None
    try:
        return load_typed(text, schema=ExperimentConfig, defaults=defaults)
    except ValueError as error:
        raise ValueError(f"config file {path}: {error}") from None


def derived_seeds(seed: int, cell: str) -> tuple[int, int]:
    """(objects seed, planner seed) of experiment seed ``seed`` in cell ``cell``.

    Independent streams per cell, so two cells of one seed share no randomness.

    >>> derived_seeds(0, "rq1/mass") == derived_seeds(0, "rq1/mass")
    True
    >>> derived_seeds(0, "rq1/mass") != derived_seeds(0, "rq1/size")
    True
    """
    key = zlib.crc32(cell.encode("utf-8"))
    streams = [np.random.SeedSequence(int(seed), spawn_key=(key, i)) for i in (0, 1)]
    objects_seed, planner_seed = (int(s.generate_state(1, np.uint32)[0]) for s in streams)
    return objects_seed, planner_seed


def run_differences(old: Mapping[str, Any], new: Mapping[str, Any],
                    ignore: tuple[str, ...] = ()) -> list[str]:
    """:func:`config_differences` of two config dicts over what decides a run's results:
    the section of the planner that neither runs (``cem`` of a PPO run, ``ppo`` of a CEM
    run) and the keys ``ignore`` are left out."""
    used = {PLANNER_SECTIONS.get(old.get("planner"), old.get("planner")),
            PLANNER_SECTIONS.get(new.get("planner"), new.get("planner"))}
    unused = [name for name in set(PLANNER_SECTIONS.values()) if name not in used]
    drop = set(ignore) | set(unused)
    return config_differences({k: v for k, v in old.items() if k not in drop},
                              {k: v for k, v in new.items() if k not in drop})
