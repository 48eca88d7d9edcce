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
        r = critical.critical_lengths(mi, ti, bi, length_limit=1e7)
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
    r = critical.critical_lengths(46.6 / 620.0, 1.54)
    assert r.critical_length == pytest.approx(11.08, abs=0.01)  # the paper's ℓ̂c = 11.1
    r = critical.critical_lengths(0.3, 0.8, 0.25)  # b < 1: the longitudinal divergence comes first
    assert r.governing.subsystem == "longitudinal"
    assert r.critical_length == pytest.approx(float(analytic.critical_length_longitudinal(0.3, 0.8, 0.25)), rel=1e-10)


def test_lag_lengthens_static_boundaries_by_the_closed_form(rng):
    m, _, t, b = random_parameters(rng, 60)
    keep = (m < 0.95) & (t > 0.05)
    tau = np.exp(rng.uniform(np.log(1e-3), np.log(1e2), m.size))
    n = 0
    for mi, ti, bi, ki in zip(m[keep], t[keep], b[keep], tau[keep]):
        r = critical.critical_lengths(mi, ti, bi, ki, length_limit=1e9)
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
        r = critical.critical_lengths(*p, np.inf)
        assert r.critical_length == np.inf
        assert all(s.stable_intervals == [(critical.LENGTH_MIN, critical.LENGTH_LIMIT)] for s in r.subsystems)


def test_intervals_agree_with_a_dense_verdict_scan(rng):
    m, _, t, b = random_parameters(rng, 25)
    tau = np.exp(rng.uniform(np.log(1e-3), np.log(1e2), 25))
    lengths = np.geomspace(critical.LENGTH_MIN, critical.LENGTH_LIMIT, 4000)
    for p in zip(m, t, b, tau):
        r = critical.critical_lengths(*p)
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
    assert critical.critical_lengths(1.5, 1.0).critical_length == 0.0
    # ... with τ̂ = 0.01 short tethers are stable, lost dynamically at a finite ℓ̂
    r = critical.critical_lengths(1.5, 1.0, 1.0, 0.01)
    lat = next(s for s in r.subsystems if s.subsystem == "lateral")
    assert r.governing is lat and 1e-4 < lat.critical_length < 1e-2
    assert lat.losses[0][1] == "dynamic"
    lo, lat_v, _ = stability.verdicts(1.5, [0.5 * lat.critical_length, 2 * lat.critical_length], 1.0, 1.0, thrust_lag=0.01)
    assert list(lat_v) == [stability.STABLE, stability.DYNAMIC]
