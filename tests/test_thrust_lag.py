"""Thrust lag τ̂ (issue 12): matrices against first principles, deflation, engines, the inertial-thrust claim."""
import numpy as np
import pytest
from scipy.optimize import linear_sum_assignment

from slingstab import model, nonlinear, stability

from conftest import random_parameters

LAGS = (1e-3, 0.05, 1.0, 30.0, 1e4, np.inf)


def _match(a, b):
    cost = np.abs(a[:, None] - b[None, :])
    i, j = linear_sum_assignment(cost)
    return cost[i, j].max()


def _lag_jacobian(p, tau):
    """First-principles Jacobian blocks; at τ̂ = inf the lag rows are zero (constant thrust axes)."""
    A_lon, A_lat, J = nonlinear.linearize(*p, thrust_lag=tau)
    return A_lon, A_lat, J


def test_lag_matrices_equal_first_principles_jacobian(rng):
    m, l, t, b = random_parameters(rng, 30)
    assert np.sum(np.abs(b - 1) > 0.05) > 20
    for k, p in enumerate(zip(m, l, t, b)):
        tau = LAGS[k % len(LAGS)]
        A_lon, A_lat, J = _lag_jacobian(p, tau)
        lon, lat = [0, 1, 5, 3, 7], [2, 6, 4, 8]
        A5 = model.longitudinal_matrix_lag(*p, tau)
        L4 = model.lateral_matrix_lag(*p, tau)
        np.testing.assert_allclose(A_lon, A5, rtol=0, atol=1e-12 * (1 + np.abs(A5).max()))
        np.testing.assert_allclose(A_lat, L4, rtol=0, atol=1e-12 * (1 + np.abs(L4).max()))
        assert np.abs(J[np.ix_(lon, lat)]).max() < 1e-12 * (1 + np.abs(J).max())
        # eigenvalue union: the nine of first principles = 5 + 4
        union = np.concatenate([np.linalg.eigvals(A5), np.linalg.eigvals(L4)])
        assert _match(np.linalg.eigvals(J), union) < 1e-6 * (1 + np.abs(union).max()), (p, tau)


def test_lag_terms_are_the_thrust_rotation():
    # b = 1, m̂ = 0.5, D/W = 1: ΔF = Δ(-F_n e_t + F_t e_n), F_n = 1.5, F_t = 1.5 (hand values)
    B_lon, B_lat = model.thrust_rotation_response(0.5, 2.0, 1.0, 1.0)
    c = 1 / np.sqrt(2)
    np.testing.assert_allclose(B_lon, [-1.5, 1.5, -1.5 / (2.0 * c), 0.0], rtol=1e-15, atol=1e-15)
    np.testing.assert_allclose(B_lat, [1.5, 1.5 / (2.0 * c), 0.0], rtol=1e-15)


def test_zero_lag_is_the_paper_bit_identically(rng):
    m, l, t, b = random_parameters(rng, 500)
    for engine in ("hurwitz", "eig"):
        ref = stability.verdicts(m, l, t, b, engine=engine)
        got = stability.verdicts(m, l, t, b, engine=engine, thrust_lag=0.0)
        for r, g in zip(ref, got):
            np.testing.assert_array_equal(r, g)
    np.testing.assert_array_equal(stability.growth_rate(m, l, t, b), stability.growth_rate(m, l, t, b, thrust_lag=0))
    # the 7-state model is unchanged: the paper's thrust law has no lag states
    assert nonlinear.linearize(0.5, 2.0, 1.0, 0.7)[2].shape == (7, 7)
    assert nonlinear.linearize(0.5, 2.0, 1.0, 0.7, thrust_lag=0.5)[2].shape == (9, 9)


def test_structural_zero_null_vectors_with_lag(rng):
    m, l, t, b = random_parameters(rng, 200)
    for tau in LAGS:
        A = model.longitudinal_matrix_lag(m, l, t, b, tau)
        v = model.longitudinal_rigid_mode_lag(m, t, b)
        assert np.abs(np.einsum("nij,nj->ni", A, v)).max() < 1e-12 * np.abs(A).max()
        L = model.lateral_matrix_lag(m, l, t, b, tau)
        assert np.abs(L @ np.array([1.0, 0.0, 1.0, 1.0])).max() < 1e-12 * np.abs(L).max()


def test_deflated_polynomials_are_q_inf_plus_kappa_c(rng):
    m, l, t, b = random_parameters(rng, 40)
    for k, p in enumerate(zip(m, l, t, b)):
        tau = LAGS[k % len(LAGS)]
        B_lon, B_lat = stability.deflated_matrices_lag(*p, tau)
        lon, lat = model.lag_coefficients(*p, tau)
        np.testing.assert_allclose(np.poly(B_lon)[1:], lon, rtol=1e-10, atol=1e-10 * np.abs(lon).max())
        np.testing.assert_allclose(np.poly(B_lat)[1:], lat, rtol=1e-10, atol=1e-10 * np.abs(lat).max())
        # and the full 5x5 / 4x4 have the extra zero only once (the rigid mode)
        assert np.sum(np.abs(np.linalg.eigvals(model.longitudinal_matrix_lag(*p, tau))) < 1e-9) == 1


def test_inertial_thrust_is_the_limit_of_a_long_lag(rng):
    m, l, t, b = random_parameters(rng, 50)
    inf = model.lag_coefficients(m, l, t, b, np.inf)
    big = model.lag_coefficients(m, l, t, b, 1e12)
    for x, y in zip(inf[0] + inf[1], big[0] + big[1]):
        np.testing.assert_allclose(x, y, rtol=1e-9, atol=1e-9)
    # and a short lag tends to the paper: P/κ → C
    lon, lat = model.lag_coefficients(m, l, t, b, 1e-12)
    for got, ref in ((lon[1:], model.longitudinal_coefficients(m, l, t, b)), (lat[1:], model.lateral_coefficients(m, l, t, b))):
        ref = np.array(ref)
        np.testing.assert_allclose(np.array(got) * 1e-12, ref, rtol=1e-9, atol=1e-9 * np.abs(ref).max())


def test_inertial_thrust_closed_forms_equal_the_matrix(rng):
    m, l, t, b = random_parameters(rng, 200)
    A = model.longitudinal_matrix(m, l, t, b)
    A[..., :, 1] -= model.thrust_rotation_response(m, l, t, b)[0]
    lon, lat = model.inertial_thrust_coefficients(m, l, t, b)
    for k in range(200):
        np.testing.assert_allclose(np.poly(A[k])[1:], [x[k] for x in lon], rtol=1e-11)
    assert all(np.all(x > 0) for x in lon + lat)


def _issue_points(n=400, seed=12):
    r = np.random.default_rng(seed)
    return r.uniform(0.02, 3, n), r.uniform(0.1, 40, n), r.uniform(0.05, 3, n), r.uniform(0.05, 5, n)


def test_issue_claim_inertial_thrust_is_stable_everywhere():
    """Issue 12: thrust fixed in inertial axes makes all of 400 random points stable (first principles)."""
    worst = []
    for p in zip(*_issue_points()):
        J = nonlinear.linearize(*p, thrust_lag=np.inf)[2]
        eigs = np.linalg.eigvals(J[:7, :7])  # γ_T, ψ_T are constants at τ̂ = inf
        worst.append(eigs.real.max())
    assert max(worst) < -1e-3
    m, l, t, b = _issue_points()
    assert np.all(stability.verdicts(m, l, t, b, thrust_lag=np.inf)[2] == stability.STABLE)


def test_issue_claim_paper_thrust_unstable_fraction():
    """The issue says 'about half' are unstable with the paper's law: uniform sampling gives ~93 %.

    The fraction depends on the sampling: over the same box, 93 % with uniform
    draws (most ℓ̂ lie beyond ℓ̂c) and 34 % with log-uniform draws.
    """
    m, l, t, b = _issue_points()
    unstable = np.mean(stability.verdicts(m, l, t, b)[2] & (stability.STATIC | stability.DYNAMIC) != 0)
    assert 0.88 < unstable < 0.97
    r = np.random.default_rng(3)
    lu = lambda a, b_, n=20000: np.exp(r.uniform(np.log(a), np.log(b_), n))  # noqa: E731
    unstable_log = np.mean(stability.verdicts(lu(0.02, 3), lu(0.1, 40), lu(0.05, 3), lu(0.05, 5))[2] != 0)
    assert 0.28 < unstable_log < 0.40


def test_engines_agree_with_lag_on_1e5_points(rng):
    n = 100_000
    m, l, t, b = random_parameters(rng, n)
    lu = lambda a, b_: np.exp(rng.uniform(np.log(a), np.log(b_), n))  # noqa: E731
    tau = np.choose(rng.integers(0, 5, n), [np.zeros(n), lu(1e-4, 1e-2), lu(1e-3, 1e3), lu(1e2, 1e6), np.full(n, np.inf)])
    h = stability.verdicts(m, l, t, b, thrust_lag=tau)
    e = stability.verdicts(m, l, t, b, engine="eig", thrust_lag=tau)
    for x, y in zip(h, e):
        assert np.mean(x != y) == 0.0
    # every kind of verdict occurs with a lag (the test can fail)
    assert set(np.unique(h[0][tau > 0])) >= {stability.STABLE, stability.STATIC, stability.DYNAMIC}


def test_quartic_verdict_on_known_roots():
    def code(roots):
        a = np.poly(roots).real
        v = stability.quartic_verdict(*(np.atleast_1d(x) for x in a[1:]), *(np.atleast_1d(1e-14 * (1 + abs(x))) for x in a[1:]))
        return int(v[0])
    assert code([-1, -2, -3 + 1j, -3 - 1j]) == stability.STABLE
    assert code([1, 2, -3 + 1j, -3 - 1j]) == stability.STATIC  # a₀ > 0, two positive reals
    assert code([-1, -2, 0.5 + 1j, 0.5 - 1j]) == stability.DYNAMIC  # a₀ > 0, N₊ = 2 from a pair
    assert code([1, -2, 0.5 + 1j, 0.5 - 1j]) == stability.STATIC | stability.DYNAMIC
    assert code([1, 2, 0.5 + 1j, 0.5 - 1j]) == stability.STATIC | stability.DYNAMIC
    assert code([-1, -2, 2j, -2j]) == stability.MARGINAL
    assert code([0.5 + 2j, 0.5 - 2j, 0.1 + 1j, 0.1 - 1j]) == stability.DYNAMIC
    assert code([3, 2, 1, 0.5]) == stability.STATIC


def test_growth_rate_sign_matches_lag_verdicts(rng):
    m, l, t, b = random_parameters(rng, 3000)
    tau = np.exp(rng.uniform(np.log(1e-3), np.log(1e3), 3000))
    rate = stability.growth_rate(m, l, t, b, thrust_lag=tau)
    v = stability.verdicts(m, l, t, b, thrust_lag=tau)[2]
    far = np.abs(rate) > 1e-8
    np.testing.assert_array_equal((rate > 0)[far], (v != stability.STABLE)[far])


def test_compiled_kernel_equals_numpy_with_lag():
    kernels = pytest.importorskip("slingstab.kernels")
    if not kernels.available():
        pytest.skip("numba not installed")
    ax = [np.geomspace(0.02, 5, 30), np.geomspace(0.05, 100, 40), np.geomspace(0.01, 5, 8), np.geomspace(0.05, 20, 5)]
    M, L, T, B = np.meshgrid(*ax, indexing="ij")
    for tau in (1e-3, 0.1, 1.0, 100.0, np.inf):
        k = kernels.classify_grid(*ax, thrust_lag=tau)
        h = stability.verdicts(M, L, T, B, thrust_lag=tau)
        for x, y in zip(k, h):
            np.testing.assert_array_equal(x, y)
    assert np.all(kernels.classify_grid(*ax, thrust_lag=np.inf)[2] == stability.STABLE)
    assert np.any(kernels.classify_grid(*ax, thrust_lag=0.1)[0] == stability.DYNAMIC)


def test_sweep_with_thrust_lag_axis_and_csv(tmp_path):
    import csv

    from slingstab import sweep

    taus = [0.0, 0.3, np.inf]
    res = sweep.sweep_response([0.2, 0.9, 2.0], [0.5, 5.0, 30.0], [0.4, 1.5], [0.3, 1.0], taus,
                               fields=("a0", "growth_rate"))
    assert res.shape == (3, 3, 2, 2, 3) and res.parameters[-1] == "thrust_lag"
    M, L, T, B, K = np.meshgrid(*(res.axes[p] for p in sweep.PARAMETERS), indexing="ij")
    for x, y in zip((res.longitudinal, res.lateral, res.combined), stability.verdicts(M, L, T, B, engine="eig", thrust_lag=K)):
        np.testing.assert_array_equal(x, y)
    paper = sweep.sweep_response([0.2, 0.9, 2.0], [0.5, 5.0, 30.0], [0.4, 1.5], [0.3, 1.0], fields=("a0", "growth_rate"))
    np.testing.assert_array_equal(res.combined[..., 0], paper.combined)  # τ̂ = 0 slice is the paper
    np.testing.assert_array_equal(res.fields["a0"][..., 0], paper.fields["a0"])
    assert np.all(res.combined[..., 2] == stability.STABLE) and np.any(paper.combined != stability.STABLE)
    assert np.all(res.fields["growth_rate"][..., 2] < 0)
    # growth-rate sign agrees with the verdicts in the lag slice
    assert np.array_equal(res.fields["growth_rate"][..., 1] > 0, res.combined[..., 1] != stability.STABLE)
    path = tmp_path / "g.csv"
    with open(path, "w") as fh:
        sweep.write_grid_csv(fh, res)
    rows = list(csv.DictReader(open(path)))
    assert list(rows[0])[:5] == list(sweep.PARAMETERS) and len(rows) == res.size
    assert {r["thrust_lag"] for r in rows} == {"0", "0.3", "inf"}
    compiled = sweep.sweep_response([0.2, 0.9, 2.0], [0.5, 5.0, 30.0], [0.4, 1.5], [0.3, 1.0], taus, engine="compiled") \
        if __import__("slingstab.kernels").kernels.available() else res
    np.testing.assert_array_equal(compiled.combined, res.combined)


def test_thrust_lag_config_charts(tmp_path, run_cli):
    """configs/thrust-lag.yaml: the (ℓ̂, τ̂) plane with the τ̂ = inf strip, and Fig. 2b/5b at three lags."""
    import csv

    from conftest import ROOT

    code, _, err = run_cli("chart", ROOT / "configs" / "thrust-lag.yaml", "--out-dir", tmp_path)
    assert code == 0, err
    for name in ("lag-plane-m05", "lag-plane-ch54", "fig2b-lag", "fig5b-lag", "critical-length-lag"):
        assert (tmp_path / f"{name}.png").stat().st_size > 10_000
    rows = list(csv.DictReader(open(tmp_path / "lag-plane-m05.csv")))
    assert "thrust_lag" in rows[0]
    # the static boundary in the plane is the closed-form law ℓ̂c(τ̂) = ℓ̂c(0)(1 + τ̂ tanθe (b+m̂)/(1+m̂))
    from slingstab import analytic

    for r in rows[::97]:
        ell, tau = float(r["length"]), float(r["thrust_lag"])
        lc = float(analytic.critical_length(0.5, 1.0)) * float(analytic.static_length_factor(0.5, 1.0, 1.0, tau))
        if abs(ell / lc - 1) > 1e-6:
            assert (r["combined"] == "stable") == (ell < lc), r

    # critical length vs τ̂: the brentq values follow the closed-form static law where stability is lost statically
    rows = list(csv.DictReader(open(tmp_path / "critical-length-lag.csv")))
    static = [r for r in rows if r["lost_by"] == "static"]
    assert len(static) > 150 and any(r["lost_by"] == "dynamic" for r in rows)
    for r in static:
        m, tau = float(r["mass_ratio"]), float(r["thrust_lag"])
        lc = float(analytic.critical_length(m, 1.0) * analytic.static_length_factor(m, 1.0, 1.0, tau))
        assert float(r["critical_length"]) == pytest.approx(lc, rel=1e-8)
