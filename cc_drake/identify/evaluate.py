"""Evaluate an identifier: calibration on held-out cubes, and on a recording's cubes.

Held-out cubes are drawn from the prior (every factor over its full range) with their
own seed (``derived_seeds(seed, "identify/heldout")``, apart from the training cubes'),
so identifiers of every design are tested on the same cubes. Their pushes are simulated
in chunks kept in ``DIR/evaluation/heldout/`` (a rerun reuses them). Per factor:
coverage of the 50 % and 90 % intervals with binomial intervals, SBC ranks, the error
of the posterior mean as a fraction of the range (:mod:`cc_drake.identify.calibration`).

With a recording (:mod:`cc_drake.fidelity.recording`, its plans the build's
``plans.npy``), its cubes are identified from the recorded episodes; with
``drake_twin`` the same cubes are also simulated in Drake and identified, so both rows
come from the same factor values. Files in ``DIR/evaluation/``: results.json, table.md, per_cube.csv,
coverage.png/svg, sbc.png/svg, posteriors.png/svg.
"""

from __future__ import annotations

import csv
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from cc_drake.experiment.config import derived_seeds
from cc_drake.factors import FACTOR_NAMES
from cc_drake.files import write_json_atomic, write_text_atomic
from cc_drake.identify.build import Identifier, default_engines
from cc_drake.identify.calibration import factor_table
from cc_drake.identify.simulate import WIDTHS, sample_cubes, simulate_chunks

__all__ = ["EvaluationReport", "check_recording", "evaluate_identifier", "factor_sets_json",
           "heldout_values", "original_values", "recording_summaries"]


@dataclass(frozen=True)
class EvaluationReport:
    out: Path
    results: dict
    table: str


def heldout_values(count: int, seed: int = 0) -> np.ndarray:
    """(count, 5) held-out cubes from the prior, independent of any build's."""
    return sample_cubes(count, derived_seeds(seed, "identify/heldout")[0])


def original_values(count: int, seed: int = 0) -> np.ndarray:
    """(count, 5) cubes for a recording on the original, from the prior, apart from the
    training and the held-out cubes; :func:`factor_sets_json` writes them for
    ``record_runs.py``."""
    return sample_cubes(count, derived_seeds(seed, "identify/original")[0])


def factor_sets_json(values) -> str:
    """A JSON list of ``{factor: value}`` dicts, the recorder's FACTORS.json."""
    import json

    return json.dumps([dict(zip(FACTOR_NAMES, map(float, row), strict=True)) for row in values])


def check_recording(identifier: Identifier, path) -> object:
    """The recording at ``path``, refused (ValueError naming the file) unless its plans
    are the identifier's ``plans.npy``."""
    from cc_drake.fidelity.recording import load_recording

    recording = load_recording(path)
    plans = identifier.plans
    if recording.plans.shape != plans.shape or not np.allclose(recording.plans, plans,
                                                               atol=1e-6, rtol=0.0):
        raise ValueError(
            f"recording {path}: its plans {recording.plans.shape} are not "
            f"{identifier.folder / 'plans.npy'} {plans.shape}; record the identifier's "
            "plans (cc-drake identify build writes them as plans.npy)")
    return recording


def recording_summaries(recording) -> tuple[np.ndarray, np.ndarray]:
    """(F, 63 K) summaries of a recording's F cubes (its P = K plans, in order) and
    their factor values (F, 5)."""
    from cc_drake.identify.summary import push_summaries

    quaternion_wxyz = recording.cube_quaternion_xyzw[..., [3, 0, 1, 2]]
    parts = [push_summaries(recording.cube_position[:, p], quaternion_wxyz[:, p],
                            recording.q[:, p]) for p in range(recording.num_plans)]
    summaries = np.concatenate(parts, axis=1)
    summaries[~np.all(np.isfinite(summaries), axis=1)] = np.nan
    values = np.array([[getattr(f, n) for n in FACTOR_NAMES] for f in recording.factor_sets])
    return summaries, values


def _draws(identifier: Identifier, summaries, seed: int) -> np.ndarray:
    """(M, S, 5) posterior draws in factor units."""
    from cc_drake.identify.build import SAMPLES
    from cc_drake.identify.simulate import from_unit

    return from_unit(identifier.posterior.sample(summaries, SAMPLES, seed=seed))


def _rows(values, draws) -> tuple[list[dict], int]:
    good = np.all(np.isfinite(draws[:, 0, :]), axis=1)
    return factor_table(values[good], draws[good], WIDTHS, FACTOR_NAMES), int((~good).sum())


def evaluate_identifier(*, directory, cubes: int = 200, recording=None, drake_twin: bool = False,
                        seed: int = 0, engines=None, quiet: bool = False) -> EvaluationReport:
    """Evaluate the identifier in ``directory`` (see the module doc); the folder, the
    options and the recording are checked before anything is simulated. drake_twin:
    also simulate the recording's cubes in Drake and identify them (the paired rows)."""
    from cc_drake.checks import is_int

    if not is_int(cubes) or cubes < 10:
        raise ValueError(f"cubes {cubes!r} is invalid: must be an integer >= 10")
    identifier = Identifier.load(directory)
    loaded = check_recording(identifier, recording) if recording is not None else None
    if engines is None:
        with default_engines() as pool:
            return evaluate_identifier(directory=directory, cubes=cubes, recording=recording,
                                       drake_twin=drake_twin, seed=seed, engines=pool,
                                       quiet=quiet)
    out = Path(directory) / "evaluation"
    values = heldout_values(cubes, seed)
    start = time.perf_counter()
    summaries, failures = simulate_chunks(out / "heldout", values, identifier.plans, engines,
                                          chunk=identifier.config.chunk, desc="held-out cubes",
                                          quiet=quiet)
    draws = _draws(identifier, summaries, seed)
    leakage = identifier.posterior.last_leakage
    rows, failed = _rows(values, draws)
    results = {"directory": str(directory), "config": identifier.config.to_dict(),
               "posterior": identifier.posterior.info, "seed": seed,
               "heldout": {"cubes": cubes, "failed": failed, "rows": rows,
                           "leakage_mean": float(np.nanmean(leakage)),
                           "leakage_max": float(np.nanmax(leakage))}}
    per_cube = {"heldout": (values, draws, failures)}
    if loaded is not None:
        info, recorded = _recording_rows(identifier, loaded, out, engines, seed, quiet,
                                         drake_twin)
        results["recording"] = info
        per_cube.update(recorded)
    results["seconds"] = time.perf_counter() - start
    table = _table(results)
    write_json_atomic(out / "results.json", results)
    write_text_atomic(out / "table.md", table)
    _write_per_cube(out / "per_cube.csv", per_cube)
    from cc_drake.identify.plots import write_plots

    write_plots(out, results, per_cube)
    return EvaluationReport(out=out, results=results, table=table)


def _recording_rows(identifier, recording, out, engines, seed, quiet, drake_twin):
    summaries, values = recording_summaries(recording)
    original = _draws(identifier, summaries, seed)
    leakage = identifier.posterior.last_leakage
    original_rows, original_failed = _rows(values, original)
    info = {"source": str(recording.source), "cubes": len(values),
            "original": {"failed": original_failed, "rows": original_rows,
                         "leakage_mean": float(np.nanmean(leakage)),
                         "leakage_max": float(np.nanmax(leakage))}}
    per_cube = {"recording_original": (values, original, [None] * len(values))}
    if not drake_twin:
        return info, per_cube
    drake_summaries, drake_failures = simulate_chunks(
        out / "recording_drake", values, identifier.plans, engines,
        chunk=identifier.config.chunk, desc="recording cubes in Drake", quiet=quiet)
    drake = _draws(identifier, drake_summaries, seed)
    drake_rows, drake_failed = _rows(values, drake)
    info["drake"] = {"failed": drake_failed, "rows": drake_rows}
    per_cube["recording_drake"] = (values, drake, drake_failures)
    return info, per_cube


def _table(results: dict) -> str:
    config = results["config"]
    lines = [f"# Identifier: {config['design']} design, K = {config['pushes']} pushes, "
             f"budget {config['budget']} episodes, seed {config['seed']}", ""]
    sets = [("held-out Drake cubes", results["heldout"])]
    if "recording" in results:
        sets.append(("recording: the original's episodes", results["recording"]["original"]))
        if "drake" in results["recording"]:
            sets.append(("recording's cubes simulated in Drake", results["recording"]["drake"]))
    for title, block in sets:
        count = block["rows"][0]["cubes"] if block["rows"] else 0
        leak = (f"; draws outside the prior, clipped: mean {block['leakage_mean']:.3f}, "
                f"max {block['leakage_max']:.3f}" if "leakage_mean" in block else "")
        lines += [f"## {title} ({count} cubes, {block['failed']} failed{leak})", "",
                  "| factor | coverage 50 % [95 % CI] | coverage 90 % [95 % CI] | "
                  "error / range (mean ± se) | 90 % width / range | SBC p |",
                  "|---|---|---|---|---|---|"]
        for row in block["rows"]:
            c50, c90 = row["coverage50_ci"], row["coverage90_ci"]
            lines.append(
                f"| {row['factor']} | {row['coverage50']:.2f} [{c50[0]:.2f}, {c50[1]:.2f}] | "
                f"{row['coverage90']:.2f} [{c90[0]:.2f}, {c90[1]:.2f}] | "
                f"{row['error_fraction']:.3f} ± {row['error_fraction_se']:.3f} | "
                f"{row['width90_fraction']:.3f} | {row['sbc_p_value']:.2g} |")
        lines.append("")
    return "\n".join(lines)


def _write_per_cube(path: Path, per_cube: dict) -> None:
    header = ["set", "cube", "failure"] + [f"{n}_{k}" for n in FACTOR_NAMES
                                            for k in ("true", "mean", "low90", "high90")]
    rows = []
    for name, (values, draws, failures) in per_cube.items():
        mean = draws.mean(axis=1)
        low, high = np.quantile(draws, [0.05, 0.95], axis=1)
        for i in range(len(values)):
            cells = [name, i, failures[i] or ""]
            for d in range(len(FACTOR_NAMES)):
                cells += [f"{values[i, d]:.6g}", f"{mean[i, d]:.6g}", f"{low[i, d]:.6g}",
                          f"{high[i, d]:.6g}"]
            rows.append(cells)
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(header)
        writer.writerows(rows)

