"""Critical tether length: one definition for every thrust lag and every entry point.

**The critical length ℓ̂c is the longest ℓ̂ such that every tether shorter
than ℓ̂c is stable**, whether stability is then lost statically or
dynamically.  It is 0 when even the shortest tether (the ℓ̂ domain floor,
:data:`LENGTH_MIN`) is unstable: then there is no safe tether length.

Each subsystem is stable exactly where the Hurwitz conditions of its deflated
characteristic polynomial (coefficients and Hurwitz determinant,
:func:`hurwitz_conditions`) are all positive.  Along ℓ̂ they change sign at
the boundaries of the stable intervals; the kind of each loss follows from
which condition changes sign: the constant term (a real eigenvalue through 0,
*static*) or another one (a complex pair through the imaginary axis,
*dynamic*).

* With the paper's thrust law (τ̂ = 0) every condition is affine in 1/ℓ̂ (the
  pendulum stiffness w² = (1+m̂)/(ℓ̂ cos θe) enters linearly), so each has
  at most one sign change, found exactly on (0, ∞) in float arithmetic,
  without numpy (``critical-length`` starts without it).  The constant
  terms' roots are the closed forms, Eq. (13) and the b ≠ 1 boundary; the
  others are where Eq. (16) (m̂ < 1), Eq. (12) (b = 1: m̂ < 1 + cos²θe) and
  their b ≠ 1 generalisations fail.
* With a thrust lag the conditions are scanned on a logarithmic grid from
  :data:`LENGTH_MIN` to ``length_limit`` and each sign change is solved by
  :func:`scipy.optimize.brentq` to round-off.

The closed-form static boundaries (Eqs. 13, 17, the b ≠ 1 boundary, times
:func:`slingstab.analytic.static_length_factor` with a lag) are reported beside
the governing answer as what they are: where a real eigenvalue crosses zero.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

from . import analytic, domain, schemas

SUBSYSTEMS = ("longitudinal", "lateral")
#: Shortest tether considered [-]: the floor of the ℓ̂ domain (:mod:`slingstab.domain`).
LENGTH_MIN = domain.DOMAINS["length"][0]
#: Default upper end of the search with a thrust lag [-]; with the paper's law the search is exact on (0, ∞).
LENGTH_LIMIT = 1.0e4
#: Relative tie of the two subsystems' critical lengths (b = 1: the same Eq. 13); a tie goes to the lateral set.
GOVERNING_TOLERANCE = 1e-12
_SCAN = 1500  # log-spaced scan points with a lag, 150 a decade from the floor to 1e4 (brackets; brentq solves)

def longitudinal_governs(lateral, longitudinal):
    """Is the longitudinal critical length the shorter (floats or arrays)?  A tie (b = 1) goes to the lateral set."""
    return longitudinal < lateral * (1 - GOVERNING_TOLERANCE)


EQ_LATERAL = "Eq. (13) = Eq. (17); dimensional Eq. (18)"
EQ_LON_B1 = "Eq. (13) (b = 1: the longitudinal and lateral static boundaries coincide)"
EQ_LON = "b ≠ 1 longitudinal static boundary (1+m̂)(b+m̂)/(m̂ sinθe tanθe (m̂ + cos²θe + b sin²θe))"
EQ_LAG_FACTOR = " × the lag factor 1 + τ̂ tanθe (b+m̂)/(1+m̂)"
EQ_PAPER_SCAN = "Hurwitz conditions of the deflated polynomials, affine in 1/ℓ̂: exact sign changes on (0, ∞)"
EQ_LAG_SCAN = "Hurwitz conditions of the thrust-lag polynomials solved along ℓ̂ (brentq)"


def _condition_values(subsystem, mass_ratio, length, drag_weight, ballistic_ratio, thrust_lag):
    """The Hurwitz conditions as a tuple (floats for floats at τ̂ = 0, else numpy arrays)."""
    if thrust_lag == 0:
        if subsystem == "longitudinal":
            a2, a1, a0 = analytic.longitudinal_coefficients(mass_ratio, length, drag_weight, ballistic_ratio)
            return a2, a1, a0, a2 * a1 - a0
        return analytic.lateral_coefficients(mass_ratio, length, drag_weight)
    from . import model

    lon, lat = model.lag_coefficients(mass_ratio, length, drag_weight, ballistic_ratio, thrust_lag)
    if subsystem == "longitudinal":
        a3, a2, a1, a0 = lon
        return a3, a2, a1, a0, a1 * (a3 * a2 - a1) - a3 * a3 * a0
    c2, c1, c0 = lat
    return c2, c1, c0, c2 * c1 - c0


def constant_term_index(subsystem, thrust_lag) -> int:
    """Position of the polynomial's constant term among :func:`hurwitz_conditions` (its sign is static stability)."""
    return (2 if subsystem == "longitudinal" else 1) + (thrust_lag != 0)


def hurwitz_conditions(subsystem, mass_ratio, length, drag_weight, ballistic_ratio=1.0, thrust_lag=0.0):
    """Quantities that are all > 0 exactly where ``subsystem`` is asymptotically stable.

    Routh-Hurwitz for the monic deflated polynomial: its coefficients and the
    Hurwitz determinant (quadratic: c₁, c₀; cubic: a₂, a₁, a₀, a₂a₁ - a₀;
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
    import numpy as np

    values = _condition_values(subsystem, mass_ratio, np.asarray(length, dtype=float), drag_weight,
                               ballistic_ratio, float(thrust_lag))
    return np.array(np.broadcast_arrays(*values))


@dataclass
class SubsystemCriticalLength:
    """Stability along ℓ̂ of one subsystem at fixed (m̂, D/W, b, τ̂).

    The computed form (floats with inf, tuples); its JSON form is
    :class:`slingstab.schemas.CriticalLengthBranch` (:meth:`to_record`), whose fields carry the
    descriptions.

    Attributes
    ----------
    subsystem : str
        ``"longitudinal"`` or ``"lateral"``.
    critical_length : float
        The record's ``critical_length`` [-], with ``inf`` where it has null.
    stable_intervals : list of (float, float)
        The record's ``stable_intervals`` [-], an unbounded end as ``inf``.
    losses, gains : list of (float, str)
        (ℓ̂ [-], kind) pairs: the record's ``losses`` and ``gains``.
    shortest : str
        The record's ``shortest``.
    static_boundary : float
        The record's ``static_boundary`` [-], with ``inf`` where it has null.
    static_equation : str
        The record's ``static_equation``.
    """

    subsystem: str
    critical_length: float
    stable_intervals: list = field(default_factory=list)
    losses: list = field(default_factory=list)
    gains: list = field(default_factory=list)
    shortest: str = "stable"
    static_boundary: float = math.inf
    static_equation: str = ""

    def to_record(self, equation: str, unit_length: float | None = None) -> schemas.CriticalLengthBranch:
        """The subsystem as its JSON record, :class:`slingstab.schemas.CriticalLengthBranch`.

        Parameters
        ----------
        equation : str
            How the stable intervals were found (:attr:`CriticalLength.search_equation`).
        unit_length : float, optional
            v²/g [m] of dimensional inputs: adds the lengths in ft and m.
        """
        from .vehicle import FOOT

        def dims(value):
            if unit_length is None or not math.isfinite(value):
                return None, None
            return value * unit_length / FOOT, value * unit_length

        num = schemas.num
        crit_ft, crit_m = dims(self.critical_length)
        static_ft, static_m = dims(self.static_boundary)
        return schemas.CriticalLengthBranch(
            critical_length=num(self.critical_length), critical_length_ft=crit_ft, critical_length_m=crit_m,
            equation=equation,
            stable_intervals=[[a, num(b)] for a, b in self.stable_intervals],
            losses=[schemas.LengthLoss(length=ell, kind=kind) for ell, kind in self.losses],
            gains=[schemas.LengthLoss(length=ell, kind=kind) for ell, kind in self.gains],
            shortest=self.shortest, static_boundary=num(self.static_boundary),
            static_boundary_ft=static_ft, static_boundary_m=static_m, static_equation=self.static_equation,
        )


def _kind(values, constant) -> str:
    """How the conditions ``values`` fail: "" (all > 0), "static", "dynamic" or "marginal" (some exactly 0)."""
    if values[constant] < 0:
        return "static"
    if any(v < 0 or math.isnan(v) for v in values):
        return "dynamic"
    return "marginal" if any(v == 0 for v in values) else ""


def _affine_root(f, lo, hi):
    """The ℓ̂ in (lo, hi) where ``f``, affine in x = 1/ℓ̂, changes sign, or None.

    Secant steps in x are exact for an affine function up to the round-off of
    ``f`` where it is evaluated; the second step evaluates it either side of
    the root, so the root has the round-off of ``f`` there.
    """
    f_lo, f_hi = f(lo), f(hi)
    if not ((f_lo > 0 > f_hi) or (f_lo < 0 < f_hi)):
        return None
    xa, fa, xb, fb = 1.0 / lo, f_lo, 1.0 / hi, f_hi
    for _ in range(2):
        x = (xa * fb - xb * fa) / (fb - fa)  # the secant's root; fa, fb of opposite signs: no cancellation
        if not x > 0:
            return None
        xa, xb = 0.5 * x, 2.0 * x
        fa, fb = f(1.0 / xa), f(1.0 / xb)
        if fa == fb:
            break
    return 1.0 / x


def _paper_roots(subsystem, p, lo, hi):
    """Sign changes of the τ̂ = 0 conditions on (lo, hi), floats only."""
    k = len(_condition_values(subsystem, p[0], 1.0, p[1], p[2], 0.0))
    roots = []
    for i in range(k):
        r = _affine_root(lambda ell, i=i: _condition_values(subsystem, p[0], ell, p[1], p[2], 0.0)[i], lo, hi)
        if r is not None:
            roots.append(r)
    return roots


def _lag_roots(subsystem, p, tau, lo, hi):
    """Every sign change of the lag conditions on a log scan of [lo, hi], each solved by brentq in log ℓ̂."""
    import numpy as np
    from scipy.optimize import brentq

    lengths = np.geomspace(lo, hi, _SCAN)
    cond = hurwitz_conditions(subsystem, p[0], lengths, p[1], p[2], tau)
    roots = []
    for k in range(cond.shape[0]):
        def fun(x, k=k):
            return float(_condition_values(subsystem, p[0], math.exp(x), p[1], p[2], tau)[k])
        sign = np.sign(cond[k])
        for i in np.nonzero(sign[:-1] * sign[1:] < 0)[0]:
            r = brentq(fun, math.log(lengths[i]), math.log(lengths[i + 1]), xtol=1e-15,
                       rtol=4 * np.finfo(float).eps, maxiter=200)
            roots.append(math.exp(r))
    return roots


def _static_boundary(subsystem, p, tau):
    m, t, b = p
    if subsystem == "lateral":
        base, eq = analytic.critical_length(m, t), EQ_LATERAL
    else:
        base, eq = analytic.critical_length_longitudinal(m, t, b), EQ_LON_B1 if b == 1 else EQ_LON
    if tau == 0:
        return float(base), eq
    if math.isinf(tau):
        return math.inf, "thrust fixed in inertial axes, τ̂ = ∞: no divergence at any length"
    return float(base) * float(analytic.static_length_factor(m, t, b, tau)), eq + EQ_LAG_FACTOR


def subsystem_critical_length(subsystem, mass_ratio, drag_weight, ballistic_ratio=1.0, thrust_lag=0.0, *,
                              length_min=LENGTH_MIN, length_limit=None) -> SubsystemCriticalLength:
    """Critical length, stable intervals and losses of one subsystem (see :func:`critical_length`)."""
    p = (float(mass_ratio), float(drag_weight), float(ballistic_ratio))
    tau = float(thrust_lag)
    hi = _limit(tau, length_limit)
    roots = _paper_roots(subsystem, p, length_min, hi) if tau == 0 else _lag_roots(subsystem, p, tau, length_min, hi)
    edges = [length_min] + sorted(set(r for r in roots if length_min < r < hi)) + [hi]
    constant = constant_term_index(subsystem, tau)
    kinds = []  # between boundaries every condition keeps its sign: decide at an interior point
    for a, b in zip(edges[:-1], edges[1:]):
        mid = math.sqrt(a * b) if math.isfinite(b) else 2.0 * a
        kinds.append(_kind([float(v) for v in _condition_values(subsystem, p[0], mid, p[1], p[2], tau)], constant))
    intervals, losses, gains = [], [], []
    for i, kind in enumerate(kinds):
        if kind == "":
            if intervals and intervals[-1][1] == edges[i]:
                intervals[-1] = (intervals[-1][0], edges[i + 1])
            else:
                intervals.append((edges[i], edges[i + 1]))
                if i > 0:
                    gains.append((edges[i], kinds[i - 1]))
        elif i > 0 and kinds[i - 1] == "":
            losses.append((edges[i], kind))
    critical = 0.0
    if intervals and intervals[0][0] == length_min:
        critical = intervals[0][1] if intervals[0][1] < hi else math.inf
    static, equation = _static_boundary(subsystem, p, tau)
    return SubsystemCriticalLength(subsystem, critical, intervals, losses, gains, kinds[0] or "stable",
                                   static, equation)


def _limit(tau, length_limit) -> float:
    """The upper end of the search: given, or exact to ∞ with the paper's law, or :data:`LENGTH_LIMIT`."""
    if length_limit is None:
        return math.inf if tau == 0 else LENGTH_LIMIT
    return float(length_limit)


def _intersect(a, b):
    """The ℓ̂ intervals in both lists (each sorted and disjoint)."""
    out = []
    for lo1, hi1 in a:
        for lo2, hi2 in b:
            lo, hi = max(lo1, lo2), min(hi1, hi2)
            if lo < hi:
                out.append((lo, hi))
    return sorted(out)


def _combine_kinds(*kinds) -> str:
    flags = {f for k in kinds for f in ("static", "dynamic") if f in k}
    if flags:
        return "+".join(f for f in ("static", "dynamic") if f in flags)
    return "marginal" if "marginal" in kinds else "stable"


#: What the governing critical length says (``CriticalLength.answer``).
ANSWERS = ("critical length", "no loss up to the searched limit", "unstable on the shortest tethers",
           "no stable tether length")


@dataclass
class CriticalLength:
    """The critical length of the vehicle and of each subsystem (:func:`critical_length`).

    Attributes
    ----------
    mass_ratio, drag_weight, ballistic_ratio, thrust_lag : float
        m̂, D/W, b, τ̂ [-].
    length_min, length_limit : float
        The ℓ̂ range searched [-] (``length_limit`` inf: exact on (0, ∞), the paper's thrust law).
    longitudinal, lateral : SubsystemCriticalLength
    ballistic_source : str
        Where b comes from, a key of :data:`slingstab.assumptions.B_SOURCES` ("given", "assumed b = 1").
    """

    mass_ratio: float
    drag_weight: float
    ballistic_ratio: float
    thrust_lag: float
    length_min: float
    length_limit: float
    longitudinal: SubsystemCriticalLength
    lateral: SubsystemCriticalLength
    ballistic_source: str = "given"

    @property
    def governing(self) -> SubsystemCriticalLength:
        """The subsystem with the shorter critical length (the lateral one on a tie, b = 1)."""
        lon, lat = self.longitudinal, self.lateral
        return lon if longitudinal_governs(lat.critical_length, lon.critical_length) else lat

    @property
    def subsystems(self) -> list:
        """Both subsystems, the governing one first."""
        gov = self.governing
        return [gov, self.lateral if gov is self.longitudinal else self.longitudinal]

    @property
    def critical_length(self) -> float:
        """Longest ℓ̂c such that every shorter tether is stable, vehicle as a whole [-] (0: none; inf: no loss)."""
        return self.governing.critical_length

    @property
    def stable_intervals(self) -> list:
        """The ℓ̂ intervals where both subsystems are stable."""
        return _intersect(self.longitudinal.stable_intervals, self.lateral.stable_intervals)

    @property
    def shortest(self) -> str:
        """Verdict on the shortest tether: "stable" or how it is unstable."""
        return _combine_kinds(self.longitudinal.shortest, self.lateral.shortest)

    @property
    def loss(self) -> str:
        """How stability is lost at the governing critical length ("" when it is not lost: 0 or inf)."""
        gov = self.governing
        return gov.losses[0][1] if gov.losses and 0 < gov.critical_length < math.inf else ""

    @property
    def search_equation(self) -> str:
        """How the stable intervals were found (exact sign changes at τ̂ = 0, else brentq) and over which ℓ̂."""
        if self.thrust_lag == 0 and math.isinf(self.length_limit):
            return EQ_PAPER_SCAN
        how = EQ_PAPER_SCAN if self.thrust_lag == 0 else EQ_LAG_SCAN
        return f"{how}, ℓ̂ from {self.length_min:g} to {self.length_limit:g}"

    @property
    def answer(self) -> str:
        """One of :data:`ANSWERS`."""
        if not self.stable_intervals:
            return "no stable tether length"
        if self.critical_length == 0:
            return "unstable on the shortest tethers"
        return "no loss up to the searched limit" if math.isinf(self.critical_length) else "critical length"

    def words(self) -> str:
        """The answer in words; never a safe length where there is none."""
        limit = "" if math.isinf(self.length_limit) else f" up to the searched limit ℓ̂ = {self.length_limit:g}"
        answer = self.answer
        if answer == "no stable tether length":
            return f"no stable tether length: unstable ({self.shortest}) at every length{limit}"
        if answer == "unstable on the shortest tethers":
            ivs = ", ".join(f"[{a:.4g}, {b:.4g}]" for a, b in self.stable_intervals)
            return (f"no safe tether length: unstable ({self.shortest}) on the shortest tethers; "
                    f"stable only for ℓ̂ in {ivs}")
        if answer == "no loss up to the searched limit":
            return f"no loss of stability{limit}: every tether up to it is stable"
        return (f"every tether shorter than ℓ̂ = {self.critical_length:.4g} is stable; "
                f"stability is lost there ({self.loss}, {self.governing.subsystem})")

    def to_dict(self) -> dict:
        """``slingstab critical-length --json``'s document for these nondimensional numbers (JSON-ready)."""
        import json

        from . import report

        return json.loads(report.critical_length_document(self).dump())

    def __str__(self) -> str:
        """``slingstab critical-length``'s text for these nondimensional numbers."""
        from . import report

        return report.critical_length_text(report.critical_length_document(self))


def critical_length(mass_ratio, drag_weight, ballistic_ratio=None, thrust_lag=0.0, *,
                    length_limit=None) -> CriticalLength:
    """The longest tether ℓ̂c such that every shorter one is stable, for any thrust lag.

    Parameters
    ----------
    mass_ratio : float
        m̂ = m/M [-].
    drag_weight : float
        Load D/W = tan θe > 0 [-].
    ballistic_ratio : float, optional
        b = (K_H/M)/(K_L/m) [-]; default 1, the paper's, reported as assumed (as the command line
        reports it without ``--ballistic-ratio``).
    thrust_lag : float
        τ̂ = τ g/v ≥ 0 [-], inf allowed.  At τ̂ = 0 the static boundaries are
        Eq. (13) (lateral, and longitudinal for b = 1) and the b ≠ 1 boundary.
    length_limit : float, optional
        Longest ℓ̂ searched [-]; default ∞ (exact) with τ̂ = 0, :data:`LENGTH_LIMIT` with a lag.

    Returns
    -------
    CriticalLength
        ``.critical_length`` (governing; 0 when even the shortest tether is
        unstable, inf when stable up to the limit), ``.governing``,
        ``.longitudinal`` and ``.lateral`` with their stable intervals, losses
        and closed-form static boundaries.

    Examples
    --------
    >>> import slingstab
    >>> r = slingstab.critical_length(46.6 / 620, 1.54)          # the CH-54, ℓ̂c = 11.1
    >>> round(r.critical_length, 2), r.governing.subsystem, r.loss
    (11.08, 'lateral', 'static')
    >>> slingstab.critical_length(2.0, 1.0).words()              # m̂ > 1: Eq. (16) fails at every length
    'no stable tether length: unstable (dynamic) at every length'
    """
    from .assumptions import ballistic_source

    source = ballistic_source(ballistic_ratio)
    ballistic_ratio = 1.0 if ballistic_ratio is None else ballistic_ratio
    for name, value in (("mass_ratio", mass_ratio), ("drag_weight", drag_weight),
                        ("ballistic_ratio", ballistic_ratio), ("thrust_lag", thrust_lag)):
        domain.check(name, value, name)
    if float(drag_weight) == 0:
        from .errors import InputError

        raise InputError("D/W = 0 (Case II) has no critical length: the pendulum is neutrally stable at any length")
    tau = float(thrust_lag) + 0.0
    hi = _limit(tau, length_limit)
    if not (LENGTH_MIN < hi <= math.inf) or math.isnan(hi):
        from .errors import InputError

        raise InputError(f"length_limit must be above the ℓ̂ domain floor {LENGTH_MIN:g} (got {hi:g})")
    subs = {s: subsystem_critical_length(s, mass_ratio, drag_weight, ballistic_ratio, tau, length_limit=hi)
            for s in SUBSYSTEMS}
    return CriticalLength(float(mass_ratio), float(drag_weight), float(ballistic_ratio), tau, LENGTH_MIN, hi,
                          subs["longitudinal"], subs["lateral"], source)


@dataclass
class LagCurves:
    """Governing critical length against τ̂, one curve per m̂ (chart data).

    Attributes
    ----------
    thrust_lag : ndarray, shape (n,)
    mass_ratio : ndarray, shape (k,)
    drag_weight, ballistic_ratio, length_limit : float
    critical_length : ndarray, shape (k, n)
        Governing ℓ̂c (0: no safe length; inf: stable up to ``length_limit``).
    kind : ndarray of str, shape (k, n)
        How stability is lost there ("static", "dynamic", or "" for none).
    governed_by : ndarray of str, shape (k, n)
    static_boundary : ndarray, shape (k, n)
        The governing subsystem's closed-form static boundary (lag factor included).
    """

    thrust_lag: object
    mass_ratio: object
    drag_weight: float
    ballistic_ratio: float
    length_limit: float
    critical_length: object
    kind: object
    governed_by: object
    static_boundary: object = None


def critical_length_vs_lag(mass_ratio, drag_weight, ballistic_ratio, thrust_lag, *,
                           length_limit=1e6) -> LagCurves:
    """:func:`critical_length` over τ̂ for each m̂ (the governing subsystem at each point)."""
    import numpy as np

    ms = np.atleast_1d(np.asarray(mass_ratio, dtype=float))
    taus = np.atleast_1d(np.asarray(thrust_lag, dtype=float))
    crit = np.empty((ms.size, taus.size))
    static = np.empty(crit.shape)
    kind = np.empty(crit.shape, dtype=object)
    gov = np.empty(crit.shape, dtype=object)
    for i, m in enumerate(ms):
        for j, tau in enumerate(taus):
            r = critical_length(m, drag_weight, ballistic_ratio, tau, length_limit=length_limit)
            crit[i, j] = r.critical_length
            kind[i, j] = r.loss
            gov[i, j] = r.governing.subsystem
            static[i, j] = min(r.longitudinal.static_boundary, r.lateral.static_boundary)
    return LagCurves(taus, ms, float(drag_weight), float(ballistic_ratio), float(length_limit), crit, kind, gov,
                     static)


@dataclass
class DragCurves:
    """Critical lengths against D/W, one curve per (m̂, b, τ̂) (Fig. 3; chart data).

    Attributes
    ----------
    drag_weight : ndarray, shape (n,)
    mass_ratio, ballistic_ratio, thrust_lag : ndarray, shape (k,)
        Parameters of each curve.
    critical_length, lateral, longitudinal : ndarray, shape (k, n)
        Governing, lateral and longitudinal ℓ̂c (0: none; inf: no loss up to the limit).
    lateral_static, longitudinal_static : ndarray, shape (k, n)
        The closed-form static boundaries (Eqs. 13, 17; the b ≠ 1 boundary; lag factor).
    lateral_kind, longitudinal_kind : ndarray of str, shape (k, n)
        How each subsystem's stability is lost at its ℓ̂c ("" where it is 0 or inf).
    governed_by : ndarray of str, shape (k, n)
    """

    drag_weight: object
    mass_ratio: object
    ballistic_ratio: object
    thrust_lag: object
    critical_length: object
    lateral: object
    longitudinal: object
    lateral_static: object
    longitudinal_static: object
    lateral_kind: object
    longitudinal_kind: object
    governed_by: object


def critical_length_vs_drag(drag_weight, mass_ratio=0.5, ballistic_ratio=1.0, thrust_lag=0.0, *,
                            length_limit=1e6) -> DragCurves:
    """:func:`critical_length` against D/W for every combination of the given m̂, b and τ̂ values."""
    import itertools

    import numpy as np

    t = np.atleast_1d(np.asarray(drag_weight, dtype=float))
    combos = list(itertools.product(*(np.atleast_1d(np.asarray(v, dtype=float)).tolist()
                                      for v in (mass_ratio, ballistic_ratio, thrust_lag))))
    shape = (len(combos), t.size)
    out = {k: np.empty(shape) for k in ("critical_length", "lateral", "longitudinal", "lateral_static",
                                         "longitudinal_static")}
    out.update({k: np.empty(shape, dtype=object) for k in ("lateral_kind", "longitudinal_kind", "governed_by")})
    for i, (m, b, tau) in enumerate(combos):
        limit = math.inf if tau == 0 else length_limit
        for j, dw in enumerate(t.tolist()):
            r = critical_length(m, dw, b, tau, length_limit=limit)
            out["critical_length"][i, j] = r.critical_length
            out["governed_by"][i, j] = r.governing.subsystem
            for s in (r.lateral, r.longitudinal):
                out[s.subsystem][i, j] = s.critical_length
                out[f"{s.subsystem}_static"][i, j] = s.static_boundary
                out[f"{s.subsystem}_kind"][i, j] = s.losses[0][1] if s.losses and 0 < s.critical_length < math.inf \
                    else ""
    m, b, tau = (np.array([c[k] for c in combos]) for k in range(3))
    return DragCurves(t, m, b, tau, **out)
