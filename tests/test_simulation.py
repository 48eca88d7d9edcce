"""Nonlinear time simulation against the linear predictions.

Every expected value is computed independently: the predicted eigenvalues
come from the analytic matrices (slingstab.stability), the measurements from
integrating the first-principles model (slingstab.nonlinear).
"""
import json
import math

import numpy as np
import pytest

from slingstab import analytic, simulation, stability, vehicle
from slingstab.cli import main
from slingstab.errors import InputError
from slingstab.vehicle import FOOT
from conftest import SCRIPT

TOL = 0.02  # relative to |λ|


def dominant(params, subsystem):
    lon, lat = stability.modes(*params)
    sub = lon if subsystem == "longitudinal" else lat
    lam = max((m.eigenvalue for m in sub.modes if not m.structural), key=lambda z: (z.real, z.imag))
    return complex(lam.real, abs(lam.imag))


def check(res, subsystem, params):
    fit = res.fits[subsystem]
    expected = dominant(params, subsystem)
    assert fit.predicted == pytest.approx(expected, rel=1e-12)
    assert fit.measured is not None
    err = abs(fit.measured - expected) / abs(expected)
    assert err < TOL, (fit.measured, expected)
    return fit


@pytest.mark.parametrize(
    "params, perturbation, subsystem, kind",
    [
        # stable, b != 1
        ((0.5, 2.0, 1.0, 0.7), {"delta": 1e-3}, "longitudinal", "stable"),
        ((0.5, 2.0, 1.0, 0.7), {"epsilon": 1e-3}, "lateral", "stable"),
        # statically unstable: l > lc = 4.24 (m = 0.5, D/W = 1)
        ((0.5, 6.0, 1.0, 1.0), {"epsilon": 1e-3}, "lateral", "static"),
        ((0.5, 6.0, 1.0, 1.0), {"delta": 1e-3}, "longitudinal", "static"),
        ((0.5, 6.0, 1.0, 0.7), {"gamma": 1e-3}, "longitudinal", "static"),
        # dynamically unstable: lateral m = 1.5, short tether; longitudinal m > 1 + cos²θe
        ((1.5, 0.3, 1.0, 1.0), {"r": 1e-3}, "lateral", "dynamic"),
        ((2.5, 1.0, 1.0, 1.0), {"delta": 1e-3}, "longitudinal", "dynamic"),
        ((3.0, 1.0, 0.5, 1.3), {"u": 1e-3}, "longitudinal", "dynamic"),
    ],
)
def test_measured_matches_dominant_eigenvalue(params, perturbation, subsystem, kind):
    res = simulation.simulate_response(*params, perturb=perturbation)
    fit = check(res, subsystem, params)
    assert res.dominant == subsystem and not res.slack
    lam = fit.measured
    if kind == "stable":
        assert lam.real < 0 and lam.imag > 0
    elif kind == "static":
        assert lam.real > 0 and lam.imag == 0
    else:
        assert lam.real > 0 and lam.imag > 0
    # the analytic verdict agrees with what the simulation shows
    lon, lat = stability.modes(*params)
    sub = lon if subsystem == "longitudinal" else lat
    assert sub.stable == (kind == "stable")


def test_rigid_heading_change_stays_a_heading_change():
    params = (0.5, 2.0, 1.0, 0.7)
    res = simulation.simulate_response(*params, perturb={"phi": 0.1, "epsilon": 0.1}, duration=20.0)
    s = res.states
    # no pendulum motion: tether rates zero, heading and azimuth stay put
    assert np.max(np.abs(s[5])) < 1e-9 and np.max(np.abs(s[6])) < 1e-9
    assert np.allclose(s[2], 0.1, atol=1e-9) and np.allclose(s[4] - np.pi, 0.1, atol=1e-9)
    assert np.allclose(s[0], 1.0, atol=1e-9) and np.allclose(s[3], res.trim[3], atol=1e-9)
    assert res.fits["lateral"].measured is None
    # the helicopter flies the new heading: its track turns by 0.1 rad
    x, y = res.helicopter_position[:2, -1]
    assert math.atan2(y, x) == pytest.approx(0.1, abs=1e-9)


def ch54_vehicle(ft, area=None):
    kw = {} if area is None else {"helicopter_drag_area": area * FOOT**2}
    return vehicle.ch54(tether_length=ft * FOOT, **kw)


def ch54(ft, area=None):
    return ch54_vehicle(ft, area).nondimensional()


def ch54_run(ft, perturb, area=None):
    veh = ch54_vehicle(ft, area)
    return simulation.simulate_response(*veh.nondimensional().params, perturb=perturb, vehicle=veh)


@pytest.mark.parametrize("area", [None, 50.0])
def test_ch54_200ft_is_stable_in_simulation(area):
    p = ch54(200.0, area)
    for pert, sub in (({"delta": 1e-3}, "longitudinal"), ({"epsilon": 1e-3}, "lateral")):
        res = ch54_run(200.0, pert, area)
        check(res, sub, p.params)
        assert res.measured_rate < 0
        # dimensional: 1/s, via v/g = 5.25 s at 100 kt
        assert res.time_scale == pytest.approx(p.unit_time) and p.unit_time == pytest.approx(5.2456, rel=1e-3)
        assert res.measured_rate == pytest.approx(res.fit.measured.real / p.unit_time)


def test_ch54_beyond_critical_length_diverges_b1():
    lc_ft = analytic.critical_length(ch54(200.0).mass_ratio, 1.54) * ch54(200.0).unit_length / FOOT
    assert lc_ft == pytest.approx(9806, abs=2)
    p = ch54(15000.0)  # 1.5 lc
    for pert, sub in (({"epsilon": 1e-3}, "lateral"), ({"delta": 1e-3}, "longitudinal")):
        res = ch54_run(15000.0, pert)
        check(res, sub, p.params)
        assert res.measured_rate > 0 and res.measured_frequency == 0.0


def test_just_beyond_critical_length_the_slow_divergence_is_measured():
    # 11000 ft ≈ 1.12 lc: the divergence is slow (λ ≈ 0.002 1/s) and its linear range tiny
    # (~1e-4 rad); the default perturbation starts inside it
    p = ch54(11000.0)
    res = ch54_run(11000.0, {})
    assert res.perturbation["delta"] < 1e-4
    check(res, "longitudinal", p.params)
    assert not res.warnings
    # a perturbation far outside that range is measured badly, and says so
    res = ch54_run(11000.0, {"delta": 1e-2})
    assert any("linear range" in w for w in res.warnings)


def test_ch54_with_drag_area_longitudinal_diverges_first():
    p = ch54(4000.0, 50.0)  # b = 0.055: longitudinal lc = 3112 ft < 4000 ft < lateral lc = 9806 ft
    lc_lon = analytic.critical_length_longitudinal(p.mass_ratio, p.drag_weight, p.ballistic_ratio)
    assert lc_lon * p.unit_length / FOOT == pytest.approx(3112, abs=2)
    lon = ch54_run(4000.0, {"delta": 1e-3}, 50.0)
    check(lon, "longitudinal", p.params)
    assert lon.measured_rate > 0
    lat = ch54_run(4000.0, {"epsilon": 1e-3}, 50.0)
    check(lat, "lateral", p.params)
    assert lat.measured_rate < 0


def test_large_perturbation_goes_slack_and_stops():
    res = simulation.simulate_response(0.5, 2.0, 0.3, perturb={"delta": 1.5}, duration=10.0)
    assert res.slack and 0 < res.slack_time < 10.0
    assert res.time[-1] <= res.slack_time + 1e-12
    assert res.tension_min < 0.05 * res.trim_tension / res.load_weight
    assert any("rigid-link model is not valid" in w for w in res.warnings)


def test_small_perturbation_keeps_tension_near_trim():
    res = simulation.simulate_response(0.5, 2.0, 1.0, 0.7, perturb={"delta": 1e-3})
    trim = res.trim_tension / res.load_weight
    assert trim == pytest.approx(1 / math.cos(math.atan(1.0)), rel=1e-12)  # T = W / cos θe at trim
    assert not res.slack and abs(res.tension_min - trim) < 1e-2


def test_dw_zero_is_refused():
    with pytest.raises(InputError, match="D/W = 0"):
        simulation.simulate_response(0.5, 2.0, 0.0, perturb={"delta": 1e-3})


@pytest.mark.parametrize(
    "items, expected",
    [(["delta=0.01"], {"delta": 0.01}), (["delta=0.01,u=0.005", "phi=-2e-3"], {"delta": 0.01, "u": 0.005, "phi": -0.002})],
)
def test_parse_perturbations(items, expected):
    assert simulation.parse_perturbations(items) == expected


@pytest.mark.parametrize("bad", ["eps=0.1", "delta=abc", "delta", "delta=nan", "delta=1,delta=2"])
def test_parse_perturbations_rejects(bad):
    with pytest.raises(InputError):
        simulation.parse_perturbations([bad])


def run_cli(args, capsys):
    with pytest.raises(SystemExit) as exc:
        main(args)
    out = capsys.readouterr()
    return exc.value.code, out.out, out.err


@pytest.mark.parametrize(
    "args, message",
    [
        (["--perturb", "eps=0.1"], "unknown perturbation 'eps'"),
        (["--perturb", "delta=abc"], "'abc' is not a number"),
        (["--perturb", "delta=0.01", "--method", "Euler"], "'Euler' is not one of 'DOP853'"),
        (["--perturb", "delta=0.01", "--rtol", "-1"], "--rtol must be"),
    ],
)
def test_cli_bad_input_is_one_line_exit_2(args, message, capsys, tmp_path):
    code, out, err = run_cli(["simulate", "--mass-ratio", "0.5", "--length", "2", "--drag-weight", "1",
                              "--out-dir", str(tmp_path), *args], capsys)
    assert code == 2
    assert err.count("\n") == 1 and message in err and "Traceback" not in err


def test_cli_json_files_and_slack_warning(capsys, tmp_path):
    code, out, err = run_cli(["simulate", "--mass-ratio", "0.5", "--length", "2", "--drag-weight", "0.3",
                              "--perturb", "delta=1.5", "--duration", "5", "--out-dir", str(tmp_path),
                              "--name", "slack", "--json"], capsys)
    assert code == 0
    data = json.loads(out)
    assert data["slack"] is True and data["tension_min"] < 0.05
    assert "slingstab: warning: the tether went slack at t = " in err
    assert sorted(p.split("/")[-1] for p in data["files"]) == ["slack.csv", "slack.png"]
    assert (tmp_path / "slack.png").stat().st_size > 10_000
    header = (tmp_path / "slack.csv").read_text().splitlines()[0]
    assert header.startswith("time,speed,u,gamma_deg") and "tension_per_load_weight" in header


def test_cli_dimensional_units(capsys, tmp_path):
    code, out, err = run_cli(["simulate", "--ch54", "--tether", "200ft", "--perturb", "epsilon=0.001",
                              "--out-dir", str(tmp_path), "--json"], capsys)
    assert code == 0 and err == ""
    data = json.loads(out)
    p = ch54(200.0)
    lam = dominant(p.params, "lateral") / p.unit_time
    assert data["time_unit"] == "s" and data["subsystem"] == "lateral" and data["slack"] is False
    assert data["predicted"]["real"] == pytest.approx(lam.real, rel=1e-12)
    assert data["measured"]["real"] == pytest.approx(lam.real, rel=TOL)
    assert data["measured"]["imag"] == pytest.approx(lam.imag, rel=TOL)
    header = (tmp_path / "simulate.csv").read_text().splitlines()[0]
    assert "time_s" in header and "load_x_rel_ft" in header


# --------------------------------------------------------------------------
# Honest verdicts: a fit outside the linear range is not an eigenvalue
# --------------------------------------------------------------------------
ISSUE12 = ["--mass-ratio", "0.3", "--length", "1.5", "--drag-weight", "0.8", "-b", "0.6", "--perturb",
           "u=0.05,gamma=0.03,phi=-0.02,delta=0.15,epsilon=0.2,q=0.1,r=-0.1", "--duration", "12"]


def test_nonlinear_climb_at_a_stable_point_is_not_reported_as_growth(tmp_path):
    import subprocess

    exe = SCRIPT
    lon, lat = stability.modes(0.3, 1.5, 0.8, 0.6)
    assert lon.stable and lat.stable  # the linear model: nothing grows here
    proc = subprocess.run([exe, "simulate", *ISSUE12, "--out-dir", str(tmp_path), "--json"], capture_output=True,
                          text=True)
    assert proc.returncode == 0, proc.stderr
    d = json.loads(proc.stdout)
    v = d["verdict"]
    assert v["kind"] == "nonlinear" and v["linear_model_stable"] is True
    assert v["departure"]["state"] == "gamma" and v["departure"]["value"] > 1.0  # γ pulls up towards 90°
    assert "nonlinear climb" in v["text"] and "not an instability of the linear model" in v["text"]
    # no fitted rate passed off as an eigenvalue: the climbing longitudinal set's fit is withdrawn;
    # the lateral one, still within 10 % of its linear eigenvalue, is kept
    assert d["stable_in_simulation"] is None
    lon, lat = d["subsystems"]["longitudinal"], d["subsystems"]["lateral"]
    assert lon["measured"] is None and lon["identified"] == [] and "not an eigenvalue" in lon["fit_discarded"]
    assert lat["fit_discarded"] is None and lat["relative_error"] < 0.1
    text = subprocess.run([exe, "simulate", *ISSUE12, "--out-dir", str(tmp_path)], capture_output=True, text=True)
    assert text.returncode == 0, text.stderr
    last = [line for line in text.stderr.splitlines() if line.startswith("simulation:")]  # stdout: the paths
    assert last and "flight-path angle drifts beyond the linear range" in last[0] and "grows" not in last[0]


def test_large_perturbation_at_an_unstable_point_names_the_growing_mode():
    params = (0.5, 6.0, 1.0, 1.0)  # lateral static divergence (ℓ̂ > ℓ̂c = 4.24)
    res = simulation.simulate_response(*params, perturb={"epsilon": 0.3})
    assert res.verdict.kind == "nonlinear" and not res.verdict.linear_model_stable
    assert res.verdict.departure.state == "swing"
    assert res.fit.measured is None and res.fit.fitted is not None
    assert "grows here" in res.verdict.text and "not an eigenvalue" in res.verdict.text
    small = simulation.simulate_response(*params, perturb={"epsilon": 1e-3})  # inside the linear range: measured
    assert small.verdict.kind == "grows" and small.verdict.departure is None
    check(small, "lateral", params)


def test_linear_response_keeps_its_measurement():
    res = simulation.simulate_response(0.5, 2.0, 1.0, 0.7, perturb={"delta": 1e-3})
    assert res.verdict.kind == "decays" and res.verdict.stable is True and res.fit.discarded is None
    assert res.verdict.departure is None


# --------------------------------------------------------------------------
# The library result is what the command prints
# --------------------------------------------------------------------------
def test_to_dict_is_the_json_document_and_text_the_report(tmp_path):
    import os
    import subprocess
    import sys

    args = ["--perturb", "delta=0.01,epsilon=0.01", "--thrust-lag", "0.5", "-o", str(tmp_path)]
    proc = subprocess.run([SCRIPT, "simulate", "--mass-ratio", "0.5", "--length", "2", "--drag-weight", "1", *args,
                           "--json"], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    doc = json.loads(proc.stdout)
    # the library in a process of its own, with the single-threaded BLAS the command sets (same last bits)
    library = ("import json, sys\nfrom slingstab import simulation\n"
               "res = simulation.simulate_response(0.5, 2.0, 1.0, thrust_lag=0.5, perturb={'delta': 0.01, 'epsilon': 0.01})\n"
               "print(json.dumps([res.to_dict(files=sys.argv[1:]), res.text()]))\n")
    lib = subprocess.run([sys.executable, "-c", library, *doc["files"]], capture_output=True, text=True,
                         env={**os.environ, "OPENBLAS_NUM_THREADS": "1"})
    to_dict, text = json.loads(lib.stdout)
    assert to_dict == doc
    printed = subprocess.run([SCRIPT, "simulate", "--mass-ratio", "0.5", "--length", "2", "--drag-weight", "1", *args],
                             capture_output=True, text=True)
    assert printed.stderr == text + "\n"
    assert "thrust lag τ̂ = 0.5" in text and "1/v/g" not in text


def test_docstring_examples():
    import doctest

    from slingstab import rates

    for module in (simulation, rates):
        assert doctest.testmod(module).failed == 0


def test_a_decaying_response_that_misses_the_growing_mode_is_not_called_stable():
    # b = 1: a pure speed change excites only the speed mode; the pendulum divergence (+0.235) is not in it
    params = (1.443, 10.852, 0.491, 1.0)
    res = simulation.simulate_response(*params, perturb={"u": 0.05})
    assert dominant(params, "longitudinal").real == pytest.approx(0.2351, abs=1e-4)
    assert res.fit.participation < 1e-12 and any("hardly excites" in w for w in res.warnings)
    assert res.verdict.kind == "decays" and not res.verdict.unstable
    assert "(stable)" not in res.verdict.text and "pendulum divergence grows here" in res.verdict.text
