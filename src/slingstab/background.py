"""Process helpers of the forked chart workers (:mod:`slingstab.pipeline`).

The idle-core gate (:func:`busy_cores`, :func:`idle_cores`, ``SLINGSTAB_JOBS``),
whether ``fork`` is safe here, a forked child's signal set-up and exceptions
that survive the trip to the parent.  ``simulate`` no longer forks: its
integration and matplotlib's import run one after the other within the
command's time target.
"""
from __future__ import annotations

import os
import pickle
import signal
import sys


def busy_cores(loadavg_file="/proc/loadavg") -> float:
    """Cores busy with other work now [-].

    Linux: the tasks runnable at this moment (the fourth field of
    ``/proc/loadavg``) less this process.  The 1-minute load average (as
    ``make -l`` uses it) lags: it still counts, for a minute, the previous
    command of a script that runs one command after another, and so would keep
    an idle machine's second core unused.  Elsewhere: that load average.
    """
    try:
        with open(loadavg_file, encoding="ascii") as fh:
            return max(0, int(fh.read().split()[3].split("/")[0]) - 1)
    except (OSError, ValueError, IndexError):
        try:
            return os.getloadavg()[0]
        except (AttributeError, OSError):  # pragma: no cover - no load average
            return 0.0


def idle_cores() -> int:
    """Cores this process may use that no other work occupies now (at least 1) [-]."""
    try:
        cores = len(os.sched_getaffinity(0))
    except (AttributeError, OSError):  # pragma: no cover - not Linux
        cores = os.cpu_count() or 1
    return max(1, int(cores - busy_cores()))


def fork_is_safe() -> bool:
    """True on Linux: a forked child of a process that has loaded numpy and matplotlib is safe there.

    macOS has ``fork`` too, but system frameworks (Accelerate, the Objective-C runtime) may
    not survive it, which is why multiprocessing defaults to spawn there; slingstab then stays
    in one process.
    """
    return hasattr(os, "fork") and sys.platform.startswith("linux")


def jobs_setting() -> int | None:
    """``SLINGSTAB_JOBS`` as a number of processes (None when unset or not a number)."""
    env = os.environ.get("SLINGSTAB_JOBS", "").strip()
    return int(env) if env.isdigit() else None


def child_signals() -> None:
    """Signals in a forked child: SIGINT and SIGHUP reach the whole process group, and the parent
    handles them and ends its children (SIGTERM, left at its default)."""
    for name in ("SIGINT", "SIGHUP"):
        if hasattr(signal, name):
            signal.signal(getattr(signal, name), signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


def portable(exc):
    """``exc`` if it survives pickling (to cross to the parent), else a RuntimeError saying what it was."""
    try:
        pickle.loads(pickle.dumps(exc))
        return exc
    except Exception:  # noqa: BLE001
        return RuntimeError(f"{type(exc).__name__}: {exc}")
