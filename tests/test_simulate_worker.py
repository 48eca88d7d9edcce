"""simulate integrates in a forked worker while the command loads matplotlib: same results, no orphans.

Every run is the installed console script in a subprocess.  With one usable CPU (``taskset -c 0``)
the run stays in one process; its outputs are the reference.
"""
import os
import shutil
import signal
import subprocess
import time
from pathlib import Path

import pytest

from conftest import SCRIPT
from slingstab import workers

pytestmark = pytest.mark.skipif(not workers.fork_is_safe() or workers.usable_cpus() < 2,
                                reason="the simulation worker needs fork (Linux) and two CPUs")

POINT = ["--mass-ratio", "0.5", "--length", "2", "--drag-weight", "1"]
#: A run of a couple of seconds: long enough to find its worker and signal it mid-integration.
LONG = [*POINT, "--duration", "1e4", "--method", "Radau", "--rtol", "1e-12", "--atol", "1e-14"]


def _children(pid) -> list[int]:
    try:
        return [int(c) for c in Path(f"/proc/{pid}/task/{pid}/children").read_text().split()]
    except FileNotFoundError:
        return []


def _gone(pid) -> bool:
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0] in ("Z", "X")
    except (FileNotFoundError, ProcessLookupError):
        return True


def _wait_gone(pids, seconds=10.0) -> bool:
    deadline = time.monotonic() + seconds
    while not all(map(_gone, pids)) and time.monotonic() < deadline:
        time.sleep(0.01)
    return all(map(_gone, pids))


def _start(out):
    """simulate of :data:`LONG` into ``out``, once its worker exists: (process, worker pid)."""
    proc = subprocess.Popen([SCRIPT, "simulate", *LONG, "-o", str(out)], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 60
    while not (kids := _children(proc.pid)) and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.002)
    if not kids:
        proc.kill()
        proc.communicate()
        pytest.fail(f"no simulation worker appeared (exit {proc.returncode})")
    return proc, kids[0]


@pytest.mark.skipif(shutil.which("taskset") is None, reason="needs taskset (util-linux)")
def test_worker_gives_the_one_process_results(tmp_path):
    runs = {}
    for name, prefix in (("worker", []), ("one cpu", ["taskset", "-c", "0"])):
        out = tmp_path / name.replace(" ", "_")
        r = subprocess.run([*prefix, SCRIPT, "simulate", *POINT, "--perturb", "delta=0.01", "-o", str(out), "--json"],
                           capture_output=True, text=True, timeout=120)
        assert r.returncode == 0, r.stderr
        runs[name] = (r.stdout.replace(str(out), "OUT"), (out / "simulate.csv").read_bytes(),
                      (out / "simulate.png").read_bytes())
    assert runs["worker"] == runs["one cpu"]
    assert '"kind": "decays"' in runs["worker"][0]  # m̂ 0.5, ℓ̂ 2, D/W 1: the pendulum decays


@pytest.mark.parametrize("signum", [signal.SIGKILL, signal.SIGTERM], ids=lambda s: signal.Signals(s).name)
def test_worker_dies_with_its_parent(tmp_path, signum):
    proc, worker = _start(tmp_path / "out")
    try:
        proc.send_signal(signum)
        _, err = proc.communicate(timeout=30)  # EOF on both pipes: the worker holds neither
        if signum == signal.SIGKILL:
            assert proc.returncode == -signal.SIGKILL
        else:
            assert proc.returncode == 128 + signum and err == "slingstab: interrupted by SIGTERM\n"
        assert _wait_gone([worker])
    finally:
        proc.kill()
        if not _gone(worker):
            os.kill(worker, signal.SIGKILL)
    assert not (tmp_path / "out").exists() or not any((tmp_path / "out").iterdir())


def test_a_killed_worker_is_one_line_and_nothing_is_written(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    (out / "simulate.csv").write_text("old")
    proc, worker = _start(out)
    os.kill(worker, signal.SIGKILL)  # as the OOM killer would
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 128 + signal.SIGKILL
    assert err == "slingstab: the simulation worker was killed by SIGKILL\n"
    assert sorted(p.name for p in out.iterdir()) == ["simulate.csv"] and (out / "simulate.csv").read_text() == "old"
