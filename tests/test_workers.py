"""slingstab.workers.in_order: results in task order, failures raised in the parent, no process left behind."""
import os
import signal
import threading
import time
from pathlib import Path

import pytest

from slingstab import workers

pytestmark = pytest.mark.skipif(not workers.fork_is_safe(), reason="forked workers run on Linux only")


def _children() -> list[int]:
    pid = os.getpid()
    return [int(c) for c in Path(f"/proc/{pid}/task/{pid}/children").read_text().split()]


@pytest.fixture(autouse=True)
def no_workers_left():
    before = set(_children())
    yield
    assert set(_children()) <= before  # every worker ended and reaped, whatever happened


def test_results_come_in_task_order():
    assert list(workers.in_order(lambda i: i * i, 7, 2)) == [(i, i * i) for i in range(7)]


def test_tasks_are_handed_out_in_the_given_order_and_answered_in_task_order():
    import time

    got = list(workers.in_order(lambda i: time.monotonic_ns(), 5, 1, order=[4, 2, 0, 3, 1]))
    assert [i for i, _ in got] == [0, 1, 2, 3, 4]
    started = {i: t for i, t in got}
    assert sorted(started, key=started.get) == [4, 2, 0, 3, 1]  # one worker: it ran them in that order


def test_the_callers_garbage_collector_is_as_it_was():
    import subprocess
    import sys

    code = ("import gc; from slingstab import workers; assert gc.get_freeze_count() == 0; "
            "assert list(workers.in_order(str, 3, 2)) == [(0, '0'), (1, '1'), (2, '2')]; "
            "print(gc.get_freeze_count(), gc.isenabled())")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    assert r.stdout.split() == ["0", "True"]  # a fresh interpreter's collector, untouched by the forks


def test_more_workers_than_tasks():
    assert list(workers.in_order(str, 2, 3)) == [(0, "0"), (1, "1")]


class _Unpicklable(Exception):
    def __init__(self):
        super().__init__("x/y")
        self.lock = threading.Lock()  # cannot cross between processes


def _fail(exc):
    def fn(i):
        if i == 2:
            raise exc
        return i
    return fn


def test_an_exception_in_a_worker_is_raised_here():
    # one worker takes the tasks in order, so what comes before the failure is known exactly; with two, a
    # failing task 2 may overtake a slow task 0 (the exception is raised as soon as it arrives)
    got = []
    with pytest.raises(ZeroDivisionError, match="^planted$"):
        for i, value in workers.in_order(_fail(ZeroDivisionError("planted")), 5, 1):
            got.append(value)
    assert got == [0, 1]  # in order, none after the failure


def test_an_exception_that_cannot_cross_says_what_it_was():
    with pytest.raises(RuntimeError, match="^_Unpicklable: x/y$"):
        list(workers.in_order(_fail(_Unpicklable()), 4, 2))


def test_a_worker_killed_by_a_signal_names_it():
    with pytest.raises(workers.WorkerDied, match="^a test worker was killed by SIGKILL$") as info:
        list(workers.in_order(lambda i: os.kill(os.getpid(), signal.SIGKILL), 3, 2, what="a test worker"))
    assert info.value.exit_code == 128 + signal.SIGKILL


def test_a_worker_killed_before_its_first_task_names_the_signal():
    # the order is read between a worker's fork and its first task: a worker killed there (by the
    # OOM killer, or a user who found it at once) is a lost connection, not the user's closed pipe
    import multiprocessing

    def order():
        for proc in multiprocessing.active_children():
            os.kill(proc.pid, signal.SIGKILL)
            proc.join(10)
        yield from range(3)

    with pytest.raises(workers.WorkerDied, match="^a test worker was killed by SIGKILL$") as info:
        list(workers.in_order(str, 3, 1, what="a test worker", order=order()))
    assert info.value.exit_code == 128 + signal.SIGKILL


def test_a_worker_that_exits_by_itself_is_a_bug():
    with pytest.raises(workers.WorkerDied, match="^a worker exited with status 7$") as info:
        list(workers.in_order(lambda i: os._exit(7), 3, 2))
    assert info.value.exit_code == 3


def test_leaving_early_ends_the_workers():
    results = workers.in_order(lambda i: i, 50, 2)
    assert next(results) == (0, 0)
    results.close()  # the caller stops reading: the finally clause ends and reaps the workers


def test_workers_write_nothing_to_stdout(capfd):
    def noisy(i):
        os.write(1, b"from a worker\n")  # fd 1: what the parent's stdout is
        return i

    assert [v for _, v in workers.in_order(noisy, 3, 2)] == [0, 1, 2]
    assert "from a worker" not in capfd.readouterr().out


def test_in_background_runs_while_the_caller_goes_on_and_raises_its_error(tmp_path):
    started, go = tmp_path / "started", tmp_path / "go"

    def task():
        started.touch()
        while not go.exists():  # until the caller, going on meanwhile, says so
            time.sleep(0.001)
        return os.getpid()

    with workers.in_background(task) as result:
        deadline = time.monotonic() + 60
        while not started.exists() and time.monotonic() < deadline:
            time.sleep(0.001)
        assert started.exists()  # the task runs before its result is asked for
        go.touch()
        assert result() != os.getpid()  # in another process
    def planted():
        raise ZeroDivisionError("planted")

    with pytest.raises(ZeroDivisionError, match="^planted$"):
        with workers.in_background(planted) as result:
            result()


def test_in_background_left_early_ends_its_worker():
    with workers.in_background(lambda: time.sleep(60)):
        (pid,) = _children()  # the answer is never asked for
    assert not Path(f"/proc/{pid}").exists()  # ended and reaped on leaving the block


def test_a_signal_held_during_the_fork_still_ends_and_reaps_the_worker():
    # a SIGTERM that arrives while a worker is forked is held until the fork is done, and then
    # unwinds the caller: the worker just forked is ended and reaped all the same (no library
    # caller is left with a process it never heard of).  In a subprocess: the fork hook stays.
    import subprocess
    import sys
    import textwrap

    code = textwrap.dedent(
        """
        import os, signal
        from pathlib import Path
        from slingstab import workers

        class Stop(Exception):
            pass

        def stop(*_):
            raise Stop

        signal.signal(signal.SIGTERM, stop)
        forks = []
        def after_fork():  # in the parent, right after the fork, the signal still held
            forks.append(True)
            if len(forks) == 1:
                os.kill(os.getpid(), signal.SIGTERM)
        os.register_at_fork(after_in_parent=after_fork)
        try:
            list(workers.in_order(str, 3, 1))
            print("no signal")
        except Stop:
            me = os.getpid()
            print("children", Path(f"/proc/{me}/task/{me}/children").read_text().split())
        """
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    assert r.stdout == "children []\n"
