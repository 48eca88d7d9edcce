"""Property-based tests (hypothesis) of the physics core."""
import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from scipy.optimize import linear_sum_assignment

from slingstab import model, nonlinear, stability


def log_uniform(lo, hi):
    return st.floats(np.log(lo), np.log(hi)).map(np.exp)


point = st.tuples(log_uniform(0.01, 10), log_uniform(0.02, 200), log_uniform(1e-3, 10), log_uniform(0.02, 50))


def _match(a, b):
    cost = np.abs(np.asarray(a)[:, None] - np.asarray(b)[None, :])
    i, j = linear_sum_assignment(cost)
    return cost[i, j].max()


@settings(max_examples=300, deadline=None)
@given(point)
def test_engines_agree(p):
    """Equal verdicts, except within the eigenvalue engine's resolution of a boundary.

    The closed form decides signs from polynomial coefficients (relative round-off); eigenvalues
    are only good to ~eps·‖B‖, so a point 1e-12 away from m̂ = 1 is "marginal" to them.
    """
    hurwitz = stability.hurwitz_verdicts(*p)
    eig = stability.eig_verdicts(*p)
    for h, e, B in zip(hurwitz, eig, stability.deflated_matrices(*p)):
        if h != e:
            assert e == stability.MARGINAL, (h, e)
            closest = np.abs(np.linalg.eigvals(B).real).min()
            assert closest <= 1e3 * np.finfo(float).eps * np.abs(B).max()


@settings(max_examples=100, deadline=None)
@given(point)
def test_matrices_equal_first_principles(p):
    union = np.concatenate([np.linalg.eigvals(model.longitudinal_matrix(*p)),
                            np.linalg.eigvals(model.lateral_matrix(*p))])
    assert _match(nonlinear.eigenvalues(*p), union) < 1e-6 * (1 + np.abs(union).max())


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(point, log_uniform(100, 1e5), log_uniform(0.5, 30), log_uniform(5, 200))
def test_verdicts_invariant_under_the_papers_scaling(p, helicopter_mass, gravity, speed):
    """A dimensional system with the same (m̂, ℓ̂, D/W, b) has eigenvalues g/v times the paper's."""
    m, l, t, b = p
    M = helicopter_mass
    k_load = t * m * M * gravity / speed**2  # tan θe = K_L v² / (m g)
    k_heli = b * k_load * M / (m * M)  # b = (K_H/M)/(K_L/m)
    sys = nonlinear.SlungLoad(
        helicopter_mass=M, load_mass=m * M, tether_length=l * speed**2 / gravity,
        helicopter_drag=k_heli, load_drag=k_load,
        thrust_tangential=(k_heli + k_load) * speed**2, thrust_normal=(1 + m) * M * gravity, gravity=gravity,
    )
    y0 = sys.trim_state(speed)
    assert np.abs(nonlinear.rhs(0.0, y0, sys)).max() < 1e-9 * gravity
    eig_dim = np.linalg.eigvals(nonlinear.jacobian(sys, y0))
    union = np.concatenate([np.linalg.eigvals(model.longitudinal_matrix(*p)),
                            np.linalg.eigvals(model.lateral_matrix(*p))])
    assert _match(eig_dim * speed / gravity, union) < 1e-6 * (1 + np.abs(union).max())
    # and the verdict computed from the dimensional inputs is the same
    q = model.nondimensionalize(M, m * M, speed, tether_length=l * speed**2 / gravity,
                                load_drag_constant=k_load, helicopter_drag_constant=k_heli, gravity=gravity)
    np.testing.assert_allclose(q.params, p, rtol=1e-9)
    assert stability.verdicts(*q.params)[2] == stability.verdicts(*p)[2]


def test_extreme_values_follow_the_papers_conditions():
    """1e-12 … 1e12 on every axis: no warnings, and the closed form keeps conditions (12)-(17)."""
    import itertools
    import warnings

    from slingstab import analytic

    vals = [1e-12, 1e-6, 1.0, 1e6, 1e12]
    m, l, t, b = np.array(list(itertools.product(vals, vals, vals, vals))).T
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        lon, lat, both = stability.verdicts(m, l, t, b)
        lon1, _, _ = stability.verdicts(m, l, t, 1.0)
    lc = analytic.critical_length(m, t)
    np.testing.assert_array_equal(lat == stability.STABLE, (m < 1) & (l < lc))
    np.testing.assert_array_equal(lon1 == stability.STABLE,
                                  (m < analytic.critical_mass_ratio_longitudinal(t)) & (l < lc))
    assert np.all(lat[l > lc] & stability.STATIC) and np.all(lat[(l < lc) & (m < 1)] == stability.STABLE)
