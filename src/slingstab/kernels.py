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
def _combine(lon, lat):
    unstable = (lon | lat) & (STATIC | DYNAMIC)
    return unstable if unstable != 0 else (lon | lat) & MARGINAL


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
        c = 1.0 / math.sqrt(1.0 + t * t)
        s = t * c
        s2, c2, t2 = s * s, c * c, t * t
        opm = 1.0 + m
        k = opm / c  # w² = k / ℓ̂
        a2 = 2.0 * t * (b + m * (s2 + b * c2)) / opm - m * t + t * (1.0 + c2)
        k1 = (s2 * (4.0 * b * opm - 2.0 * b * t2 * (m - 1.0) - m * (3.0 - t2)) - 3.0 * m * m * t2) / opm
        g0 = 2.0 * t / opm
        k0 = m * s2 * (1.0 + b * t2) + m * m * t2
        tol2 = R * (2.0 * t * (b + m * (s2 + b * c2)) / opm + m * t + t * (1.0 + c2))
        t1 = (s2 * (4.0 * b * opm + 2.0 * b * t2 * abs(m - 1.0) + m * (3.0 + t2)) + 3.0 * m * m * t2) / opm
        c1 = t * (1.0 - m)
        tolc1 = R * t * (1.0 + m)
        mt2 = m * t2
        for il in range(nl):
            w2 = k * inv_l[il]
            a1 = w2 + k1
            a0 = g0 * ((b + m) * w2 - k0)
            vlon = _cubic(a2, a1, a0, tol2, R * (w2 + t1), R * g0 * ((b + m) * w2 + k0))
            vlat = _quadratic(c1, w2 - mt2, tolc1, R * (w2 + mt2))
            lon[it, ib, im, il] = vlon
            lat[it, ib, im, il] = vlat
            both[it, ib, im, il] = _combine(vlon, vlat)


if numba is not None:
    _grid = numba.njit(parallel=True, cache=True, error_model="numpy")(_grid_body)


def classify_grid(mass_ratio, length, drag_weight, ballistic_ratio, out=None):
    """Verdicts on the tensor grid of four 1-D axes.

    Parameters
    ----------
    mass_ratio, length, drag_weight, ballistic_ratio : array_like, 1-D
        Axis values of m̂, ℓ̂, D/W, b [-] (length-1 axes for fixed values).
    out : tuple of three uint8 arrays, shape (n_D/W, n_b, n_m̂, n_ℓ̂), optional
        Where to write (longitudinal, lateral, combined): lets a sweep fill
        one D/W slice at a time.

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
    _grid(m, l, t, b, *out)
    return tuple(a.transpose(2, 3, 0, 1) for a in out)
