"""Forked worker processes that compute side by side and die with their parent.

:func:`in_order` hands tasks ``0 .. n-1`` to forked workers, each the next as
soon as it is done with one, and yields their results in task order;
:func:`in_background` runs one function in a worker while this process goes
on.  The workers inherit the imported libraries (``fork``, Linux only, see
:func:`fork_is_safe`) and send back only pickles of results and exceptions;
whatever is written is written by the parent.

A worker holds nothing of its parent's that could keep it, or a reader of the
parent's stdout, waiting once the parent is gone: it closes the other workers'
connection ends and its parent's end of its own, points its stdout at
``/dev/null``, and asks the kernel to kill it when the parent dies
(``PR_SET_PDEATHSIG``), checking right after that the parent still lives (it
may have died before the request was made).
"""
from __future__ import annotations

import contextlib
import gc
import os
import pickle
import signal
import sys

from . import errors

#: ``prctl(2)`` option: the signal this process gets when its parent dies (linux/prctl.h).
PR_SET_PDEATHSIG = 1
#: Signals held back while a worker is forked, until it has its own handlers (the parent's would
#: unwind the child as if it were the parent).
HELD = {signal.SIGINT, signal.SIGTERM, signal.SIGHUP}


class WorkerDied(Exception):
    """A worker process ended without its answer: killed by a signal (the OOM killer, ``kill``) or exited.

    Parameters
    ----------
    what : str
        What the worker was, e.g. ``"a chart-drawing worker"``.
    exitcode : int
        :attr:`multiprocessing.Process.exitcode`: ``-n`` when killed by signal ``n``.

    Attributes
    ----------
    exit_code : int
        The command's exit status: 128 + n for signal n (as a shell reports a process killed by n),
        else 3 (a worker that exits on its own is a bug).
    """

    def __init__(self, what: str, exitcode):
        if exitcode is not None and exitcode < 0:
            try:
                name = signal.Signals(-exitcode).name
            except ValueError:  # pragma: no cover - a signal Python has no name for
                name = f"signal {-exitcode}"
            super().__init__(f"{what} was killed by {name}")
            self.exit_code = 128 - exitcode
        else:
            super().__init__(f"{what} exited with status {exitcode}")
            self.exit_code = 3


def fork_is_safe() -> bool:
    """True on Linux: a forked child of a process that has loaded numpy and matplotlib is safe there.

    macOS has ``fork`` too, but system frameworks (Accelerate, the Objective-C runtime) may
    not survive it, which is why multiprocessing defaults to spawn there; work then stays
    in one process.
    """
    return hasattr(os, "fork") and sys.platform.startswith("linux")


def usable_cpus() -> int:
    """The CPUs this process may run on (its affinity mask where the OS has one) [-]."""
    try:
        return len(os.sched_getaffinity(0))
    except (AttributeError, OSError):  # pragma: no cover - not Linux
        return os.cpu_count() or 1


def portable(exc):
    """``exc`` if it survives pickling (to cross to the parent), else a RuntimeError saying what it was."""
    try:
        pickle.loads(pickle.dumps(exc))
        return exc
    except Exception:  # noqa: BLE001
        return RuntimeError(f"{type(exc).__name__}: {exc}")


def _die_with_parent(parent_pid: int) -> None:
    """Have the kernel SIGKILL this process when its parent ends; leave now if it already has."""
    import ctypes

    libc = ctypes.CDLL(None, use_errno=True)
    libc.prctl(PR_SET_PDEATHSIG, int(signal.SIGKILL), 0, 0, 0)
    if os.getppid() != parent_pid:  # the parent died before the request: no signal will come
        os._exit(0)


def _isolate(inherited, parent_pid: int) -> None:
    """A new worker's set-up: its own signals, nothing of the parent's that others wait on."""
    _die_with_parent(parent_pid)
    # SIGINT and SIGHUP reach the whole process group: the parent handles them and ends its workers
    # (SIGTERM, at its default here, not the parent's handler that would unwind like the parent)
    for name in ("SIGINT", "SIGHUP"):
        signal.signal(getattr(signal, name), signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    signal.pthread_sigmask(signal.SIG_UNBLOCK, HELD)  # held since the fork (see _start)
    for conn in inherited:  # the parent's ends: held here, they would hide the parent's death
        conn.close()
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, 1)  # a reader of the parent's stdout (| cat) waits for no worker
    os.close(devnull)


def _serve(conn, fn, inherited, parent_pid):
    """Body of a worker: answer the task numbers it is sent until it gets None or its parent is gone."""
    _isolate(inherited, parent_pid)
    try:
        while (i := conn.recv()) is not None:
            try:
                answer = (i, fn(i), None)
            except BaseException as exc:  # noqa: B036 -- every failure goes back to the parent to be reported
                answer = (i, None, portable(exc))
            conn.send(answer)
    except (EOFError, OSError):  # the parent went away: nobody to answer
        pass
    conn.close()


@contextlib.contextmanager
def _frozen_heap():
    """Forks inside see the heap as permanent (:func:`gc.freeze`): a worker's collector never scans it.

    What a worker inherits is never its garbage, and a collection that walks it costs time (and
    copies the pages it touches).  This process's collector is as it was afterwards, unless objects
    were frozen before (someone else's freeze is left alone, with ours).
    """
    frozen_before = gc.get_freeze_count()
    gc.freeze()
    try:
        yield
    finally:
        if not frozen_before:
            gc.unfreeze()


def _start(ctx, fn, n_jobs, todo, procs, busy):
    """Fork ``n_jobs`` workers serving ``fn``, each sent its first task from ``todo`` (None: nothing left)."""
    conns = []  # the parent ends so far: each new worker closes them all (see _isolate)
    for _ in range(n_jobs):
        parent, child = ctx.Pipe()
        conns.append(parent)
        proc = ctx.Process(target=_serve, args=(child, fn, list(conns), os.getpid()), daemon=True)
        held = signal.pthread_sigmask(signal.SIG_BLOCK, HELD)  # until the child has its own handlers
        try:
            proc.start()
            procs[parent] = proc  # before a signal held meanwhile unwinds: then _end reaps it too
            errors.register_child(proc.pid)  # a second signal's exit kills it first (errors._die)
        finally:
            child.close()
            if parent not in procs:  # the fork failed
                parent.close()
            signal.pthread_sigmask(signal.SIG_SETMASK, held)
        task = next(todo, None)
        with contextlib.suppress(OSError):  # it died at once: _answers reads the lost connection
            parent.send(task)               # and reports how (WorkerDied), never a broken pipe
        if task is not None:
            busy.add(parent)


def in_order(fn, n_tasks: int, n_jobs: int, what: str = "a worker", order=None):
    """Yield ``(i, fn(i))`` for ``i`` in ``range(n_tasks)``, in order, computed by ``n_jobs`` forked workers.

    The workers are forked at the call and start on their first tasks at once; the results come as
    the returned iterator is iterated.  ``fn`` runs in the workers (inherited through ``fork``: it
    need not pickle); its results and exceptions cross as pickles.  An exception of ``fn`` is raised
    here; a worker that dies is a :class:`WorkerDied` (naming the signal that killed it), not a hang.
    Once the iterator has ended or is closed (:class:`Answers`; ``with in_order(...) as answers``),
    the workers are ended and reaped; they never outlive this process.

    Parameters
    ----------
    what : str
        What a worker is, for the message of :class:`WorkerDied`.
    order : iterable of int, optional
        The order the tasks are handed out (default ``0 .. n-1``); the longest first keeps the
        workers equally busy to the end.  Results are yielded in task order all the same.
    """
    procs, busy, todo = _fork(fn, n_jobs, range(n_tasks) if order is None else order)
    return Answers(procs, _answers(procs, busy, todo, n_tasks, what))


class Answers:
    """What :func:`in_order` returns: an iterator of ``(i, fn(i))``, and a context manager.

    :meth:`close` (also on leaving a ``with`` block) ends and reaps the workers whether or not an
    answer was asked for yet; a bare generator's ``close`` does nothing before its first answer.
    """

    def __init__(self, procs, answers):
        self._procs, self._answers = procs, answers

    def __iter__(self):
        return self

    def __next__(self):
        return next(self._answers)

    def close(self) -> None:
        """End and reap the workers, whether or not every answer was taken."""
        self._answers.close()
        _end(self._procs)

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> bool:
        self.close()
        return False


def _fork(fn, n_jobs: int, order):
    """Fork ``n_jobs`` workers serving ``fn`` on the tasks of ``order``: (workers, the busy ones, tasks left)."""
    import multiprocessing

    ctx = multiprocessing.get_context("fork")
    todo = iter(order)
    procs, busy = {}, set()
    try:
        with _frozen_heap():
            _start(ctx, fn, n_jobs, todo, procs, busy)
    except BaseException:
        _end(procs)
        raise
    return procs, busy, todo


def _answers(procs, busy, todo, n_tasks, what):
    """The generator of :func:`in_order`: answers in task order, the next task to each worker that answers."""
    from multiprocessing.connection import wait

    done, ready = {}, 0
    try:
        while ready < n_tasks:
            for conn in wait(list(busy)):
                try:
                    i, result, exc = conn.recv()
                    if exc is None:
                        done[i] = result
                        nxt = next(todo, None)
                        conn.send(nxt)
                except (EOFError, OSError):  # the worker is gone (a lost connection, not the user's stdout)
                    procs[conn].join()
                    raise WorkerDied(what, procs[conn].exitcode) from None
                if exc is not None:
                    raise exc
                if nxt is None:
                    busy.discard(conn)
            while ready in done:
                yield ready, done.pop(ready)
                ready += 1
    finally:
        _end(procs)


def _end(procs) -> None:
    """End the workers still running and reap them all."""
    for proc in procs.values():
        if proc.is_alive():
            proc.terminate()
    for conn, proc in procs.items():
        proc.join()
        if proc.pid is not None:
            errors.forget_child(proc.pid)
        conn.close()


@contextlib.contextmanager
def in_background(fn, what: str = "a worker"):
    """Run ``fn()`` in a forked worker from now on, while this process goes on; yields ``result()`` to wait for it.

    ``result()`` returns what ``fn()`` returned (a pickle of it) or raises its exception (see
    :func:`in_order`); on leaving the block the worker is ended and reaped, done or not.  Where a
    fork is unsafe (:func:`fork_is_safe`) or this process may use one CPU only, ``fn`` runs in
    ``result()`` itself, here.

    Examples
    --------
    >>> with in_background(lambda: sum(range(10))) as result:
    ...     pass  # import or compute something else meanwhile
    ...     total = result()
    >>> total
    45
    """
    if not fork_is_safe() or usable_cpus() < 2:
        yield fn
        return
    with in_order(lambda _: fn(), 1, 1, what) as answers:  # ended on leaving, answered or not
        yield lambda: next(answers)[1]
