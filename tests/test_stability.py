"""Verdicts against the paper's conditions (12), (13), (16), (17) and between engines."""
import numpy as np
import pytest

from slingstab import analytic, model, stability
from slingstab.stability import DYNAMIC, MARGINAL, STABLE, STATIC

from conftest import random_parameters


def test_engines_agree_on_1e5_random_points(rng):
    m, l, t, b = random_parameters(rng, 120_000)
    h_lon, h_lat = stability.hurwitz_verdicts(m, l, t, b)
    e_lon, e_lat = stability.eig_verdicts(m, l, t, b)
    np.testing.assert_array_equal(h_lon, e_lon)
    np.testing.assert_array_equal(h_lat, e_lat)
    # the sample must exercise every kind, or the agreement means little
    assert {STABLE, STATIC, DYNAMIC} <= set(np.unique(h_lon)) and {STABLE, STATIC, DYNAMIC} <= set(np.unique(h_lat))


def test_engines_agree_near_the_static_boundary(rng):
    m, _, t, b = random_parameters(rng, 20_000)
    lc = analytic.critical_length_longitudinal(m, t, b)
    for rel in (1 - 1e-6, 1 + 1e-6):
        h = stability.hurwitz_verdicts(m, lc * rel, t, b)
        e = stability.eig_verdicts(m, lc * rel, t, b)
        np.testing.assert_array_equal(h[0], e[0])
        np.testing.assert_array_equal(h[1], e[1])


def test_case1_longitudinal_conditions_12_and_13(rng):
    m, l, t, _ = random_parameters(rng, 50_000, b_one=True)
    lon, _, _ = stability.verdicts(m, l, t, 1.0)
    lc = analytic.critical_length(m, t)
    mc = analytic.critical_mass_ratio_longitudinal(t)
    stable = (m < mc) & (l < lc)
    np.testing.assert_array_equal(lon == STABLE, stable)
    # (13) violated: divergence (a real positive root of the pendulum quadratic)
    assert np.all(lon[l > lc] & STATIC)
    # (12) violated with (13) met and complex roots: growing oscillation only
    p, q = analytic.case1_quadratic(m, l, t)
    osc = (m > mc) & (l < lc) & (p * p < 4 * q)
    assert osc.sum() > 100 and np.all(lon[osc] == DYNAMIC)


def test_lateral_conditions_16_and_17(rng):
    m, l, t, b = random_parameters(rng, 50_000)
    _, lat, _ = stability.verdicts(m, l, t, b)
    lc = analytic.critical_length(m, t)
    np.testing.assert_array_equal(lat == STABLE, (m < 1) & (l < lc))
    assert np.all(lat[l > lc] & STATIC)
    c1, c0 = model.lateral_coefficients(m, l, t)
    osc = (m > 1) & (l < lc) & (c1 * c1 < 4 * c0)
    assert osc.sum() > 100 and np.all(lat[osc] == DYNAMIC)


def test_lateral_is_independent_of_ballistic_ratio(rng):
    m, l, t, b = random_parameters(rng, 1000)
    np.testing.assert_array_equal(stability.verdicts(m, l, t, b)[1], stability.verdicts(m, l, t, 1.0)[1])


def test_case2_frequency_and_marginal_verdict():
    # θe = 0: s²[s² + (1+m̂)/ℓ̂] = 0 in both subsystems, Eq. (14)
    for m, l in [(0.5, 3.0), (2.0, 0.7), (0.05, 40.0)]:
        w = analytic.case2_frequency(m, l)
        assert w == pytest.approx(np.sqrt((1 + m) / l))
        for A in (model.longitudinal_matrix(m, l, 0.0, 1.3), model.lateral_matrix(m, l, 0.0)):
            eig = np.linalg.eigvals(A)
            assert np.sort(np.abs(eig.imag))[-1] == pytest.approx(w, rel=1e-12)
            assert np.abs(eig.real).max() < 1e-12
        for engine in ("hurwitz", "eig"):
            lon, lat, both = stability.verdicts(m, l, 0.0, 1.3, engine=engine)
            assert lon == MARGINAL and lat == MARGINAL and both == MARGINAL


def test_case2_eigenvector_of_the_pendulum():
    m, l = 0.5, 3.0
    w = np.sqrt((1 + m) / l)
    A = model.longitudinal_matrix(m, l, 0.0)
    # the paper prints u = -i m̂/ω; with u̇ = -m̂ δ (the tether pulls the helicopter aft as the
    # load swings back) the eigenvector of s = iω has u = +i m̂/ω; q leads δ by 90° as the paper says
    x = np.array([1j * m / w, 0, 1j * w, 1])
    np.testing.assert_allclose(A @ x, 1j * w * x, atol=1e-12)
    assert np.abs(np.linalg.eigvals(A) - 1j * w).min() < 1e-12


def test_exact_boundaries_are_marginal_not_random():
    # lateral dynamic boundary (16): m̂ = 1 exactly, below the static boundary
    for engine in ("hurwitz", "eig"):
        _, lat, _ = stability.verdicts(1.0, 1.0, 0.5, 1.0, engine=engine)
        assert lat == MARGINAL
    # longitudinal static boundary (13) at b = 1: ℓ̂ = ℓ̂c to the last bit gives marginal or one side,
    # but never a dynamic verdict, and both engines agree
    m, t = 0.5, 1.0
    lc = float(analytic.critical_length(m, t))
    for l in (lc, np.nextafter(lc, 0), np.nextafter(lc, np.inf)):
        h = stability.verdicts(m, l, t, 1.0)[0]
        assert h in (MARGINAL, STABLE, STATIC)
    assert stability.verdicts(m, lc, t, 1.0)[0] == MARGINAL


def test_structural_zero_never_flips_a_verdict(rng):
    # b = 1 points that conditions (12) and (13) call stable: the raw 4x4 eigenvalues put the
    # rigid mode on the positive side by round-off at some of them; the verdict must not care
    m, l, t, _ = random_parameters(rng, 20_000, b_one=True)
    stable = (m < analytic.critical_mass_ratio_longitudinal(t)) & (l < analytic.critical_length(m, t))
    raw = np.linalg.eigvals(model.longitudinal_matrix(m, l, t, 1.0))
    rigid = raw[np.arange(len(m)), np.abs(raw).argmin(axis=1)]
    fooled = stable & (rigid.real > 0)
    assert fooled.sum() > 50
    assert np.all(raw.real.max(axis=1)[fooled] > 0)  # a naive max(Re λ) > 0 test would say unstable
    lon, _, _ = stability.verdicts(m[fooled], l[fooled], t[fooled], 1.0)
    assert np.all(lon == STABLE)
    lon_eig, _ = stability.eig_verdicts(m[fooled], l[fooled], t[fooled], 1.0)
    assert np.all(lon_eig == STABLE)


def test_combine():
    assert stability.combine(STABLE, STABLE) == STABLE
    assert stability.combine(STABLE, MARGINAL) == MARGINAL
    assert stability.combine(STATIC, MARGINAL) == STATIC
    assert stability.combine(STATIC, DYNAMIC) == STATIC | DYNAMIC
    assert stability.verdict_name(np.array([0, 1, 2, 3, 4])).tolist() == [
        "stable", "static", "dynamic", "static+dynamic", "marginal"]


def test_modes_names_and_speed_mode_case1():
    lon, lat = stability.modes(0.5, 2.0, 1.0, 1.0)
    names = [mo.name for mo in lon.modes]
    assert names[0].startswith("rigid") and lon.modes[0].structural
    speed = [mo for mo in lon.modes if mo.name == "speed mode"]
    assert len(speed) == 1 and speed[0].eigenvalue == pytest.approx(-2.0)  # s = -2 tan θe, Eq. (11)
    np.testing.assert_allclose(np.abs(speed[0].shape), [1, 0, 0, 0], atol=1e-9)
    assert sum("pendulum oscillation" in n for n in names) == 2
    assert lat.modes[0].name.startswith("heading")
    np.testing.assert_allclose(lat.modes[0].shape, [1, 0, 1])
    osc = lat.modes[1]
    assert osc.damping_ratio == pytest.approx(-osc.eigenvalue.real / abs(osc.eigenvalue))
    assert osc.period == pytest.approx(2 * np.pi / abs(osc.eigenvalue.imag))


def test_growth_rate_sign_matches_verdicts(rng):
    m, l, t, b = random_parameters(rng, 5000)
    g = stability.growth_rate(m, l, t, b)
    _, _, both = stability.verdicts(m, l, t, b)
    assert np.all((g > 1e-9) == ((both & (STATIC | DYNAMIC)) != 0)[np.abs(g) > 1e-9])
