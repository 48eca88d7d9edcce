"""``critical-length`` as the installed console script: the one definition, in words that never contradict it."""
import json
import subprocess

import pytest

from slingstab import analytic, critical
from conftest import SCRIPT

HEAVY = ["--helicopter-mass", "10000kg", "--load-mass", "12000kg", "--load-drag-area", "6m^2",
         "--helicopter-drag-area", "3m^2", "--speed", "60kt"]
F50 = ["--ch54", "--helicopter-drag-area", "50ft^2"]


def run(*args, code=0):
    r = subprocess.run([SCRIPT, *map(str, args)], capture_output=True, text=True, timeout=120)
    assert r.returncode == code, r.stderr
    return r


def doc(*args):
    return json.loads(run("critical-length", *args, "--json").stdout)


@pytest.mark.parametrize("args", [["--mass-ratio", 2, "--drag-weight", 1], HEAVY,
                                  ["--mass-ratio", 2, "--drag-weight", 1, "--thrust-lag", "1e-6"]])
def test_no_positive_number_where_nothing_is_stable(args):
    d = doc(*args)
    assert d["critical_length"] == 0 and d["answer"] == "no stable tether length" and d["stable_intervals"] == []
    if d["inputs"] is not None:
        assert d["critical_length_ft"] == 0 == d["critical_length_m"]
    text = run("critical-length", *args).stdout
    assert "no stable tether length: unstable (dynamic) at every length" in text
    assert d["lateral"]["static_boundary"] > 0  # the closed form stays, as the static boundary it is


def test_the_verdict_at_a_length_agrees():
    # modes says UNSTABLE (dynamic) at ℓ̂ = 1, and so does critical-length beside its answer
    modes = json.loads(run("modes", "--mass-ratio", 2, "--length", 1, "--drag-weight", 1, "--json").stdout)
    d = doc("--mass-ratio", 2, "--drag-weight", 1, "--length", 1)
    assert modes["verdict"] == d["verdict"] == "dynamic" and d["within_critical_length"] is False
    assert "within the critical length" not in run("critical-length", "--mass-ratio", 2, "--drag-weight", 1,
                                                   "--length", 1).stdout


def test_a_search_limit_below_the_first_loss_is_not_an_answer():
    args = ["--mass-ratio", 0.5, "--drag-weight", 1, "--thrust-lag", 0.3, "--length-limit", "1e-3", "--length", 8]
    text = run("critical-length", *args).stdout
    assert "within the critical length" not in text and "inf" not in text
    assert "no loss of stability up to the searched limit ℓ̂ = 0.001" in text and "UNSTABLE (static)" in text
    d = doc(*args)
    assert d["critical_length"] is None and d["answer"] == "no loss up to the searched limit"
    assert d["within_critical_length"] is None and d["verdict"] == "static"
    full = doc(*args[:6])  # without the limit the loss is found, where the lag's static law puts it
    ref = float(analytic.critical_length(0.5, 1.0) * analytic.static_length_factor(0.5, 1.0, 1.0, 0.3))
    assert full["critical_length"] == pytest.approx(ref, rel=1e-10) == pytest.approx(5.515, abs=1e-3)
    assert full["length_min"] == critical.LENGTH_MIN == 1e-6


def test_json_is_the_library_document():
    d = doc("--mass-ratio", 0.5, "--drag-weight", 1, "-b", 0.25, "--thrust-lag", 3)
    lib = critical.critical_length(0.5, 1.0, 0.25, 3.0).to_dict()
    assert d == lib


def test_thrust_lag_3_is_16_97():
    assert doc("--mass-ratio", 0.5, "--drag-weight", 1, "--thrust-lag", 3)["critical_length"] == \
        pytest.approx(16.97, abs=0.005)


def test_assumptions_long_tether_caveat_and_b_source():
    d = doc("--ch54")
    assert any("no rotor downwash" in a for a in d["assumptions"])
    assert any("weightless" in w and "9806 ft" in w for w in d["warnings"])  # the paper's own doubt
    text = run("critical-length", "--ch54", "--thrust-lag", "2s").stdout  # 15 564 ft
    assert "warning: a 15564 ft" in text and "constant thrust magnitude" in text
    d = doc(*F50)
    assert d["critical_length_ft"] == pytest.approx(3112, abs=1) and d["warnings"] == []
    b = next(a for a in d["assumptions"] if a.startswith("b = (K_H/M)/(K_L/m)"))
    assert "b = 0.0551 from the quoted D/W = 1.54 (used" in b and "from the two drag areas b = 0.05872" in b
    assert "governing ℓc = 3178.4 ft" in b


def _chart(tmp_path, body):
    (tmp_path / "c.yaml").write_text("version: 1\ncharts:\n" + body)
    run("chart", tmp_path / "c.yaml", "-o", tmp_path / "out", "-q")
    import csv

    name = body.split("name: ")[1].split()[0]
    with open(tmp_path / "out" / f"{name}.csv", newline="") as fh:
        return list(csv.DictReader(fh))


def test_critical_length_chart_honours_the_thrust_lag(tmp_path):
    rows = _chart(tmp_path, "  - name: lag3\n    kind: critical-length\n    grid:\n      mass_ratio: 0.5\n"
                            "      drag_weight: {start: 0.5, stop: 2, num: 3, spacing: log}\n      thrust_lag: [0, 3]\n")
    at1 = {float(r["thrust_lag"]): r for r in rows if float(r["drag_weight"]) == 1.0}
    cli = doc("--mass-ratio", 0.5, "--drag-weight", 1, "--thrust-lag", 3)["critical_length"]
    assert float(at1[3.0]["critical_length"]) == pytest.approx(cli, rel=1e-9) == pytest.approx(16.97, abs=0.005)
    assert float(at1[0.0]["critical_length"]) == pytest.approx(4.243, abs=5e-4)  # Eq. (13)


def test_critical_length_charts_say_no_safe_length_with_zero(tmp_path):
    rows = _chart(tmp_path, "  - name: heavy\n    kind: critical-length-lag\n    grid:\n      mass_ratio: 2\n"
                            "      drag_weight: 1\n      thrust_lag: {start: 1e-6, stop: 1, num: 7, spacing: log}\n")
    small = [r for r in rows if float(r["thrust_lag"]) <= 1e-4]
    assert small and all(float(r["critical_length"]) == 0 and r["lost_by"] == "none" for r in small)
    for r in rows:  # each value is the command's answer
        tau = float(r["thrust_lag"])
        assert float(r["critical_length"]) == pytest.approx(
            critical.critical_length(2.0, 1.0, 1.0, tau, length_limit=1e6).critical_length, rel=1e-9)  # CSV: 10 digits


def test_a_range_of_thrust_lags_is_refused_by_validate(tmp_path):
    (tmp_path / "c.yaml").write_text("version: 1\ncharts:\n  - name: x\n    kind: critical-length\n    grid:\n"
                                     "      mass_ratio: 0.5\n      drag_weight: {start: 0.5, stop: 2, num: 3}\n"
                                     "      thrust_lag: {start: 0.1, stop: 2, num: 3}\n")
    r = run("validate", tmp_path / "c.yaml", code=2)
    assert "grid.thrust_lag" in r.stderr and "one curve per value" in r.stderr


def test_inertial_thrust_curve_in_a_critical_length_chart(tmp_path):
    rows = _chart(tmp_path, "  - name: inf\n    kind: critical-length\n    grid:\n      mass_ratio: 0.5\n"
                            "      drag_weight: {start: 0.5, stop: 2, num: 2, spacing: log}\n      thrust_lag: [0, .inf]\n")
    inf = [r for r in rows if r["thrust_lag"] == "inf"]
    assert len(inf) == 2 and all(r["critical_length"] == "" and r["lost_by_lateral"] == "none" for r in inf)


def test_guide_example_output_is_what_the_command_prints():
    from conftest import ROOT

    readme = (ROOT / "docs" / "guide" / "command-line.md").read_text(encoding="utf-8")
    block = readme.split("$ slingstab critical-length --mass-ratio 2 --drag-weight 1\n")[1].split("```")[0]
    out = run("critical-length", "--mass-ratio", 2, "--drag-weight", 1).stdout.splitlines()
    shown = [line for line in block.splitlines() if line and line != "…"]
    assert len(shown) == 4 and all(line in out for line in shown)
