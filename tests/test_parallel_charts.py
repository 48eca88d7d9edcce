"""Charts drawn in worker processes: same bytes as in one process, same failure behaviour, no orphans.

The workers only compute and render into memory; the parent writes every
file, so atomicity and the exit codes are those of the one-process path.
Every run here is the installed console script in a subprocess.
"""
import os
import resource
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest
import yaml

from conftest import SCRIPT, assert_one_line
from slingstab import config as cfg
from slingstab import pipeline

CONFIG = textwrap.dedent("""\
    version: 1
    charts:
      - name: lon
        kind: stability-region
        subsystem: longitudinal
        grid:
          mass_ratio: {start: 0.05, stop: 3, num: 21}
          length: {start: 0.5, stop: 20, num: 21}
          drag_weight: 1.0
        formats: [png, svg]
      - name: crit
        kind: critical-length
        subsystem: combined
        grid:
          mass_ratio: 0.5
          drag_weight: {start: 0.01, stop: 10, num: 40, spacing: log}
          ballistic_ratio: 1
      - name: lat
        kind: stability-region
        subsystem: lateral
        grid:
          mass_ratio: {start: 0.05, stop: 3, num: 21}
          length: {start: 0.5, stop: 20, num: 21}
          drag_weight: 1.0
    """)
NAMES = {f"{n}.{ext}" for n in ("lon", "crit", "lat") for ext in ("png", "csv", "yaml")} | {"lon.svg"}

@pytest.fixture
def config_file(tmp_path):
    path = tmp_path / "three.yaml"
    path.write_text(CONFIG)
    return path


def _config(path, charts):
    path.write_text(yaml.safe_dump({"version": 1, "charts": charts}))
    return path


@pytest.fixture
def slow_file(tmp_path):
    """Four charts that keep two workers busy for seconds: time to signal the processes."""
    axes = {"mass_ratio": {"start": 0.05, "stop": 3, "num": 200}, "length": {"start": 0.5, "stop": 20, "num": 200}}
    return _config(tmp_path / "slow.yaml", [
        {"name": f"c{k}", "kind": "stability-region", "subsystem": "combined",
         "grid": {**axes, "drag_weight": 0.5 + k}} for k in range(4)])


@pytest.fixture
def endless_file(tmp_path):
    """Two charts that would keep two workers busy for minutes: what ends them is their parent's death."""
    lags = {"start": 0.001, "stop": 1000, "num": 4000, "spacing": "log"}
    return _config(tmp_path / "endless.yaml", [
        {"name": f"lag{k}", "kind": "critical-length-lag",
         "grid": {"mass_ratio": [0.1, 0.2, 0.3, 0.5, 0.7, 1.0, 1.5, 2.0], "drag_weight": 1 + k, "thrust_lag": lags}}
        for k in range(2)])


def chart(config, out, *extra, **kw):
    return subprocess.run([SCRIPT, "chart", str(config), "-o", str(out), *extra], capture_output=True, text=True,
                          timeout=300, **kw)


def test_workers_write_the_same_bytes_as_one_process(tmp_path, config_file):
    conf, _ = cfg.load(config_file)
    assert pipeline.parallel_jobs(conf, 2) == 2  # the path under test really runs in workers
    outs = {}
    for jobs in ("1", "2"):
        out = tmp_path / f"out{jobs}"
        proc = chart(config_file, out, "--jobs", jobs)
        assert proc.returncode == 0, proc.stderr
        assert proc.stdout.splitlines() == [str(out / f"{n}.{e}") for n, es in
                                            (("lon", ("png", "svg")), ("crit", ()), ("lat", ())) for e in
                                            (*es, *(("png",) if not es else ()), "csv", "yaml")]
        outs[jobs] = {p.name: p.read_bytes() for p in out.iterdir()}
    assert set(outs["1"]) == NAMES
    assert outs["1"] == outs["2"]


def test_parallel_only_for_several_small_charts(config_file, tmp_path):
    conf, _ = cfg.load(config_file)
    assert pipeline.parallel_jobs(conf, 1) == 1
    assert pipeline.parallel_jobs(conf, 8) == 3  # never more workers than charts
    big = tmp_path / "big.yaml"
    big.write_text(CONFIG.replace("num: 21}", "num: 600}", 2))  # 360 000 points > PARALLEL_MAX_POINTS
    assert pipeline.grid_size(cfg.load(big)[0].charts[0]) > pipeline.PARALLEL_MAX_POINTS
    assert pipeline.parallel_jobs(cfg.load(big)[0], 2) == 1


def test_charts_without_a_grid_are_handed_out_first_then_the_largest_grids(tmp_path):
    conf, _ = cfg.load(_config(tmp_path / "mixed.yaml", [
        {"name": name, "kind": "stability-region", "subsystem": "lateral",
         "grid": {"mass_ratio": {"start": 0.1, "stop": 3, "num": n}, "length": {"start": 0.5, "stop": 20, "num": 21},
                  "drag_weight": 1.0}} for name, n in (("small", 5), ("large", 40), ("middle", 21))] + [
        {"name": "crit", "kind": "critical-length", "grid": {"mass_ratio": 0.5, "drag_weight": {"start": 0.1, "stop": 10, "num": 5}}}]))
    assert [conf.charts[i].name for i in pipeline.drawing_order(conf)] == ["crit", "large", "middle", "small"]
    paper, _ = cfg.load(Path(__file__).resolve().parents[1] / "configs" / "paper.yaml")
    # Fig. 3 (log-log, the slowest to draw) first; the four 161 x 161 regions in the config's order
    assert [paper.charts[i].name for i in pipeline.drawing_order(paper)] == ["fig3", "fig2a", "fig2b", "fig5a",
                                                                             "fig5b"]


@pytest.mark.parametrize("cpus", [1, 2])
def test_default_jobs_are_the_cpus_this_process_may_use(config_file, cpus):
    allowed = sorted(os.sched_getaffinity(0))
    if len(allowed) < cpus:
        pytest.skip(f"needs {cpus} CPUs")
    code = (f"import os; os.sched_setaffinity(0, {set(allowed[:cpus])}); from slingstab import config, pipeline; "
            f"print(pipeline.parallel_jobs(config.load({str(config_file)!r})[0]))")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    assert int(r.stdout) == min(cpus, 3)


def test_jobs_must_be_a_positive_number(config_file, tmp_path):
    r = chart(config_file, tmp_path / "out", "--jobs", "0")
    assert r.returncode == 2
    assert_one_line(r.stderr, fragment="--jobs")
    assert not (tmp_path / "out").exists()


def _children(pid) -> list[int]:
    try:
        return [int(c) for c in Path(f"/proc/{pid}/task/{pid}/children").read_text().split()]
    except FileNotFoundError:
        return []


def _start_with_workers(config, out, n=2):
    """The chart command with ``n`` workers, once they exist: (process, worker pids)."""
    proc = subprocess.Popen([SCRIPT, "chart", str(config), "-o", str(out), "--jobs", str(n), "--quiet"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: resource.setrlimit(resource.RLIMIT_CORE, (0, 0)))  # SIGQUIT: no core
    deadline = time.monotonic() + 120
    while len(kids := _children(proc.pid)) < n and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.005)
    if len(kids) < n:
        proc.kill()
        proc.communicate()
        pytest.fail(f"the workers never appeared (exit {proc.returncode})")
    return proc, kids


def _gone(pid) -> bool:
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0] in ("Z", "X")
    except (FileNotFoundError, ProcessLookupError):
        return True


def _end(pids):
    for pid in pids:
        if not _gone(pid):
            os.kill(pid, signal.SIGKILL)


@pytest.mark.parametrize("signum", [signal.SIGKILL, signal.SIGQUIT, signal.SIGUSR1, signal.SIGALRM],
                         ids=lambda s: signal.Signals(s).name)
def test_workers_die_with_their_parent(tmp_path, endless_file, signum):
    proc, workers = _start_with_workers(endless_file, tmp_path / "out")
    try:
        proc.send_signal(signum)
        proc.communicate(timeout=30)  # EOF on stdout and stderr: no worker holds them (| cat ends)
        assert proc.returncode == -signum
        deadline = time.monotonic() + 10
        while not all(map(_gone, workers)) and time.monotonic() < deadline:
            time.sleep(0.01)
        assert all(map(_gone, workers)), [Path(f"/proc/{p}/stat").read_text() for p in workers if not _gone(p)]
    finally:
        proc.kill()
        _end(workers)


@pytest.mark.parametrize("what", ["worker killed", "interrupt"])
def test_failure_while_workers_draw_keeps_previous_outputs(tmp_path, slow_file, what):
    out = tmp_path / "out"
    r = chart(slow_file, out, "--quiet", "--jobs", "1")
    assert r.returncode == 0, r.stderr
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    proc, workers = _start_with_workers(slow_file, out)
    try:
        if what == "worker killed":  # as the OOM killer would
            os.kill(workers[0], signal.SIGKILL)
        else:
            proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=120)
    finally:
        proc.kill()
        _end(workers)
    if what == "worker killed":
        assert proc.returncode == 128 + signal.SIGKILL
        assert err == "slingstab: a chart-drawing worker was killed by SIGKILL\n"
    else:
        assert proc.returncode == 130 and err == "slingstab: interrupted\n"
    assert all(map(_gone, workers))
    after = {p.name: p.read_bytes() for p in out.iterdir()}
    assert after == before  # no temporary files; charts re-drawn identically or untouched
