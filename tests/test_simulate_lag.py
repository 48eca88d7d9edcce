"""``slingstab simulate --thrust-lag T`` (issue 12): the nonlinear model with the lag law
dγ_T/dt = (γ − γ_T)/τ̂, dψ_T/dt = (ψ − ψ_T)/τ̂ against ``stability.modes(..., thrust_lag=τ̂)``.

Points (from ``slingstab modes`` / ``critical-length --thrust-lag 0.3``): at m̂ = 0.5, D/W = 1,
τ̂ = 0.3 the critical length is ℓ̂c ≈ 5.515 (both subsystems), so ℓ̂ = 2 is stable and ℓ̂ = 10 is
statically unstable (real positive roots); m̂ = 3, ℓ̂ = 0.3, D/W = 0.3 is dynamically unstable in the
lateral set (λ ≈ +0.043 ± 3.515i) while its longitudinal set is stable.
"""
from __future__ import annotations

import json
import math
import subprocess

import pytest

from slingstab import stability
from conftest import SCRIPT

TOL = 0.02  # issue 12: measured within 2 % of the predicted dominant eigenvalue


def _simulate(tmp_path, *args):
    proc = subprocess.run([SCRIPT, "simulate", *args, "--out-dir", str(tmp_path), "--json"],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    return json.loads(proc.stdout)


def _dominant(sub):
    lam = max((m.eigenvalue for m in sub.modes if not m.structural), key=lambda z: (z.real, z.imag))
    return complex(lam.real, abs(lam.imag))


@pytest.mark.parametrize("point, perturb, kinds", [
    ((0.5, 2.0, 1.0), "delta=1e-3,epsilon=1e-3", {"longitudinal": 0, "lateral": 0}),  # stable
    ((0.5, 10.0, 1.0), "delta=1e-4,epsilon=1e-4", {"longitudinal": 1, "lateral": 1}),  # static
    ((3.0, 0.3, 0.3), "delta=1e-3,epsilon=1e-3", {"longitudinal": 0, "lateral": 2}),  # dynamic (lateral)
], ids=["stable", "static", "dynamic"])
def test_measured_matches_lagged_modes(tmp_path, point, perturb, kinds):
    m, ell, dw = point
    tau = 0.3
    lon, lat = stability.modes(m, ell, dw, 1.0, thrust_lag=tau)
    assert {"longitudinal": lon.verdict, "lateral": lat.verdict} == kinds  # the point is what it claims
    assert len(lon.states) == 5 and len(lat.states) == 4
    doc = _simulate(tmp_path, "--mass-ratio", str(m), "--length", str(ell), "--drag-weight", str(dw),
                    "--thrust-lag", str(tau), "--perturb", perturb)
    assert doc["thrust_lag"] == tau
    for name, sub in (("longitudinal", lon), ("lateral", lat)):
        fit = doc["subsystems"][name]
        pred = _dominant(sub)
        assert complex(fit["predicted"]["real"], fit["predicted"]["imag"]) == pytest.approx(pred, rel=1e-12)
        meas = complex(fit["measured"]["real"], fit["measured"]["imag"])
        assert abs(meas - pred) / abs(pred) < TOL, (name, meas, pred)
    # the headline verdict follows the lagged linear model
    unstable = any(kinds.values())
    assert doc["verdict"]["kind"] == ("grows" if unstable else "decays")
    # the lag differs from the paper's law here: the τ̂ = 0 eigenvalue is not what was measured
    lon0, lat0 = stability.modes(m, ell, dw, 1.0)
    meas = doc["subsystems"]["lateral"]["measured"]
    assert abs(complex(meas["real"], meas["imag"]) - _dominant(lat0)) / abs(_dominant(lat0)) > 10 * 1e-3


def test_history_has_the_thrust_axes_only_with_a_lag(tmp_path):
    common = ["--mass-ratio", "0.5", "--length", "2", "--drag-weight", "1", "--perturb", "gamma=1e-3,phi=1e-3",
              "--duration", "4"]
    _simulate(tmp_path / "lag", *common, "--thrust-lag", "0.3")
    lines = (tmp_path / "lag" / "simulate.csv").read_text().splitlines()
    names = lines[0].split(",")
    assert "thrust_gamma_T_deg" in names and "thrust_psi_T_deg" in names
    row0 = dict(zip(names, map(float, lines[1].split(","))))
    last = dict(zip(names, map(float, lines[-1].split(","))))
    assert row0["thrust_gamma_T_deg"] == 0.0 and row0["thrust_psi_T_deg"] == 0.0  # thrust starts aligned
    assert last["thrust_gamma_T_deg"] != 0.0 and last["thrust_psi_T_deg"] != 0.0  # ... and follows the path
    doc0 = _simulate(tmp_path / "paper", *common)
    assert doc0["thrust_lag"] == 0.0
    assert "thrust_gamma_T_deg" not in (tmp_path / "paper" / "simulate.csv").read_text().splitlines()[0]
    doc_explicit = _simulate(tmp_path / "zero", *common, "--thrust-lag", "0")
    assert (tmp_path / "zero" / "simulate.csv").read_bytes() == (tmp_path / "paper" / "simulate.csv").read_bytes()
    assert doc_explicit["subsystems"] == doc0["subsystems"]


def test_inertial_thrust_is_stable_where_the_paper_is_not(tmp_path):
    """τ̂ = inf: thrust fixed in inertial axes, the lag states constant; ℓ̂ = 10 decays."""
    doc = _simulate(tmp_path, "--mass-ratio", "0.5", "--length", "10", "--drag-weight", "1",
                    "--thrust-lag", "inf", "--perturb", "delta=1e-3")
    assert doc["thrust_lag"] == "inf"
    lon, _ = stability.modes(0.5, 10.0, 1.0, 1.0, thrust_lag=math.inf)
    fit = doc["subsystems"]["longitudinal"]
    meas = complex(fit["measured"]["real"], fit["measured"]["imag"])
    assert abs(meas - _dominant(lon)) / abs(_dominant(lon)) < TOL
    assert doc["verdict"]["kind"] == "decays"


def test_bad_thrust_lag_is_refused_before_any_output(tmp_path):
    out = tmp_path / "never"
    proc = subprocess.run([SCRIPT, "simulate", "--mass-ratio", "0.5", "--length", "2", "--drag-weight", "1",
                           "--thrust-lag", "-1", "--out-dir", str(out)], capture_output=True, text=True)
    assert proc.returncode == 2
    assert proc.stderr.startswith("slingstab: error:") and "--thrust-lag" in proc.stderr
    assert "Traceback" not in proc.stderr and not out.exists()
