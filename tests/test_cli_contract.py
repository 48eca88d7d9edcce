"""The command-line contract, tested on the installed console script as a user runs it.

Every failure is one line on stderr and an exit code (2 refused input, 1 an
output that could not be written, 128+n a signal, 141 a closed stdout pipe,
3 a bug); no traceback; no temporary or partial file; previous outputs either
untouched or replaced as a complete set; devices and FIFOs stay what they are.
"""
from __future__ import annotations

import contextlib
import json
import os
import signal
import stat
import subprocess
import sys
import textwrap
import threading
import time
from pathlib import Path

import pytest

from test_config import GOOD
from conftest import SCRIPT, assert_one_line, assert_refused

POINT = ("--mass-ratio", "0.5", "--length", "2", "--drag-weight", "1")


# --------------------------------------------------------------------------
# Helpers: one place that builds command lines, so that option renames are one edit
# --------------------------------------------------------------------------
def argv(command, *args):
    return [SCRIPT, command, *[str(a) for a in args]]


def out_dir_option():
    return "--out-dir"


def sweep_args(mass_ratio="0.1:2:5", length="1:5:5", drag_weight="1", out=None, *extra):
    args = ["--mass-ratio", mass_ratio, "--length", length, "--drag-weight", drag_weight, *extra]
    return args + (["--output", str(out)] if out is not None else [])


def run(command, *args, timeout=60, **kw):
    kw.setdefault("capture_output", "stdout" not in kw)
    if "stdout" in kw:
        kw.setdefault("stderr", subprocess.PIPE)
    return subprocess.run(argv(command, *args), text=True, timeout=timeout, **kw)


def assert_config_refused(r, fragment=""):
    """A refused config: one line per error (validate and chart list every one), the first as expected."""
    assert r.returncode == 2, (r.returncode, r.stderr)
    lines = r.stderr.splitlines(keepends=True)
    assert lines and all(line.startswith("slingstab: error: ") and line.endswith("\n") for line in lines), r.stderr
    assert "Traceback" not in r.stderr and fragment in lines[0], r.stderr


def snapshot(directory: Path) -> dict:
    return {p.name: p.read_bytes() for p in sorted(directory.iterdir())}


def no_temporaries(directory: Path):
    left = [p.name for p in directory.iterdir() if p.name.startswith(".") or p.suffix == ".tmp"]
    assert not left, left


# --------------------------------------------------------------------------
# 1. The error handler
# --------------------------------------------------------------------------
def test_the_console_script_is_installed():
    assert SCRIPT and os.access(SCRIPT, os.X_OK)


@pytest.mark.parametrize("command, args", [("modes", POINT), ("sweep", sweep_args(out="-"))])
def test_closed_stdout_pipe_exits_quietly_with_141(command, args):
    r_fd, w_fd = os.pipe()
    os.close(r_fd)  # the reader is gone before the first byte: every write is EPIPE
    try:
        proc = subprocess.run(argv(command, *args), stdout=w_fd, stderr=subprocess.PIPE, text=True, timeout=60)
    finally:
        os.close(w_fd)
    assert proc.returncode == 141, proc.stderr
    assert proc.stderr == ""


def test_head_reading_one_byte(tmp_path):
    """`slingstab modes … | head -c1` and `sweep --out - | head -1`: no message, whatever the timing."""
    for command, args in (("modes", POINT), ("sweep", sweep_args("0.1:2:200", "1:5:200", out="-"))):
        proc = subprocess.Popen(argv(command, *args), stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        assert len(proc.stdout.read(1)) == 1
        proc.stdout.close()
        err = proc.stderr.read().decode()
        proc.wait(timeout=60)
        assert proc.returncode in (0, 141) and err.strip() in ("", "stdout: 40000 rows"), (proc.returncode, err)
        assert "Traceback" not in err and "Exception ignored" not in err


def test_full_stdout_is_one_line():
    with open("/dev/full", "w") as full:  # opening /dev/full for writing is harmless
        r = subprocess.run(argv("modes", *POINT), stdout=full, stderr=subprocess.PIPE, text=True, timeout=60)
    assert_refused(r, "cannot write to stdout: No space left on device", code=74)


def test_internal_error_is_one_line_and_debug_gives_the_traceback():
    code = textwrap.dedent("""\
        import sys
        from slingstab import report, cli
        def broken(*a, **k):
            raise ZeroDivisionError("a planted bug")
        report.parameters_text = broken
        cli.main(sys.argv[1:])
    """)
    cmd = [sys.executable, "-c", code, "modes", *POINT]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=60)
    assert r.returncode == 3
    assert_one_line(r.stderr, start="slingstab: internal error: ZeroDivisionError: a planted bug",
                    fragment="(set SLINGSTAB_DEBUG=1 for the traceback)")
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=60, env={**os.environ, "SLINGSTAB_DEBUG": "1"})
    assert r.returncode == 3 and "Traceback" in r.stderr and "a planted bug" in r.stderr


def test_usage_errors_are_one_line():
    r = run("modes", "--no-such-option")
    assert_refused(r, "No such option")  # click words it "No such option: X" or "No such option 'X'"
    assert "--no-such-option" in r.stderr
    assert_refused(run("no-such-command"), "No such command")
    assert_refused(run("modes", "--mass-ratio", "abc"), "--mass-ratio")


def test_unwritable_target_names_the_path(tmp_path):
    blocked = tmp_path / "ro"
    blocked.mkdir()
    target = blocked / "g.csv"
    target.mkdir()  # a directory where the CSV should go: no rename can replace it
    r = run("sweep", *sweep_args(out=target))
    assert_refused(r, f"cannot write {str(target)!r}", code=74)
    assert target.is_dir() and not any(target.iterdir())
    no_temporaries(blocked)


# --------------------------------------------------------------------------
# 3. Non-regular targets are written, never renamed over
# --------------------------------------------------------------------------
def _read_fifo(path, into, limit=None):
    with open(path, "rb") as fh:
        into.append(fh.read() if limit is None else fh.read(limit))


def test_sweep_into_a_fifo_writes_through_it(tmp_path):
    fifo = tmp_path / "pipe.csv"
    os.mkfifo(fifo)
    got = []
    reader = threading.Thread(target=_read_fifo, args=(fifo, got))
    reader.start()
    r = run("sweep", *sweep_args(out=fifo))
    reader.join(30)
    assert r.returncode == 0, r.stderr
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode)
    assert got[0].decode().splitlines()[0].startswith("mass_ratio,length,drag_weight,ballistic_ratio")
    assert len(got[0].decode().splitlines()) == 26
    assert sorted(p.name for p in tmp_path.iterdir()) == ["pipe.csv"]


def test_fifo_whose_reader_leaves_is_one_line_and_stays_a_fifo(tmp_path):
    fifo = tmp_path / "pipe.csv"
    os.mkfifo(fifo)
    got = []
    reader = threading.Thread(target=_read_fifo, args=(fifo, got, 10))
    reader.start()
    r = run("sweep", *sweep_args("0.1:2:1000", "1:5:300", out=fifo))
    reader.join(30)
    assert_refused(r, f"cannot write {str(fifo)!r}: Broken pipe", code=74)
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["pipe.csv"]


def test_chart_into_fifos_and_through_symlinks(tmp_path):
    cfg = tmp_path / "good.yaml"
    cfg.write_text(GOOD)
    out = tmp_path / "out"
    out.mkdir()
    os.mkfifo(out / "lon.png")
    real = tmp_path / "real-lat.csv"
    real.write_text("old\n")
    (out / "lat.csv").symlink_to(real)
    got = []
    reader = threading.Thread(target=_read_fifo, args=(out / "lon.png", got))
    reader.start()
    r = run("chart", cfg, out_dir_option(), out, "--quiet")
    reader.join(30)
    assert r.returncode == 0, r.stderr
    assert got[0].startswith(b"\x89PNG")
    assert stat.S_ISFIFO(os.lstat(out / "lon.png").st_mode)
    assert (out / "lat.csv").is_symlink() and real.read_text().startswith("mass_ratio,")
    no_temporaries(out)


# --------------------------------------------------------------------------
# 6. Signals: the old set or the new set, nothing else
# --------------------------------------------------------------------------
def _variant(text):
    """GOOD with other numbers: every file of every chart differs from GOOD's."""
    return text.replace("num: 11}", "num: 12}")


@pytest.fixture(scope="module")
def chart_sets(tmp_path_factory):
    """The outputs of GOOD (old) and of its variant (new), each run to completion."""
    base = tmp_path_factory.mktemp("sets")
    sets = {}
    for key, text in (("old", GOOD), ("new", _variant(GOOD))):
        cfg = base / f"{key}.yaml"
        cfg.write_text(text)
        r = run("chart", cfg, out_dir_option(), base / key, "--quiet", timeout=120)
        assert r.returncode == 0, r.stderr
        sets[key] = snapshot(base / key)
    assert all(sets["old"][n] != sets["new"][n] for n in sets["old"])
    return sets


class Watched:
    """A subprocess whose stderr (with -X importtime lines) is read by a thread."""

    def __init__(self, cmd, pre_exec_ignore_hup=False, session=False):
        env = {**os.environ, "PYTHONPROFILEIMPORTTIME": "1"}
        self.proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, env=env,
                                     start_new_session=session)  # session: its workers share its process group
        self.lines, self.seen, self.cond = [], set(), threading.Condition()
        self.thread = threading.Thread(target=self._read, daemon=True)
        self.thread.start()

    def _read(self):
        for line in self.proc.stderr:
            with self.cond:
                self.lines.append(line)
                if line.startswith("import time:"):
                    self.seen.add(line.rstrip().split("|")[-1].strip())
                self.cond.notify_all()
        with self.cond:
            self.seen.add(None)  # EOF
            self.cond.notify_all()

    def wait_for_import(self, module, timeout=60):
        """Block until ``module`` has been imported (or the process ended)."""
        with self.cond:
            assert self.cond.wait_for(lambda: module in self.seen or None in self.seen, timeout)
            assert module in self.seen, "".join(self.lines[-5:])

    def wait_for_temporary(self, directory: Path, timeout=60):
        t0 = time.monotonic()
        while time.monotonic() - t0 < timeout and self.proc.poll() is None:
            if any(p.name.startswith(".") for p in directory.iterdir()):
                return
            time.sleep(0.001)

    def finish(self, timeout=60):
        self.proc.wait(timeout)
        self.thread.join(timeout)
        return self.proc.returncode, "".join(ln for ln in self.lines if not ln.startswith("import time:"))


def _check_signal_outcome(code, err, signum):
    if code == 0:
        assert err == "", err
        return
    assert code == 128 + signum, (code, err)
    name = signal.Signals(signum).name
    expected = "slingstab: interrupted" if signum == signal.SIGINT else f"slingstab: interrupted by {name}"
    assert err == expected + "\n", err


def _interrupt(cmd, out, signum, moment, compute_module):
    w = Watched(cmd)
    if moment == "imports":
        w.wait_for_import("json")  # after the handlers, while typer and numpy load
    elif moment == "compute":
        w.wait_for_import(compute_module)
    else:
        w.wait_for_import("json")
        w.wait_for_temporary(out)
    w.proc.send_signal(signum)
    code, err = w.finish()
    _check_signal_outcome(code, err, signum)
    no_temporaries(out)
    return code


@pytest.mark.parametrize("signum, moment", [(signal.SIGHUP, "imports"), (signal.SIGTERM, "compute"),
                                            (signal.SIGINT, "write"), (signal.SIGTERM, "write"),
                                            (signal.SIGHUP, "write")],
                         ids=["HUP-imports", "TERM-compute", "INT-write", "TERM-write", "HUP-write"])
def test_chart_interrupted_leaves_old_or_new_set(tmp_path, chart_sets, signum, moment):
    out = tmp_path / "out"
    out.mkdir()
    for name, data in chart_sets["old"].items():
        (out / name).write_bytes(data)
    cfg = tmp_path / "cfg.yaml"
    cfg.write_text(_variant(GOOD))
    _interrupt(argv("chart", cfg, out_dir_option(), out, "--quiet"), out, signum, moment, "slingstab.sweep")
    after = snapshot(out)
    assert set(after) == set(chart_sets["old"])
    for chart in ("lon", "lat"):
        files = [f"{chart}.png", f"{chart}.csv", f"{chart}.yaml"]
        olds = [after[f] == chart_sets["old"][f] for f in files]
        news = [after[f] == chart_sets["new"][f] for f in files]
        assert all(olds) or all(news), (chart, olds, news)


@pytest.mark.parametrize("signum, moment", [(signal.SIGINT, "imports"), (signal.SIGTERM, "compute"),
                                            (signal.SIGHUP, "write")],
                         ids=["INT-imports", "TERM-compute", "HUP-write"])
def test_simulate_interrupted_leaves_old_or_new_set(tmp_path, signum, moment):
    out = tmp_path / "out"
    out.mkdir()
    old = {"simulate.png": b"old png", "simulate.csv": b"old csv"}
    for name, data in old.items():
        (out / name).write_bytes(data)
    # the integrator's module is imported as the integration starts
    _interrupt(argv("simulate", *POINT, "--duration", "8", out_dir_option(), out), out, signum, moment,
               "scipy.integrate")
    after = snapshot(out)
    assert set(after) == set(old)
    if after != old:  # the complete new set
        assert after["simulate.png"].startswith(b"\x89PNG") and after["simulate.csv"].startswith(b"t")


def test_ignored_signal_stays_ignored(tmp_path):
    """Under nohup (SIGHUP ignored) a hang-up does not stop the run."""
    cmd = [sys.executable, "-c",
           "import signal, os, sys; signal.signal(signal.SIGHUP, signal.SIG_IGN); "
           f"os.execv({SCRIPT!r}, [{SCRIPT!r}, 'modes', *{list(POINT)!r}])"]
    w = Watched(cmd)
    w.wait_for_import("json")
    w.proc.send_signal(signal.SIGHUP)
    code, err = w.finish()
    assert code == 0 and err == "", err


# --------------------------------------------------------------------------
# 5. chart never writes over its own config
# --------------------------------------------------------------------------
def test_chart_never_overwrites_its_config(tmp_path):
    cfg = tmp_path / "lon.yaml"
    cfg.write_text("# my comments\n" + GOOD)
    before = cfg.read_bytes()
    r = run("chart", cfg, out_dir_option(), tmp_path, "--quiet")
    assert_refused(r, "would overwrite the input config")
    assert cfg.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["lon.yaml"]
    link = tmp_path / "other"
    link.symlink_to(tmp_path)  # the same directory by another name
    r = run("chart", cfg, out_dir_option(), link, "--quiet")
    assert_refused(r, "would overwrite the input config")
    assert cfg.read_bytes() == before


# --------------------------------------------------------------------------
# 9. simulate's options
# --------------------------------------------------------------------------
@pytest.mark.parametrize("option, value, fragment", [
    ("--atol", "1e-300", "--atol must be between 1e-20 and 0.01"),
    ("--rtol", "0", "--rtol must be between 1e-13 and 0.01"),
    ("--rtol", "nan", "--rtol': 'nan' is not a number"),
    ("--duration", "1e308", "--duration must be between 0.001 and 1e+04 v/g"),
    ("--duration", "5e-324", "--duration': 5e-324 is too small for a double"),
    ("--duration", "1e7", "--duration must be between"),
    ("--duration", "-1", "--duration must be between"),
    ("--name", "a/b", "--name must be a plain file stem"),
    ("--name", "x" * 240, "--name must be a plain file stem"),
])
def test_simulate_refuses_bad_options_before_creating_out(tmp_path, option, value, fragment):
    out = tmp_path / "a" / "b"
    r = run("simulate", *POINT, option, value, out_dir_option(), out)
    assert_refused(r, fragment)
    assert not (tmp_path / "a").exists()


def test_simulate_duration_bound_in_seconds_with_dimensional_inputs(tmp_path):
    r = run("simulate", "--ch54", "--tether", "200ft", "--duration", "1e6", out_dir_option(), tmp_path / "o")
    unit = 100 * 1852 / 3600 / 9.80665  # v/g at 100 kt [s]
    assert_refused(r, f"--duration must be between {1e-3 * unit:.4g} and {1e4 * unit:.4g} s")
    assert not (tmp_path / "o").exists()


# --------------------------------------------------------------------------
# 2, 7, 10. Configs: bombs, strictness, and "validate OK means chart runs"
# --------------------------------------------------------------------------
def _chart0(extra="", grid_extra="", name="lon"):
    """A one-chart config; ``extra`` lines go into the chart, ``grid_extra`` into its grid."""
    lines = ["version: 1", "charts:", f"  - name: {name}", "    kind: stability-region",
             "    subsystem: longitudinal"]
    lines += [f"    {ln}" for ln in extra.splitlines()]
    lines += ["    grid:", "      mass_ratio: {start: 0.05, stop: 3, num: 11}",
              "      length: {start: 0.5, stop: 20, num: 11}", "      drag_weight: 1.0"]
    lines += [f"      {ln}" for ln in grid_extra.splitlines()]
    return "\n".join(lines) + "\n"


SPEED_CHART = textwrap.dedent("""\
    version: 1
    charts:
      - name: s
        kind: critical-length-speed
        vehicle: {vehicle}
        speed: {{start: 20kt, stop: {stop}}}
    """)

BAD_CONFIGS = {
    # 2. bombs: each refused quickly, in one line
    "self-alias": ("version: 1\ncharts: &a [*a]\n", "c.yaml:2: an alias refers to the node that contains it"),
    "self-alias-map": ("version: 1\ncharts: [&a {x: *a}]\n", "c.yaml:2: an alias refers to the node"),
    "deep-10000": ("version: 1\ncharts: " + "[" * 10000 + "]" * 10000 + "\n", "c.yaml: nested too deeply"),
    "deep-100": ("version: 1\ncharts: " + "[" * 100 + "]" * 100 + "\n", "c.yaml:2: nested more than 64 levels"),
    "power-tower": (SPEED_CHART.format(vehicle="{preset: ch54}", stop="'10**10**10 kt'"),
                    "c.yaml:6: charts[0].speed.stop: cannot read '10**10**10 kt' as a speed"),
    # 7. what used to pass validate and crash chart
    "mathtext": (_chart0('title: "$\\\\foo{$"'), "c.yaml:6: charts[0].title: is not valid mathtext"),
    "x-is-y": (_chart0("x: length\ny: length"), "c.yaml:7: charts[0].y: x and y are both 'length'"),
    "long-name": (_chart0(name="a" * 245), "c.yaml:3: charts[0].name: must be at most 200 characters (got 245)"),
    "log-overflow": (_chart0().replace("length: {start: 0.5, stop: 20, num: 11}",
                                       "length: {start: 1e-300, stop: 20, spacing: log}"),
                     "c.yaml:8: charts[0].grid.length.start: must be from 1e-06 to 1e+06"),
    "vehicle-dw-0": (SPEED_CHART.format(vehicle="{preset: ch54, drag_weight: 0}", stop="150kt"),
                     "c.yaml:5: charts[0].vehicle.drag_weight: must be > 0"),
    "vehicle-dw-inf": (SPEED_CHART.format(vehicle="{preset: ch54, drag_weight: .inf}", stop="150kt"),
                       "c.yaml:5: charts[0].vehicle.drag_weight: must be 0 or from 1e-06 to 1e+06"),
    "speed-out-of-domain": (SPEED_CHART.format(vehicle="{preset: ch54}", stop="1e9kt"),
                            "c.yaml:6: charts[0].speed.stop: drag weight at 1e9kt is outside its domain"),
    "huge-title": (_chart0("title: " + "x" * 900_000), "c.yaml:6: charts[0].title: string should have at most 200"),
    # 10. strictness
    "bool-number": (_chart0().replace("drag_weight: 1.0", "drag_weight: true"),
                    "c.yaml:9: charts[0].grid.drag_weight: input should be a valid number (got True, a boolean)"),
    "sexagesimal": (_chart0().replace("drag_weight: 1.0", "drag_weight: 1:30"),
                    "charts[0].grid.drag_weight: input should be a valid number (got '1:30'"),
    "numeric-string": (_chart0().replace("drag_weight: 1.0", "drag_weight: '1e3'"),
                       "(got '1e3', a string: write numbers unquoted)"),
    "name-newline": (_chart0(name='"c1\\n"'), "c.yaml:3: charts[0].name: must be a file-name stem"),
    "version-5000-digits": ("version: " + "9" * 5000 + "\ncharts: []\n",
                            "c.yaml:1: invalid YAML: an integer of 5000 digits is too long"),
    "version-big": ("version: 123456789012\ncharts: []\n", "c.yaml:1: version: a number is newer than this"),
    "merge-then-duplicate": (_chart0(grid_extra="<<: {ballistic_ratio: 2}\nballistic_ratio: 3\nballistic_ratio: 4"),
                             "c.yaml:12: duplicate key 'ballistic_ratio'"),
    "merge-bad-value": ("version: 1\nx-base: &g {ballistic_ratio: -1}\n" + _chart0(grid_extra="<<: *g")[11:],
                        "c.yaml:2: charts[0].grid.ballistic_ratio: must be > 0 (got -1)"),
    "unknown-top-level": ("version: 1\nbase: 1\n" + _chart0()[11:], "c.yaml:2: base: unknown key"),
}


@pytest.mark.parametrize("case", list(BAD_CONFIGS))
def test_bad_config_is_one_line_for_validate(tmp_path, case):
    text, fragment = BAD_CONFIGS[case]
    path = tmp_path / "c.yaml"
    path.write_text(text)
    r = run("validate", path, timeout=30)
    assert_config_refused(r, "slingstab: error: " + fragment if fragment.startswith("c.yaml") else fragment)


@pytest.mark.parametrize("case", ["self-alias", "mathtext", "vehicle-dw-0", "long-name"])
def test_chart_refuses_what_validate_refuses_and_writes_nothing(tmp_path, case):
    text, fragment = BAD_CONFIGS[case]
    path = tmp_path / "c.yaml"
    path.write_text(text)
    r = run("chart", path, out_dir_option(), tmp_path / "out", timeout=30)
    assert_config_refused(r, fragment)
    assert not (tmp_path / "out").exists()


def test_merge_keys_reuse_a_grid_and_the_chart_runs(tmp_path):
    text = textwrap.dedent("""\
        version: 1
        grids:
        charts:
          - name: a
            kind: stability-region
            grid: &g
              mass_ratio: {start: 0.05, stop: 3, num: 5}
              length: {start: 0.5, stop: 20, num: 5}
              drag_weight: 1.0
          - name: b
            kind: stability-region
            grid:
              <<: *g
              drag_weight: 2.0
              ballistic_ratio: 0
        """).replace("grids:\n", "")
    path = tmp_path / "m.yaml"
    path.write_text(text)
    # the error in the merged mapping names its own line
    assert_refused(run("validate", path), "m.yaml:14: charts[1].grid.ballistic_ratio: must be > 0 (got 0)")
    path.write_text(text.replace("      ballistic_ratio: 0\n", ""))
    r = run("validate", path)
    assert r.returncode == 0 and r.stderr == "", r.stderr
    out = tmp_path / "out"
    r = run("chart", path, out_dir_option(), out, "--quiet")
    assert r.returncode == 0 and r.stderr == "", r.stderr
    a = (out / "a.csv").read_text().splitlines()
    b = (out / "b.csv").read_text().splitlines()
    assert len(a) == len(b) == 26
    assert {row.split(",")[2] for row in b[1:]} == {"2"}  # D/W overridden, the rest merged


@pytest.mark.parametrize("special", ["/dev/zero", "fifo"])
def test_config_from_an_endless_source_reads_at_most_the_limit(tmp_path, special):
    if special == "fifo":
        path = tmp_path / "c.yaml"
        os.mkfifo(path)

        def feed():
            with contextlib.suppress(BrokenPipeError), open(path, "wb") as fh:
                for _ in range(64):
                    fh.write(b"# " + b"x" * 65534 + b"\n")

        threading.Thread(target=feed, daemon=True).start()
    else:
        path = Path(special)
    r = run("validate", path, timeout=30)
    assert_refused(r, "more than 1 MiB, too large for a config")


# --------------------------------------------------------------------------
# 2, 4, 8, 10. Command-line numbers: sizes, domains, digits
# --------------------------------------------------------------------------
@pytest.mark.parametrize("args, fragment", [
    (sweep_args("1:2:1000000000"), "--mass-ratio: num must be from 2 to 1,000,000 (got 1,000,000,000)"),
    (sweep_args("0.1:2:65536", "1:5:65536", "0.1:1:65536", None, "-b", "0.5:2:65536"),
     "a grid of 18,446,744,073,709,551,616 points needs"),
    (sweep_args("1e308:-1e308:3"), "--mass-ratio must be from 1e-06 to 1e+06, slingstab's domain for it (got 1e+308)"),
    (sweep_args("٣"), "--mass-ratio: cannot read '٣'; give a number or start:stop:num[:log] in digits 0-9"),
    (sweep_args("1_000"), "--mass-ratio: cannot read '1_000'"),
    (sweep_args("0.5", "2", "1e200"), "--drag-weight must be 0 or from 1e-06 to 1e+06"),
    (sweep_args("0.5", "2", "1e-7"), "--drag-weight must be 0 or from 1e-06 to 1e+06"),
])
def test_sweep_refuses_before_allocating(tmp_path, args, fragment):
    out = tmp_path / "g.csv"
    r = run("sweep", *args, "--output", out, timeout=30)
    assert_refused(r, fragment)
    assert not out.exists()


def test_too_large_second_chart_is_refused_before_the_first_is_written(tmp_path):
    big = _chart0(name="small") + textwrap.indent(textwrap.dedent("""\
          - name: big
            kind: stability-region
            subsystem: combined
            grid:
              mass_ratio: {start: 0.05, stop: 3, num: 4000}
              length: {start: 0.5, stop: 20, num: 4000}
              drag_weight: [0.5, 1, 1.5, 2, 2.5, 3, 3.5, 4, 4.5, 5, 5.5, 6]
              ballistic_ratio: 1
        """), "  ")
    path = tmp_path / "c.yaml"
    path.write_text(big)
    limit_gib = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") / 2**31
    if 4000 * 4000 * 12 * (3 + 8 * 10) / 2**30 <= limit_gib:  # three verdicts and ten float fields a point
        pytest.skip("this machine has the memory for the big chart")
    for command in ("validate", "chart"):
        r = run(command, path, out_dir_option(), tmp_path / "out") if command == "chart" else run(command, path)
        assert_refused(r, "a grid of 192,000,000 points needs")
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("m, dw", [(1e-6, 1e-6), (1e-6, 1e6), (1e6, 1e-6), (1e6, 1e6)])
def test_critical_length_at_the_domain_corners_follows_eq13_and_eq16(m, dw):
    r = run("critical-length", "--mass-ratio", m, "--drag-weight", dw, "--ballistic-ratio", "1", "--json")
    assert r.returncode == 0 and r.stderr == "", r.stderr
    d = json.loads(r.stdout)  # strict JSON: no NaN or Infinity anywhere
    sin, tan = dw / (1 + dw * dw) ** 0.5, dw
    for sub in ("lateral", "longitudinal"):  # b = 1: both static boundaries are Eq. (13)
        assert d[sub]["static_boundary"] == pytest.approx((1 + m) / (m * sin * tan), rel=1e-12)
    if m < 1:  # every shorter tether is stable up to the static boundary
        assert d["critical_length"] == pytest.approx((1 + m) / (m * sin * tan), rel=1e-12)
        assert d["longitudinal"]["critical_length"] == pytest.approx(d["critical_length"], rel=1e-12)
    else:  # m̂ > 1: Eq. (16) fails at every length, there is no safe tether
        assert d["critical_length"] == 0 and d["answer"] == "no stable tether length"
    assert d["asymptote"] == pytest.approx((1 + m) / (m * dw), rel=1e-12)


@pytest.mark.parametrize("args, fragment", [
    (("--mass-ratio", "0.5", "--drag-weight", "1e-308"), "--drag-weight': 1e-308 is too small for a double"),
    (("--mass-ratio", "1e7", "--drag-weight", "1"), "--mass-ratio must be from 1e-06 to 1e+06"),
    (("--helicopter-mass", "1kg", "--load-mass", "1e9kg", "--speed", "100kt", "--load-drag-area", "64ft^2"),
     "the mass ratio m̂ from the dimensional inputs must be from 1e-06 to 1e+06"),
    (("--helicopter-mass", "620slug", "--load-mass", "46.6slug", "--speed", "10**10**10 kt"),
     "--speed: cannot read '10**10**10 kt' as a speed"),
    (("--helicopter-mass", "620slug", "--load-mass", "46.6slug", "--speed", "٣ kt"),
     "--speed: cannot read '٣ kt' as a speed: it does not start with a number (digits 0-9)"),
])
def test_point_commands_refuse_outside_the_domain(args, fragment):
    assert_refused(run("critical-length", *args, "--json", timeout=30), fragment)


def test_modes_at_a_domain_corner_is_clean_json():
    r = run("modes", "--mass-ratio", "1e6", "--length", "1e-6", "--drag-weight", "1e6", "-b", "1e-6", "--json")
    assert r.returncode == 0 and r.stderr == "", r.stderr  # no RuntimeWarning either
    d = json.loads(r.stdout)
    assert d["verdict"] in ("stable", "static", "dynamic", "static+dynamic", "marginal")


def test_sweep_csv_has_no_nan_or_inf(tmp_path):
    r = run("sweep", *sweep_args("1e-6:1e6:4:log", "1e-6:1e6:4:log", "0"), "--growth-rate", "--output", "-")
    assert r.returncode == 0 and r.stderr == "", r.stderr
    text = r.stdout.lower()
    assert "nan" not in text and "inf" not in text and len(text.splitlines()) == 17


def test_quantity_grammar_in_modes():
    base = ("--helicopter-mass", "620slug", "--load-mass", "46.6 slug", "--tether", "200ft", "--load-drag-area")
    ok = run("modes", *base, "64 ft²", "--speed", "100 kt", "--json")
    assert ok.returncode == 0, ok.stderr
    p = json.loads(ok.stdout)["parameters"]
    v = 100 * 1852 / 3600  # [m/s]
    assert p["mass_ratio"] == pytest.approx(46.6 / 620, rel=1e-12)
    assert p["length"] == pytest.approx(200 * 0.3048 * 9.80665 / v**2, rel=1e-12)
    for bad, fragment in [("100 kt^100", "an exponent must be an integer from -4 to 4"),
                          ("100 kt" + "*kt/kt" * 30, "longer than 100 characters")]:
        assert_refused(run("modes", *base, "64ft^2", "--speed", bad), fragment)


# --------------------------------------------------------------------------
# Generated command lines and configs, run as a user runs them
# --------------------------------------------------------------------------
from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

NUMBER_TEXT = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.sampled_from(["0", "-0", "1e-6", "1e6", "1e-7", "1e7", "1e308", "5e-324", "nan", "inf", "-1", "٣", "1_0",
                     " 2 ", "1e3", "0x10", "", "1:2:3", "1:2:0", "1e-6:1e6:3:log", "2:1:4", "1e308:-1e308:3"]),
    st.text(alphabet="0123456789.eE+-:log ", max_size=12),
)
QUANTITY_TEXT = st.one_of(
    st.sampled_from(["620slug", "100kt", "200ft", "64ft^2", "10**10**10 kt", "1e999kg", "3ft", "100 kt^5",
                     "((1))kt", "1e6 kt", "1 kg/m^3", "100 m/s/s", "  ", "٣kt"]),
    st.text(alphabet="0123456789.e^*/() ktfgslugm", max_size=16),
)


def _point_args(draw_values):
    return [x for pair in draw_values for x in pair]


command_lines = st.one_of(
    st.tuples(st.sampled_from(["modes", "critical-length"]),
              st.lists(st.tuples(st.sampled_from(["--mass-ratio", "--length", "--drag-weight", "-b"]), NUMBER_TEXT),
                       min_size=1, max_size=4).map(_point_args),
              st.booleans()),
    st.tuples(st.just("modes"),
              st.lists(st.tuples(st.sampled_from(["--helicopter-mass", "--load-mass", "--speed", "--tether",
                                                  "--load-drag-area", "--air-density"]), QUANTITY_TEXT),
                       min_size=3, max_size=6).map(_point_args),
              st.booleans()),
    st.tuples(st.just("sweep"),
              st.lists(st.tuples(st.sampled_from(["--mass-ratio", "--length", "--drag-weight", "-b"]), NUMBER_TEXT),
                       min_size=3, max_size=4).map(_point_args),
              st.just(False)),
)


def _check_invariants(r, out_dir: Path | None = None):
    err = r.stderr
    assert "Traceback" not in err and "Warning" not in err and "internal error" not in err, err
    assert r.returncode in (0, 2), (r.returncode, err)
    if r.returncode == 2:  # one line per error (a config may have several)
        assert err.endswith("\n") and all(ln.startswith("slingstab: error: ") for ln in err.splitlines()), err
    if out_dir is not None and out_dir.exists():
        no_temporaries(out_dir)


@settings(derandomize=True, max_examples=10, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
@given(command_lines)
def test_generated_command_lines_keep_the_contract(tmp_path, line):
    command, args, as_json = line
    out = tmp_path / "gen-out"
    extra = (["--json"] if as_json else []) + (["--out", str(out / "g.csv")] if command == "sweep" else [])
    r = run(command, *args, *extra, timeout=60)
    _check_invariants(r, out)
    if r.returncode == 0 and as_json:
        json.loads(r.stdout, parse_constant=lambda c: pytest.fail(f"{c} in JSON"))
    if r.returncode == 0 and command == "sweep":
        text = (out / "g.csv").read_text()
        assert "nan" not in text and "inf" not in text
    if r.returncode != 0:
        assert not out.exists()


CONFIG_EDITS = st.lists(st.tuples(
    st.sampled_from(["drag_weight: 1.0", "num: 11}", "name: lon", "subsystem: longitudinal", "version: 1",
                     "stop: 3,", "start: 0.5,"]),
    st.sampled_from(["drag_weight: true", "drag_weight: '1'", "drag_weight: 1:30", "drag_weight: 1e-7",
                     "drag_weight: 0", "drag_weight: .inf", "num: 3}", "num: 2.0}", "name: \"a\\n\"", "name: b.c",
                     "subsystem: longitudinal\n    title: '$x$'", "subsystem: lateral\n    x: length\n    y: length",
                     "version: 0x1", "version: 1.0", "stop: 1e6,", "stop: 1e7,", "start: 1e-300,", "<<: {}",
                     "drag_weight: &d 2.0"])),
    min_size=1, max_size=3)


@settings(derandomize=True, max_examples=5, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
@given(CONFIG_EDITS)
def test_generated_configs_validate_ok_means_chart_runs(tmp_path, edits):
    text = GOOD.replace("num: 11}", "num: 4}")
    for old, new in edits:
        text = text.replace(old, new, 1)
    path = tmp_path / "gen.yaml"
    path.write_text(text)
    out = tmp_path / "gen-out"
    r = run("validate", path, timeout=60)
    _check_invariants(r)
    c = run("chart", path, out_dir_option(), out, "--quiet", timeout=120)
    _check_invariants(c, out)
    assert c.returncode == r.returncode, (r.stderr, c.stderr)  # validate OK ⇔ chart runs
    if c.returncode == 2:
        assert c.stderr == r.stderr and not out.exists()
    else:
        assert c.stderr == "" and all(p.stat().st_size > 0 for p in out.iterdir())


@pytest.mark.parametrize("second", [signal.SIGINT, signal.SIGTERM], ids=["INT-INT", "INT-TERM"])
@pytest.mark.parametrize("moment", ["imports", "compute", "write"])
def test_a_second_signal_soon_after_the_first_still_ends_in_one_line(tmp_path, moment, second):
    """SIGINT, then a second signal 8-22 ms later: temporaries removed, one line, 128 + n of the signal named."""
    for delay in (0.008, 0.014, 0.022):
        out = tmp_path / f"out-{delay}"
        out.mkdir()
        cfg = tmp_path / "cfg.yaml"
        cfg.write_text(_variant(GOOD))
        w = Watched(argv("chart", cfg, out_dir_option(), out, "--quiet"))
        w.wait_for_import({"imports": "json", "compute": "slingstab.sweep", "write": "json"}[moment])
        if moment == "write":
            w.wait_for_temporary(out)
        w.proc.send_signal(signal.SIGINT)
        time.sleep(delay)
        if w.proc.poll() is None:
            w.proc.send_signal(second)
        code, err = w.finish()
        assert code in (0, 130, 128 + second), (delay, code, err)  # never killed by the signal (negative)
        if code != 0:
            _check_signal_outcome(code, err, code - 128)
        no_temporaries(out)


def _group_is_gone(pgid) -> bool:
    try:
        os.killpg(pgid, 0)  # a zombie counts: a worker nobody reaped is still there
    except ProcessLookupError:
        return True
    return False


@pytest.mark.parametrize("signals", [(signal.SIGINT,), (signal.SIGINT, signal.SIGTERM)], ids=["INT", "INT-TERM"])
def test_no_chart_worker_outlives_an_interrupted_run(tmp_path, signals):
    """Interrupted while workers still draw: when the command has exited, every worker has ended and been reaped."""
    cfg = tmp_path / "paper.yaml"
    cfg.write_text(Path(__file__).parents[1].joinpath("configs", "paper.yaml").read_text())
    out = tmp_path / "out"
    out.mkdir()
    w = Watched(argv("chart", cfg, out_dir_option(), out, "--quiet", "--jobs", "2"), session=True)
    w.wait_for_import("json")
    w.wait_for_temporary(out)  # the first chart is being written, the other four are still being drawn
    for s in signals:  # back to back: the second comes while the first unwinds, the workers still drawing
        w.proc.send_signal(s)
    code, err = w.finish()
    assert _group_is_gone(w.proc.pid), "a worker was left behind"
    if code != 0:
        _check_signal_outcome(code, err, code - 128)
    no_temporaries(out)
