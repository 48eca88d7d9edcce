"""Hostile and mistaken input: one located line, exit 2, nothing written, nothing lost."""
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from conftest import ROOT, SCRIPT
from test_config import GOOD, replace_nth


def check_refused(run_cli, tmp_path, path, fragment):
    out = tmp_path / "out"
    for command in (("validate", path), ("chart", path, "--out-dir", out)):
        code, stdout, err = run_cli(*command)
        assert code == 2, err
        assert err.count("\n") == 1 and "Traceback" not in err, err
        assert fragment in err, err
        # file:line errors name the file; file-level ones (size, encoding) the path as given
        assert err.startswith((f"slingstab: error: {path.name}", f"slingstab: error: {path}")), err
    assert not out.exists()


@pytest.mark.parametrize(
    "text, fragment",
    [
        ("version: 1\ncharts: [\n", "bad.yaml:3: invalid YAML"),
        ("", "bad.yaml:1: the config must be a mapping"),
        ("# only a comment\n", "bad.yaml:1: the config must be a mapping"),
        ("- 1\n- 2\n", "bad.yaml:1: the config must be a mapping"),
        ("version: 1\n", "bad.yaml:1: charts: missing"),
        ("version: 1\ncharts: 3\n", "bad.yaml:2: charts:"),
        ("version: 1\ncharts:\n  - name: x\n    kind: stability-region\n", "bad.yaml:3: charts[0].grid: missing"),
        (GOOD.replace("\ncharts:", "\nchart:"), "did you mean 'charts'?"),
        (GOOD.replace("version: 1", "version: 99"), "bad.yaml:1: version: 99 is newer"),
        (GOOD.replace("version: 1", "version: one"), "bad.yaml:1: version:"),
        (GOOD.replace("num: 11}", "num: 0}", 1), "bad.yaml:7: charts[0].grid.mass_ratio.num"),
        (GOOD.replace("drag_weight: 1.0", "drag_weight: -0.5", 1), "charts[0].grid.drag_weight: must be >= 0"),
        (GOOD.replace("drag_weight: 1.0", "drag_weight: .nan", 1), "charts[0].grid.drag_weight"),
        (GOOD.replace("drag_weight: 1.0", "drag_weight: .inf", 1), "charts[0].grid.drag_weight"),
        (GOOD.replace("stop: 3,", "stop: 1e400,", 1), "charts[0].grid.mass_ratio"),
        ("version: 1\nversion: 1\ncharts: []\n", "bad.yaml:2: duplicate key 'version'"),
        ("\tversion: 1\n", "invalid YAML"),
    ],
)
def test_bad_configs(tmp_path, run_cli, text, fragment):
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    check_refused(run_cli, tmp_path, path, fragment)


def test_python_tags_are_never_executed(tmp_path, run_cli):
    marker = tmp_path / "pwned"
    path = tmp_path / "bad.yaml"
    for text in (f'!!python/object/apply:os.system ["touch {marker}"]\n',
                 f'version: 1\ncharts: !!python/object/apply:os.system ["touch {marker}"]\n',
                 "version: !!python/name:os.system\ncharts: []\n"):
        path.write_text(text)
        check_refused(run_cli, tmp_path, path, "invalid YAML: could not determine a constructor")
    assert not marker.exists()


def test_alias_bomb_is_refused_before_it_expands(tmp_path, run_cli):
    lines = ["version: 1", "charts:", '  - &a ["x", "x", "x", "x", "x", "x", "x", "x", "x"]']
    for i in range(1, 12):  # 9**12 ≈ 3e11 nodes once expanded
        lines.append(f"  - &{chr(97 + i)} [" + ", ".join([f"*{chr(96 + i)}"] * 9) + "]")
    path = tmp_path / "bad.yaml"
    path.write_text("\n".join(lines) + "\n")
    check_refused(run_cli, tmp_path, path, "expands to more than 100,000 YAML nodes")


def test_file_of_many_megabytes_is_refused_unread(tmp_path, run_cli):
    path = tmp_path / "bad.yaml"
    path.write_text("version: 1\n# " + "x" * (8 << 20) + "\ncharts: []\n")
    check_refused(run_cli, tmp_path, path, "bad.yaml: 8.0 MiB is too large for a config")


def test_binary_file_is_refused(tmp_path, run_cli):
    path = tmp_path / "bad.yaml"
    path.write_bytes(b"\xff\xfe\x00\x01 not text")
    check_refused(run_cli, tmp_path, path, "cannot read config")


# --------------------------------------------------------------------------
# Generated bad configs: never a traceback
# --------------------------------------------------------------------------
junk = st.recursive(
    st.none() | st.booleans() | st.integers(-10**6, 10**6) | st.floats(allow_nan=True, allow_infinity=True)
    | st.text(max_size=12),
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=8), inner, max_size=4),
    max_leaves=12,
)


def _mutate(data, path, value):
    node = data
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value
    return data


def _paths(obj, prefix=()):
    yield prefix
    if isinstance(obj, dict):
        for k, v in obj.items():
            yield from _paths(v, prefix + (k,))
    elif isinstance(obj, list):
        for i, v in enumerate(obj):
            yield from _paths(v, prefix + (i,))


GOOD_DATA = yaml.safe_load(GOOD)
PATHS = [p for p in _paths(GOOD_DATA) if p]


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.lists(st.tuples(st.sampled_from(PATHS), junk), min_size=1, max_size=3))
def test_generated_bad_configs_never_trace_back(tmp_path, run_cli, edits):
    data = yaml.safe_load(GOOD)
    for p, value in edits:
        try:
            _mutate(data, p, value)
        except (KeyError, IndexError, TypeError):
            pass  # an earlier edit removed that place
    path = tmp_path / "gen.yaml"
    path.write_text(yaml.safe_dump(data, allow_unicode=True))
    code, out, err = run_cli("validate", path)
    assert code in (0, 2), err
    assert "Traceback" not in err and "internal error" not in err, err
    if code == 2:
        # validate lists every error, one line each, located in the file
        assert err and all(line.startswith("slingstab: error: gen.yaml:") for line in err.splitlines()), err
        assert out == ""
        return
    # valid: said so, and the chart command draws every chart it listed
    names = [c["name"] for c in data["charts"]]
    assert err == "" and out.startswith(f"{path}: OK, {len(names)} chart(s): "), out
    code, out, err = run_cli("chart", path, "--out-dir", tmp_path / "out", "--quiet", "--jobs", "1")
    assert code == 0, err
    written = out.splitlines()
    assert [Path(p).name for p in written if p.endswith(".yaml")] == [f"{n}.yaml" for n in names]
    assert all(Path(p).stat().st_size > 0 for p in written)


@settings(max_examples=100, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.binary(max_size=200) | st.text(max_size=200))
def test_arbitrary_bytes_never_trace_back(tmp_path, run_cli, blob):
    path = tmp_path / "gen.yaml"
    path.write_bytes(blob if isinstance(blob, bytes) else blob.encode("utf-8", "surrogatepass"))
    code, out, err = run_cli("validate", path)
    assert code == 2 and err.endswith("\n") and "Traceback" not in err and "internal error" not in err, err
    assert all(line.startswith("slingstab: error: ") for line in err.splitlines()), err  # every error, a line each


# --------------------------------------------------------------------------
# Parameters and grids
# --------------------------------------------------------------------------
@pytest.mark.parametrize("flag, value", [("--mass-ratio", "0"), ("--mass-ratio", "-1"), ("--length", "-2"),
                                         ("--drag-weight", "-0.1"), ("--ballistic-ratio", "0"),
                                         ("--ballistic-ratio", "nan"), ("--length", "inf"),
                                         ("--mass-ratio", "1:-1:5")])
def test_sweep_rejects_impossible_parameters(tmp_path, run_cli, flag, value):
    args = {"--mass-ratio": "0.1:2:5", "--length": "1:5:5", "--drag-weight": "1", "--ballistic-ratio": "1"}
    args[flag] = value
    out = tmp_path / "g.csv"
    code, _, err = run_cli("sweep", *[x for kv in args.items() for x in kv], "--output", out)
    assert code == 2 and err.count("\n") == 1 and flag in err, err
    assert not out.exists()


def test_grid_too_large_is_refused_up_front_with_its_size(tmp_path, run_cli):
    out = tmp_path / "g.csv"
    t0 = time.process_time()
    code, _, err = run_cli("sweep", "--mass-ratio", "0.1:2:100000", "--length", "1:5:100000", "--drag-weight",
                           "0.1:3:100000", "--output", out)
    assert code == 2 and "points needs" in err and "GiB" in err and err.count("\n") == 1, err
    assert "1,000,000,000,000,000" in err
    assert not out.exists()


def test_case2_drag_weight_zero_is_exact(run_cli):
    import json

    code, out, _ = run_cli("modes", "--mass-ratio", "0.5", "--length", "3", "--drag-weight", "0", "--json")
    d = json.loads(out)
    assert d["verdict"] == "marginal" and d["stable"] is False and d["instability"] == []
    w = ((1 + 0.5) / 3) ** 0.5  # Eq. (14)
    pend = [e for e in d["longitudinal"]["eigenvalues"] if e["imag"] > 0]
    assert pend[0]["real"] == 0.0 and pend[0]["imag"] == pytest.approx(w, rel=1e-12)


# --------------------------------------------------------------------------
# Outputs
# --------------------------------------------------------------------------
def test_failed_chart_run_keeps_previous_outputs(tmp_path):
    cfg = tmp_path / "good.yaml"
    cfg.write_text(replace_nth(replace_nth(GOOD, "num: 11}", "num: 400}", 3), "num: 11}", "num: 400}", 2))  # lat: s
    out = tmp_path / "out"
    cmd = [SCRIPT, "chart", str(cfg), "--out-dir", str(out), "--quiet", "--jobs", "1"]  # charts in order
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    assert {"lon.png", "lon.csv", "lon.yaml", "lat.png", "lat.csv", "lat.yaml"} <= set(before)
    first = (out / "lon.yaml").stat().st_ino
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 120
        while (out / "lon.yaml").stat().st_ino == first and proc.poll() is None and time.monotonic() < deadline:
            time.sleep(0.002)  # until the first chart's new set is renamed into place
        proc.send_signal(signal.SIGINT)  # Ctrl-C while the second chart is computed
        _, err = proc.communicate(timeout=60)
    finally:
        proc.kill()
        proc.wait()  # reaped: no zombie for a later test to count among its children
    assert proc.returncode == 130 and err == "slingstab: interrupted\n", err
    after = {p.name: p.read_bytes() for p in out.iterdir()}
    assert set(after) == set(before)  # no temporary or truncated files
    for name, data in after.items():
        assert data == before[name]  # deterministic re-render of chart 1, untouched chart 2


def test_unwritable_output_directory_is_a_clear_error(tmp_path, run_cli):
    cfg = tmp_path / "good.yaml"
    cfg.write_text(GOOD)
    blocker = tmp_path / "file"
    blocker.write_text("x")
    code, _, err = run_cli("chart", cfg, "--out-dir", blocker / "sub")
    assert code == 2 and err.count("\n") == 1 and "output directory" in err, err
    code, _, err = run_cli("sweep", "--mass-ratio", "0.1:1:3", "--length", "1", "--drag-weight", "1",
                           "--output", blocker / "sub" / "g.csv")
    assert code == 2 and err.count("\n") == 1 and "output directory" in err, err


def test_ctrl_c_during_a_long_sweep_exits_promptly_and_leaves_no_files(tmp_path):
    out = tmp_path / "g.csv"
    env = {**os.environ, "PYTHONPATH": str(ROOT / "src")}
    proc = subprocess.Popen(
        [sys.executable, "-m", "slingstab.cli", "sweep", "--mass-ratio", "0.05:3:400", "--length", "0.5:30:400",
         "--drag-weight", "0.1:3:100", "--ballistic-ratio", "0.2:5:10", "--engine", "hurwitz", "--output", str(out)],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    first = proc.stderr.readline()  # the sweep has started once it says so
    assert first.startswith("sweeping 160,000,000 points"), first
    time.sleep(0.5)
    assert proc.poll() is None, proc.communicate()
    proc.send_signal(signal.SIGINT)
    try:
        _, err = proc.communicate(timeout=20)
    except subprocess.TimeoutExpired:
        proc.kill()
        raise
    assert proc.returncode == 130, err
    assert err.strip().splitlines()[-1] == "slingstab: interrupted" and "Traceback" not in err
    assert list(tmp_path.iterdir()) == []


# --------------------------------------------------------------------------
# Memory: a bounded raster, and out of memory never reads as "unstable"
# --------------------------------------------------------------------------
import resource  # noqa: E402
import subprocess  # noqa: E402

from conftest import SCRIPT, assert_refused  # noqa: E402

TWELVE_PANELS = """\
version: 1
charts:
  - name: p12
    kind: stability-region
    grid:
      mass_ratio: {start: 0.1, stop: 1, num: 5}
      length: {start: 0.5, stop: 5, num: 5}
      drag_weight: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.1, 1.2]
"""


def _limited(megabytes):
    """preexec_fn: an address-space limit (``ulimit -v``) of ``megabytes`` MiB."""
    def limit():
        resource.setrlimit(resource.RLIMIT_AS, (megabytes << 20, megabytes << 20))
    return limit


@pytest.mark.parametrize("args", [("chart", "CFG", "-o", "OUT", "--dpi", "2400"),
                                  ("simulate", "--mass-ratio", "0.5", "--length", "2", "--drag-weight", "1",
                                   "--duration", "5", "-o", "OUT", "--dpi", "2400")], ids=["chart-12-panels", "simulate"])
def test_a_raster_beyond_the_budget_is_refused_with_its_size(tmp_path, args):
    cfg = tmp_path / "p12.yaml"
    cfg.write_text(TWELVE_PANELS)
    out = tmp_path / "out"
    argv = [str(cfg) if a == "CFG" else str(out) if a == "OUT" else a for a in args]
    r = subprocess.run([SCRIPT, *argv, "-q"], capture_output=True, text=True, timeout=120)
    assert_refused(r, "at 2400 dpi would be ")
    assert "a figure may have; lower --dpi" in r.stderr and " GiB to draw" in r.stderr
    assert not out.exists() or list(out.iterdir()) == []


@pytest.mark.parametrize("megabytes, args", [
    (200, ("simulate", "--mass-ratio", "0.5", "--length", "2", "--drag-weight", "1", "--fail-if-unstable")),
    (200, ("modes", "--mass-ratio", "0.5", "--length", "2", "--drag-weight", "1", "--fail-if-unstable")),
    (400, ("sweep", "--mass-ratio", "0.1:1:4000", "--length", "1:2:4000", "--drag-weight", "0.5", "-b", "0.5:2:4",
           "--growth-rate", "--engine", "hurwitz", "-q")),
], ids=["simulate-200MiB", "modes-200MiB", "sweep-400MiB"])
def test_out_of_memory_is_its_own_exit_code_never_unstable(tmp_path, megabytes, args):
    """A stable point under ``ulimit -v``: exit 71 and one line, never 1 (--fail-if-unstable's "unstable")."""
    out = tmp_path / "out"
    extra = ("-o", out) if args[0] == "simulate" else ("--output", out / "s.csv") if args[0] == "sweep" else ()
    r = subprocess.run([SCRIPT, *args, *map(str, extra)], capture_output=True, text=True, timeout=120,
                       preexec_fn=_limited(megabytes))
    assert_refused(r, "slingstab: error: out of memory", code=71)


def test_the_raster_budget_is_checked_before_any_chart_is_computed_or_written(tmp_path):
    """A config whose second chart is too large at --dpi writes nothing, not even its first chart."""
    cfg = tmp_path / "two.yaml"
    cfg.write_text(TWELVE_PANELS.replace("charts:\n", "charts:\n  - name: first\n    kind: critical-length\n"
                                         "    grid: {mass_ratio: 0.5, drag_weight: {start: 0.1, stop: 5, num: 9}}\n"))
    out = tmp_path / "out"
    r = subprocess.run([SCRIPT, "chart", str(cfg), "-o", str(out), "--dpi", "1200"], capture_output=True,
                       text=True, timeout=120)
    assert_refused(r, "chart 'p12' at 1200 dpi would be ")
    assert not out.exists()


@pytest.mark.parametrize("config", ["paper.yaml", "ch54.yaml", "thrust-lag.yaml"])
def test_the_checked_figure_size_is_the_drawn_one(tmp_path, config):
    """pipeline.figure_inches (the up-front raster check) equals every shipped chart's PNG size."""
    import struct

    from conftest import ROOT

    from slingstab import config as cfg, pipeline

    conf, _ = cfg.load(ROOT / "configs" / config)
    r = subprocess.run([SCRIPT, "chart", str(ROOT / "configs" / config), "-o", str(tmp_path), "--dpi", "40", "-q"],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    for chart in conf.charts:
        with open(tmp_path / f"{chart.name}.png", "rb") as fh:
            width, height = struct.unpack(">II", fh.read(24)[16:24])  # the IHDR chunk
        w_in, h_in = pipeline.figure_inches(chart)
        assert (width, height) == (int(round(w_in * 40)), int(round(h_in * 40))), chart.name
