"""A computation in a forked process while this one imports what it needs next.

``simulate`` spends ~0.6 s importing matplotlib for its figure and ~0.2 s
integrating before it can draw.  With an idle core the two overlap: the
integration runs in a forked child (numpy is already imported, and single
threaded, see :mod:`slingstab.cli`), this process imports matplotlib
meanwhile, then takes the result.  The result, or the exception, crosses as a
pickle.  Without an idle core, or without ``fork``, the function runs here
when the result is asked for, so the outcome is the same either way (tested
byte for byte).

The child ignores SIGINT and SIGHUP (they reach the whole process group; the
parent handles them and ends the child), never runs the parent's exit
handlers or temp-file clean-up, and is ended and reaped by :meth:`Deferred.close`.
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


class Deferred:
    """The pending result of :func:`start`: :meth:`result` waits for it, :meth:`close` ends the child."""

    def __init__(self, fn, args, kwargs, pid=None, fd=None):
        self._call = (fn, args, kwargs)
        self._pid, self._fd = pid, fd

    @property
    def forked(self) -> bool:
        """True when the computation runs in a child process."""
        return self._pid is not None

    def result(self):
        """The function's return value; its exception is raised here."""
        if self._pid is None:
            fn, args, kwargs = self._call
            return fn(*args, **kwargs)
        chunks = []
        with os.fdopen(self._fd, "rb") as fh:
            self._fd = None
            while chunk := fh.read(1 << 16):
                chunks.append(chunk)
        self.close()
        if not chunks:
            raise RuntimeError("the background computation process died")
        ok, value = pickle.loads(b"".join(chunks))
        if ok:
            return value
        raise value

    def close(self) -> None:
        """End the child if it still runs, and reap it."""
        if self._fd is not None:
            os.close(self._fd)
            self._fd = None
        if self._pid is not None:
            pid, self._pid = self._pid, None
            try:
                os.kill(pid, signal.SIGTERM)
            except ProcessLookupError:
                pass
            os.waitpid(pid, 0)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False


def child_signals() -> None:
    """Signals in a forked child: SIGINT and SIGHUP reach the whole process group, and the parent
    handles them and ends its children (SIGTERM, left at its default)."""
    for name in ("SIGINT", "SIGHUP"):
        if hasattr(signal, name):
            signal.signal(getattr(signal, name), signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


def start(fn, *args, **kwargs) -> Deferred:
    """Run ``fn(*args, **kwargs)`` in a forked child where a second core is idle, else later here.

    ``SLINGSTAB_JOBS=1`` always runs it here; any larger value forks regardless of the load.
    """
    jobs = jobs_setting()
    if not fork_is_safe() or (jobs if jobs is not None else idle_cores()) < 2:
        return Deferred(fn, args, kwargs)
    read, write = os.pipe()
    pid = os.fork()
    if pid == 0:  # the child: compute, send, leave without the parent's exit handlers
        code = 0
        try:
            os.close(read)
            child_signals()
            try:
                data = pickle.dumps((True, fn(*args, **kwargs)), protocol=pickle.HIGHEST_PROTOCOL)
            except Exception as exc:  # noqa: BLE001 -- every failure goes to the parent, to be reported there
                data = pickle.dumps((False, portable(exc)), protocol=pickle.HIGHEST_PROTOCOL)
            with os.fdopen(write, "wb") as fh:
                fh.write(data)
        except BaseException:  # noqa: BLE001 -- e.g. the parent is gone (EPIPE); it reports, not us
            code = 1
        finally:
            os._exit(code)
    os.close(write)
    return Deferred(fn, args, kwargs, pid=pid, fd=read)


def portable(exc):
    """``exc`` if it survives pickling (to cross to the parent), else a RuntimeError saying what it was."""
    try:
        pickle.loads(pickle.dumps(exc))
        return exc
    except Exception:  # noqa: BLE001
        return RuntimeError(f"{type(exc).__name__}: {exc}")
