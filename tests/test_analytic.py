"""The paper's closed forms, Eqs. (11)-(18), against the matrices."""
import numpy as np
import pytest

from slingstab import analytic, model, stability, vehicle

from conftest import random_parameters


def test_eq11_characteristic_polynomial_case1(rng):
    m, l, t, _ = random_parameters(rng, 200, b_one=True)
    A = model.longitudinal_matrix(m, l, t, 1.0)
    coeffs = analytic.case1_characteristic(m, l, t)
    for k in range(len(m)):
        p = np.poly(A[k])
        np.testing.assert_allclose(p, coeffs[:, k], rtol=1e-9, atol=1e-10 * np.abs(p).max())
        eig = np.linalg.eigvals(A[k])
        assert np.abs(eig - analytic.speed_mode_eigenvalue(t[k])).min() < 1e-9 * (1 + abs(t[k]))


def test_eq15_lateral_characteristic_polynomial(rng):
    m, l, t, b = random_parameters(rng, 200)
    A = model.lateral_matrix(m, l, t, b)
    coeffs = analytic.lateral_characteristic(m, l, t)
    for k in range(len(m)):
        np.testing.assert_allclose(np.poly(A[k]), coeffs[:, k], rtol=1e-9, atol=1e-10 * np.abs(coeffs[:, k]).max())


def test_eq13_critical_length_is_where_the_constant_term_vanishes(rng):
    m, _, t, b = random_parameters(rng, 1000)
    lc = analytic.critical_length(m, t)
    _, c0 = model.lateral_coefficients(m, lc, t)
    assert np.all(np.abs(c0) < 1e-9 * (1 + m * t * t))
    lc_lon = analytic.critical_length_longitudinal(m, t, b)
    _, _, a0 = model.longitudinal_coefficients(m, lc_lon, t, b)
    assert np.all(np.abs(a0) < 1e-9 * (1 + t) ** 3 * (1 + b) * (1 + m) ** 2)
    # b = 1: the two boundaries coincide (the paper's remark after Eq. 17)
    np.testing.assert_allclose(analytic.critical_length_longitudinal(m, t, 1.0), lc, rtol=1e-12)


def test_b_orders_the_two_static_boundaries(rng):
    m, _, t, _ = random_parameters(rng, 1000)
    lat = analytic.critical_length(m, t)
    assert np.all(analytic.critical_length_longitudinal(m, t, 0.5) < lat)
    assert np.all(analytic.critical_length_longitudinal(m, t, 2.0) > lat)


def test_verdict_changes_exactly_at_longitudinal_boundary_for_b_not_one(rng):
    m, _, t, b = random_parameters(rng, 2000)
    lc = analytic.critical_length_longitudinal(m, t, b)
    above = stability.verdicts(m, lc * (1 + 1e-7), t, b)[0]
    # beyond it a0 < 0: the product of the three roots is positive, so one real root is > 0
    assert np.all(above & stability.STATIC)
    # just inside, a0 > 0: an even number (0 or 2) of positive real roots
    B, _ = stability.deflated_matrices(m, lc * (1 - 1e-7), t, b)
    eig = np.linalg.eigvals(B)
    n_pos = np.sum((eig.real > 0) & (eig.imag == 0), axis=1)
    assert np.all(n_pos % 2 == 0) and np.any(n_pos == 0)
    below = stability.verdicts(m, lc * (1 - 1e-7), t, b)[0]
    np.testing.assert_array_equal((below & stability.STATIC) != 0, n_pos == 2)


def test_ch54_example():
    veh = vehicle.ch54()
    p = veh.nondimensional()
    assert p.mass_ratio == pytest.approx(46.6 / 620)
    assert p.drag_weight == 1.54
    lc = analytic.critical_length(p.mass_ratio, p.drag_weight)
    assert lc == pytest.approx(11.1, abs=0.05)  # the paper's ℓ̂c = 11.1
    assert lc * p.unit_length / vehicle.FOOT == pytest.approx(9800, rel=0.01)  # "about 9800 ft"
    # the box's drag area at sea level gives a somewhat lower D/W than the paper quotes
    assert veh.drag_weight_from_area == pytest.approx(1.445, abs=0.005)


def test_eq18_equals_nondimensional_critical_length(rng):
    veh = vehicle.ch54()
    for v in np.linspace(20, 120, 11) * vehicle.KNOT:
        at = veh.at_speed(v)
        p = at.nondimensional()
        lc = analytic.critical_length(p.mass_ratio, p.drag_weight) * p.unit_length
        eq18 = analytic.critical_length_dimensional(at.helicopter_mass, at.load_mass, at.load_drag_constant, v,
                                                    at.gravity)
        assert eq18 == pytest.approx(lc, rel=1e-12)


def test_eq18_decreases_with_speed_to_its_asymptote():
    veh = vehicle.ch54()
    speeds = np.geomspace(10, 5000, 200) * vehicle.KNOT
    lc = analytic.critical_length_dimensional(veh.helicopter_mass, veh.load_mass, veh.load_drag_constant, speeds,
                                              veh.gravity)
    asym = analytic.critical_length_asymptote(veh.helicopter_mass, veh.load_mass, veh.load_drag_constant)
    assert np.all(np.diff(lc) < 0)
    assert np.all(lc > asym)
    assert lc[-1] == pytest.approx(asym, rel=1e-4)
    assert asym == pytest.approx((620 + 46.6) * vehicle.SLUG / veh.load_drag_constant)
