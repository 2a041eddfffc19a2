"""The local Ray's processes end with the process that started them, however it ends.

``ray.shutdown()`` stops a local Ray cleanly, but a driver killed with SIGKILL leaves
Ray's dashboard and runtime-env agents running for about a minute (the runtime-env
agent waits out aiohttp's 60 s shutdown before it notices). :func:`start_reaper` starts a
small watcher process (this file run as a script, standard library only, in its own
session so a signal to the driver's group does not reach it) that:

- every 0.5 s notes the driver's descendants that are Ray's (their command line names
  Ray's package or a ``ray::`` worker), with their start times, so that a process
  re-parented after the driver died is still known and a reused PID is not;
- when its standard input closes (the driver closed it after ``ray.shutdown()``, or the
  driver died and the kernel closed it), sends SIGTERM to those still alive, then
  SIGKILL to any left after 2 s, and exits.

Linux only (it reads ``/proc``); elsewhere :func:`start_reaper` returns None.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import threading
import time

__all__ = ["RAY_MARKERS", "alive", "ray_processes_of", "start_reaper"]

RAY_MARKERS = (b"/ray/", b"ray::")
"""A command line holding one of these is one of Ray's processes (its package path, or
a worker's ``ray::`` title)."""
POLL_SECONDS = 0.5
GRACE_SECONDS = 2.0


def start_reaper() -> subprocess.Popen | None:
    """The watcher of this process's Ray processes (see the module's docstring); close
    its ``stdin`` after ``ray.shutdown()`` to have it end any that are left."""
    if not os.path.isdir("/proc/self"):
        return None
    return subprocess.Popen([sys.executable, "-I", os.path.abspath(__file__), str(os.getpid())],
                            stdin=subprocess.PIPE, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, start_new_session=True)


def _stat(pid: int) -> tuple[int, int] | None:
    """(parent PID, start time in clock ticks) of ``pid``, or None if it is gone."""
    try:
        with open(f"/proc/{pid}/stat", "rb") as file:
            text = file.read()
    except OSError:
        return None
    fields = text[text.rindex(b")") + 2:].split()  # after "pid (comm) "
    return int(fields[1]), int(fields[19])


def _is_ray(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/cmdline", "rb") as file:
            cmdline = file.read()
    except OSError:
        return False
    return any(marker in cmdline for marker in RAY_MARKERS)


def _descendants(root: int) -> dict[int, int]:
    """{pid: start time} of every process below ``root``."""
    parents: dict[int, list[tuple[int, int]]] = {}
    for name in os.listdir("/proc"):
        if name.isdigit():
            stat = _stat(int(name))
            if stat is not None:
                parents.setdefault(stat[0], []).append((int(name), stat[1]))
    found, todo = {}, [root]
    while todo:
        for pid, start in parents.get(todo.pop(), ()):
            if pid not in found:
                found[pid] = start
                todo.append(pid)
    return found


def ray_processes_of(driver: int) -> dict[int, int]:
    """{pid: start time} of the Ray processes below ``driver`` (this one left out)."""
    me = os.getpid()
    return {pid: start for pid, start in _descendants(driver).items()
            if pid != me and _is_ray(pid)}


def alive(pid: int, start: int) -> bool:
    """Whether process ``pid`` still runs and is the one that started at ``start``."""
    stat = _stat(pid)
    return stat is not None and stat[1] == start


def _watch(driver: int, seen: dict[int, int], lock: threading.Lock) -> None:
    while True:
        found = ray_processes_of(driver)
        with lock:
            seen.update(found)
        time.sleep(POLL_SECONDS)


def _reap(seen: dict[int, int]) -> None:
    for sig in (signal.SIGTERM, signal.SIGKILL):
        left = {pid: start for pid, start in seen.items() if alive(pid, start)}
        for pid in left:
            try:
                os.kill(pid, sig)
            except OSError:
                pass
        deadline = time.monotonic() + GRACE_SECONDS
        while sig == signal.SIGTERM and time.monotonic() < deadline:
            if not any(alive(pid, start) for pid, start in left.items()):
                return
            time.sleep(0.1)


def _main(driver: int) -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C reaches the driver, not us
    seen: dict[int, int] = {}
    lock = threading.Lock()
    threading.Thread(target=_watch, args=(driver, seen, lock), daemon=True).start()
    while sys.stdin.buffer.read(4096):  # until the driver closes it or dies
        pass
    with lock:
        _reap(dict(seen))


if __name__ == "__main__":
    _main(int(sys.argv[1]))
