"""slingstab.background: the integration in a forked child gives exactly what it gives in-process."""
import json
import os
import subprocess

import pytest

from slingstab import background
from conftest import SCRIPT
from slingstab.errors import InputError


def _square_sum(xs, offset=0):
    return sum(x * x for x in xs) + offset


def _refuse(what):
    raise InputError(f"refused: {what}")


class _Unpicklable(Exception):
    def __init__(self, a, b):  # pickling re-calls __init__ with one argument, which fails
        super().__init__(f"{a}/{b}")


def _raise_unpicklable():
    raise _Unpicklable("x", "y")


@pytest.fixture(params=["1", "2"], ids=["in-process", "forked"])
def jobs(request, monkeypatch):
    monkeypatch.setenv("SLINGSTAB_JOBS", request.param)
    return int(request.param)


def test_result_and_errors_are_the_same_forked_or_not(jobs):
    with background.start(_square_sum, [1, 2, 3], offset=0.5) as run:
        assert run.forked == (jobs > 1)
        assert run.result() == 14.5
    with background.start(_refuse, "this") as run, pytest.raises(InputError, match="^refused: this$"):
        run.result()


def test_an_exception_that_cannot_cross_still_says_what_it_was(monkeypatch):
    monkeypatch.setenv("SLINGSTAB_JOBS", "2")
    with background.start(_raise_unpicklable) as run, pytest.raises(RuntimeError, match="_Unpicklable: x/y"):
        run.result()


def test_close_ends_and_reaps_a_child_still_computing(monkeypatch):
    import time

    monkeypatch.setenv("SLINGSTAB_JOBS", "2")
    run = background.start(time.sleep, 30)
    pid = run._pid
    run.close()  # before the result: the child is ended, not waited for
    with pytest.raises(ChildProcessError):
        os.waitpid(pid, os.WNOHANG)  # already reaped: no zombie left behind


def test_busy_cores_gate(monkeypatch):
    monkeypatch.delenv("SLINGSTAB_JOBS", raising=False)
    monkeypatch.setattr(os, "sched_getaffinity", lambda pid: {0, 1})
    monkeypatch.setattr(background, "busy_cores", lambda: 1)
    assert not background.start(_square_sum, [1]).forked  # one core free: no second process
    monkeypatch.setattr(background, "busy_cores", lambda: 0)
    with background.start(_square_sum, [2]) as run:
        assert run.forked and run.result() == 4


SIM = ["simulate", "--ch54", "--tether", "200ft", "--perturb", "delta=0.01,epsilon=0.01", "--json"]


def _simulate(tmp_path, jobs, *args):
    out = tmp_path / f"jobs{jobs}"
    env = {**os.environ, "SLINGSTAB_JOBS": str(jobs)}
    r = subprocess.run([SCRIPT, *args, "--out-dir", str(out)], capture_output=True, text=True, env=env,
                       timeout=300)
    return r, out


def test_simulate_writes_the_same_bytes_with_the_integration_forked(tmp_path):
    (r1, o1), (r2, o2) = (_simulate(tmp_path, j, *SIM) for j in (1, 2))
    assert r1.returncode == r2.returncode == 0, (r1.stderr, r2.stderr)
    for name in ("simulate.png", "simulate.csv"):
        assert (o1 / name).read_bytes() == (o2 / name).read_bytes(), name
    d1, d2 = json.loads(r1.stdout), json.loads(r2.stdout)
    assert d1.pop("files") != d2.pop("files")
    assert d1 == d2
    assert d1["subsystems"]["lateral"]["relative_error"] < 1e-4  # and it is the right answer


def test_simulate_refusal_inside_the_integration_is_one_line_either_way(tmp_path):
    args = ["simulate", "--mass-ratio", "0.5", "--length", "2", "--drag-weight", "0"]
    (r1, o1), (r2, o2) = (_simulate(tmp_path, j, *args) for j in (1, 2))
    assert r1.returncode == r2.returncode == 2
    assert r1.stderr == r2.stderr and r1.stderr.startswith("slingstab: error: D/W = 0 puts the trimmed load")
    assert len(r1.stderr.splitlines()) == 1
    assert not o1.exists() and not o2.exists()


def test_no_fork_where_it_is_not_safe(monkeypatch):
    """macOS has fork, but its system frameworks may not survive it: one process there, whatever the setting."""
    import sys as _sys

    from slingstab import pipeline

    monkeypatch.setattr(_sys, "platform", "darwin")
    monkeypatch.setenv("SLINGSTAB_JOBS", "2")
    assert not background.fork_is_safe()
    assert not background.start(_square_sum, [3]).forked
    conf = type("C", (), {"charts": [object(), object()]})()
    assert pipeline.parallel_jobs(conf, 2) == 1
