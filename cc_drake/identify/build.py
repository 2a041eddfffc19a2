"""Build an identifier into a folder, resumably, and use it on cubes and recordings.

A build (:func:`build_identifier`) takes four steps, each kept on disk:

1. ``config.yaml`` (refused if the folder holds another config) and ``versions.json``;
2. the design's K plans, ``plans.npy`` (K, 6, 9) (``cem``: one resumable search per
   factor in ``design/<factor>/``);
3. the training cubes (drawn from the prior) and their pushes, ``train/chunk_XXX.npz``
   (:func:`cc_drake.identify.simulate.simulate_chunks`: a chunk's diagrams are built,
   run and freed together);
4. the NPE posterior (``posterior.pt``, ``posterior.json``), then ``build.json`` last:
   the budget, the seconds and the build process's peak memory.

Rerunning the same build resumes at the first missing piece; a build interrupted
anywhere ends with the same files as an uninterrupted one (tested).
"""

from __future__ import annotations

import dataclasses
import resource
import time
from pathlib import Path

import numpy as np

from cc_drake.experiment.config import derived_seeds
from cc_drake.factors import FACTOR_NAMES, FACTOR_RANGES, Factors
from cc_drake.files import (
    write_json_atomic,
    write_npy_atomic,
    write_text_atomic,
)
from cc_drake.identify.config import IdentifyConfig
from cc_drake.identify.posterior import Posterior
from cc_drake.identify.simulate import from_unit, sample_cubes, simulate_chunks, to_unit
from cc_drake.typed_yaml import config_differences, load_typed

__all__ = ["Identification", "Identifier", "build_identifier", "check_factor_values",
           "default_engines"]

BUILD_FILES = ("config.yaml", "plans.npy", "posterior.pt", "posterior.json", "build.json")
SAMPLES = 1000
"""Posterior draws per cube: the mean and the quantiles are read from them."""


def default_engines(*, backend: str = "threads", workers: int | None = None):
    """Drake's rollout engine as ``factor_sets -> engine``: one
    :class:`~cc_drake.rollout.pool.EnginePool`, whose diagrams are built for the first
    (largest) set of cubes and given every later set in place. Close it (``with``)."""
    from cc_drake.rollout.pool import EnginePool

    return EnginePool(backend=backend, workers=workers)


def check_factor_values(values: dict) -> Factors:
    """A cube of the prior's support: every factor given, each inside its full range;
    ValueError naming the factor otherwise (before anything is simulated)."""
    missing = [n for n in FACTOR_NAMES if values.get(n) is None]
    if missing:
        raise ValueError(f"factor(s) {missing} missing: identification simulates the pushes "
                         "on a cube, give all five factors")
    for name in FACTOR_NAMES:
        low, high = FACTOR_RANGES[name]
        value = values[name]
        if not (isinstance(value, (int, float)) and low <= float(value) <= high):
            raise ValueError(f"{name} = {value!r} is invalid: the identifier's prior covers "
                             f"{name} in [{low:g}, {high:g}]")
    return Factors(**{n: float(values[n]) for n in FACTOR_NAMES})


@dataclasses.dataclass(frozen=True)
class Identification:
    """The posterior of one cube: per factor the mean, the 50 % and the 90 % central
    intervals (factor units), and the draws (SAMPLES, 5) in factor units; ``failure``
    is the reason when a push failed (then everything is NaN)."""

    mean: np.ndarray
    interval50: np.ndarray
    interval90: np.ndarray
    draws: np.ndarray
    failure: str | None = None

    def to_dict(self) -> dict:
        factors = {name: {"mean": float(self.mean[i]),
                          "interval90": [float(v) for v in self.interval90[i]],
                          "interval50": [float(v) for v in self.interval50[i]]}
                   for i, name in enumerate(FACTOR_NAMES)}
        out = {"factors": factors}
        if self.failure is not None:
            out["failure"] = self.failure
        return out


def _identifications(draws_unit: np.ndarray, failures) -> list[Identification]:
    out = []
    for draws, failure in zip(draws_unit, failures, strict=True):
        values = from_unit(draws)
        out.append(Identification(
            mean=values.mean(axis=0),
            interval50=np.quantile(values, [0.25, 0.75], axis=0).T,
            interval90=np.quantile(values, [0.05, 0.95], axis=0).T,
            draws=values, failure=failure))
    return out


@dataclasses.dataclass
class Identifier:
    """A built identifier: its config, the K plans and the posterior."""

    config: IdentifyConfig
    plans: np.ndarray
    posterior: Posterior
    folder: Path

    @classmethod
    def load(cls, folder) -> Identifier:
        folder = Path(folder)
        missing = [name for name in BUILD_FILES if not (folder / name).is_file()]
        if missing:
            raise ValueError(f"identifier folder {folder} is incomplete: missing "
                             f"{', '.join(missing)}; finish it by rerunning the same "
                             "cc-drake identify build command")
        return cls(config=read_config(folder), plans=np.load(folder / "plans.npy"),
                   posterior=Posterior.load(folder), folder=folder)

    def identify_summaries(self, summaries, failures=None, *, seed: int = 0):
        """One :class:`Identification` per row of ``summaries`` (M, 63 K)."""
        summaries = np.atleast_2d(summaries)
        failures = [None] * len(summaries) if failures is None else list(failures)
        for index, row in enumerate(summaries):
            if failures[index] is None and not np.all(np.isfinite(row)):
                failures[index] = "an episode is not finite (a failed push)"
        draws = self.posterior.sample(summaries, SAMPLES, seed=seed)
        return _identifications(draws, failures)

    def identify_cubes(self, cubes, engines, *, seed: int = 0) -> list[Identification]:
        """Simulate the K pushes on each cube (``cc_drake.Factors``) and identify it."""
        from cc_drake.identify.summary import summaries_from_results

        cubes = list(cubes)
        with engines(cubes) as engine:
            results = engine.run(self.plans)
        failures = []
        for cube in range(len(cubes)):
            reasons = [r.failures[cube] for r in results if r.failures[cube] is not None]
            failures.append(reasons[0] if reasons else None)
        return self.identify_summaries(summaries_from_results(results), failures, seed=seed)


def read_config(folder: Path) -> IdentifyConfig:
    """The IdentifyConfig of a build folder; ValueError naming the file."""
    path = Path(folder) / "config.yaml"
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as error:
        raise ValueError(f"{path}: not readable ({error})") from None
    try:
        return load_typed(text, schema=IdentifyConfig)
    except ValueError as error:
        raise ValueError(f"{path}: not an identify config ({error})") from None


def _prepare_folder(out: Path, config: IdentifyConfig) -> Path:
    if (out / "config.yaml").exists():
        differences = config_differences(read_config(out).to_dict(), config.to_dict())
        if differences:
            raise ValueError(f"{out} holds an identifier with a different config "
                             f"({'; '.join(differences)}); rerun with the same options to "
                             "resume it, or choose another --out")
    try:
        out.mkdir(parents=True, exist_ok=True)
        write_text_atomic(out / "config.yaml", config.to_yaml())
    except OSError as error:
        raise PermissionError(f"output folder {out} is not writable: {error}") from None
    if not (out / "versions.json").exists():
        from cc_drake.experiment.results import software_versions

        write_json_atomic(out / "versions.json", software_versions())
    return out.resolve()


def train_values(config: IdentifyConfig) -> np.ndarray:
    """(N, 5) the training cubes of a build (N = ``config.train_cubes``)."""
    return sample_cubes(config.train_cubes, derived_seeds(config.seed, "identify/train")[0])


def build_identifier(*, config: IdentifyConfig, out, engines=None, quiet: bool = False,
                     on_chunk=None) -> Identifier:
    """Build (or resume) an identifier into ``out`` (see the module doc); returns it.

    engines: ``factor_sets -> engine`` (default :func:`default_engines`). on_chunk(index)
    after every newly simulated training chunk. Everything is checked (the folder, sbi's
    presence) before anything is simulated.
    """
    from cc_drake.estimation.baseline import require_sbi

    require_sbi()
    out = _prepare_folder(Path(out), config)
    if engines is None:
        with default_engines() as pool:
            return _Build(config, out, pool, quiet, on_chunk)
    return _Build(config, out, engines, quiet, on_chunk)


def _Build(config: IdentifyConfig, out: Path, engines, quiet: bool, on_chunk) -> Identifier:
    from cc_drake.identify.designs import design_plans

    start = time.perf_counter()
    plans, design = design_plans(config, out, engines, quiet=quiet)
    write_npy_atomic(out / "plans.npy", plans)
    values = train_values(config)
    summaries, failures = simulate_chunks(out / "train", values, plans, engines,
                                          chunk=config.chunk, desc="training cubes",
                                          quiet=quiet, on_chunk=on_chunk)
    if not (out / "posterior.pt").is_file() or not (out / "posterior.json").is_file():
        posterior = Posterior.fit(to_unit(values), summaries, estimator=config.estimator,
                                  seed=derived_seeds(config.seed, "identify/npe")[1])
        posterior.save(out)
    posterior = Posterior.load(out)
    if not (out / "build.json").is_file():
        write_json_atomic(out / "build.json", {
            "design": config.design, "pushes": config.pushes, "budget": config.budget,
            "design_episodes": design["episodes"], "train_cubes": len(values),
            "train_episodes": len(values) * config.pushes,
            "episodes": design["episodes"] + len(values) * config.pushes,
            "failed_train_cubes": int(sum(f is not None for f in failures)),
            "searches": design.get("searches", []), "info": design.get("info"),
            "posterior": posterior.info,
            "seconds_last_session": time.perf_counter() - start,
            "peak_memory_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,
            "diagrams_built": getattr(engines, "diagrams_built", None)})
    return Identifier(config=config, plans=plans, posterior=posterior, folder=out)
