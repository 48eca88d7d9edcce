"""Modes are named from their shapes, for every thrust lag."""
import json
import subprocess

import numpy as np
import pytest

from slingstab import stability
from conftest import SCRIPT


def names(sub):
    return [(m.name, m.eigenvalue) for m in sub.modes if not m.structural]


def test_thrust_realignment_is_not_a_pendulum_mode():
    for tau in (0.3, 0.05):
        lon, lat = stability.modes(0.5, 2.0, 1.0, 1.0, thrust_lag=tau)
        for sub, state in ((lon, "gamma_T"), (lat, "psi_T")):
            k = sub.states.index(state)
            thrust = [m for m in sub.modes if not m.structural and m.name == "thrust realignment"]
            assert len(thrust) == 1 and abs(thrust[0].shape[k]) == pytest.approx(1.0)
            assert thrust[0].eigenvalue.real < -1.0 / tau * 0.9  # the fast realignment, ≈ -1/τ̂ and faster


def test_inertial_thrust_modes_at_minus_one_have_distinct_names():
    lon, lat = stability.modes(0.5, 2.0, 1.0, 1.0, thrust_lag=np.inf)
    lon_names, lat_names = dict((n, lam) for n, lam in names(lon)), dict((n, lam) for n, lam in names(lat))
    assert lon_names["flight-path mode"] == pytest.approx(-1.0) and lat_names["heading mode"] == pytest.approx(-1.0)
    assert "pendulum subsidence" not in lon_names and "lateral pendulum subsidence" not in lat_names


def test_static_divergence_beyond_the_critical_length_is_named_by_its_shape():
    r = subprocess.run([SCRIPT, "modes", "--ch54", "--helicopter-drag-area", "50ft^2", "--tether", "4000ft", "--json"],
                       capture_output=True, text=True, timeout=120)
    lon = json.loads(r.stdout)["longitudinal"]["eigenvalues"]
    grow = [e for e in lon if e["real"] > 0 and not e["structural"]]
    assert len(grow) == 1 and grow[0]["mode"] == "pendulum divergence"  # the tether trails away: not "speed mode"
    assert abs(grow[0]["shape"]["delta"]["real"]) > 0.6
    assert sum(e["mode"] == "speed mode" for e in lon) == 1


def test_paper_case1_names_stay():
    lon, lat = stability.modes(0.5, 2.0, 1.0, 1.0)
    assert sorted(n for n, _ in names(lon)) == ["pendulum oscillation", "pendulum oscillation", "speed mode"]
    assert [n for n, _ in names(lat)] == ["lateral pendulum oscillation"] * 2


def run(*args):
    r = subprocess.run([SCRIPT, *map(str, args)], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    return r.stdout


@pytest.mark.parametrize("command", ["modes", "critical-length"])
def test_help_defines_the_state_variables(command):
    text = " ".join(run(command, "--help").split())
    for phrase in ("q = dδ/dt, rate of the tether angle δ (not a pitch rate)", "φ, flight-path heading (not a bank angle)",
                   "r = dε/dt, rate of the tether angle ε (not a yaw rate)"):
        assert phrase in text


def test_schema_describes_the_states():
    schema = json.loads(run("schema", "modes"))
    states = schema["$defs"]["SubsystemModes"]["properties"]["states"]["description"]
    assert "q: q = dδ/dt, rate of the tether angle δ (not a pitch rate)" in states and "phi: φ, flight-path heading" in states


def test_units_per_time_are_bracketed():
    text = run("modes", "--mass-ratio", 0.5, "--length", 2, "--drag-weight", 1)
    assert "eigenvalue [1/(v/g)]" in text and "ωn [rad/(v/g)]" in text and "/v/g" not in text
    assert "eigenvalue [1/s]" in run("modes", "--ch54", "--tether", "200ft")


def test_modes_state_their_assumptions():
    d = json.loads(run("modes", "--mass-ratio", 0.5, "--length", 2, "--drag-weight", 1, "--json"))
    assert d["assumptions"][0].startswith("thrust law: the thrust components are fixed in flight-path axes")
    assert any("no rotor downwash" in a for a in d["assumptions"])
    assert "assumptions:\n  - thrust law" in run("modes", "--mass-ratio", 0.5, "--length", 2, "--drag-weight", 1)
