"""Ray for cc-drake: the session behind the ``"ray"`` rollout backend and cell-level
parallelism (``docs/scale.md``).

Ray is an optional extra (``pip install 'cc-drake[ray]'``). Nothing here imports it at
module level; :func:`import_ray` does, with a clear error when it is missing.

- :mod:`cc_drake.rollout.ray_actors`: the ``"ray"`` backend of
  :class:`cc_drake.rollout.engine.RolloutEngine` (one actor per worker, each owning a
  shard of the variations).
- :class:`RaySession`: connect to a cluster (``address="auto"`` or ``"HOST:PORT"``) or
  start Ray on this machine, and shut it down afterwards if it started it; a Ray it
  starts ends with the process however the process ends
  (:mod:`cc_drake.rollout.ray_reaper`: a SIGKILLed driver left Ray's agents running
  for about a minute).
- ``cc_drake.experiment.executor``: cells x seeds as Ray tasks (``--executor ray``).
"""

from __future__ import annotations

import logging
import re
import socket
import subprocess

from cc_drake.rollout.ray_reaper import start_reaper

__all__ = ["RAY_MISSING", "RaySession", "check_address", "death_summary", "ensure_ray",
           "import_ray"]

_PROCESS_SESSION = None  # the session ensure_ray started: it lasts as long as the process

RAY_MISSING = "Ray is not installed: pip install 'cc-drake[ray]' (or 'ray>=2.9,<3')"

_HOST_PORT = re.compile(r"^[A-Za-z0-9_.\-\[\]:]+:\d{1,5}$")


def import_ray():
    """The ``ray`` module; ValueError saying how to install it if it is missing."""
    try:
        import ray
    except ModuleNotFoundError as error:
        if error.name != "ray":
            raise
        raise ValueError(RAY_MISSING) from None
    return ray


def check_address(address: str | None) -> None:
    """ValueError unless ``address`` is None, "auto" or "HOST:PORT"."""
    if address is None or address == "auto" or _HOST_PORT.match(address):
        return
    raise ValueError(f"--address {address!r} is invalid: give auto (the cluster this machine "
                     "belongs to) or HOST:PORT of the cluster's head (ray start --head prints "
                     "it), or leave it out to start Ray on this machine")


def death_summary(error) -> str:
    """What Ray says about a dead worker process, in one line (it does not know the
    signal: a SIGKILL, the out-of-memory killer or a crash look the same)."""
    text = str(error)
    kind = re.search(r"Worker exit type: (\w+)", text)
    detail = re.search(r"Worker exit detail: (.*?\.)", text)
    said = "; ".join(m.group(1) for m in (kind, detail) if m) or text.splitlines()[0]
    return f"died (Ray: {said}; Ray does not report the signal)"


def ensure_ray():
    """The ``ray`` module, connected: a local Ray (all CPUs, no dashboard) is started for
    the rest of the process if none is initialised (Ray stops it at exit)."""
    global _PROCESS_SESSION
    ray = import_ray()
    if not ray.is_initialized():
        _PROCESS_SESSION = RaySession()
        _PROCESS_SESSION.__enter__()
    return ray


class RaySession:
    """``with RaySession(address, num_cpus=K):`` Ray connected for the block.

    address: None starts a fresh local Ray (``num_cpus`` CPUs, default all, no dashboard);
    "auto" or "HOST:PORT" connects to a running cluster. If Ray is already initialised
    (e.g. by the caller) it is used as it is and left running. A cluster that does not
    answer is a ValueError naming the address.
    """

    def __init__(self, address: str | None = None, *, num_cpus: int | None = None):
        check_address(address)
        self.address = address
        self.num_cpus = num_cpus
        self.started = False
        self._reaper: subprocess.Popen | None = None

    def __enter__(self):
        ray = import_ray()
        self._Probe()
        if ray.is_initialized():
            return ray
        options = {"include_dashboard": False, "logging_level": logging.WARNING}
        try:
            if self.address is None:
                ray.init(address="local", num_cpus=self.num_cpus, **options)
            else:
                ray.init(address=self.address, **options)
        except (ConnectionError, RuntimeError, TimeoutError) as error:
            raise ValueError(f"--address {self.address}: no Ray cluster answers there "
                             f"({str(error).splitlines()[0]}); start one with "
                             "`ray start --head` or leave --address out") from None
        self.started = True
        if self.address is None:
            self._reaper = start_reaper()
        return ray

    def _Probe(self) -> None:
        """A quick TCP check of HOST:PORT: ``ray.init`` waits for ever on a dead address."""
        if self.address in (None, "auto"):
            return
        host, port = self.address.rsplit(":", 1)
        try:
            socket.create_connection((host.strip("[]"), int(port)), timeout=5).close()
        except OSError as error:
            raise ValueError(f"--address {self.address}: no Ray cluster answers there "
                             f"({error}); start one with `ray start --head` on the head "
                             "node, or leave --address out to start Ray on this machine") from None

    def __exit__(self, *exc) -> None:
        if self.started:
            import_ray().shutdown()
            self.started = False
        if self._reaper is not None:  # it ends what shutdown left, then itself
            self._reaper.stdin.close()
            try:
                self._reaper.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self._reaper.kill()
            self._reaper = None
