"""The settings of one experiment run, its profiles and its seeds (SPEC §6, §7, §10).

An :class:`ExperimentConfig` is plain data: what to run (research question, factor,
planner), the search budget, the object counts, the scorer and the seeds. It is written
to ``DIR/config.yaml`` and compared with the config of a resumed run: everything in it
can change a result. How the run is executed (backend, workers, progress bar) can not
(the rollout engine's trajectories are bitwise identical for every backend and worker
count), so it is not part of the config.

Profiles (:data:`PROFILES`), the object counts per set being group 0 + group 1:

=========  =====================  =======  ==============  =====  ===========
profile    CEM plans x iterations  elites  objects per set  seeds  PPO episodes
=========  =====================  =======  ==============  =====  ===========
quick      4 x 4                  2        5 + 5            1      16
default    5 x 10                 2        10 + 10          3      50
paper      5 x 100 (SPEC §7)      2        10 + 10          5      500
=========  =====================  =======  ==============  =====  ===========

PPO's budget is matched to CEM's: one PPO iteration is one batch episode on all objects,
so PPO gets ``n_plans * n_iterations`` iterations (the paper: 500 = 5 x 100).

Seeds: experiment seed ``k`` of cell ``c`` (e.g. "rq1/mass") draws its objects and seeds
its planner from two independent streams, ``SeedSequence(k, spawn_key=(crc32(c), i))``
for i = 0 (objects) and 1 (planner); see :func:`derived_seeds`. The objects do not
depend on the planner, so CEM and PPO of the same seed see the same cubes.
"""

from __future__ import annotations

import dataclasses
import math
import zlib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from cc_drake.scoring import DEFAULT_GAMMA, DEFAULT_RESOLUTION

__all__ = [
    "PLANNERS",
    "PROFILES",
    "ExperimentConfig",
    "ObjectSettings",
    "PPOSettings",
    "ScorerSettings",
    "SearchSettings",
    "derived_seeds",
    "resolve_config",
]

PLANNERS: tuple[str, ...] = ("cem", "ppo")
RESEARCH_QUESTIONS: tuple[str, ...] = ("rq1", "rq2", "rq3", "rq4", "rq5")


def _is_int(value: Any) -> bool:
    return isinstance(value, int | np.integer) and not isinstance(value, bool)


def _require(condition: bool, message: str) -> None:
    if not condition:
        raise ValueError(message)


@dataclass(frozen=True)
class SearchSettings:
    """CEM's settings without its seed (derived per cell and seed); see CEMConfig."""

    n_plans: int = 5
    n_iterations: int = 100
    elite_fraction: float = 0.4
    sampler: str = "gaussian"
    smoothing: float = 0.7
    init_std: float = 0.5
    min_std: float = 0.1


@dataclass(frozen=True)
class PPOSettings:
    """PPO's budget: iterations, one batch episode (every object) each."""

    n_iterations: int = 500


@dataclass(frozen=True)
class ObjectSettings:
    """Objects ``[n0, n1]`` of group 0 and group 1 in each set (SPEC §6)."""

    fit: tuple[int, int] = (10, 10)
    eval: tuple[int, int] = (10, 10)
    test: tuple[int, int] = (10, 10)

    def __post_init__(self) -> None:
        for name in ("fit", "eval", "test"):
            counts = getattr(self, name)
            ok = isinstance(counts, Sequence) and len(counts) == 2
            _require(ok and all(_is_int(n) and n >= 1 for n in counts),
                     f"objects.{name} = {counts!r} is invalid: must be two integers >= 1")
            object.__setattr__(self, name, (int(counts[0]), int(counts[1])))
        _require(sum(self.eval) >= 3 and sum(self.test) >= 3,
                 "objects: the eval and test sets need at least 3 objects (silhouette)")


@dataclass(frozen=True)
class ScorerSettings:
    """The arguments of :class:`cc_drake.scoring.Scorer` (γ in m², resolution in m)."""

    gamma: float = DEFAULT_GAMMA
    clustering: str = "kmedoids"
    silhouette: str = "divergence"
    silhouette_weight: float = 0.1
    downsample: int = 1
    resolution: float = DEFAULT_RESOLUTION


@dataclass(frozen=True)
class ExperimentConfig:
    """One experiment: the cells of a research question, each over several seeds.

    rq: "rq1" .. "rq5". factor: run only this factor's cells (the main factor for rq4),
    or None for all. planner: "cem" or "ppo" (``search`` or ``ppo`` applies). profile:
    the profile the budget came from (informative). seed, seeds: experiment seeds
    ``seed, seed + 1, ..., seed + seeds - 1``.
    """

    rq: str = "rq1"
    planner: str = "cem"
    profile: str = "default"
    factor: str | None = None
    seed: int = 0
    seeds: int = 3
    search: SearchSettings = field(default_factory=SearchSettings)
    ppo: PPOSettings = field(default_factory=PPOSettings)
    objects: ObjectSettings = field(default_factory=ObjectSettings)
    scorer: ScorerSettings = field(default_factory=ScorerSettings)

    def __post_init__(self) -> None:
        _require(self.rq in RESEARCH_QUESTIONS,
                 f"rq {self.rq!r} is unknown; choose one of {', '.join(RESEARCH_QUESTIONS)}")
        _require(self.planner in PLANNERS,
                 f"planner {self.planner!r} is unknown; choose one of {', '.join(PLANNERS)}")
        _require(self.profile in PROFILES,
                 f"profile {self.profile!r} is unknown; choose one of {', '.join(PROFILES)}")
        _require(_is_int(self.seed) and self.seed >= 0,
                 f"seed {self.seed!r} is invalid: must be an integer >= 0")
        _require(_is_int(self.seeds) and self.seeds >= 1,
                 f"seeds {self.seeds!r} is invalid: must be an integer >= 1")
        _require(_is_int(self.ppo.n_iterations) and self.ppo.n_iterations >= 1,
                 f"ppo.n_iterations {self.ppo.n_iterations!r} is invalid: must be >= 1")
        from cc_drake.planners import CEMConfig

        CEMConfig(**dataclasses.asdict(self.search))  # validates the search settings
        self.make_scorer()  # Scorer validates its settings
        from cc_drake.scenarios import scenarios_for

        scenarios_for(self.rq, self.factor)  # unknown factor, or a factor for rq5

    @property
    def experiment_seeds(self) -> list[int]:
        """The experiment seeds, one ``seed_<k>`` folder each."""
        return list(range(self.seed, self.seed + self.seeds))

    def scenarios(self) -> list:
        """The cells of this run: the research question's scenarios, paper order."""
        from cc_drake.scenarios import scenarios_for

        return scenarios_for(self.rq, self.factor)

    def make_scorer(self):
        """A fresh :class:`cc_drake.scoring.Scorer` with these settings."""
        from cc_drake.scoring import Scorer

        return Scorer(**dataclasses.asdict(self.scorer))

    def to_dict(self) -> dict[str, Any]:
        """Plain data (lists, not tuples) for YAML; :meth:`from_dict` inverts it."""
        data = dataclasses.asdict(self)
        data["objects"] = {k: list(v) for k, v in data["objects"].items()}
        return data

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> ExperimentConfig:
        data = dict(data)
        parts = {"search": SearchSettings, "ppo": PPOSettings, "objects": ObjectSettings,
                 "scorer": ScorerSettings}
        try:
            for name, schema in parts.items():
                if name in data:
                    data[name] = schema(**data[name])
            return cls(**data)
        except TypeError as error:
            raise ValueError(f"experiment config: {error}") from None


PROFILES: dict[str, dict[str, Any]] = {
    "quick": {"n_plans": 4, "n_iterations": 4, "objects": 5, "seeds": 1},
    "default": {"n_plans": 5, "n_iterations": 10, "objects": 10, "seeds": 3},
    "paper": {"n_plans": 5, "n_iterations": 100, "objects": 10, "seeds": 5},
}
"""Budget of each profile: CEM plans x iterations, objects per group in every set, seeds."""


def resolve_config(
    *,
    rq: str,
    planner: str = "cem",
    profile: str = "default",
    factor: str | None = None,
    seed: int = 0,
    seeds: int | None = None,
    n_iterations: int | None = None,
    n_plans: int | None = None,
    objects: int | None = None,
) -> ExperimentConfig:
    """The config of a profile with optional overrides (the command line's options).

    objects: objects per group in every set (fit, eval and test get ``objects`` +
    ``objects``). n_iterations / n_plans override CEM's budget; PPO's iterations follow
    as ``n_plans * n_iterations``. Raises ValueError on any invalid value.
    """
    if profile not in PROFILES:
        raise ValueError(f"profile {profile!r} is unknown; choose one of {', '.join(PROFILES)}")
    base = PROFILES[profile]
    for name, value in (("n_iterations", n_iterations), ("n_plans", n_plans),
                        ("objects", objects), ("seeds", seeds)):
        if value is not None and not (_is_int(value) and value >= 1):
            raise ValueError(f"{name} {value!r} is invalid: must be an integer >= 1")
    plans = base["n_plans"] if n_plans is None else n_plans
    iterations = base["n_iterations"] if n_iterations is None else n_iterations
    count = base["objects"] if objects is None else objects
    counts = (count, count)
    return ExperimentConfig(
        rq=rq,
        planner=planner,
        profile=profile,
        factor=factor,
        seed=seed,
        seeds=base["seeds"] if seeds is None else seeds,
        search=SearchSettings(n_plans=plans, n_iterations=iterations),
        ppo=PPOSettings(n_iterations=plans * iterations),
        objects=ObjectSettings(fit=counts, eval=counts, test=counts),
    )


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


def config_differences(old: Mapping[str, Any], new: Mapping[str, Any], prefix: str = "") -> list[str]:
    """``"key: old -> new"`` for every leaf where two config dicts differ."""
    out = []
    for key in sorted(set(old) | set(new), key=str):
        a, b = old.get(key, "<missing>"), new.get(key, "<missing>")
        if isinstance(a, Mapping) and isinstance(b, Mapping):
            out += config_differences(a, b, f"{prefix}{key}.")
        elif a != b and not (isinstance(a, float) and isinstance(b, float)
                             and math.isnan(a) and math.isnan(b)):
            out.append(f"{prefix}{key}: {a!r} (folder) vs {b!r} (now)")
    return out
