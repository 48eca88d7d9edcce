"""The matrices derived from Eqs. (4)-(10) against the first-principles model."""
import numpy as np
import pytest
from scipy.optimize import linear_sum_assignment

import slingstab
from slingstab import model, nonlinear

from conftest import random_parameters


def _match(a, b):
    """Largest distance between two multisets of complex numbers."""
    cost = np.abs(a[:, None] - b[None, :])
    i, j = linear_sum_assignment(cost)
    return cost[i, j].max()


def test_first_principles_eigenvalues_equal_union_of_subsystems(rng):
    m, l, t, b = random_parameters(rng, 60)
    assert np.sum(np.abs(b - 1) > 0.05) > 40  # mostly b != 1, where the paper has no closed form
    for p in zip(m, l, t, b):
        seven = nonlinear.eigenvalues(*p)
        union = np.concatenate([np.linalg.eigvals(slingstab.longitudinal_matrix(*p)),
                                np.linalg.eigvals(slingstab.lateral_matrix(*p))])
        scale = 1.0 + np.abs(union).max()
        assert _match(seven, union) < 1e-6 * scale, p


def test_first_principles_jacobian_is_block_diagonal_and_equals_matrices(rng):
    m, l, t, b = random_parameters(rng, 50)
    for p in zip(m, l, t, b):
        A_lon, A_lat, J = nonlinear.linearize(*p)
        lon, lat = [0, 1, 5, 3], [2, 6, 4]
        np.testing.assert_allclose(A_lon, model.longitudinal_matrix(*p), atol=1e-12 * (1 + np.abs(A_lon).max()))
        np.testing.assert_allclose(A_lat, model.lateral_matrix(*p), atol=1e-12 * (1 + np.abs(A_lat).max()))
        # the paper's separation: no coupling between the two sets at this equilibrium
        assert np.abs(J[np.ix_(lon, lat)]).max() < 1e-12 * (1 + np.abs(J).max())
        assert np.abs(J[np.ix_(lat, lon)]).max() < 1e-12 * (1 + np.abs(J).max())


def test_trim_is_an_equilibrium_of_the_nonlinear_model(rng):
    for p in zip(*random_parameters(rng, 10)):
        sys = nonlinear.SlungLoad.from_parameters(*p)
        y0 = sys.trim_state()
        assert np.abs(nonlinear.rhs(0.0, y0, sys)).max() < 1e-13
        # tension balances weight and drag of the load: m g / cos θe
        _, _, tension, _ = nonlinear.forces(sys, y0)
        assert tension == pytest.approx(p[0] * np.sqrt(1 + p[2] ** 2), rel=1e-12)


def test_structural_zero_null_vectors(rng):
    m, l, t, b = random_parameters(rng, 200)
    A = model.longitudinal_matrix(m, l, t, b)
    v = model.longitudinal_rigid_mode(m, t, b)
    assert np.abs(np.einsum("nij,nj->ni", A, v)).max() < 1e-12 * np.abs(A).max()
    L = model.lateral_matrix(m, l, t, b)
    assert np.abs(L @ np.array([1.0, 0.0, 1.0])).max() < 1e-12 * np.abs(L).max()
    # b = 1: the rigid mode of the paper's Eq. (11) discussion, with δ = +2 tan θe
    np.testing.assert_allclose(model.longitudinal_rigid_mode(0.3, 0.8, 1.0), [1, -1.6, 0, 1.6])


def test_deflated_polynomials_match_matrix_characteristic_polynomials(rng):
    m, l, t, b = random_parameters(rng, 300)
    A = model.longitudinal_matrix(m, l, t, b)
    a2, a1, a0 = model.longitudinal_coefficients(m, l, t, b)
    for k in range(len(m)):
        p = np.poly(A[k])
        np.testing.assert_allclose(p[1:4], [a2[k], a1[k], a0[k]], rtol=1e-9, atol=1e-11 * np.abs(p).max())
        assert abs(p[4]) < 1e-11 * np.abs(p).max()
    c1, c0 = model.lateral_coefficients(m, l, t, b)
    L = model.lateral_matrix(m, l, t, b)
    for k in range(len(m)):
        p = np.poly(L[k])
        np.testing.assert_allclose(p[1:3], [c1[k], c0[k]], rtol=1e-9, atol=1e-11 * np.abs(p).max())


def test_matrices_broadcast_over_any_shape():
    m = np.linspace(0.1, 2, 3)[:, None, None]
    l = np.linspace(1, 5, 4)[None, :, None]
    t = np.array([0.1, 1.0])[None, None, :]
    assert slingstab.longitudinal_matrix(m, l, t, 0.5).shape == (3, 4, 2, 4, 4)
    assert slingstab.lateral_matrix(m, l, t).shape == (3, 4, 2, 3, 3)
    np.testing.assert_array_equal(slingstab.longitudinal_matrix(m, l, t, 0.5)[1, 2, 0],
                                  slingstab.longitudinal_matrix(m[1, 0, 0], l[0, 2, 0], t[0, 0, 0], 0.5))


def test_equilibrium_eqs_1_to_3():
    eq = model.equilibrium(0.2, 1.5, 0.7)
    assert np.tan(eq.theta) == pytest.approx(1.5)
    assert eq.thrust_tangential == pytest.approx((0.7 + 0.2) * 1.5)  # (K_H + K_L) v² / Mg
    assert eq.thrust_normal == pytest.approx(1.2)  # (M + m) g / Mg


def test_nondimensionalize_paper_scaling():
    from slingstab.vehicle import FOOT, KNOT, SLUG

    p = model.nondimensionalize(620 * SLUG, 46.6 * SLUG, 100 * KNOT, tether_length=200 * FOOT,
                                drag_weight=1.54, gravity=9.80665)
    assert p.mass_ratio == pytest.approx(46.6 / 620)
    assert p.unit_length / FOOT == pytest.approx(885.4, rel=1e-3)  # v²/g at 100 kt
    assert p.length == pytest.approx(200 * FOOT / p.unit_length)
    assert p.ballistic_ratio == 1.0
    # b from drag constants: (K_H/M)/(K_L/m)
    kl = 1.54 * 46.6 * SLUG * 9.80665 / (100 * KNOT) ** 2
    q = model.nondimensionalize(620 * SLUG, 46.6 * SLUG, 100 * KNOT, helicopter_drag_constant=2 * kl,
                                drag_weight=1.54)
    assert q.ballistic_ratio == pytest.approx(2 * 46.6 / 620)
