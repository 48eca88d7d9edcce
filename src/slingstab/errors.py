"""The exceptions the CLI turns into one line, and the signals it turns into them.

Exit codes (see README, "What slingstab refuses, and why"):

* 2 -- :class:`InputError`: bad input, refused before anything is written;
* 74 -- :class:`OutputError` (sysexits' EX_IOERR): an output could not be written (disk full,
  permission denied, a FIFO whose reader went away); the message names the path.  Not 1, which
  ``--fail-if-unstable`` reserves for "unstable", so that a pipeline cannot mistake one for the other;
* 128 + n -- :class:`Interrupted` by signal n (130 for Ctrl-C, 143 SIGTERM, 129 SIGHUP);
* 141 -- stdout was a pipe that closed (``slingstab … | head``): quiet, like a
  tool killed by SIGPIPE;
* 71 -- out of memory (sysexits' EX_OSERR): a MemoryError, e.g. under ``ulimit -v``;
* 3 -- an internal error (a bug), one line unless ``SLINGSTAB_DEBUG=1``.

This module imports nothing heavy: :func:`install_signal_handlers` runs first
thing in the entry point, before typer, numpy or matplotlib are imported.
"""
from __future__ import annotations

import signal
import sys

#: The signals that interrupt a run cleanly (temporary files removed, outputs kept whole).
SIGNALS = tuple(getattr(signal, n) for n in ("SIGINT", "SIGTERM", "SIGHUP") if hasattr(signal, n))


class InputError(ValueError):
    """Bad user input; the message is shown as is, without a traceback (exit 2)."""


EXIT_OUTPUT = 74  # sysexits.h EX_IOERR
#: Out of memory (a MemoryError): sysexits' EX_OSERR, never 1, which ``--fail-if-unstable`` reserves.
EXIT_MEMORY = 71


class OutputError(Exception):
    """An output file could not be written; the message names the path (exit 74, EX_IOERR)."""

    def __init__(self, path, exc: OSError):
        reason = getattr(exc, "strerror", None) or str(exc) or type(exc).__name__
        super().__init__(f"cannot write {str(path)!r}: {reason}")
        self.path = str(path)
        self.errno = getattr(exc, "errno", None)


class Interrupted(BaseException):
    """A signal (SIGINT, SIGTERM, SIGHUP) arrived; unwinding removes temporary files.

    A ``BaseException`` (like KeyboardInterrupt) so that no ``except Exception``
    swallows it, but not a KeyboardInterrupt, which typer would turn into a bare
    exit code.
    """

    def __init__(self, signum: int):
        super().__init__(signum)
        self.signum = int(signum)

    @property
    def exit_code(self) -> int:
        """The process's exit code: 128 + the signal number (130 for SIGINT)."""
        return 128 + self.signum

    @property
    def name(self) -> str:
        """The signal's name, e.g. ``"SIGTERM"`` (``"signal N"`` for a number with no name)."""
        try:
            return signal.Signals(self.signum).name
        except ValueError:  # pragma: no cover
            return f"signal {self.signum}"


#: Set by the CLI's main() once it runs; before that (while modules load) nothing can need cleaning up.
running = False
_deferring = 0  # depth of blocked_signals() sections
_pending = None  # a signal that arrived inside one
_caught = None  # the signal already raised as Interrupted (None: none yet)
#: Temporary files not yet renamed (outputs.FileSet keeps it), removed by :func:`_die`.
temporaries: set = set()
#: Process ids of the worker processes running now (slingstab.workers keeps it), killed by :func:`_die`.
children: set = set()


def interrupted_message(signum: int) -> str:
    """The one line printed on an interrupt by signal ``signum`` (no signal name for SIGINT, Ctrl-C).

    Parameters
    ----------
    signum : int
        The signal number.

    Returns
    -------
    str
        ``"slingstab: interrupted"`` or ``"slingstab: interrupted by SIGTERM"`` (etc.), no newline.
    """
    name = signal.Signals(signum).name
    return "slingstab: interrupted" if name == "SIGINT" else f"slingstab: interrupted by {name}"


def _importing(frame) -> bool:
    """True if ``frame`` runs inside an import (an exception there may be swallowed or mangled)."""
    while frame is not None:
        if frame.f_code.co_filename.startswith("<frozen importlib"):
            return True
        frame = frame.f_back
    return False


#: Set once the run's outcome is being reported: a later signal changes neither the line nor the code.
finishing = False


def block_for_exit() -> None:
    """Hold SIGINT/SIGTERM/SIGHUP until the process ends (the console script, once its outcome is set).

    Python gives the signals back to their default actions as it finalizes; a signal then
    would kill the process by the signal, after the line and the exit code are decided.
    """
    if hasattr(signal, "pthread_sigmask"):
        signal.pthread_sigmask(signal.SIG_BLOCK, SIGNALS)


def remove_temporaries() -> None:
    """Remove every temporary file still registered (none is left when each file set has ended)."""
    import os

    for tmp in list(temporaries):
        try:
            os.unlink(tmp)
        except OSError:
            pass
        temporaries.discard(tmp)


def kill_children() -> None:
    """SIGKILL the registered workers and reap them: none writes a byte after the one line.

    None is registered once each worker set has ended; what is left (a signal between forking and
    the block that ends them) goes here, before the line is written.
    """
    import os

    for pid in list(children):
        try:
            os.kill(pid, signal.SIGKILL)
            os.waitpid(pid, 0)
        except OSError:  # already reaped, or not ours
            pass
        children.discard(pid)


def _die(signum) -> None:
    """End the workers, remove the temporary files, write the one line and end the process now (no unwinding)."""
    import os

    block_for_exit()  # a further signal must not interrupt this, and so add a second line
    try:
        kill_children()
        remove_temporaries()
        os.write(2, (interrupted_message(signum) + "\n").encode())
    finally:
        os._exit(128 + signum)


def _handler(signum, frame):
    global _pending, _caught
    # Never set the signals to SIG_IGN here: if the exception below is swallowed (an import's weakref
    # callback, a __del__), the signal would be lost and every later Ctrl-C ignored.
    if finishing:
        return  # the outcome is decided and being reported
    if _deferring:
        _pending = signum  # raised when the section ends
        return
    if not running or _caught is not None or _importing(frame):
        # Not started, a second signal, or inside an import, where importlib would swallow the
        # exception or turn it into an ImportError: leave at once (renames are never cut: they defer).
        _die(signum)
    _caught = signum
    raise Interrupted(signum)


def raise_if_interrupted() -> None:
    """Raise :class:`Interrupted` again if a signal was caught but its exception swallowed."""
    if _caught is not None:
        raise Interrupted(_caught)


def register_temporary(path) -> None:
    """Record ``path`` as a temporary file to remove if the run ends by a signal."""
    temporaries.add(str(path))


def forget_temporary(path) -> None:
    """Stop tracking temporary file ``path`` (renamed or removed); no error if it is not tracked."""
    temporaries.discard(str(path))


def register_child(pid: int) -> None:
    """Record worker process ``pid`` to be killed and reaped if the run ends by a signal."""
    children.add(int(pid))


def forget_child(pid: int) -> None:
    """Stop tracking worker process ``pid`` (it has ended); no error if it is not tracked."""
    children.discard(int(pid))


class _QuietInterrupts:
    """An unraisable-exception hook that says nothing of :class:`Interrupted` (see install_signal_handlers)."""

    def __init__(self, hook):
        self.hook = hook

    def __call__(self, unraisable):
        if not isinstance(unraisable.exc_value, Interrupted):
            self.hook(unraisable)


def install_signal_handlers() -> dict:
    """Turn SIGINT, SIGTERM and SIGHUP into :class:`Interrupted`; return the previous handlers.

    A signal the parent ignores (``nohup``, background jobs) stays ignored.
    Outside the main thread (where handlers cannot be set) nothing changes.
    """
    old = {}
    if not isinstance(sys.unraisablehook, _QuietInterrupts):
        # an Interrupted raised inside a weakref callback or __del__ is swallowed ("Exception ignored
        # in ..." on stderr) and raised again later (raise_if_interrupted): the one line stays one line
        sys.unraisablehook = _QuietInterrupts(sys.unraisablehook)
    try:
        for s in SIGNALS:
            previous = signal.getsignal(s)
            if previous is not signal.SIG_IGN and previous is not _handler:
                old[s] = signal.signal(s, _handler)
    except ValueError:  # not the main thread
        pass
    return old


def restore_signal_handlers(old: dict) -> None:
    """Put back the handlers :func:`install_signal_handlers` replaced (for in-process callers)."""
    for s, h in old.items():
        signal.signal(s, h)
    if isinstance(sys.unraisablehook, _QuietInterrupts):
        sys.unraisablehook = sys.unraisablehook.hook


class blocked_signals:
    """Context manager: defer SIGINT/SIGTERM/SIGHUP to the end of the section.

    Used where an exception between two statements would do harm: creating a
    temporary file and recording it, renaming a set of files.  Python runs
    signal handlers between bytecodes, even after ``pthread_sigmask`` blocks
    the signal, so the handler itself defers while a section is open; the
    mask in addition keeps system calls from being interrupted.
    """

    def __enter__(self):
        global _deferring
        _deferring += 1
        self._old = signal.pthread_sigmask(signal.SIG_BLOCK, SIGNALS) if hasattr(signal, "pthread_sigmask") else None
        return self

    def __exit__(self, typ, exc, tb):
        global _deferring, _pending, _caught
        if self._old is not None:
            signal.pthread_sigmask(signal.SIG_SETMASK, self._old)  # an OS-pending signal is handled now
        _deferring -= 1
        if _deferring == 0 and _pending is not None and typ is None:
            signum, _pending = _pending, None
            if _caught is None:
                _caught = signum
                raise Interrupted(signum)
            _die(signum)  # a second signal: the first one's exception was swallowed or is unwinding
        return False
