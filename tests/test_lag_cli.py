"""--thrust-lag on modes, critical-length and sweep, run as the installed console script."""
import json
import subprocess

import pytest

from slingstab import analytic, stability
from conftest import SCRIPT


def run(*args):
    return subprocess.run([SCRIPT, *map(str, args)], capture_output=True, text=True, timeout=120)


def test_modes_thrust_lag_inf_is_stable_where_the_paper_diverges():
    base = ["modes", "--mass-ratio", 0.5, "--length", 8, "--drag-weight", 1, "--json"]
    paper = json.loads(run(*base).stdout)
    assert paper["verdict"] == "static"  # ℓ̂ = 8 > ℓ̂c = 4.24 (Eq. 13)
    r = run(*base, "--thrust-lag", "inf")
    assert r.returncode == 0, r.stderr
    lag = json.loads(r.stdout)
    assert lag["verdict"] == "stable" and lag["thrust_lag"] == "inf"
    assert lag["longitudinal"]["states"] == ["u", "gamma", "q", "delta", "gamma_T"]
    assert lag["lateral"]["states"] == ["phi", "r", "epsilon", "psi_T"]
    # --thrust-lag 0 is the paper exactly
    assert json.loads(run(*base, "--thrust-lag", 0).stdout) == paper


def test_modes_thrust_lag_with_units_converts_with_v_over_g():
    # CH-54 at 100 kt: v/g = 5.245 s, so 2 s is τ̂ = 0.3813
    r = run("modes", "--ch54", "--tether", "15000ft", "--thrust-lag", "2s", "--json")
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert out["thrust_lag"] == pytest.approx(2.0 / (100 * 0.514444 / 9.80665), rel=1e-4)
    bad = run("modes", "--mass-ratio", 0.5, "--length", 8, "--drag-weight", 1, "--thrust-lag", "2s")
    assert bad.returncode == 2 and bad.stderr.startswith("slingstab: error: --thrust-lag") and "Traceback" not in bad.stderr
    neg = run("modes", "--mass-ratio", 0.5, "--length", 8, "--drag-weight", 1, "--thrust-lag", "-1")
    assert neg.returncode == 2 and len(neg.stderr.strip().splitlines()) == 1


def test_critical_length_thrust_lag_json():
    r = run("critical-length", "--mass-ratio", 0.5, "--drag-weight", 1, "--thrust-lag", 1, "--json")
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    ref = float(analytic.critical_length(0.5, 1.0) * analytic.static_length_factor(0.5, 1.0, 1.0, 1.0))
    assert out["critical_length"] == pytest.approx(ref, rel=1e-10) and out["thrust_lag"] == 1
    assert [out[s]["losses"][0]["kind"] for s in ("longitudinal", "lateral")] == ["static", "static"]
    r0 = json.loads(run("critical-length", "--mass-ratio", 0.5, "--drag-weight", 1, "--thrust-lag", 0, "--json").stdout)
    assert r0["critical_length"] == pytest.approx(float(analytic.critical_length(0.5, 1.0)), rel=1e-10)
    inf = json.loads(run("critical-length", "--mass-ratio", 0.5, "--drag-weight", 1, "--thrust-lag", "inf", "--json").stdout)
    assert inf["critical_length"] is None and inf["thrust_lag"] == "inf"  # stable up to the limit (JSON has no inf)
    assert all(inf[s]["stable_intervals"] == [[1e-6, 1e4]] for s in ("longitudinal", "lateral"))  # from the ℓ̂ floor


def test_critical_length_thrust_lag_headline_is_the_governing_one():
    """b < 1 with a lag: the flat keys hold the shorter (longitudinal) length, as without a lag."""
    import jsonschema

    r = run("critical-length", "--mass-ratio", 0.5, "--drag-weight", 1, "-b", 0.3, "--thrust-lag", 0.5, "--json")
    out = json.loads(r.stdout)
    lon, lat = out["longitudinal"]["critical_length"], out["lateral"]["critical_length"]
    assert out["governing"] == "longitudinal" and out["critical_length"] == min(lon, lat) == lon < lat
    for name, tau in (("longitudinal", 0.5), ("lateral", 0.5)):  # the lag's linear static law, both subsystems
        base = (analytic.critical_length_longitudinal(0.5, 1.0, 0.3) if name == "longitudinal"
                else analytic.critical_length(0.5, 1.0))
        assert out[name]["critical_length"] == pytest.approx(
            float(base * analytic.static_length_factor(0.5, 1.0, 0.3, tau)), rel=1e-9)
    schema = json.loads(run("schema", "critical-length").stdout)
    jsonschema.validate(out, schema)
    modes = json.loads(run("modes", "--mass-ratio", 0.5, "--length", 8, "--drag-weight", 1, "--thrust-lag", "inf",
                           "--json").stdout)
    jsonschema.validate(modes, json.loads(run("schema", "modes").stdout))
    assert modes["thrust_lag"] == "inf" and modes["stable"] is True


def test_sweep_thrust_lag_column(tmp_path):
    out = tmp_path / "g.csv"
    r = run("sweep", "--mass-ratio", 0.5, "--length", "1:10:4", "--drag-weight", 1, "--thrust-lag", "0:2:3", "--output", out)
    assert r.returncode == 0, r.stderr
    lines = out.read_text().splitlines()
    assert lines[0] == "mass_ratio,length,drag_weight,ballistic_ratio,thrust_lag,longitudinal,lateral,combined"
    rows = [ln.split(",") for ln in lines[1:]]
    assert len(rows) == 12
    for row in rows:
        ell, tau = float(row[1]), float(row[4])
        v = stability.verdicts(0.5, ell, 1.0, 1.0, thrust_lag=tau)[2]
        assert row[7] == stability.verdict_name(v)
    assert {r[7] for r in rows} == {"stable", "static"}


@pytest.mark.parametrize("tau, ok", [("0", True), ("1e-6", True), ("1e6", True), ("inf", True),
                                     ("1e-9", False), ("2e6", False), ("-1", False)])
def test_thrust_lag_has_one_domain_for_flags_and_configs(tmp_path, tau, ok):
    """--thrust-lag (modes, sweep) and a config's grid.thrust_lag accept and refuse the same τ̂."""
    modes = run("modes", "--mass-ratio", 0.5, "--length", 2, "--drag-weight", 1, "--thrust-lag", tau)
    sweep = run("sweep", "--mass-ratio", 0.5, "--length", 2, "--drag-weight", 1, "--thrust-lag", tau,
                "--output", tmp_path / "s.csv")
    cfg = tmp_path / "c.yaml"
    yaml_tau = {"inf": ".inf"}.get(tau, tau)
    cfg.write_text("version: 1\ncharts:\n- name: c\n  kind: stability-region\n  x: length\n  y: mass_ratio\n  grid:\n"
                   "    mass_ratio: {start: 0.1, stop: 2, num: 5}\n    length: {start: 0.5, stop: 20, num: 5}\n"
                   f"    drag_weight: 1.0\n    thrust_lag: {yaml_tau}\n")
    validate = run("validate", cfg)
    for r in (modes, sweep, validate):
        assert (r.returncode == 0) == ok, r.stderr
    if not ok:
        why = "must be >= 0" if tau.startswith("-") else "must be 0, from 1e-06 to 1e+06, or"
        assert why in modes.stderr and why in sweep.stderr and why in validate.stderr
        assert len(modes.stderr.splitlines()) == len(sweep.stderr.splitlines()) == 1
        assert validate.stderr.startswith("slingstab: error: c.yaml:11: charts[0].grid.thrust_lag: ")
