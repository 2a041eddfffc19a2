"""One run per folder: ``DIR/.cc-drake.lock``, held while a run writes into ``DIR``.

The lock is an exclusive ``flock`` on the file, which the kernel releases when the
holding process dies in any way (SIGKILL included), so a lock left by a dead run is
never mistaken for a live one and PIDs reused by the system do not matter. The file
names the holder (host, PID, start time, command line): a second run into the folder is
refused at once with those details, and a run that finds the name of a holder whose lock
is free (it died without releasing it) takes the folder over with a warning. A clean
release empties the file. (``flock`` is local to a machine: two hosts sharing the
folder over NFS are not kept apart.)
"""

from __future__ import annotations

import datetime
import fcntl
import json
import os
import socket
import sys
import warnings
from pathlib import Path
from typing import Any

__all__ = ["LOCK_NAME", "FolderInUse", "FolderLock"]

LOCK_NAME = ".cc-drake.lock"


class FolderInUse(ValueError):
    """Another live run holds the folder's lock."""


def _holder_text(holder: dict[str, Any] | None) -> str:
    if not holder:
        return "a run that left no details"
    return (f"host {holder.get('host', '?')}, PID {holder.get('pid', '?')}, started "
            f"{holder.get('started', '?')}: {holder.get('command', '?')}")


class FolderLock:
    """``with FolderLock(directory):`` the folder is this process's until the block ends.

    Raises :class:`FolderInUse` (naming the holder) if a live process holds it; warns
    (RuntimeWarning, naming the dead holder) when taking over a lock left by a process
    that died. ``directory`` must exist.
    """

    def __init__(self, directory: str | os.PathLike):
        self.path = Path(directory) / LOCK_NAME
        self._fd: int | None = None

    def acquire(self) -> FolderLock:
        fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = _read(fd)
            os.close(fd)
            raise FolderInUse(
                f"{self.path.parent} is in use by another run ({_holder_text(holder)}; lock "
                f"file {self.path}); wait for it to end or stop it, or choose another "
                "folder") from None
        except BaseException:
            os.close(fd)
            raise
        previous = _read(fd)
        if previous is not None:
            warnings.warn(f"{self.path.parent}: taking over the folder from a run that died "
                          f"without releasing it ({_holder_text(previous)})", RuntimeWarning,
                          stacklevel=3)
        me = {"host": socket.gethostname(), "pid": os.getpid(),
              "started": datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds"),
              "command": " ".join(sys.argv)}
        try:
            os.ftruncate(fd, 0)
            os.pwrite(fd, (json.dumps(me) + "\n").encode("utf-8"), 0)
        except OSError as error:
            os.close(fd)
            raise OSError(error.errno, f"could not write the lock file ({error.strerror})",
                          str(self.path)) from None
        self._fd = fd
        return self

    def release(self) -> None:
        if self._fd is None:
            return
        try:
            os.ftruncate(self._fd, 0)
        except OSError:
            pass  # the lock is released by closing all the same
        os.close(self._fd)
        self._fd = None

    def __enter__(self) -> FolderLock:
        return self.acquire()

    def __exit__(self, *exc) -> None:
        self.release()


def _read(fd: int) -> dict[str, Any] | None:
    """The holder named in the lock file, None if empty; unreadable details as {}."""
    data = os.pread(fd, 65536, 0)
    if not data.strip():
        return None
    try:
        holder = json.loads(data.decode("utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError):
        return {}
    return holder if isinstance(holder, dict) else {}
