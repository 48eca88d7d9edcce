"""Critical length along ℓ̂ for any thrust lag (critical.py): brentq on the Hurwitz conditions."""
import numpy as np
import pytest

from slingstab import analytic, critical, stability

from conftest import random_parameters


def test_zero_lag_equals_eq13_and_b_closed_form(rng):
    m, _, t, b = random_parameters(rng, 150)
    keep = (m < 0.95) & (t > 0.02)
    checked_lon = 0
    for mi, ti, bi in zip(m[keep], t[keep], b[keep]):
        r = critical.critical_length(mi, ti, bi, length_limit=1e7)
        sub = {s.subsystem: s for s in r.subsystems}
        assert sub["lateral"].critical_length == pytest.approx(float(analytic.critical_length(mi, ti)), rel=1e-10)
        assert sub["lateral"].losses[0][1] == "static"
        lon = sub["longitudinal"]
        if lon.losses and lon.losses[0][1] == "static":
            ref = float(analytic.critical_length_longitudinal(mi, ti, bi))
            assert lon.critical_length == pytest.approx(ref, rel=1e-10)
            checked_lon += 1
        # the governing subsystem is listed first
        assert r.subsystems[0].critical_length <= r.subsystems[1].critical_length
    assert checked_lon > 0.7 * keep.sum()


def test_ch54_paper_value_and_governing_order():
    r = critical.critical_length(46.6 / 620.0, 1.54)
    assert r.critical_length == pytest.approx(11.08, abs=0.01)  # the paper's ℓ̂c = 11.1
    r = critical.critical_length(0.3, 0.8, 0.25)  # b < 1: the longitudinal divergence comes first
    assert r.governing.subsystem == "longitudinal"
    assert r.critical_length == pytest.approx(float(analytic.critical_length_longitudinal(0.3, 0.8, 0.25)), rel=1e-10)


def test_lag_lengthens_static_boundaries_by_the_closed_form(rng):
    m, _, t, b = random_parameters(rng, 60)
    keep = (m < 0.95) & (t > 0.05)
    tau = np.exp(rng.uniform(np.log(1e-3), np.log(1e2), m.size))
    n = 0
    for mi, ti, bi, ki in zip(m[keep], t[keep], b[keep], tau[keep]):
        r = critical.critical_length(mi, ti, bi, ki, length_limit=1e9)
        f = float(analytic.static_length_factor(mi, ti, bi, ki))
        for s in r.subsystems:
            if s.losses and s.losses[0][1] == "static" and len(s.stable_intervals) == 1:
                ref = f * float(analytic.critical_length(mi, ti) if s.subsystem == "lateral"
                                else analytic.critical_length_longitudinal(mi, ti, bi))
                assert s.critical_length == pytest.approx(ref, rel=1e-9)
                n += 1
    assert n > keep.sum()


def test_inertial_thrust_has_no_critical_length(rng):
    m, _, t, b = random_parameters(rng, 30)
    for p in zip(m, t, b):
        r = critical.critical_length(*p, np.inf)
        assert r.critical_length == np.inf
        assert all(s.stable_intervals == [(critical.LENGTH_MIN, critical.LENGTH_LIMIT)] for s in r.subsystems)


def test_intervals_agree_with_a_dense_verdict_scan(rng):
    m, _, t, b = random_parameters(rng, 25)
    tau = np.exp(rng.uniform(np.log(1e-3), np.log(1e2), 25))
    lengths = np.geomspace(critical.LENGTH_MIN, critical.LENGTH_LIMIT, 4000)
    for p in zip(m, t, b, tau):
        r = critical.critical_length(*p)
        for s in r.subsystems:
            lon, lat, _ = stability.verdicts(p[0], lengths, p[1], p[2], thrust_lag=p[3])
            v = lon if s.subsystem == "longitudinal" else lat
            inside = np.zeros(lengths.size, bool)
            for lo, hi in s.stable_intervals:
                inside |= (lengths > lo * (1 + 1e-9)) & (lengths < hi * (1 - 1e-9))
            near = np.zeros(lengths.size, bool)
            for lo, hi in s.stable_intervals:
                near |= (np.abs(lengths / lo - 1) < 1e-9) | (np.abs(lengths / hi - 1) < 1e-9)
            np.testing.assert_array_equal((v == stability.STABLE)[~near], inside[~near])


def test_small_lag_stabilizes_short_tethers_beyond_eq16():
    # m̂ = 1.5 > 1: the paper's lateral pendulum is undamped at every ℓ̂ (Eq. 16) ...
    assert critical.critical_length(1.5, 1.0).critical_length == 0.0
    # ... with τ̂ = 0.01 short tethers are stable, lost dynamically at a finite ℓ̂
    r = critical.critical_length(1.5, 1.0, 1.0, 0.01)
    lat = next(s for s in r.subsystems if s.subsystem == "lateral")
    assert r.governing is lat and 1e-4 < lat.critical_length < 1e-2
    assert lat.losses[0][1] == "dynamic"
    lo, lat_v, _ = stability.verdicts(1.5, [0.5 * lat.critical_length, 2 * lat.critical_length], 1.0, 1.0, thrust_lag=0.01)
    assert list(lat_v) == [stability.STABLE, stability.DYNAMIC]


def test_stability_lost_and_regained_along_length():
    # m̂ = 3.26, D/W = 0.0467, b = 1.81, τ̂ = 0.00455: the longitudinal set is stable on short tethers,
    # oscillates, is stable again from ℓ̂ ≈ 60 and diverges beyond ℓ̂ ≈ 700
    r = critical.critical_length(3.26, 0.0467, 1.81, 0.00455)
    lon = next(s for s in r.subsystems if s.subsystem == "longitudinal")
    assert len(lon.stable_intervals) == 2
    assert [k for _, k in lon.losses] == ["dynamic", "static"]
    (a, b_), (c, d) = lon.stable_intervals
    assert a == critical.LENGTH_MIN and b_ == lon.critical_length < c < d < critical.LENGTH_LIMIT
    probe = [np.sqrt(a * b_), np.sqrt(b_ * c), np.sqrt(c * d), 2 * d]
    v = stability.verdicts(3.26, probe, 0.0467, 1.81, thrust_lag=0.00455)[0]
    assert list(v) == [stability.STABLE, stability.DYNAMIC, stability.STABLE, stability.STATIC]


# --------------------------------------------------------------------------
# The one definition against an independent eigenvalue scan of the first-principles model
# --------------------------------------------------------------------------
def _first_principles_stable(m, ell, t, b, tau):
    """(longitudinal, lateral) stable by numpy eigvals of nonlinear.linearize, the structural zero removed."""
    from slingstab import nonlinear

    out = []
    for A in nonlinear.linearize(m, ell, t, b, tau)[:2]:
        lam = np.linalg.eigvals(A)
        lam = np.delete(lam, np.argmin(np.abs(lam)))  # the rigid mode's exact zero
        out.append(bool(lam.real.max() < 0))
    return out


@pytest.mark.parametrize("tau", [0.0, 1e-3, 0.3, 30.0, np.inf])
def test_critical_length_matches_a_first_principles_eigenvalue_scan(rng, tau):
    n = 12
    m = np.exp(rng.uniform(np.log(0.05), np.log(4.0), n))  # heavy loads m̂ > 1 included
    t = np.exp(rng.uniform(np.log(0.05), np.log(3.0), n))
    b = np.exp(rng.uniform(np.log(0.1), np.log(10.0), n))
    b[:3] = 1.0
    lengths = np.geomspace(2e-6, 5e3, 45)
    zeros = 0
    for p in zip(m, t, b):
        r = critical.critical_length(*p, tau, length_limit=1e4)
        for ell in lengths:
            lon, lat = _first_principles_stable(p[0], ell, p[1], p[2], tau)
            for s, ref in ((r.longitudinal, lon), (r.lateral, lat)):
                edges = [x for iv in s.stable_intervals for x in iv]
                if any(abs(ell / e - 1) < 1e-6 for e in edges if np.isfinite(e)):
                    continue  # on a boundary: no claim either way
                inside = any(lo < ell < hi for lo, hi in s.stable_intervals)
                assert inside == ref, (p, tau, s.subsystem, ell, s.stable_intervals)
            if ell < r.critical_length:  # the definition: every shorter tether is stable
                assert lon and lat, (p, tau, ell)
        crit = r.critical_length
        if 0 < crit < 1e4:  # just beyond it the governing subsystem is unstable
            gov = _first_principles_stable(p[0], crit * (1 + 1e-6), p[1], p[2], tau)
            assert not gov[r.governing is r.lateral], (p, tau, crit)
        elif crit == 0:
            zeros += 1
            assert not all(_first_principles_stable(p[0], critical.LENGTH_MIN * 1.01, p[1], p[2], tau))
    if tau == 0:
        assert zeros > 0  # heavy loads were drawn: some points have no safe length


def test_heavy_load_has_no_stable_tether_length():
    # m̂ = 2 > 1: the lateral pendulum is undamped at every length (Eq. 16), and for b = 1 the
    # longitudinal one too (Eq. 12: m̂ > 1 + cos²θe = 1.5); only the static boundaries are at Eq. (13)
    r = critical.critical_length(2.0, 1.0)
    assert r.critical_length == 0 and r.answer == "no stable tether length" and r.stable_intervals == []
    assert r.words() == "no stable tether length: unstable (dynamic) at every length"
    assert r.lateral.static_boundary == pytest.approx(float(analytic.critical_length(2.0, 1.0)), rel=1e-15)
    assert r.lateral.shortest == r.longitudinal.shortest == "dynamic"
    # a tiny lag does not change the answer (the lag path agrees with the paper's)
    small = critical.critical_length(2.0, 1.0, 1.0, 1e-6)
    assert small.critical_length == 0 and small.answer == "no stable tether length"


def test_zero_lag_is_exact_beyond_any_scan():
    # m̂ = D/W = 1e-6: Eq. (13) puts the static boundary at 1e18, found without a scan
    r = critical.critical_length(1e-6, 1e-6)
    assert r.critical_length == pytest.approx(float(analytic.critical_length(1e-6, 1e-6)), rel=1e-12)
    assert r.length_limit == np.inf and r.loss == "static"


def test_a_limit_below_the_first_loss_is_not_a_critical_length():
    r = critical.critical_length(0.5, 1.0, 1.0, 0.3, length_limit=1e-3)
    assert r.critical_length == np.inf and r.answer == "no loss up to the searched limit"
    assert "up to the searched limit ℓ̂ = 0.001" in r.words()
    assert critical.critical_length(0.5, 1.0, 1.0, 0.3).critical_length == pytest.approx(5.515, abs=1e-3)


def test_result_prints_and_serializes_like_the_command():
    r = critical.critical_length(0.5, 1.0, 0.25, 3.0)
    d = r.to_dict()
    assert d["critical_length"] == r.critical_length and d["governing"] == "longitudinal"
    assert d["answer_text"] in str(r) and d["assumptions"][0].startswith("thrust law")
    assert d["stable_intervals"] == [[critical.LENGTH_MIN, r.critical_length]]


def test_exported_from_the_package():
    import slingstab

    assert slingstab.critical_length is critical.critical_length
    assert slingstab.model_assumptions()[0].startswith("thrust law")


def test_speed_curves_follow_the_definition():
    import slingstab.sweep as sweep
    from slingstab import vehicle

    heavy = vehicle.Vehicle(helicopter_mass=10000.0, load_mass=12000.0, speed=60 * vehicle.KNOT, load_drag_area=6.0,
                            helicopter_drag_area=3.0)
    s = sweep.critical_length_vs_speed(heavy, np.linspace(20, 120, 6) * vehicle.KNOT)
    assert np.all(s.lateral == 0) and s.reference_lateral == 0  # m̂ = 1.2 > 1: Eq. (16) at every length
    ch54 = sweep.critical_length_vs_speed(vehicle.ch54(), np.linspace(20, 200, 10) * vehicle.KNOT)
    np.testing.assert_allclose(ch54.lateral, analytic.critical_length_dimensional(
        *(getattr(vehicle.ch54(), k) for k in ("helicopter_mass", "load_mass", "load_drag_constant")), ch54.speed,
        vehicle.ch54().gravity), rtol=1e-12)  # Eq. (18) where m̂ < 1
