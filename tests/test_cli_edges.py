"""Edges of the command-line contract found by hostile testing (red-team report, issue 9).

Each test runs the installed ``slingstab`` console script as a subprocess, as a
user does, and asserts one line on stderr, the exit code, and that no file
(input, output, temporary, directory) is written or touched where it must not be.
"""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest
from conftest import SCRIPT, assert_refused as refused

POINT = ["--mass-ratio", "0.5", "--length", "2", "--drag-weight", "1"]
CH54 = ["--helicopter-mass", "620slug", "--load-mass", "46.6slug", "--load-drag-area", "64ft^2"]


def run(*args, timeout=120, **kw):
    kw.setdefault("capture_output", "stdout" not in kw and "stderr" not in kw)
    return subprocess.run([SCRIPT, *map(str, args)], text=True, timeout=timeout, **kw)


def leftovers(directory: Path):
    """Temporary files a run might leave (FileSet names them '.<target>.<random><suffix>')."""
    return [p for p in directory.rglob(".*") if p.is_file()]


# --------------------------------------------------------------------------
# red-team #3 and #4: signals are never lost, never a traceback, from the moment slingstab runs
# --------------------------------------------------------------------------
def _caught_signals(pid: int) -> int:
    with open(f"/proc/{pid}/status") as fh:
        for line in fh:
            if line.startswith("SigCgt:"):
                return int(line.split()[1], 16)
    return 0


def _wait_for_handlers(proc, timeout=60.0):
    """Wait until slingstab's handlers are installed: SIGTERM and SIGHUP caught (Python itself catches neither).

    Both, since they are installed one after the other: a SIGHUP sent once SIGTERM is caught but
    before its own handler is there would meet the kernel's default.
    """
    wanted = (1 << (signal.SIGTERM - 1)) | (1 << (signal.SIGHUP - 1))
    end = time.monotonic() + timeout
    while time.monotonic() < end and proc.poll() is None:
        try:
            if (_caught_signals(proc.pid) & wanted) == wanted:
                return True
        except FileNotFoundError:
            return False
        time.sleep(0.002)
    return False


@pytest.mark.skipif(not os.path.exists("/proc/self/status"), reason="needs Linux /proc")
@pytest.mark.parametrize(
    "sig,delay",
    [(signal.SIGINT, 0.0), (signal.SIGTERM, 0.0), (signal.SIGHUP, 0.0), (signal.SIGINT, 0.05),
     (signal.SIGTERM, 0.15), (signal.SIGINT, 0.4)],
)
def test_signal_while_modules_load_is_one_line(tmp_path, sig, delay):
    """A signal once the entry point has run (typer, numpy, matplotlib still loading) is one line, 128+n."""
    proc = subprocess.Popen([SCRIPT, "chart", str(Path(__file__).parents[1] / "configs" / "paper.yaml"),
                             "--out-dir", str(tmp_path / "o"), "-q"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert _wait_for_handlers(proc)
    time.sleep(delay)
    proc.send_signal(sig)
    out, err = proc.communicate(timeout=120)
    assert proc.returncode == 128 + sig, (proc.returncode, err)
    name = "" if sig == signal.SIGINT else f" by {signal.Signals(sig).name}"
    assert err == f"slingstab: interrupted{name}\n"
    assert leftovers(tmp_path) == []


SWALLOW = textwrap.dedent(
    """
    import os, signal, sys, tempfile
    from pathlib import Path
    from slingstab import errors, outputs
    errors.install_signal_handlers()
    errors.running = True
    d = Path(sys.argv[1])
    try:                       # as importlib's weakref callback does: the exception is swallowed
        os.kill(os.getpid(), signal.SIGINT)
    except BaseException:
        pass
    assert signal.getsignal(signal.SIGINT) is errors._handler, "the handlers must stay installed"
    try:                       # a swallowed signal is raised again before anything is committed
        with outputs.FileSet() as files:
            files.write_text(d / "a.txt", "new")
    except errors.Interrupted as exc:
        print("re-raised", exc.signum)
    files = outputs.FileSet()
    files.write_text(d / "b.txt", "partial")   # a temporary, not yet renamed
    os.kill(os.getpid(), signal.SIGINT)        # the second Ctrl-C still ends the process
    print("not reached")
    """
)


def test_swallowed_signal_is_not_lost_and_second_ctrl_c_works(tmp_path):
    (tmp_path / "a.txt").write_text("old")
    r = subprocess.run([sys.executable, "-c", SWALLOW, str(tmp_path)], capture_output=True, text=True, timeout=60)
    assert r.returncode == 130, r.stderr
    assert r.stdout == "re-raised 2\n" and r.stderr == "slingstab: interrupted\n"
    assert (tmp_path / "a.txt").read_text() == "old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.txt"]  # b.txt's temporary removed


LEFT_OPEN = textwrap.dedent(
    """
    import sys
    from pathlib import Path
    from slingstab import cli, outputs
    d = Path(sys.argv[1])
    files = outputs.FileSet()
    files.write_text(d / "b.txt", "partial")   # a temporary whose set never ends (as when a signal
    try:                                       # lands on the first instruction of its __exit__)
        cli.main(["--version"])
    except SystemExit as exc:
        print("exit", exc.code)
    """
)


def test_a_temporary_still_registered_when_the_command_ends_is_removed(tmp_path):
    r = subprocess.run([sys.executable, "-c", LEFT_OPEN, str(tmp_path)], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    assert r.stdout.endswith("exit 0\n"), r.stdout
    assert list(tmp_path.iterdir()) == []


# --------------------------------------------------------------------------
# red-team #2 and #12: sweep never writes over its input, and says plainly what it needs
# --------------------------------------------------------------------------
CONFIGS = Path(__file__).parents[1] / "configs"


def test_sweep_never_overwrites_its_config(tmp_path):
    conf = tmp_path / "one.yaml"
    text = (CONFIGS / "paper.yaml").read_text()
    conf.write_text(text)
    r = run("sweep", conf, "--chart", "fig2a", "--output", conf)
    refused(r, "would overwrite the input config")
    assert conf.read_text() == text
    link = tmp_path / "link.csv"
    link.symlink_to(conf)
    refused(run("sweep", conf, "--chart", "fig2a", "--output", link), "would overwrite the input config")
    assert conf.read_text() == text


def test_sweep_on_a_config_without_grid_chart_says_so(tmp_path):
    r = run("sweep", CONFIGS / "ch54.yaml", "--output", tmp_path / "x.csv")
    refused(r, "has no grid chart")
    assert "choose one with --chart" not in r.stderr and list(tmp_path.iterdir()) == []


def test_sweep_output_with_trailing_slash_is_refused(tmp_path):
    r = run("sweep", *POINT[:2], "--length", "1:2:3", "--drag-weight", "1", "--output", f"{tmp_path}/x.csv/")
    refused(r, "a directory path; give a CSV file name")
    assert list(tmp_path.iterdir()) == []


# --------------------------------------------------------------------------
# red-team #6: closed stdout or stderr
# --------------------------------------------------------------------------
def _shell(cmd: str):
    return subprocess.run(["sh", "-c", cmd], capture_output=True, text=True, timeout=120)


@pytest.mark.parametrize("args", [["modes", *POINT], ["critical-length", "--ch54"],
                                  ["sweep", "--mass-ratio", "0.1:3:5", "--length", "2", "--drag-weight", "1",
                                   "--output", "-"]])
def test_closed_stdout_is_a_quiet_closed_pipe(args):
    r = _shell(" ".join([SCRIPT, *args]) + " >&-")
    assert (r.returncode, r.stderr) == (141, "")


def test_closed_stderr_never_sends_messages_to_stdout(tmp_path):
    r = _shell(f"{SCRIPT} modes --mass-ratio -1 --length 2 --drag-weight 1 2>&-")
    assert (r.returncode, r.stdout) == (2, "")
    out = tmp_path / "s.csv"
    r = _shell(f"{SCRIPT} sweep --mass-ratio 0.1:3:5 --length 2 --drag-weight 1 --output {out} 2>&-")
    assert (r.returncode, r.stdout) == (0, f"{out}\n")  # the path, as with stderr open: no message
    assert out.read_text().count("\n") == 6  # header and 5 rows, no stray message inside


# --------------------------------------------------------------------------
# red-team #5: extreme quantities are refused in one line, in the user's terms
# --------------------------------------------------------------------------
@pytest.mark.parametrize("speed", ["1e-200kt", "1e160kt", "1e-160kt"])
def test_extreme_speed_is_refused_in_the_users_terms(speed):
    r = run("critical-length", *CH54, "--speed", speed)
    refused(r, "airspeed of")
    assert f"{float(speed[:-2]):.3g} kt" in r.stderr
    assert "Case II" not in r.stderr  # D/W underflowed to 0: not a drag-free load


def test_offset_unit_is_refused():
    r = run("modes", *CH54, "--tether", "200ft", "--speed", "100 degC*m/s/K")
    refused(r, "--speed: cannot use '100 degC*m/s/K' as a speed: an offset unit")


def test_extreme_vehicle_speed_range_refused_at_validate(tmp_path):
    conf = tmp_path / "vs.yaml"
    conf.write_text("version: 1\ncharts:\n  - name: vs\n    kind: critical-length-speed\n"
                    "    vehicle: {preset: ch54}\n    speed: {start: 1e-300 kt, stop: 1e300 kt, num: 20}\n")
    for command in ("validate", "chart"):
        r = run(command, conf, *(["--out-dir", tmp_path / "o"] if command == "chart" else []))
        refused(r, "vs.yaml:6: charts[0].speed.start: an airspeed of 1e-300 kt")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["vs.yaml"]


# --------------------------------------------------------------------------
# red-team #8, #9: a refused simulate creates nothing; its work is bounded
# --------------------------------------------------------------------------
@pytest.mark.parametrize("perturb", ["delta=10", "u=-1"])
def test_refused_simulate_creates_no_directory(tmp_path, perturb):
    r = run("simulate", *POINT, "--perturb", perturb, "--out-dir", tmp_path / "a" / "b")
    refused(r, "outside the model's range")
    assert list(tmp_path.iterdir()) == []


def test_simulate_into_a_file_path_is_refused_before_the_run(tmp_path):
    (tmp_path / "f").write_text("x")
    r = run("simulate", *POINT, "--out-dir", tmp_path / "f" / "sub")
    refused(r, "is not a directory")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["f"]


def test_default_duration_is_capped_at_the_duration_limit(monkeypatch):
    from slingstab import simulation

    monkeypatch.setattr(simulation, "MAX_DURATION", 5.0)  # the default here is 10 v/g
    res = simulation.simulate_response(0.5, 2.0, 1.0, 1.0, perturb={"delta": 1e-3})
    assert res.duration == 5.0
    assert any("capped" in w and "5 v/g" in w for w in res.warnings)


def test_integration_work_is_bounded(monkeypatch):
    from slingstab import simulation
    from slingstab.errors import InputError

    monkeypatch.setattr(simulation, "MAX_EVALUATIONS", 100)  # this run needs about 650
    with pytest.raises(InputError, match="more than 100 evaluations of the equations of motion"):
        simulation.simulate_response(0.5, 2.0, 1.0, 1.0, perturb={"delta": 1e-3})


# --------------------------------------------------------------------------
# red-team #10: chart checks every target before writing the first
# --------------------------------------------------------------------------
def test_chart_checks_every_target_before_the_first(tmp_path):
    out = tmp_path / "o"
    (out / "fig5b.png").mkdir(parents=True)  # the fifth chart's figure: a directory in the way
    r = run("chart", CONFIGS / "paper.yaml", "--out-dir", out)
    refused(r, f"cannot write {str(out / 'fig5b.png')!r}: Is a directory", code=74)
    assert sorted(p.name for p in out.iterdir()) == ["fig5b.png"]  # not one of the earlier charts' files


# --------------------------------------------------------------------------
# red-team #12: minor consistencies
# --------------------------------------------------------------------------
@pytest.mark.parametrize("spec,fragment", [("0.1:0.1:5", "--mass-ratio: start and stop must differ (got 0.1:0.1)"),
                                           ("0.1:3:1", "--mass-ratio: num must be from 2 to")])
def test_sweep_ranges_refused_as_in_configs(tmp_path, spec, fragment):
    r = run("sweep", "--mass-ratio", spec, "--length", "2", "--drag-weight", "1", "--output", tmp_path / "x.csv")
    refused(r, fragment)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("text", ["1_0", "\u0663"])
def test_point_numbers_refuse_underscores_and_other_digits(text):
    refused(run("modes", "--mass-ratio", text, "--length", "2", "--drag-weight", "1"),
            f"'--mass-ratio': {text!r} is not a number (digits 0-9")


def test_negative_tether_names_the_option_and_the_value():
    refused(run("modes", "--ch54", "--tether", "-5ft"), "--tether must be > 0 (got '-5ft')")


def test_config_file_errors_name_the_path_as_given():
    refused(run("validate", "/dev/zero"), "/dev/zero: more than 1 MiB")
    refused(run("validate", ""), "'': cannot read config")


# --------------------------------------------------------------------------
# Red-team findings on the 1.0 speed work (each was an internal error or a false message)
# --------------------------------------------------------------------------
def test_case_ii_with_a_thrust_lag_is_neutrally_stable_not_an_internal_error():
    """D/W = 0 makes the lag quartic's Routh table degenerate; one point must work as a grid does."""
    import json as _json

    for tau in ("0.5", "inf"):
        r = run("modes", "--mass-ratio", "0.5", "--length", "2", "--drag-weight", "0", "--thrust-lag", tau, "--json")
        assert r.returncode == 0, r.stderr
        doc = _json.loads(r.stdout)
        assert doc["verdict"] == "marginal"
        pendulum = [e for e in doc["lateral"]["eigenvalues"] if abs(e["imag"]) > 0.1]
        # Case II: ω = √((1+m̂)/ℓ̂) = √0.75 with any thrust law, undamped
        assert [abs(e["imag"]) for e in pendulum] == pytest.approx([0.75 ** 0.5] * 2, rel=1e-9)


@pytest.mark.parametrize("lag", ["2 foo", "s", "nan", "2 m/m"])
def test_bad_dimensional_thrust_lag_is_one_line(lag):
    r = run("modes", "--ch54", "--tether", "200ft", "--thrust-lag", lag)
    assert r.returncode == 2 and len(r.stderr.splitlines()) == 1, r.stderr
    assert r.stderr.startswith("slingstab: error: --thrust-lag") and "KeyError" not in r.stderr


def test_quoted_zero_drag_weight_with_a_drag_area_is_case_ii(tmp_path):
    """--ch54 carries a load drag area; --drag-weight 0 quotes Case II, it is not an underflow."""
    r = run("modes", "--ch54", "--tether", "200ft", "--drag-weight", "0")
    assert r.returncode == 0, r.stderr
    r = run("modes", "--helicopter-mass", "620slug", "--load-mass", "46.6slug", "--speed", "100kt",
            "--tether", "200ft", "--drag-weight", "0", "--helicopter-drag-area", "30ft^2")
    assert r.returncode == 2 and "outside the paper's scaling: b = (K_H/M)/(K_L/m) is infinite" in r.stderr
    assert "airspeed" not in r.stderr


def test_dpi_too_small_to_draw_text_is_refused_before_anything_is_made(tmp_path):
    out = tmp_path / "out"
    r = run("simulate", "--mass-ratio", "0.5", "--length", "2", "--drag-weight", "1", "--dpi", "5",
            "--out-dir", out)
    assert r.returncode == 2 and len(r.stderr.splitlines()) == 1 and "10<=x<=2400" in r.stderr, r.stderr
    assert not out.exists()


def test_the_small_drag_weight_the_case_ii_refusal_suggests_does_simulate(tmp_path):
    import json as _json
    import re

    r = run("simulate", "--mass-ratio", "0.5", "--length", "2", "--drag-weight", "0", "--out-dir", tmp_path)
    suggested = re.search(r"such as ([0-9.e-]+)", r.stderr).group(1)
    r = run("simulate", "--mass-ratio", "0.5", "--length", "2", "--drag-weight", suggested, "--json",
            "--out-dir", tmp_path)
    assert r.returncode == 0, r.stderr
    doc = _json.loads(r.stdout)
    assert doc["verdict"]["kind"] == "decays" and doc["relative_error"] < 1e-4


def test_integration_budget_message_counts_evaluations(tmp_path):
    r = run("simulate", "--mass-ratio", "0.5", "--length", "2", "--drag-weight", "1", "--method", "RK23",
            "--rtol", "1e-13", "--atol", "1e-20", "--out-dir", tmp_path)
    assert r.returncode == 2 and len(r.stderr.splitlines()) == 1
    assert "more than 100,000 evaluations of the equations of motion" in r.stderr


# --------------------------------------------------------------------------
# example: any directory entry counts as existing; every shipped example installs
# --------------------------------------------------------------------------
def test_example_never_follows_a_dangling_link(tmp_path):
    (tmp_path / "paper.yaml").symlink_to(tmp_path / "elsewhere" / "new.yaml")
    refused(run("example", "paper", "-o", tmp_path), "exists; use --force")
    assert not (tmp_path / "elsewhere").exists() and os.path.islink(tmp_path / "paper.yaml")


def test_example_thrust_lag_is_shipped_and_charts(tmp_path):
    r = run("example", "thrust-lag", "-o", tmp_path, "-q")
    assert r.returncode == 0 and r.stdout == f"{tmp_path / 'thrust-lag.yaml'}\n", r.stderr
    root = Path(__file__).resolve().parents[1]
    assert (tmp_path / "thrust-lag.yaml").read_bytes() == (root / "configs" / "thrust-lag.yaml").read_bytes()
    assert (root / "src" / "slingstab" / "configs" / "thrust-lag.yaml").read_bytes() == \
        (root / "configs" / "thrust-lag.yaml").read_bytes()
    assert run("validate", tmp_path / "thrust-lag.yaml").returncode == 0


def test_example_into_a_full_stdout_says_the_file_was_written(tmp_path):
    with open("/dev/full", "w") as full:
        r = run("example", "paper", "-o", tmp_path, stdout=full, stderr=subprocess.PIPE)
    assert r.returncode == 74
    refused(r, f"{tmp_path / 'paper.yaml'} was written, but stdout failed", code=74)
    assert (tmp_path / "paper.yaml").exists()


def test_the_charts_guide_lists_every_chart_kind():
    from slingstab import config

    guide = (Path(__file__).resolve().parents[1] / "docs" / "guide" / "charts.md").read_text(encoding="utf-8")
    section = guide[guide.index("A config has `version: 1`"):][:600]
    assert all(f"`{kind}`" in section for kind in config.KINDS), section


# --------------------------------------------------------------------------
# One number grammar, one domain check: options, ranges, YAML values
# --------------------------------------------------------------------------
SIM = [*POINT, "--duration", "5"]


@pytest.mark.parametrize("args, fragment", [
    (("simulate", *POINT, "--perturb", "delta=1_0e-4"), "--perturb delta: '1_0e-4' is not a number"),
    (("simulate", *POINT, "--perturb", "delta=٣e-4"), "--perturb delta: '٣e-4' is not a number"),
    (("simulate", *POINT, "--duration", "١٠"), "'--duration': '١٠' is not a number"),
    (("simulate", *POINT, "--rtol", "1_0e-11"), "'--rtol': '1_0e-11' is not a number"),
    (("critical-length", "--mass-ratio", "0.5", "--drag-weight", "1", "--thrust-lag", "1", "--length-limit", "1_0"),
     "'--length-limit': '1_0' is not a number"),
    (("critical-length", "--mass-ratio", "0.5", "--drag-weight", "1", "--length-limit", "nan"),
     "'--length-limit': 'nan' is not a number"),
    (("critical-length", "--mass-ratio", "0.5", "--drag-weight", "1", "--length-limit", "-5"),
     "'--length-limit': must be > 0 (got -5)"),
    (("modes", *POINT, "--thrust-lag", "1e999"), "--thrust-lag: 1e999 is too large for a double"),
    (("modes", *POINT, "--thrust-lag", "1e-999"), "--thrust-lag: 1e-999 is too small for a double"),
    (("modes", "--ch54", "--tether", "200ft", "--thrust-lag", "5e-324 s"), "5e-324 is too small for a double"),
    (("sweep", "--mass-ratio", "0.1:1:3", "--length", "1_0:20:3", "--drag-weight", "1", "--output", "-"),
     "--length: cannot read '1_0:20:3'"),
    (("sweep", "--mass-ratio", "0.1:1:3", "--length", "1:2:3", "--drag-weight", "0:2e-6:4", "--output", "-"),
     "--drag-weight must be 0 or from 1e-06 to 1e+06, slingstab's domain for it (got 6.666666666666666e-07)"),
    (("sweep", "--mass-ratio", "0.1:1:3", "--length", "1:2:3", "--drag-weight", "1", "--thrust-lag", "0:2e-6:4",
      "--output", "-"), "--thrust-lag must be 0, from 1e-06 to 1e+06, or inf"),
    (("modes", "--mass-ratio", "1000001", "--length", "1", "--drag-weight", "1"), "(got 1000001)"),
])
def test_one_number_grammar_and_domain_everywhere(args, fragment):
    refused(run(*args), fragment)


@pytest.mark.parametrize("value, fragment", [
    ("thrust_lag: 1e999", "charts[0].grid.thrust_lag: 1e999 is too large for a double"),
    ("thrust_lag: 1e-999", "charts[0].grid.thrust_lag: 1e-999 is too small for a double"),
    ("thrust_lag: 1_0e-4", "charts[0].grid.thrust_lag: input should be a valid number"),
    ("thrust_lag: ٣e-4", "charts[0].grid.thrust_lag: input should be a valid number"),
    ("thrust_lag: {start: 0, stop: 2e-6, num: 4}",
     "charts[0].grid.thrust_lag: value 1 of the range, 6.666666666666666e-07, is outside the domain"),
    ("drag_weight: {start: 0, stop: 2e-6, num: 4}",
     "charts[0].grid.drag_weight: value 1 of the range, 6.666666666666666e-07, is outside the domain"),
])
def test_yaml_values_follow_the_same_grammar_and_domain(tmp_path, value, fragment):
    key = value.split(":")[0]
    text = textwrap.dedent("""\
        version: 1
        charts:
          - name: a
            kind: stability-region
            grid:
              mass_ratio: {start: 0.1, stop: 1, num: 3}
              length: 1
              drag_weight: 0.5
        """)
    text = text.replace("      length: 1\n", "      length: {start: 0.5, stop: 5, num: 3}\n") if key == "drag_weight" else text
    text = text.replace("      drag_weight: 0.5\n", "") + f"      {value}\n" if key == "drag_weight" else text + f"      {value}\n"
    if key == "drag_weight":
        text = text.replace("mass_ratio: {start: 0.1, stop: 1, num: 3}", "mass_ratio: 0.5")
    path = tmp_path / "c.yaml"
    path.write_text(text, encoding="utf-8")
    for command in (("validate", path), ("chart", path, "-o", tmp_path / "out")):
        refused(run(*command), f"c.yaml:{text.count(chr(10))}: {fragment}")
    assert not (tmp_path / "out").exists()


def test_minus_zero_is_zero_in_csvs(tmp_path):
    r = run("sweep", "--mass-ratio", "0.1:1:3", "--length", "1:2:3", "--drag-weight", "-0", "--thrust-lag", "-0",
            "--output", "-")
    assert r.returncode == 0 and "-0" not in r.stdout.replace("e-0", ""), r.stdout


# --------------------------------------------------------------------------
# Any terminal: ASCII-only streams get ASCII; the completion protocol is one line
# --------------------------------------------------------------------------
ASCII_ENVS = [{"PYTHONIOENCODING": "ascii"},
              {"LC_ALL": "C", "PYTHONCOERCECLOCALE": "0", "PYTHONUTF8": "0", "PYTHONIOENCODING": ""}]


@pytest.mark.parametrize("env", ASCII_ENVS, ids=["PYTHONIOENCODING=ascii", "C-locale"])
@pytest.mark.parametrize("args, expected", [
    (("modes", *POINT, "--thrust-lag", "1"), "m^ = 0.5   l^ = 2   D/W = 1 (theta_e = 45.00 deg)"),
    (("critical-length", "--mass-ratio", "0.5", "--drag-weight", "1"), "l^c = "),
    (("schema", "config"), '"description": "l^c against D/W (Fig. 3); one curve per (m^, b, tau^)'),
])
def test_ascii_only_stdout_degrades_to_ascii(env, args, expected):
    r = run(*args, env={**os.environ, **env})
    assert r.returncode == 0 and r.stderr == "", r.stderr
    assert r.stdout.isascii() and expected in r.stdout, r.stdout[:400]


#: A config with one small stability-region chart named "a".
ONE_SMALL_CHART = textwrap.dedent("""\
    version: 1
    charts:
      - name: a
        kind: stability-region
        grid: {mass_ratio: {start: 0.1, stop: 1, num: 3}, length: {start: 0.5, stop: 5, num: 3}, drag_weight: 1}
    """)


def test_chart_into_a_non_ascii_directory_on_an_ascii_terminal(tmp_path):
    cfg = tmp_path / "c.yaml"
    cfg.write_text(ONE_SMALL_CHART)
    r = run("chart", cfg, "-o", "ünï", "-q", cwd=tmp_path, env={**os.environ, "PYTHONIOENCODING": "ascii"})
    assert r.returncode == 0, r.stderr
    assert r.stdout.splitlines() == ["\\xfcn\\xef/a.png", "\\xfcn\\xef/a.csv", "\\xfcn\\xef/a.yaml"]
    assert sorted(os.listdir(tmp_path / "ünï")) == ["a.csv", "a.png", "a.yaml"]


@pytest.mark.parametrize("env, fragment", [
    ({"_SLINGSTAB_COMPLETE": "complete_bash", "COMP_CWORD": "abc"}, "shell completion (complete_bash): COMP_WORDS"),
    ({"_SLINGSTAB_COMPLETE": "complete_bash", "COMP_CWORD": "abc", "COMP_WORDS": "slingstab mo"},
     "shell completion (complete_bash): invalid literal"),
    ({"_SLINGSTAB_COMPLETE": "garbage"}, "_SLINGSTAB_COMPLETE='garbage' is not a completion request"),
    ({"_SLINGSTAB_COMPLETE": ""}, "_SLINGSTAB_COMPLETE='' is not a completion request"),
])
def test_malformed_completion_requests_are_one_line(env, fragment):
    refused(run(env={**os.environ, **env}), fragment)


def test_a_completion_request_still_completes():
    env = {**os.environ, "_SLINGSTAB_COMPLETE": "complete_bash", "COMP_WORDS": "slingstab mo", "COMP_CWORD": "1"}
    r = run(env=env)
    assert r.returncode == 0 and "modes" in r.stdout, (r.stdout, r.stderr)


# --------------------------------------------------------------------------
# The smaller edges: empty and control-character paths, long names, help texts, messages
# --------------------------------------------------------------------------
def test_empty_output_paths_are_refused(tmp_path):
    cfg = tmp_path / "c.yaml"
    cfg.write_text((Path(__file__).resolve().parents[1] / "configs" / "paper.yaml").read_text())
    refused(run("chart", cfg, "-o", "", cwd=tmp_path), "the output directory is '' (empty)")
    refused(run("sweep", "--mass-ratio", "0.1:1:3", "--length", "1:2:3", "--drag-weight", "1", "--output", "",
                cwd=tmp_path), "--output is '' (empty)")
    assert sorted(os.listdir(tmp_path)) == ["c.yaml"]


@pytest.mark.parametrize("bad", ["a\nb", "a\rb", "a\x1bb"])
def test_control_characters_in_output_paths_are_refused(tmp_path, bad):
    refused(run("simulate", *SIM, "-o", tmp_path / bad), "contains the control character")
    refused(run("sweep", "--mass-ratio", "0.1:1:3", "--length", "1:2:3", "--drag-weight", "1",
                "--output", tmp_path / f"{bad}.csv"), "contains the control character")
    assert os.listdir(tmp_path) == []


def test_a_path_component_too_long_says_so(tmp_path):
    r = run("sweep", "--mass-ratio", "0.1:1:3", "--length", "1:2:3", "--drag-weight", "1",
            "--output", tmp_path / ("a" * 256))
    refused(r, "File name too long: a path component is 256 bytes (at most 255)", code=74)
    refused(run("simulate", *SIM, "-o", tmp_path / ("d" * 256)), "File name too long")


def test_help_texts_say_each_thing_once():
    assert " ".join(run("critical-length", "--help").stdout.split()).count("1e4") == 1
    sim = " ".join(run("simulate", "--help").stdout.split())
    assert "(default: png)" in sim and "a chart config's formats" not in sim


def test_sweep_names_a_chart_that_is_not_a_grid_chart(tmp_path):
    root = Path(__file__).resolve().parents[1]
    refused(run("sweep", root / "configs" / "thrust-lag.yaml", "--chart", "critical-length-lag", "--output", "-"),
            "chart 'critical-length-lag' is a critical-length-lag chart, not a grid chart")


def test_config_copy_records_a_format_override(tmp_path):
    cfg = tmp_path / "c.yaml"
    cfg.write_text(ONE_SMALL_CHART)
    assert run("chart", cfg, "-o", tmp_path / "out", "--format", "svg", "-q").returncode == 0
    copy = tmp_path / "out" / "a.yaml"
    assert "formats:\n  - svg\n" in copy.read_text()
    r = run("chart", copy, "-o", tmp_path / "again", "-q")  # the copy redraws what was written
    assert r.returncode == 0 and sorted(os.listdir(tmp_path / "again")) == ["a.csv", "a.svg", "a.yaml"]


def test_an_unusable_output_directory_is_named(tmp_path):
    d = tmp_path / "ro"
    d.mkdir()
    r = subprocess.run(["chattr", "+i", str(d)], capture_output=True)
    if r.returncode != 0:
        pytest.skip("this file system refuses chattr +i")
    try:
        refused(run("simulate", *SIM, "-o", d), f"output directory {str(d)!r} is not writable")
    finally:
        subprocess.run(["chattr", "-i", str(d)], capture_output=True)


def test_minus_zero_in_a_config_is_zero(tmp_path):
    cfg = tmp_path / "mz.yaml"
    cfg.write_text(textwrap.dedent("""\
        version: 1
        charts:
          - name: mz
            kind: stability-region
            grid:
              mass_ratio: {start: 0.1, stop: 1, num: 3}
              length: {start: 0.5, stop: 5, num: 3}
              drag_weight: -0.0
              thrust_lag: [-0.0, 1]
        """))
    assert run("chart", cfg, "-o", tmp_path / "out", "-q").returncode == 0
    rows = (tmp_path / "out" / "mz.csv").read_text().splitlines()
    assert all(",-0," not in f",{row}," for row in rows) and rows[1].split(",")[2:5:2] == ["0", "0"], rows[:3]
