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
    """Wait until slingstab's handlers are installed (SIGTERM caught: Python itself never catches it)."""
    end = time.monotonic() + timeout
    while time.monotonic() < end and proc.poll() is None:
        try:
            if _caught_signals(proc.pid) & (1 << (signal.SIGTERM - 1)):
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
@pytest.mark.parametrize("speed", ["1e-200kt", "1e-320kt", "1e160kt", "1e-160kt"])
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
            f"'--mass-ratio': {text!r} is not a valid float")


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
