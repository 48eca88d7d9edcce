"""Eigenvalues at the domain corners: never an instability that the exact (Routh-Hurwitz) test excludes."""
import json
import subprocess

import numpy as np
import pytest

from slingstab import model, stability
from conftest import SCRIPT

CORNERS = np.array([1e-6, 1e-4, 1e-2, 1.0, 1e2, 1e4, 1e6])


@pytest.mark.parametrize("tau", [0.0, 1e-3, 1.0, 1e3, np.inf])
def test_eig_engine_agrees_with_the_exact_test_over_a_corner_grid(tau):
    m, l, t, b = (x.ravel() for x in np.meshgrid(CORNERS, CORNERS, CORNERS, CORNERS, indexing="ij"))
    exact = stability.verdicts(m, l, t, b, thrust_lag=tau)
    eig = stability.verdicts(m, l, t, b, engine="eig", thrust_lag=tau)
    for h, e in zip(exact[:2], eig[:2]):
        decided = e != stability.MARGINAL  # eig may only say "marginal" where round-off hides the sign
        np.testing.assert_array_equal(e[decided], h[decided])
        assert decided.mean() > 0.85


def test_polished_eigenvalues_are_roots_of_the_closed_form_polynomial():
    p, tau = (1e6, 1.0, 1e6, 1.0), 1.0
    B_lon, _ = stability.deflated_matrices_lag(*p, tau)
    c = model.lag_coefficients(*p, tau)[0]
    lam = np.sort_complex(stability.accurate_eigenvalues(B_lon, c))
    ref = np.sort_complex(np.roots([1.0] + [float(x) for x in c]))
    np.testing.assert_allclose(lam, ref, rtol=1e-9)
    assert lam.real.max() == pytest.approx(-2.0000055, rel=1e-6)  # LAPACK alone gives +247.65 here


def test_modes_table_never_contradicts_its_verdict():
    r = subprocess.run([SCRIPT, "modes", "--mass-ratio", "1e6", "--length", "1", "--drag-weight", "1e6",
                        "--thrust-lag", "1", "--json"], capture_output=True, text=True, timeout=120)
    d = json.loads(r.stdout)
    assert d["verdict"] == "stable"
    for sub in ("longitudinal", "lateral"):
        rates = [e["real"] for e in d[sub]["eigenvalues"] if not e["structural"]]
        assert max(rates) < 0 and not any("divergence" in e["mode"] for e in d[sub]["eigenvalues"])


@pytest.mark.parametrize("tau", [0.0, 1.0, np.inf])
def test_modes_at_corners_agree_with_the_exact_verdict(tau):
    for m in CORNERS[::2]:
        for ell in CORNERS[::3]:
            for t in CORNERS[::2]:
                lon, lat = stability.modes(m, ell, t, 1e-2, thrust_lag=tau)
                for sub in (lon, lat):
                    rates = [mode.eigenvalue.real for mode in sub.modes if not mode.structural]
                    if sub.verdict == stability.STABLE:
                        assert max(rates) <= 0, (m, ell, t, tau, rates)
                    elif sub.verdict & (stability.STATIC | stability.DYNAMIC):
                        assert max(rates) > 0, (m, ell, t, tau, rates)
