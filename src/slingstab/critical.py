"""Critical tether length for any thrust lag: stable intervals along ℓ̂.

With the paper's thrust law (τ̂ = 0) the longest stable tether has closed
forms, Eq. (13) and :func:`slingstab.analytic.critical_length_longitudinal`.
With a thrust lag it has none, and stability can be lost and regained as ℓ̂
grows.  Here the Hurwitz conditions of each subsystem's deflated
characteristic polynomial (all coefficients and the Hurwitz determinants
positive, :func:`hurwitz_conditions`) are followed along ℓ̂: sign changes are
bracketed on a logarithmic scan and each boundary is solved by
:func:`scipy.optimize.brentq` to round-off, so the result is not a grid value.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import brentq

from . import model, stability

SUBSYSTEMS = ("longitudinal", "lateral")
#: Default upper end of the scan [-]: tethers longer than 10⁴ v²/g are not asked about.
LENGTH_LIMIT = 1.0e4
#: Default lower end of the scan [-].
LENGTH_MIN = 1.0e-4
_SCAN = 1200  # log-spaced scan points (brackets only; boundaries come from brentq)


def hurwitz_conditions(subsystem, mass_ratio, length, drag_weight, ballistic_ratio=1.0, thrust_lag=0.0):
    """Quantities that are all > 0 exactly where ``subsystem`` is asymptotically stable.

    Routh-Hurwitz for the monic deflated polynomial: its coefficients and the
    Hurwitz determinants (quadratic: c₁, c₀; cubic: a₂, a₁, a₀, a₂a₁ - a₀;
    quartic: a₃, a₂, a₁, a₀, a₃a₂a₁ - a₁² - a₃²a₀).

    Parameters
    ----------
    subsystem : {"longitudinal", "lateral"}
    mass_ratio, length, drag_weight, ballistic_ratio : array_like
        m̂, ℓ̂, D/W, b [-].
    thrust_lag : float
        τ̂ ≥ 0 [-], inf allowed (scalar).

    Returns
    -------
    conditions : ndarray, shape (k, ...)
    """
    tau = float(thrust_lag)
    if tau == 0:
        if subsystem == "longitudinal":
            a2, a1, a0 = model.longitudinal_coefficients(mass_ratio, length, drag_weight, ballistic_ratio)
            return np.array(np.broadcast_arrays(a2, a1, a0, a2 * a1 - a0))
        c1, c0 = model.lateral_coefficients(mass_ratio, length, drag_weight, ballistic_ratio)
        return np.array(np.broadcast_arrays(c1, c0))
    lon, lat = model.lag_coefficients(mass_ratio, length, drag_weight, ballistic_ratio, tau)
    if subsystem == "longitudinal":
        a3, a2, a1, a0 = lon
        return np.array(np.broadcast_arrays(a3, a2, a1, a0, a1 * (a3 * a2 - a1) - a3 * a3 * a0))
    c2, c1, c0 = lat
    return np.array(np.broadcast_arrays(c2, c1, c0, c2 * c1 - c0))


@dataclass
class SubsystemCriticalLength:
    """Stability along ℓ̂ of one subsystem at fixed (m̂, D/W, b, τ̂).

    Attributes
    ----------
    subsystem : str
    critical_length : float
        Longest ℓ̂ such that every shorter tether is stable [-]; ``inf`` when
        stable up to ``length_limit``, 0 when unstable already at ``length_min``.
    stable_intervals : list of (float, float)
        Every ℓ̂ interval in [length_min, length_limit] where it is stable.
    losses : list of (float, str)
        Each ℓ̂ where stability is lost with increasing ℓ̂ and the kind beyond
        it ("static", "dynamic", "static+dynamic").
    """

    subsystem: str
    critical_length: float
    stable_intervals: list = field(default_factory=list)
    losses: list = field(default_factory=list)


@dataclass
class CriticalLengths:
    """Both subsystems, the governing one (shortest critical length) first."""

    mass_ratio: float
    drag_weight: float
    ballistic_ratio: float
    thrust_lag: float
    length_min: float
    length_limit: float
    subsystems: list

    @property
    def governing(self) -> SubsystemCriticalLength:
        return self.subsystems[0]

    @property
    def critical_length(self) -> float:
        """Longest ℓ̂ from which every shorter tether is stable, vehicle as a whole [-]."""
        return self.governing.critical_length


def _roots_along_length(fun, lengths, values):
    """Every sign change of ``fun`` on the scan, solved by brentq in log ℓ̂."""
    roots = []
    sign = np.sign(values)
    for i in np.nonzero(sign[:-1] * sign[1:] < 0)[0]:
        lo, hi = np.log(lengths[i]), np.log(lengths[i + 1])
        r = brentq(lambda x: fun(np.exp(x)), lo, hi, xtol=1e-15, rtol=4 * np.finfo(float).eps, maxiter=200)
        roots.append(float(np.exp(r)))
    return roots


def subsystem_critical_length(subsystem, mass_ratio, drag_weight, ballistic_ratio=1.0, thrust_lag=0.0, *,
                              length_min=LENGTH_MIN, length_limit=LENGTH_LIMIT) -> SubsystemCriticalLength:
    """Critical length and stable intervals of one subsystem (see :func:`critical_lengths`)."""
    p = (float(mass_ratio), float(drag_weight), float(ballistic_ratio))
    lengths = np.geomspace(length_min, length_limit, _SCAN)
    cond = hurwitz_conditions(subsystem, p[0], lengths, p[1], p[2], thrust_lag)
    boundaries = set()
    for k in range(cond.shape[0]):
        def fun(ell, k=k):
            return float(hurwitz_conditions(subsystem, p[0], ell, p[1], p[2], thrust_lag)[k])
        boundaries.update(_roots_along_length(fun, lengths, cond[k]))
    edges = [length_min] + sorted(boundaries) + [length_limit]
    # stability is decided between boundaries (at geometric midpoints), never at a boundary
    mids = np.sqrt(np.array(edges[:-1]) * np.array(edges[1:]))
    codes = _verdicts(subsystem, p, mids, thrust_lag)
    intervals, losses = [], []
    for i, code in enumerate(codes):
        if code == stability.STABLE:
            if intervals and intervals[-1][1] == edges[i]:
                intervals[-1] = (intervals[-1][0], edges[i + 1])
            else:
                intervals.append((edges[i], edges[i + 1]))
        elif i > 0 and codes[i - 1] == stability.STABLE:
            losses.append((edges[i], stability.verdict_name(code)))
    critical = 0.0
    if intervals and intervals[0][0] == length_min:
        critical = intervals[0][1] if intervals[0][1] < length_limit else float("inf")
    return SubsystemCriticalLength(subsystem, critical, intervals, losses)


def _verdicts(subsystem, p, lengths, thrust_lag):
    lon, lat, _ = stability.verdicts(p[0], lengths, p[1], p[2], thrust_lag=float(thrust_lag))
    return lon if subsystem == "longitudinal" else lat


def critical_lengths(mass_ratio, drag_weight, ballistic_ratio=1.0, thrust_lag=0.0, *,
                     length_min=LENGTH_MIN, length_limit=LENGTH_LIMIT) -> CriticalLengths:
    """The longest tether from which every shorter one is stable, for any thrust lag.

    Parameters
    ----------
    mass_ratio, drag_weight, ballistic_ratio : float
        m̂ > 0, D/W > 0, b > 0 [-].
    thrust_lag : float
        τ̂ = τ g/v ≥ 0 [-], inf allowed.  At τ̂ = 0 the result equals Eq. (13)
        (lateral) and ℓ̂c,lon (longitudinal) to round-off.
    length_min, length_limit : float
        The ℓ̂ range searched [-]; ``inf`` means "stable up to length_limit".

    Returns
    -------
    CriticalLengths
        Per subsystem, the governing (shortest critical length) first, with
        its stable intervals and the kind of each loss of stability.
    """
    subs = [subsystem_critical_length(s, mass_ratio, drag_weight, ballistic_ratio, thrust_lag,
                                      length_min=length_min, length_limit=length_limit) for s in SUBSYSTEMS]
    subs.sort(key=lambda s: s.critical_length)  # stable sort: longitudinal first on a tie (b = 1)
    return CriticalLengths(float(mass_ratio), float(drag_weight), float(ballistic_ratio), float(thrust_lag),
                           float(length_min), float(length_limit), subs)


@dataclass
class LagCurves:
    """Governing critical length against τ̂, one curve per m̂ (chart data).

    Attributes
    ----------
    thrust_lag : ndarray, shape (n,)
    mass_ratio : ndarray, shape (k,)
    drag_weight, ballistic_ratio, length_limit : float
    critical_length : ndarray, shape (k, n)
        Governing ℓ̂c (inf: stable up to ``length_limit``).
    kind : ndarray of str, shape (k, n)
        How stability is lost there ("static", "dynamic", ... or "" for none).
    governed_by : ndarray of str, shape (k, n)
    """

    thrust_lag: np.ndarray
    mass_ratio: np.ndarray
    drag_weight: float
    ballistic_ratio: float
    length_limit: float
    critical_length: np.ndarray
    kind: np.ndarray
    governed_by: np.ndarray


def critical_length_vs_lag(mass_ratio, drag_weight, ballistic_ratio, thrust_lag, *,
                           length_limit=1e6) -> LagCurves:
    """:func:`critical_lengths` over τ̂ for each m̂ (the governing subsystem at each point)."""
    ms = np.atleast_1d(np.asarray(mass_ratio, dtype=float))
    taus = np.atleast_1d(np.asarray(thrust_lag, dtype=float))
    crit = np.empty((ms.size, taus.size))
    kind = np.empty(crit.shape, dtype=object)
    gov = np.empty(crit.shape, dtype=object)
    for i, m in enumerate(ms):
        for j, tau in enumerate(taus):
            r = critical_lengths(m, drag_weight, ballistic_ratio, tau, length_limit=length_limit)
            crit[i, j] = r.critical_length
            kind[i, j] = r.governing.losses[0][1] if r.governing.losses and r.critical_length > 0 else ""
            gov[i, j] = r.governing.subsystem
    return LagCurves(taus, ms, float(drag_weight), float(ballistic_ratio), float(length_limit), crit, kind, gov)
