"""Fault injection: an experiment killed again and again must end as if never touched.

:func:`run_fault_injection` runs one command of ``cc-drake experiment`` (e.g. an RQ1
cell) twice in subprocesses, into two folders:

1. ``reference/``: uninterrupted; its timings (start-up, an iteration, the test and
   the writing) set the scale of the kill moments.
2. ``faulted/``: started again and again, each attempt hit by one fault at a random
   moment, uniform over the next stretch of the work the folder still lacks, timed by
   the reference: the start-up and two iterations while the search is unfinished, the
   start-up and 1.5 times the test and writing once it is done, 1.1 times the start-up
   for a rerun of the finished folder (:func:`kill_window`). An attempt resumes what
   the last one checkpointed, so the kills spread over every stage of the unfinished
   seed (start-up, engine build, search, test, writing) in about the proportion of
   their durations, and each attempt has a fair chance to move on:

   - SIGKILL of the whole command (its process group: the driver and its rollout
     workers), until ``kills`` attempts have been killed;
   - SIGKILL of one rollout worker process (``--backend processes``) in
     ``worker_kills`` of the attempts (every other attempt while the seed is
     unfinished): the first worker alive a random while (uniform, up to a quarter of the
     longest delay) after the command's workers are up, the command then left to go on
     for 3-6 s (enough for the engine to restart it) before a SIGKILL of the command, if
     it still runs; survived when
     the engine restarted the worker (a new worker process appeared, or its warning
     says "restarting") and the attempt ended well or by that SIGKILL;
   - one attempt started under a file-size limit of 4 KiB (``RLIMIT_FSIZE``, the
     ``ulimit -f`` of a full disk) once the folder has a checkpoint (or half the kills
     are done), left to run until a write fails: it must end with exit 2 and an error
     naming the file, without a traceback;

   then resumed without faults to the end.

The two folders must then hold the same results: every seed's best plan and test
arrays bitwise, its CEM state, its iterations (timings aside), its test scores (timings
aside), the folder's ``results.json`` rows (timings aside), and every manifest intact
(:func:`cc_drake.experiment.manifest.verify_folder`). The summary (returned, and
written by ``experiments/fault_injection.py``) counts the faults injected and survived.
"""

from __future__ import annotations

import json
import os
import resource
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from cc_drake.experiment.layout import ResultsPaths, SeedPaths
from cc_drake.experiment.manifest import MANIFEST_NAME

__all__ = ["compare_results", "kill_window", "run_fault_injection"]

TIMING_KEYS = ("seconds", "sim_seconds", "score_seconds", "timing", "test_seconds",
               "build_seconds", "search_seconds")
BITWISE = (SeedPaths.BEST_PLAN, SeedPaths.TEST_TRAJECTORIES, SeedPaths.TEST_LABELS,
           SeedPaths.TEST_FACTORS, SeedPaths.SCENARIO)


def _command(out: Path, args: list[str]) -> list[str]:
    return [sys.executable, "-m", "cc_drake", "experiment", *args, "--quiet", "--out", str(out)]


def _launch(out: Path, args: list[str], *, file_limit: int | None = None) -> subprocess.Popen:
    def limit() -> None:
        resource.setrlimit(resource.RLIMIT_FSIZE, (file_limit, file_limit))

    return subprocess.Popen(_command(out, args), stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, text=True, start_new_session=True,
                            preexec_fn=None if file_limit is None else limit)


def _kill(process: subprocess.Popen) -> None:
    """SIGKILL the command's whole process group (the driver and its workers)."""
    try:
        os.killpg(process.pid, signal.SIGKILL)
    except ProcessLookupError:
        pass


def _workers(pid: int) -> list[int]:
    """The rollout worker processes (multiprocessing's spawned children) of ``pid``."""
    found = []
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            stat = Path(f"/proc/{entry}/stat").read_text()
            command = Path(f"/proc/{entry}/cmdline").read_bytes()
        except OSError:
            continue
        parent = int(stat.rsplit(")", 1)[1].split()[1])  # the field after the state
        if parent == pid and b"spawn_main" in command:
            found.append(int(entry))
    return sorted(found)


def _progress(out: Path) -> dict[str, Any]:
    """Iterations checkpointed and seeds finished so far in a results folder."""
    iterations, finished = 0, 0
    for seed in ResultsPaths(out).seed_folders():
        try:
            iterations += len(json.loads(seed.checkpoint.read_text())["rows"])
        except (OSError, ValueError, KeyError):
            pass
        finished += (seed.path / MANIFEST_NAME).exists()
    return {"iterations": iterations, "finished_seeds": finished}


class _Reference:
    """The uninterrupted run, in the background; :meth:`wait` -> its timings."""

    def __init__(self, out: Path, args: list[str]):
        self.out, self.args, self.start = out, args, time.monotonic()
        self.process = _launch(out, args)
        self.first: float | None = None
        self.interruptions: list[int] = []

    def poll(self) -> None:
        if self.first is None and any(seed.checkpoint.exists() for seed
                                      in ResultsPaths(self.out).seed_folders()):
            self.first = time.monotonic() - self.start
        code = self.process.poll()
        if code in (130, 143, -signal.SIGTERM, -signal.SIGINT) and len(self.interruptions) < 5:
            # stopped from outside (a shared machine): it resumes, as any run does
            self.process.communicate()
            self.interruptions.append(code)
            self.process = _launch(self.out, self.args)

    def wait(self) -> dict[str, Any]:
        while True:
            self.poll()
            if self.process.poll() is not None and self.process.poll() not in (
                    130, 143, -signal.SIGTERM, -signal.SIGINT):
                break
            if self.process.poll() is not None and len(self.interruptions) >= 5:
                break
            time.sleep(0.05)
        timing = _reference_timing(self.out, self.process, self.start, self.first)
        return {**timing, "interrupted_from_outside": self.interruptions}


def kill_window(reference: dict[str, Any], progress: dict[str, Any]) -> float:
    """The seconds a kill moment is drawn from (uniformly), given what the faulted
    folder holds (``progress``) and the reference's timings: its start-up (to the first
    checkpoint, less one iteration) and two iterations while the search is unfinished;
    the start-up and 1.5 times the test and writing once the search is done; 1.1 times
    the start-up for a rerun of a finished folder.

    >>> timing = {"seconds": 40.0, "first_checkpoint_seconds": 15.0,
    ...           "iteration_seconds": 5.0, "iterations": 4}
    >>> [kill_window(timing, {"iterations": i, "finished_seeds": 0}) for i in (0, 4)]
    [20.0, 25.0]
    """
    iteration = reference["iteration_seconds"]
    startup = max(0.2, reference["first_checkpoint_seconds"] - iteration)
    if progress["finished_seeds"]:
        return 1.1 * startup
    total = reference["iterations"]
    if progress["iterations"] < total:
        return startup + 2.0 * iteration
    rest = max(1.0, reference["seconds"] - reference["first_checkpoint_seconds"]
               - (total - 1) * iteration)
    return startup + 1.5 * rest


def _reference(out: Path, args: list[str]) -> dict[str, Any]:
    """Run the reference; its wall time and the time its first checkpoint appeared."""
    return _Reference(out, args).wait()


def _reference_timing(out: Path, process, start: float, first: float | None) -> dict[str, Any]:
    _, error = process.communicate()
    if process.returncode != 0:
        raise RuntimeError(f"the reference run failed (exit {process.returncode}): {error}")
    seconds = time.monotonic() - start
    iteration = float(np.median([row["seconds"] for seed in ResultsPaths(out).seed_folders()
                                 for row in json.loads(seed.checkpoint.read_text())["rows"]]))
    return {"seconds": seconds, "first_checkpoint_seconds": first or seconds,
            "iteration_seconds": iteration, "iterations": _progress(out)["iterations"]}


def _kill_a_worker(process: subprocess.Popen, record: dict[str, Any], *, delay: float,
                   rng: np.random.Generator) -> None:
    """Once the command's rollout workers are up, wait ``delay`` more seconds, SIGKILL
    the first worker alive from then on (the engine keeps its workers for one stage,
    the search or the test, so there may be none at that very moment), let the command
    go on (its engine restarts the worker) for a random while, then SIGKILL the command
    if it still runs. ``record["restarted"]``: a new worker appeared after the kill."""
    workers = []
    while process.poll() is None and not workers:
        workers = _workers(process.pid)
        time.sleep(0.05)
    deadline = time.monotonic() + delay
    while process.poll() is None and time.monotonic() < deadline:
        time.sleep(0.01)
    workers = []
    while process.poll() is None and not workers:
        workers = _workers(process.pid)
        time.sleep(0.01)
    if not workers:
        record["injected"] = False  # the command ended first
        return
    victim = int(rng.choice(workers))
    os.kill(victim, signal.SIGKILL)
    record.update(injected=True, worker_pid=victim)
    more = float(rng.uniform(3.0, 6.0))
    deadline = time.monotonic() + more
    seen = set(workers)
    while process.poll() is None and time.monotonic() < deadline:
        seen.update(_workers(process.pid))
        time.sleep(0.05)
    record["restarted"] = len(seen - set(workers)) > 0
    if process.poll() is None:
        _kill(process)
        record["then_sigkill_after"] = round(more, 3)


def _attempt(out: Path, args: list[str], *, fault: str, delay: float,
             rng: np.random.Generator) -> dict[str, Any]:
    """One attempt of the faulted run with one fault at ``delay`` seconds."""
    process = _launch(out, args, file_limit=4096 if fault == "disk_full" else None)
    record: dict[str, Any] = {"fault": fault, "delay": round(delay, 3)}
    deadline = time.monotonic() + (0.0 if fault == "worker_sigkill" else delay)
    while process.poll() is None and time.monotonic() < deadline:
        time.sleep(0.01)
    if fault == "sigkill" and process.poll() is None:
        _kill(process)
        record["injected"] = True
    elif fault == "worker_sigkill" and process.poll() is None:
        _kill_a_worker(process, record, delay=delay, rng=rng)
    _, error = process.communicate()
    record["exit"] = process.returncode
    record.setdefault("injected", fault == "disk_full")
    if fault == "disk_full":
        lines = [line for line in error.splitlines() if line.strip()]
        record["error"] = lines[-1] if lines else ""
        record["clear_error"] = (process.returncode == 2 and "File too large" in error
                                 and "Traceback" not in error)
    elif process.returncode not in (0, -signal.SIGKILL):
        record["error"] = error.strip().splitlines()[-1:] or [""]
    if fault == "worker_sigkill" and record["injected"]:
        said = [line.split("Warning: ", 1)[-1].strip() for line in error.splitlines()
                if "restarting" in line]
        record["engine_said"] = said[0] if said else ""
    record.update(_progress(out))
    return record


def run_fault_injection(*, out: str | os.PathLike, args: list[str], kills: int = 20,
                        worker_kills: int = 3, seed: int = 0, max_attempts: int | None = None,
                        longest: float | None = None) -> dict[str, Any]:
    """Run the reference and the faulted run of ``cc-drake experiment ARGS`` below
    ``out`` (module doc); the summary. args: the command's arguments after
    ``experiment`` (they should include ``--backend processes`` for worker kills).
    longest: the longest kill delay in seconds; given, the reference runs beside the
    faulted run instead of before it (worker kills then come after the faulted run's
    own first checkpoint)."""
    out = Path(out)
    if kills < 1 or worker_kills < 0:
        raise ValueError(f"kills {kills} must be >= 1 and worker_kills {worker_kills} >= 0")
    for name in ("reference", "faulted"):
        if (out / name).exists():
            raise ValueError(f"{out / name} exists: give a fresh --out")
    out.mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(seed)
    start = time.monotonic()
    if longest is None:
        background = None
        reference = _reference(out / "reference", args)
        longest = reference["seconds"]
    else:
        background = _Reference(out / "reference", args)
    faults = ["worker_sigkill"] * worker_kills
    attempts: list[dict[str, Any]] = []
    max_attempts = 3 * (kills + worker_kills) if max_attempts is None else max_attempts
    disk_full_done = False
    while len(attempts) < max_attempts:
        killed = sum(a["fault"] == "sigkill" and a["exit"] == -signal.SIGKILL for a in attempts)
        if killed >= kills and not faults and disk_full_done:
            break
        progress = _progress(out / "faulted")
        if progress["finished_seeds"]:
            faults = []  # nothing left for a worker to do: no worker kill possible
        if not disk_full_done and (progress["iterations"] >= 1 or killed >= kills // 2):
            fault, disk_full_done = "disk_full", True
        elif faults and progress["finished_seeds"] == 0 and (
                not attempts or attempts[-1]["fault"] != "worker_sigkill"):
            fault = faults.pop()  # every other attempt while the seed is unfinished
        else:
            fault = "sigkill"
        # a worker is killed once the engine runs: after the reference's first checkpoint
        if background is not None:
            background.poll()
        if fault == "worker_sigkill":  # counted from the moment the workers are up
            delay = float(rng.uniform(0.2, 0.25 * longest))
        elif background is not None:
            delay = float(np.exp(rng.uniform(np.log(0.2), np.log(longest))))
        else:
            delay = float(rng.uniform(0.2, kill_window(reference, progress)))
        attempts.append(_attempt(out / "faulted", args, fault=fault, delay=delay, rng=rng))
        if fault == "worker_sigkill" and not attempts[-1]["injected"]:
            faults.append(fault)  # no worker was alive at that moment: try again later
    final = _launch(out / "faulted", args)
    _, error = final.communicate()
    if background is not None:
        reference = background.wait()
    comparison = compare_results(out / "faulted", out / "reference")
    return _summary(args, reference, attempts, final.returncode, error, comparison,
                    seconds=time.monotonic() - start, longest=longest)


def _summary(args, reference, attempts, final_exit, final_error, comparison, *,
             seconds: float, longest: float) -> dict[str, Any]:
    from cc_drake.experiment.manifest import verify_folder

    sigkills = [a for a in attempts if a["fault"] == "sigkill" and a["exit"] == -signal.SIGKILL]
    workers = [a for a in attempts if a["fault"] == "worker_sigkill" and a["injected"]]
    disk = [a for a in attempts if a["fault"] == "disk_full"]
    unexpected = [a for a in attempts if a["exit"] not in (0, -signal.SIGKILL)
                  and a["fault"] != "disk_full"]
    check = verify_folder(comparison["faulted"])
    iterations = _progress(comparison["reference"])["iterations"]
    return {
        "command": ["cc-drake", "experiment", *args],
        "reference_seconds": round(reference["seconds"], 1),
        "reference_interrupted_from_outside": reference.get("interrupted_from_outside", []),
        "longest_delay_seconds": round(longest, 1),
        "faults_injected": {"driver_sigkill": len(sigkills), "worker_sigkill": len(workers),
                            "disk_full": len(disk)},
        "driver_sigkills_by_stage": _by_stage(sigkills, iterations),
        "faults_survived": {
            "driver_sigkill": len(sigkills) if final_exit == 0 else 0,
            "worker_sigkill": sum(a["exit"] in (0, -signal.SIGKILL)
                                  and (a["restarted"] or bool(a["engine_said"]))
                                  for a in workers),
            "disk_full": sum(bool(a.get("clear_error")) for a in disk)},
        "attempts_that_failed_otherwise": unexpected,
        "final_exit": final_exit,
        "final_error": final_error.strip().splitlines()[-1:] if final_exit else [],
        "manifests_intact": check.ok,
        "results_equal": comparison["equal"],
        "differences": comparison["differences"],
        "compared": comparison["compared"],
        "attempts": attempts,
        "seconds": round(seconds, 1),
    }


def _by_stage(attempts: list[dict[str, Any]], iterations: int) -> dict[str, int]:
    """How many of ``attempts`` were killed in each stage, told by what the folder held
    just after the kill (``iterations``: the reference's checkpointed iterations)."""
    stages = {"before_first_checkpoint": 0, "search": 0, "test_and_writing": 0,
              "finished_seed": 0}
    for attempt in attempts:
        if attempt["finished_seeds"]:
            stages["finished_seed"] += 1
        elif attempt["iterations"] == 0:
            stages["before_first_checkpoint"] += 1
        elif attempt["iterations"] < iterations:
            stages["search"] += 1
        else:
            stages["test_and_writing"] += 1
    return stages


def _without_timing(data: Any) -> Any:
    if isinstance(data, dict):
        return {k: _without_timing(v) for k, v in data.items() if k not in TIMING_KEYS}
    if isinstance(data, list):
        return [_without_timing(v) for v in data]
    return data


def compare_results(faulted: Path, reference: Path) -> dict[str, Any]:
    """What differs between two results folders of one config, timings aside."""
    faulted, reference = Path(faulted), Path(reference)
    differences, compared = [], []
    seeds = sorted(seed.path.relative_to(reference)
                   for seed in ResultsPaths(reference).seed_folders())
    for seed in seeds:
        for name in BITWISE:
            compared.append(f"{seed}/{name}")
            a, b = faulted / seed / name, reference / seed / name
            if not a.is_file() or a.read_bytes() != b.read_bytes():
                differences.append(f"{seed}/{name}")
        for name in (SeedPaths.CHECKPOINT, SeedPaths.TEST_SCORES):
            compared.append(f"{seed}/{name}")
            try:
                a, b = (json.loads((d / seed / name).read_text()) for d in (faulted, reference))
            except (OSError, ValueError):
                differences.append(f"{seed}/{name}")
                continue
            if _without_timing(a) != _without_timing(b):
                differences.append(f"{seed}/{name}")
    compared.append(ResultsPaths.RESULTS_JSON)
    try:
        a, b = (json.loads(ResultsPaths(d).results_json.read_text()) for d in (faulted, reference))
        if _without_timing(a) != _without_timing(b):
            differences.append(ResultsPaths.RESULTS_JSON)
    except (OSError, ValueError):
        differences.append(ResultsPaths.RESULTS_JSON)
    return {"equal": not differences and bool(seeds), "differences": differences,
            "compared": compared, "faulted": faulted, "reference": reference}
