"""Compiled grid classifier (numba): the fast path of the sweep engine.

Same closed-form tests as :func:`slingstab.stability.hurwitz_verdicts`, but

* on a tensor grid the work is hoisted: everything except the pendulum
  stiffness w² = (1+m̂)/(ℓ̂ cos θe) depends on (D/W, b, m̂) only, so the
  inner loop over ℓ̂ costs a handful of flops per point;
* no temporaries: one pass, two ``uint8`` verdicts written per point;
* the outer loop runs on all cores (``numba.prange``).

numba is imported only when this module is, i.e. for large sweeps; without
numba, :func:`available` is False and the sweep falls back to numpy.
"""
from __future__ import annotations

import math

import numpy as np

try:
    import numba
except ImportError:  # pragma: no cover - exercised only where numba is missing
    numba = None

_ROUNDOFF = 64.0 * np.finfo(float).eps
STATIC, DYNAMIC, MARGINAL = 1, 2, 4


def available() -> bool:
    """True if numba could be imported, so the compiled classifier can run (else the sweep uses numpy)."""
    return numba is not None


def _njit(*args, **kwargs):
    if numba is None:
        return (lambda f: f) if not args or not callable(args[0]) else args[0]
    return numba.njit(*args, cache=True, error_model="numpy", **kwargs)


@_njit(inline="always")
def _sign(x, tol):
    return 1 if x > tol else (-1 if x < -tol else 0)


@_njit(inline="always")
def _quadratic(c1, c0, tol1, tol0):
    s1 = _sign(c1, tol1)
    s0 = _sign(c0, tol0)
    cplx = c1 * c1 < 4.0 * c0
    static = (not cplx) and (s0 < 0 or s1 < 0)
    dynamic = cplx and s1 < 0
    code = (STATIC if static else 0) | (DYNAMIC if dynamic else 0)
    if code == 0 and (s0 == 0 or (cplx and s1 == 0)):
        code = MARGINAL
    return code


@_njit(inline="always")
def _cubic(a2, a1, a0, tol2, tol1, tol0):
    s0 = _sign(a0, tol0)
    h = a2 * a1 - a0
    sh = _sign(h, abs(a2) * tol1 + abs(a1) * tol2 + tol0)
    disc = 18.0 * a2 * a1 * a0 - 4.0 * a2 * a2 * a2 * a0 + a2 * a2 * a1 * a1 - 4.0 * a1 * a1 * a1 - 27.0 * a0 * a0
    cplx = disc < 0.0
    real_pos = (not cplx) and (_sign(a2, tol2) < 0 or _sign(a1, tol1) < 0)
    static = s0 < 0 or (real_pos and s0 != 0) or ((not cplx) and s0 == 0 and real_pos)
    dynamic = cplx and sh < 0
    code = (STATIC if static else 0) | (DYNAMIC if dynamic else 0)
    if code == 0 and (s0 == 0 or (cplx and sh == 0)):
        code = MARGINAL
    return code


@_njit(inline="always")
def _changes5(v0, v1, v2, v3, v4):
    """Sign changes in a sequence, zeros skipped (Sturm / Routh counting)."""
    count = 0
    last = 0.0
    for v in (v0, v1, v2, v3, v4):
        if v != 0.0 and v == v:
            if last != 0.0 and (v > 0.0) != (last > 0.0):
                count += 1
            last = v
    return count


@_njit(inline="always")
def _positive_real_roots4(a3, a2, a1, a0):
    """Sturm count of the real roots in (0, ∞) of s⁴ + a₃s³ + a₂s² + a₁s + a₀."""
    # p1 = p' = 4s³ + 3a₃s² + 2a₂s + a₁;  p2 = -rem(p0, p1)
    q0, q1, q2, q3 = 4.0, 3.0 * a3, 2.0 * a2, a1
    f = 1.0 / q0
    r1, r2, r3 = a3 - f * q1, a2 - f * q2, a1 - f * q3
    f = r1 / q0
    p20, p21, p22 = -(r2 - f * q1), -(r3 - f * q2), -(a0 - f * q3)
    # p3 = -rem(p1, p2)
    f = q0 / p20
    r1, r2, r3 = q1 - f * p21, q2 - f * p22, q3
    f = r1 / p20
    p30, p31 = -(r2 - f * p21), -(r3 - f * p22)
    # p4 = -rem(p2, p3)
    f = p20 / p30
    r1, r2 = p21 - f * p31, p22
    f = r1 / p30
    p40 = -(r2 - f * p31)
    at_zero = _changes5(a0, a1, p22, p31, p40)
    at_inf = _changes5(1.0, q0, p20, p30, p40)
    return at_zero - at_inf


@_njit
def _companion_dynamic(a3, a2, a1, a0):
    """A complex pair with Re > 0 among the companion matrix's eigenvalues (rare, degenerate points)."""
    comp = np.zeros((4, 4))
    comp[0, 0], comp[0, 1], comp[0, 2], comp[0, 3] = -a3, -a2, -a1, -a0
    comp[1, 0] = comp[2, 1] = comp[3, 2] = 1.0
    eigs = np.linalg.eigvals(comp.astype(np.complex128))
    scale = max(1.0, abs(a3), abs(a2), abs(a1), abs(a0))
    for e in eigs:
        if e.real > _ROUNDOFF * scale and e.imag != 0.0:
            return True
    return False


@_njit(inline="always")
def _quartic(a3, a2, a1, a0, tol3, tol2, tol1, tol0):
    """Same tests as :func:`slingstab.stability.quartic_verdict`, one point."""
    R = _ROUNDOFF
    h2 = a3 * a2 - a1
    t2 = abs(a3) * tol2 + abs(a2) * tol3 + tol1 + R * (abs(a3 * a2) + abs(a1))
    h3 = a1 * h2 - a3 * a3 * a0
    t3 = abs(a1) * t2 + abs(h2) * tol1 + 2.0 * abs(a3 * a0) * tol3 + a3 * a3 * tol0 + R * (abs(a1 * h2) + abs(a3 * a3 * a0))
    s1, s2, s3, s0 = _sign(a3, tol3), _sign(h2, t2), _sign(h3, t3), _sign(a0, tol0)
    col = (1, s1, s2 * s1, s3 * s2, s0)
    rhp = 0
    for i in range(4):
        if col[i] * col[i + 1] < 0:
            rhp += 1
    # Sturm only where Routh leaves the kind open (0 or 1 roots with Re > 0 are real)
    degenerate = s1 == 0 or s2 == 0 or s3 == 0 or s0 == 0
    real_pos = rhp if rhp < 2 and not degenerate else _positive_real_roots4(a3, a2, a1, a0)
    static = (real_pos > 0 and s0 != 0) or s0 < 0
    dynamic = (not degenerate) and rhp > real_pos
    if degenerate and s0 != 0:  # a zero in Routh's column: the companion's eigenvalues decide the pairs
        dynamic = _companion_dynamic(a3, a2, a1, a0)
    code = (STATIC if static else 0) | (DYNAMIC if dynamic else 0)
    if code == 0 and (s0 == 0 or s3 == 0):
        code = MARGINAL
    return code


@_njit(inline="always")
def _combine(lon, lat):
    unstable = (lon | lat) & (STATIC | DYNAMIC)
    return unstable if unstable != 0 else (lon | lat) & MARGINAL


@_njit(inline="always")
def _paper_row(t, b, m):
    """ℓ̂-independent parts of the paper's deflated polynomials and bands at one (D/W, b, m̂).

    Returns (k, a₂, k₁, g₀, k₀, tol₂, t₁, c₁, tol_c₁, m̂t²): w² = k/ℓ̂, a₁ = w² + k₁,
    a₀ = g₀((b+m̂)w² - k₀), c₀ = w² - m̂t² (see :func:`_grid_body`).
    """
    R = _ROUNDOFF
    c = 1.0 / math.sqrt(1.0 + t * t)
    s = t * c
    s2, c2, t2 = s * s, c * c, t * t
    opm = 1.0 + m
    return (opm / c,
            2.0 * t * (b + m * (s2 + b * c2)) / opm - m * t + t * (1.0 + c2),
            (s2 * (4.0 * b * opm - 2.0 * b * t2 * (m - 1.0) - m * (3.0 - t2)) - 3.0 * m * m * t2) / opm,
            2.0 * t / opm,
            m * s2 * (1.0 + b * t2) + m * m * t2,
            R * (2.0 * t * (b + m * (s2 + b * c2)) / opm + m * t + t * (1.0 + c2)),
            (s2 * (4.0 * b * opm + 2.0 * b * t2 * abs(m - 1.0) + m * (3.0 + t2)) + 3.0 * m * m * t2) / opm,
            t * (1.0 - m),
            R * t * (1.0 + m),
            m * t2)


def _grid_body(m_ax, l_ax, t_ax, b_ax, lon, lat, both):
    """lon, lat, both: (nt, nb, nm, nl) uint8, filled in place."""
    nt, nb, nm, nl = t_ax.size, b_ax.size, m_ax.size, l_ax.size
    R = _ROUNDOFF
    inv_l = 1.0 / l_ax
    for job in numba.prange(nt * nb * nm) if numba is not None else range(nt * nb * nm):
        it = job // (nb * nm)
        ib = (job // nm) % nb
        im = job % nm
        t, b, m = t_ax[it], b_ax[ib], m_ax[im]
        k, a2, k1, g0, k0, tol2, t1, c1, tolc1, mt2 = _paper_row(t, b, m)
        for il in range(nl):
            w2 = k * inv_l[il]
            a1 = w2 + k1
            a0 = g0 * ((b + m) * w2 - k0)
            vlon = _cubic(a2, a1, a0, tol2, R * (w2 + t1), R * g0 * ((b + m) * w2 + k0))
            vlat = _quadratic(c1, w2 - mt2, tolc1, R * (w2 + mt2))
            lon[it, ib, im, il] = vlon
            lat[it, ib, im, il] = vlat
            both[it, ib, im, il] = _combine(vlon, vlat)


def _grid_lag_body(m_ax, l_ax, t_ax, b_ax, kappa, lon, lat, both):
    """As :func:`_grid_body` with a thrust lag, κ = 1/τ̂ ≥ 0: P = Q∞ + κC (quartic, cubic)."""
    nt, nb, nm, nl = t_ax.size, b_ax.size, m_ax.size, l_ax.size
    R = _ROUNDOFF
    inv_l = 1.0 / l_ax
    for job in numba.prange(nt * nb * nm) if numba is not None else range(nt * nb * nm):
        it = job // (nb * nm)
        ib = (job // nm) % nb
        im = job % nm
        t, b, m = t_ax[it], b_ax[ib], m_ax[im]
        k, a2, k1, g0, k0, tol2, t1, c1, tolc1, mt2 = _paper_row(t, b, m)  # the paper's cubic and bands
        c = 1.0 / math.sqrt(1.0 + t * t)
        t2, c2, opm, bm = t * t, c * c, 1.0 + m, b + m
        # Q∞ (model.inertial_thrust_coefficients), ℓ̂-independent parts
        e3 = t * (b * (m * (1.0 + c2) + 3.0) + c2 + 3.0 * m + 1.0) / opm
        e2c = t2 * (2.0 * (b * b + m) + 3.0 * b * opm * (1.0 + c2)) / opm
        e1c = bm * 2.0 * b * t2 * t * (1.0 + c2) / opm
        e1l = bm * 3.0 * t / c
        e0l = 2.0 * bm * bm * t2 / (opm * c)
        q2 = t * (1.0 + b)
        q1c = b * t2
        q0l = t * bm / c
        for il in range(nl):
            il_ = inv_l[il]
            w2 = k * il_
            a1 = w2 + k1
            a0 = g0 * ((b + m) * w2 - k0)
            e2 = e2c + w2
            e1 = e1c + e1l * il_
            e0 = e0l * il_
            vlon = _quartic(e3 + kappa, e2 + kappa * a2, e1 + kappa * a1, e0 + kappa * a0,
                            R * (e3 + kappa), R * e2 + kappa * tol2, R * e1 + kappa * R * (w2 + t1),
                            R * e0 + kappa * R * g0 * ((b + m) * w2 + k0))
            c0 = w2 - mt2
            q1 = q1c + w2
            q0 = q0l * il_
            vlat = _cubic(q2 + kappa, q1 + kappa * c1, q0 + kappa * c0,
                          R * (q2 + kappa), R * q1 + kappa * tolc1, R * q0 + kappa * R * (w2 + mt2))
            lon[it, ib, im, il] = vlon
            lat[it, ib, im, il] = vlat
            both[it, ib, im, il] = _combine(vlon, vlat)


if numba is not None:
    _grid = numba.njit(parallel=True, cache=True, error_model="numpy")(_grid_body)
    _grid_lag = numba.njit(parallel=True, cache=True, error_model="numpy")(_grid_lag_body)


def classify_grid(mass_ratio, length, drag_weight, ballistic_ratio, out=None, thrust_lag=0.0):
    """Verdicts on the tensor grid of four 1-D axes, at one thrust lag τ̂.

    Parameters
    ----------
    mass_ratio, length, drag_weight, ballistic_ratio : array_like, 1-D
        Axis values of m̂, ℓ̂, D/W, b [-] (length-1 axes for fixed values).
    out : tuple of three uint8 arrays, shape (n_D/W, n_b, n_m̂, n_ℓ̂), optional
        Where to write (longitudinal, lateral, combined): lets a sweep fill
        one D/W slice at a time.
    thrust_lag : float
        τ̂ ≥ 0 [-], inf allowed; 0 (default) is the paper's kernel, unchanged.

    Returns
    -------
    longitudinal, lateral, combined : ndarray of uint8, shape (n_m̂, n_ℓ̂, n_D/W, n_b)
        Views in the argument order (stored with ℓ̂ innermost).
    """
    axes = [np.ascontiguousarray(np.atleast_1d(np.asarray(a, dtype=float))) for a in
            (mass_ratio, length, drag_weight, ballistic_ratio)]
    m, l, t, b = axes
    shape = (t.size, b.size, m.size, l.size)
    if out is None:
        out = tuple(np.empty(shape, np.uint8) for _ in range(3))
    if thrust_lag == 0:
        _grid(m, l, t, b, *out)
    else:
        _grid_lag(m, l, t, b, 1.0 / float(thrust_lag), *out)
    return tuple(a.transpose(2, 3, 0, 1) for a in out)
