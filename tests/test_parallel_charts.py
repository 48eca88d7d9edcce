"""Charts drawn in worker processes (issue 11): same bytes as in order, same failure behaviour.

The workers only compute and render into memory; the parent writes every
file, so atomicity and the exit codes are those of the serial path.
"""
import os
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from slingstab import config as cfg
from slingstab import background, pipeline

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


def slingstab_exe():
    exe = Path(sys.executable).with_name("slingstab")
    return str(exe) if exe.exists() else shutil.which("slingstab")


@pytest.fixture
def config_file(tmp_path):
    path = tmp_path / "three.yaml"
    path.write_text(CONFIG)
    return path


def test_workers_write_the_same_bytes_as_one_process(tmp_path, config_file):
    conf, _ = cfg.load(config_file)
    assert pipeline.parallel_jobs(conf, 2) == 2  # the path under test really runs in workers
    outs = {}
    for jobs in ("1", "2"):
        out = tmp_path / f"out{jobs}"
        proc = subprocess.run([slingstab_exe(), "chart", str(config_file), "-o", str(out)], capture_output=True,
                              text=True, env={**os.environ, "SLINGSTAB_JOBS": jobs})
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


def test_busy_cores_counts_what_runs_now_not_the_last_minute(tmp_path):
    f = tmp_path / "loadavg"
    f.write_text("3.97 2.10 1.50 1/115 7625\n")  # a minute of load, but only this process runs now
    assert background.busy_cores(f) == 0
    f.write_text("0.10 0.10 0.10 4/115 7625\n")  # three others run now
    assert background.busy_cores(f) == 3
    f.write_text("garbage\n")
    assert background.busy_cores(f) == pytest.approx(os.getloadavg()[0], abs=1.0)  # falls back to the average


def test_workers_only_on_idle_cores(config_file, monkeypatch):
    conf, _ = cfg.load(config_file)
    monkeypatch.delenv("SLINGSTAB_JOBS", raising=False)
    monkeypatch.setattr(os, "sched_getaffinity", lambda pid: {0, 1, 2, 3})
    for busy, jobs in ((0, 3), (1, 3), (2, 2), (3, 1), (7.5, 1)):
        monkeypatch.setattr(background, "busy_cores", lambda busy=busy: busy)
        assert pipeline.parallel_jobs(conf) == jobs, busy


def _interrupt_lateral(monkeypatch, action):
    from slingstab import charts

    real = charts.stability_region_plot

    def failing(result, x, y, subsystem="combined", **kw):
        if subsystem == "lateral":
            action()
        return real(result, x, y, subsystem, **kw)

    monkeypatch.setattr(charts, "stability_region_plot", failing)


@pytest.mark.parametrize("what", ["interrupt", "worker dies"])
def test_failure_in_a_worker_keeps_previous_outputs(tmp_path, config_file, run_cli, monkeypatch, what):
    monkeypatch.setenv("SLINGSTAB_JOBS", "2")
    out = tmp_path / "out"
    code, _, err = run_cli("chart", config_file, "--out-dir", out, "--quiet")
    assert code == 0, err
    before = {p.name: p.read_bytes() for p in out.iterdir()}

    def interrupt():
        raise KeyboardInterrupt

    _interrupt_lateral(monkeypatch, interrupt if what == "interrupt" else (lambda: os._exit(7)))
    code, _, err = run_cli("chart", config_file, "--out-dir", out, "--quiet")
    if what == "interrupt":
        assert code == 130 and "interrupted" in err
    else:
        assert code == 3 and "worker process died" in err and err.count("\n") == 1
    after = {p.name: p.read_bytes() for p in out.iterdir()}
    assert after == before  # no temporary files; lon and crit re-rendered identically, lat untouched
