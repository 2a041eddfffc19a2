"""Cubes from the prior and the K pushes on them, simulated in chunks that are kept.

Cubes are drawn uniformly over every factor's full range (:data:`cc_drake.FACTOR_RANGES`,
the prior the estimator is trained with), seeded. They are simulated ``chunk`` at a
time: one engine (``cc_drake.rollout.RolloutEngine`` by default) holds a chunk's
diagrams, runs the K plans on them and is closed, so a build holds at most ``chunk``
diagrams at once whatever its size. Each chunk's summaries are saved as
``chunk_XXX.npz`` with a digest of its cubes, the plans and the summary layout; a rerun
reuses every chunk whose digest matches, so an interrupted build resumes where it
stopped and ends with the same numbers.
"""

from __future__ import annotations

import hashlib
import json
import sys
from pathlib import Path

import numpy as np

from cc_drake.factors import FACTOR_NAMES, FACTOR_RANGES, Factors
from cc_drake.identify.summary import PUSH_SUMMARY_SIZE, summaries_from_results

__all__ = ["LOWS", "WIDTHS", "progress", "sample_cubes", "simulate_chunks", "to_unit",
           "from_unit"]

LOWS = np.array([FACTOR_RANGES[n][0] for n in FACTOR_NAMES])
WIDTHS = np.array([FACTOR_RANGES[n][1] - FACTOR_RANGES[n][0] for n in FACTOR_NAMES])
SUMMARY_LAYOUT = f"identify-summary-v1-{PUSH_SUMMARY_SIZE}"
"""Part of every chunk's digest: a change of the summary invalidates saved chunks."""


def to_unit(values) -> np.ndarray:
    """Factor values (..., 5) -> positions in their ranges, in [0, 1]."""
    return (np.asarray(values, dtype=np.float64) - LOWS) / WIDTHS


def from_unit(unit) -> np.ndarray:
    """The inverse of :func:`to_unit`."""
    return LOWS + np.asarray(unit, dtype=np.float64) * WIDTHS


def sample_cubes(count: int, seed: int) -> np.ndarray:
    """(count, 5) factor values drawn uniformly over the full ranges (FACTOR_NAMES order)."""
    rng = np.random.default_rng(seed)
    return from_unit(rng.uniform(0.0, 1.0, (count, len(FACTOR_NAMES))))


def progress(total: int, desc: str, quiet: bool, initial: int = 0):
    """A tqdm bar on stderr counting episodes."""
    from tqdm import tqdm

    return tqdm(total=total, initial=initial, disable=quiet, desc=desc, unit="ep",
                file=sys.stderr, dynamic_ncols=True)


def _digest(values: np.ndarray, plans: np.ndarray) -> str:
    h = hashlib.sha256(SUMMARY_LAYOUT.encode())
    for array in (values, plans):
        h.update(np.ascontiguousarray(array, dtype=np.float64).tobytes())
    return h.hexdigest()[:16]


def _read_chunk(path: Path, digest: str):
    if not path.is_file():
        return None
    with np.load(path, allow_pickle=False) as saved:
        if str(saved["digest"]) != digest:
            return None
        return saved["summaries"], json.loads(str(saved["failures"]))


def simulate_chunks(folder: Path, values: np.ndarray, plans: np.ndarray, engines, *,
                    chunk: int, desc: str = "cubes", quiet: bool = False,
                    on_chunk=None) -> tuple[np.ndarray, list]:
    """Summaries (N, 63 K) of the K ``plans`` on the N cubes ``values`` (N, 5), and each
    cube's failure (``None`` or the first failed push's reason), chunk by chunk in
    ``folder``. ``on_chunk(index)`` is called after each newly simulated chunk."""
    folder.mkdir(parents=True, exist_ok=True)
    plans = np.asarray(plans, dtype=np.float64)
    starts = list(range(0, len(values), chunk))
    paths = [folder / f"chunk_{k // chunk:03d}.npz" for k in starts]
    digests = [_digest(values[k:k + chunk], plans) for k in starts]
    saved = [_read_chunk(p, d) for p, d in zip(paths, digests, strict=True)]
    done = sum(len(values[k:k + chunk]) for k, s in zip(starts, saved, strict=True) if s)
    parts, failures = [], []
    with progress(len(values) * len(plans), desc, quiet, initial=done * len(plans)) as bar:
        for index, (start, path, digest) in enumerate(zip(starts, paths, digests, strict=True)):
            if saved[index] is None:
                saved[index] = _simulate_chunk(path, digest, values[start:start + chunk],
                                               plans, engines)
                bar.update(len(values[start:start + chunk]) * len(plans))
                if on_chunk is not None:
                    on_chunk(index)
            parts.append(saved[index][0])
            failures += saved[index][1]
    return np.concatenate(parts), failures


def _simulate_chunk(path: Path, digest: str, values: np.ndarray, plans: np.ndarray, engines):
    cubes = [Factors(**dict(zip(FACTOR_NAMES, row, strict=True))) for row in values]
    with engines(cubes) as engine:
        results = engine.run(plans)
    summaries = summaries_from_results(results)
    failures = []
    for cube in range(len(cubes)):
        reasons = [r.failures[cube] for r in results if r.failures[cube] is not None]
        failures.append(reasons[0] if reasons else None)
    temporary = path.with_name(f".{path.stem}.tmp.npz")
    np.savez_compressed(temporary, digest=digest, summaries=summaries,
                        failures=json.dumps(failures))
    temporary.replace(path)
    return summaries, failures
