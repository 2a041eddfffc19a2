"""The paper's whole programme: every cell of its Tables 2-9, resumable, priced first.

:func:`plan_programme` lays the programme out as results folders of
:func:`~cc_drake.experiment.runner.run_experiment` inside one folder ``DIR``:

- per research question and planner, the *paper's rows* with ``seeds`` seeds: RQ1's five
  factors (``DIR/rq1_<planner>``), RQ2's F and level 6 of both chains
  (``DIR/rq2_<planner>_rows``), RQ3's F and gap level 4 (``DIR/rq3_<planner>_rows``),
  all of RQ4 and RQ5 (``DIR/rq4_<planner>``, ``DIR/rq5_<planner>``);
- the *other levels* with one seed (RQ2 levels 1-5, RQ3 levels 1-3:
  ``DIR/rq2_<planner>_levels``, ``DIR/rq3_<planner>_levels``);
- the controls (``random``, ``ppo-frozen``) run RQ1 and the paper's rows of RQ2 and RQ3
  only: they answer whether the search, and learning, buy anything there.

RQ2's and RQ3's F row is RQ1's cell of the same seed: copied from ``DIR/rq1_<planner>``
(``reuse``) when that folder has it, never run twice. After the parts run, the parts of a
research question and planner are joined, without simulating, into ``DIR/<rq>_<planner>``
(``reuse_only``), the folder ``cc-drake report`` reads; ``DIR/report.md`` is the report of
the joined folders (the tables with intervals and the conclusions table).

:func:`price` counts what is left (cells x seeds without ``test_scores.json`` in their
part folder nor a reusable copy; a search's finished iterations are subtracted; an F row
that RQ1's part of the same programme runs is counted there only) in
episodes (one cube simulated under one plan: the search's plans on the fit + eval
objects, then the best plan on the fit and test objects) and in hours, at the seconds per
episode measured on the seeds ``DIR`` already holds, or, with none, at
:data:`DEFAULT_EPISODE_SECONDS`.
"""

from __future__ import annotations

import dataclasses
import json
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from cc_drake.experiment.config import PLANNERS, ExperimentConfig
from cc_drake.experiment.layout import ResultsPaths
from cc_drake.scenarios import RESEARCH_QUESTIONS

__all__ = ["DEFAULT_EPISODE_SECONDS", "Part", "Price", "plan_programme", "price"]

DEFAULT_EPISODE_SECONDS = 0.075
"""Wall seconds per episode of a programme run alone on this 2-core machine with the
default 2 threaded rollout workers, on the contact scene (4 ms); used to price a programme
whose folder holds no finished seed yet. Measured: ``cc-drake paper --rq rq5 --planners ppo
--seeds 3`` ran its 37 440 episodes in 46.9 min, 0.0751 s each, build, scoring, test and
report included (``docs/results/rq5_ppo_contact/paper_timing.json``). The figure fixed
before that run, 0.096 s (derived from CEM cells run two at a time and the thread scaling
of ``docs/bench_rollout.json``), priced it 28 % high; the previous 2 ms scene's, 0.16 s,
would have priced it 113 % high."""
CONTROLS = ("random", "ppo-frozen")
OTHER_LEVELS = {"rq2": [1, 2, 3, 4, 5], "rq3": [1, 2, 3]}
PAPER_LEVELS = {"rq2": [0, 6], "rq3": [0, 4]}


@dataclass(frozen=True)
class Part:
    """One results folder of the programme: its config, folder, the folders it copies
    finished cells x seeds from, and the joined folder it belongs to."""

    config: ExperimentConfig
    out: Path
    reuse: tuple[Path, ...]
    joined: Path


@dataclass(frozen=True)
class Price:
    """What is left to run: cells x seeds, episodes and hours (at ``episode_seconds``,
    measured on ``measured_on`` finished seeds, 0: the default)."""

    items: int
    items_done: int
    episodes: int
    episode_seconds: float
    measured_on: int
    per_part: tuple[tuple[str, int, int], ...]

    @property
    def hours(self) -> float:
        return self.episodes * self.episode_seconds / 3600.0

    def text(self) -> str:
        """A few lines: the programme's size, what is left, at what cost."""
        source = (f"{self.episode_seconds:.3f} s per episode measured on the {self.measured_on} "
                  "seeds this folder holds" if self.measured_on else
                  f"{self.episode_seconds:.3f} s per episode (this machine's default, "
                  "DEFAULT_EPISODE_SECONDS; this folder holds no finished seed yet)")
        lines = [f"programme: {self.items + self.items_done} cells x seeds, "
                 f"{self.items_done} done, {self.items} to run: {self.episodes} episodes, "
                 f"about {self.hours:.1f} h at {source}"]
        lines += [f"  {name}: {items} cells x seeds, {episodes} episodes"
                  for name, items, episodes in self.per_part if items]
        return "\n".join(lines)


def _check_choice(values: Sequence[str], allowed: Sequence[str], what: str) -> list[str]:
    values = list(dict.fromkeys(values))
    unknown = [v for v in values if v not in allowed]
    if unknown or not values:
        raise ValueError(f"{what} {', '.join(unknown) or '(none)'} is not one of "
                         f"{', '.join(allowed)}")
    return values


def plan_programme(*, out: str | Path, base: ExperimentConfig, rqs: Sequence[str],
                   planners: Sequence[str], seeds: int) -> list[Part]:
    """The parts of the programme (the module doc) in running order: RQ1 first (the F
    rows the others copy), then RQ2-RQ5; ``base`` gives everything but rq, planner,
    levels, chains, seed and seeds (e.g. a profile, a factor). ValueError on an unknown
    rq or planner or seeds < 1."""
    rqs = [rq for rq in RESEARCH_QUESTIONS if rq in _check_choice(rqs, RESEARCH_QUESTIONS,
                                                                 "research question")]
    planners = _check_choice(planners, PLANNERS, "planner")
    if isinstance(seeds, bool) or not isinstance(seeds, int) or seeds < 1:
        raise ValueError(f"seeds {seeds!r} is invalid: must be an integer >= 1")
    out = Path(out)
    parts = []
    for rq in rqs:
        for planner in planners:
            if planner in CONTROLS and rq in ("rq4", "rq5"):
                continue
            joined = out / f"{rq}_{planner}"
            rq1 = (out / f"rq1_{planner}",) if rq in PAPER_LEVELS else ()

            def part(name, levels, count, joined=joined, rq=rq, planner=planner, rq1=rq1):
                factor = None if rq == "rq5" else base.factor  # RQ5's cells have no factor
                config = dataclasses.replace(base, rq=rq, planner=planner, levels=levels,
                                             chains=None, seed=0, seeds=count, factor=factor)
                config.validate()
                return Part(config, out / name, rq1, joined)

            if rq in PAPER_LEVELS:
                parts.append(part(f"{rq}_{planner}_rows", PAPER_LEVELS[rq], seeds))
                if planner not in CONTROLS:
                    parts.append(part(f"{rq}_{planner}_levels", OTHER_LEVELS[rq], 1))
            else:
                parts.append(part(f"{rq}_{planner}", None, seeds))
    return parts


def episodes_per_item(config: ExperimentConfig) -> tuple[int, int]:
    """(episodes of one cell x seed's search, episodes per search iteration): the search
    on fit + eval objects (PPO: one more batch episode for its deterministic policy) and
    the best plan's test (fit + test objects) in the first."""
    batch = sum(config.objects.fit) + sum(config.objects.eval)
    test = sum(config.objects.fit) + sum(config.objects.test)
    if config.planner in ("ppo", "ppo-frozen"):
        per_iteration = config.ppo.episodes_per_update * batch
        return config.ppo.n_iterations * batch + batch + test, per_iteration
    per_iteration = config.cem.n_plans * batch
    return config.cem.n_iterations * per_iteration + test, per_iteration


def _finished(folder: Path, cell: str, seed: int) -> Path | None:
    path = ResultsPaths(folder).seed(cell, seed).test_scores
    return path if path.is_file() else None


def _iterations_done(folder: Path, cell: str, seed: int) -> int:
    path = ResultsPaths(folder).seed(cell, seed).checkpoint
    if not path.is_file():
        return 0
    try:
        return len(json.loads(path.read_text(encoding="utf-8"))["rows"])
    except (ValueError, KeyError, TypeError):
        return 0  # a corrupt checkpoint: the runner names it when the part runs


def price(parts: Sequence[Part], *, episode_seconds: float | None = None) -> Price:
    """What the parts still need (the module doc); simulates nothing."""
    items = done = episodes = 0
    per_part, measured, seconds, measured_episodes = [], 0, 0.0, 0
    outs = {part.out for part in parts}
    for part in parts:
        total, per_iteration = episodes_per_item(part.config)
        left_items = left_episodes = 0
        copied = any(folder in outs for folder in part.reuse)
        for scenario in part.config.scenarios():
            if copied and scenario.name.startswith("rq1/"):
                continue  # the F row: RQ1's part of this programme runs it, this one copies
            for seed in part.config.experiment_seeds:
                found = next((path for path in (_finished(f, scenario.name, seed)
                                                for f in (part.out, *part.reuse)) if path),
                             None)
                if found is not None:
                    done += 1
                    if found.is_relative_to(part.out):
                        scores = json.loads(found.read_text(encoding="utf-8"))
                        if isinstance(scores.get("seconds"), int | float):
                            measured, seconds = measured + 1, seconds + scores["seconds"]
                            measured_episodes += total
                    continue
                left_items += 1
                left_episodes += total - per_iteration * _iterations_done(
                    part.out, scenario.name, seed)
        items, episodes = items + left_items, episodes + left_episodes
        per_part.append((part.out.name, left_items, left_episodes))
    if episode_seconds is None:
        episode_seconds = seconds / measured_episodes if measured else DEFAULT_EPISODE_SECONDS
    return Price(items, done, episodes, float(episode_seconds), measured, tuple(per_part))


def joined_configs(parts: Sequence[Part]) -> dict[Path, tuple[ExperimentConfig, list[Path]]]:
    """Per joined folder whose parts are more than itself: its config (the union of the
    parts' levels, their largest seed count) and the part folders it copies from."""
    groups: dict[Path, list[Part]] = {}
    for part in parts:
        groups.setdefault(part.joined, []).append(part)
    joined = {}
    for folder, members in groups.items():
        if len(members) == 1 and members[0].out == folder:
            continue
        levels = sorted({level for part in members for level in part.config.levels or []})
        config = dataclasses.replace(members[0].config, levels=levels or None,
                                     seeds=max(part.config.seeds for part in members))
        joined[folder] = (config, [part.out for part in members])
    return joined


class Progress:
    """Prints, when a cell x seed finishes, how many are done and the time left: the
    episodes left at the seconds per episode measured in this session (before its first
    finished seed: the programme's price)."""

    def __init__(self, parts: Sequence[Part], first: Price, *, stream, interval: float = 20.0):
        import threading
        import time

        self.parts, self.first, self.stream, self.interval = parts, first, stream, interval
        self._start, self._time = time.perf_counter(), time.perf_counter
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._Watch, name="paper-progress", daemon=True)
        self._last = first.items_done

    def __enter__(self) -> Progress:
        self._thread.start()
        return self

    def __exit__(self, *exc) -> None:
        self._stop.set()
        self._thread.join()
        self.report()

    def _Watch(self) -> None:
        while not self._stop.wait(self.interval):
            self.report(only_on_change=True)

    def report(self, only_on_change: bool = False) -> None:
        now = price(self.parts)
        if only_on_change and now.items_done == self._last:
            return
        self._last = now.items_done
        elapsed = self._time() - self._start
        ran = self.first.episodes - now.episodes
        rate = elapsed / ran if ran > 0 else self.first.episode_seconds
        total = now.items + now.items_done
        print(f"paper: {now.items_done}/{total} cells x seeds done, {elapsed / 3600:.2f} h "
              f"this session, ETA {now.episodes * rate / 3600:.2f} h ({now.episodes} "
              f"episodes at {rate:.3f} s)", file=self.stream, flush=True)


def run_programme(parts: Sequence[Part], *, quiet: bool = False, stream=None,
                  progress_interval: float = 20.0, **options) -> list[Path]:
    """Run every part (resuming what its folder holds), then join them; returns the
    joined folders that hold a finished cell x seed, in programme order. ``options`` go
    to :func:`~cc_drake.experiment.runner.run_experiment` (backend, workers, executor,
    address, cpus_per_cell)."""
    import sys

    from cc_drake.experiment.runner import run_experiment

    stream = sys.stderr if stream is None else stream
    with Progress(parts, price(parts), stream=stream, interval=progress_interval):
        for part in parts:
            reuse = [folder for folder in part.reuse if ResultsPaths(folder).config.is_file()]
            run_experiment(config=part.config, out=part.out, reuse=reuse, quiet=quiet,
                           **options)
    for folder, (config, sources) in joined_configs(parts).items():
        run_experiment(config=config, out=folder, reuse=sources, reuse_only=True, quiet=True)
    folders = list(dict.fromkeys(part.joined for part in parts))
    return [folder for folder in folders if ResultsPaths(folder).results_json.is_file()]
