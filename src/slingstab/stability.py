"""Stability engines, verdicts and modes.

A verdict is a small integer of flags, so that a whole grid classifies into
one ``uint8`` array:

* ``STATIC``   (1): a real eigenvalue > 0, the system diverges;
* ``DYNAMIC``  (2): a complex pair with Re > 0, oscillations grow;
* ``MARGINAL`` (4): nothing grows, but an eigenvalue sits on the imaginary
  axis within round-off of the data (a point on a stability boundary, or the
  undamped Case II).  Set only when neither flag above is.

The structural zero eigenvalue of each subsystem (a rigid motion, present
for every parameter set) is removed exactly before anything is decided:
the matrices are deflated with their analytic null vectors
(:func:`slingstab.model.deflate`) and the polynomials are the deflated
ones (:func:`slingstab.model.longitudinal_coefficients`).  Round-off can
therefore never turn the rigid mode into a verdict.

Two engines give the same verdicts:

* ``"eig"``: batched eigenvalues of the deflated 3×3 and 2×2 matrices;
* ``"hurwitz"``: closed-form Routh-Hurwitz and discriminant tests on the
  deflated characteristic polynomials (fast, and the default).
"""
from __future__ import annotations

import functools
import os
from dataclasses import dataclass, field

import numpy as np

from . import domain, model, schemas

STABLE, STATIC, DYNAMIC, MARGINAL = 0, 1, 2, 4
VERDICT_NAMES = {
    STABLE: "stable",
    STATIC: "static",
    DYNAMIC: "dynamic",
    STATIC | DYNAMIC: "static+dynamic",
    MARGINAL: "marginal",
}

# Width of the "on the boundary" band, in units of the round-off of the
# quantity tested.  Only points within a few ulps of a boundary are marginal.
_ROUNDOFF = 64.0 * np.finfo(float).eps


def verdict_name(code) -> np.ndarray | str:
    """The name of a verdict code, or an array of names for an array of codes.

    Parameters
    ----------
    code : int or array_like of int
        Verdict codes, 0 to 4 (:data:`STABLE`, :data:`STATIC`, :data:`DYNAMIC`, both, :data:`MARGINAL`).

    Returns
    -------
    str or ndarray of str
        ``'stable'``, ``'static'``, ``'dynamic'``, ``'static+dynamic'`` or ``'marginal'``.

    Raises
    ------
    TypeError
        Codes that are not integers.
    ValueError
        A code that no verdict has (flags are exclusive: marginal never with a growing flag).

    Examples
    --------
    >>> verdict_name(STATIC | DYNAMIC)
    'static+dynamic'
    >>> verdict_name(99)
    Traceback (most recent call last):
    ...
    ValueError: verdict code must be one of 0, 1, 2, 3, 4 (got 99)
    """
    code = np.asarray(code)
    if code.dtype.kind not in "iu":
        raise TypeError(f"verdict code must be an integer or an array of them (got {code.dtype})")
    if code.size and (code.min() < 0 or code.max() > MARGINAL):
        bad = code[(code < 0) | (code > MARGINAL)].flat[0]
        raise ValueError(f"verdict code must be one of {', '.join(map(str, VERDICT_NAMES))} (got {bad})")
    names = np.array(["stable", "static", "dynamic", "static+dynamic", "marginal"], dtype=object)
    idx = np.where(code & MARGINAL, 4, code & 3)
    return str(names[idx]) if idx.ndim == 0 else names[idx]


def instability_kinds(code) -> list[str]:
    """``["static"]``, ``["dynamic"]``, both, or ``[]`` for one verdict."""
    code = int(code)
    return [name for flag, name in ((STATIC, "static"), (DYNAMIC, "dynamic")) if code & flag]


def combine(longitudinal, lateral):
    """Verdict of the whole vehicle from its two subsystems."""
    lon = np.asarray(longitudinal, dtype=np.uint8)
    lat = np.asarray(lateral, dtype=np.uint8)
    unstable = (lon | lat) & (STATIC | DYNAMIC)
    return np.where(unstable != 0, unstable, (lon | lat) & MARGINAL).astype(np.uint8)


# --------------------------------------------------------------------------
# Eigenvalue engine
# --------------------------------------------------------------------------
def deflated_matrices(mass_ratio, length, drag_weight, ballistic_ratio=1.0):
    """Deflated longitudinal (..., 3, 3) and lateral (..., 2, 2) matrices."""
    A = model.longitudinal_matrix(mass_ratio, length, drag_weight, ballistic_ratio)
    L = model.lateral_matrix(mass_ratio, length, drag_weight, ballistic_ratio)
    v_lon = model.longitudinal_rigid_mode(mass_ratio, drag_weight, ballistic_ratio)
    v_lat = model.lateral_rigid_mode(L.shape[:-2])
    return model.deflate(A, np.broadcast_to(v_lon, A.shape[:-1])), model.deflate(L, v_lat)


def classify_eigenvalues(eigenvalues, scale) -> np.ndarray:
    """Verdict from the non-structural eigenvalues of one subsystem.

    Parameters
    ----------
    eigenvalues : ndarray, shape (..., n), complex
    scale : ndarray, shape (...)
        Magnitude of the matrix entries; sets the round-off band.
    """
    re = eigenvalues.real
    tol = _ROUNDOFF * np.asarray(scale)[..., None]
    growing = re > tol
    # LAPACK returns real eigenvalues with an exactly zero imaginary part
    static = np.any(growing & (eigenvalues.imag == 0), axis=-1)
    dynamic = np.any(growing & (eigenvalues.imag != 0), axis=-1)
    marginal = np.any(np.abs(re) <= tol, axis=-1) & ~(static | dynamic)
    return (static * STATIC | dynamic * DYNAMIC | marginal * MARGINAL).astype(np.uint8)


#: Newton steps that polish each eigenvalue on its subsystem's characteristic polynomial.
POLISH_STEPS = 4


def polish(eigenvalues, coefficients, steps=POLISH_STEPS):
    """Eigenvalues refined by Newton's method on the monic polynomial whose roots they are.

    Where the matrix entries span many decades (domain corners), LAPACK's
    eigenvalues are accurate only relative to ‖A‖ and a small root can come
    out with the wrong sign; the deflated polynomials' coefficients are
    closed forms, accurate to round-off.  A step is kept only where it lowers
    ``|P(λ)|``, so an eigenvalue that already is a root is left as it is, and a
    real eigenvalue stays real.

    Parameters
    ----------
    eigenvalues : ndarray, shape (..., n), complex
    coefficients : sequence of n array_like, shape (...)
        c₁ … cₙ of sⁿ + c₁ sⁿ⁻¹ + … + cₙ (:func:`slingstab.model.longitudinal_coefficients` and the like).

    Returns
    -------
    ndarray, shape (..., n), complex
    """
    z = np.asarray(eigenvalues, dtype=complex)
    c = [np.asarray(a, dtype=float)[..., None] for a in coefficients]

    def horner(x):
        p, dp = np.ones_like(x), np.zeros_like(x)
        for a in c:
            dp = dp * x + p
            p = p * x + a
        return p, dp

    p, dp = horner(z)
    with np.errstate(all="ignore"):
        for _ in range(steps):
            step = np.where(dp != 0, p / dp, 0)
            z_new = z - np.where(z.imag == 0, step.real, step)  # a real root's Newton step is real
            p_new, dp_new = horner(z_new)
            better = np.isfinite(z_new) & (np.abs(p_new) < np.abs(p))
            z, p, dp = np.where(better, z_new, z), np.where(better, p_new, p), np.where(better, dp_new, dp)
    return z


def _residual_ok(z, c):
    """|P(λ)| within the round-off of evaluating P at λ (Horner's bound), for each eigenvalue."""
    p, bound = np.ones_like(z), np.ones(z.shape)
    az = np.abs(z)
    for a in c:
        p = p * z + a
        bound = bound * az + np.abs(a)
    with np.errstate(invalid="ignore"):
        return np.abs(p) <= _ROUNDOFF * (len(c) + 1) * bound


def _companion(c):
    """Companion matrices (..., n, n) of the monic polynomials sⁿ + c₁ sⁿ⁻¹ + … + cₙ."""
    c = np.broadcast_arrays(*[np.asarray(a, dtype=float) for a in c])
    n = len(c)
    C = np.zeros(c[0].shape + (n, n))
    C[..., 0, :] = -np.stack(c, axis=-1)
    C[..., np.arange(1, n), np.arange(n - 1)] = 1.0
    return C


def accurate_eigenvalues(B, coefficients):
    """Eigenvalues of the deflated matrices ``B`` (..., n, n), each a root of its polynomial to round-off.

    LAPACK's eigenvalues of ``B`` are polished on the closed-form characteristic
    polynomial (:func:`polish`); where one is still not a root to within the
    round-off of evaluating the polynomial (a small root lost against entries
    many decades larger, or a complex pair returned as two real values), the
    subsystem's eigenvalues are taken from the polynomial's balanced companion
    matrix instead, polished the same way.

    Parameters
    ----------
    B : ndarray, shape (..., n, n)
    coefficients : sequence of n array_like
        The monic characteristic polynomial of ``B``, highest power omitted.
    """
    c = [np.asarray(a, dtype=float)[..., None] for a in coefficients]
    z = polish(np.linalg.eigvals(B), coefficients)
    bad = ~np.all(_residual_ok(z, c), axis=-1)
    if bad.any():
        cb = [np.broadcast_to(a[..., 0], bad.shape)[bad] for a in c]
        z[bad] = polish(np.linalg.eigvals(_companion(cb)), cb)
    return z


def eig_verdicts(mass_ratio, length, drag_weight, ballistic_ratio=1.0):
    """Verdicts by batched eigenvalues of the deflated matrices (:func:`accurate_eigenvalues`).

    Returns
    -------
    longitudinal, lateral : ndarray of uint8
    """
    B_lon, B_lat = deflated_matrices(mass_ratio, length, drag_weight, ballistic_ratio)
    c_lon = model.longitudinal_coefficients(mass_ratio, length, drag_weight, ballistic_ratio)
    c_lat = model.lateral_coefficients(mass_ratio, length, drag_weight, ballistic_ratio)
    lon = classify_eigenvalues(accurate_eigenvalues(B_lon, c_lon), np.abs(B_lon).max(axis=(-2, -1)))
    lat = classify_eigenvalues(accurate_eigenvalues(B_lat, c_lat), np.abs(B_lat).max(axis=(-2, -1)))
    return lon, lat


# --------------------------------------------------------------------------
# Closed-form (Routh-Hurwitz) engine
# --------------------------------------------------------------------------
def _sign(x, tol):
    """-1, 0 or +1, where 0 means within round-off ``tol`` of zero."""
    return np.where(x > tol, 1, np.where(x < -tol, -1, 0)).astype(np.int8)


def quadratic_verdict(c1, c0, tol1, tol0) -> np.ndarray:
    """Verdict for the roots of s² + c₁ s + c₀ (real coefficients).

    Complex roots (c₁² < 4c₀) grow iff c₁ < 0; real roots include a positive
    one iff c₀ < 0 or c₁ < 0.
    """
    s1, s0 = _sign(c1, tol1), _sign(c0, tol0)
    complex_roots = c1 * c1 < 4.0 * c0
    static = ~complex_roots & ((s0 < 0) | (s1 < 0))
    dynamic = complex_roots & (s1 < 0)
    marginal = ~(static | dynamic) & ((s0 == 0) | (complex_roots & (s1 == 0)))
    return (static * STATIC | dynamic * DYNAMIC | marginal * MARGINAL).astype(np.uint8)


def cubic_discriminant(a2, a1, a0):
    """Discriminant of s³ + a₂ s² + a₁ s + a₀: negative iff one real root and a complex pair."""
    return 18.0 * a2 * a1 * a0 - 4.0 * a2**3 * a0 + a2 * a2 * a1 * a1 - 4.0 * a1**3 - 27.0 * a0 * a0


def cubic_verdict(a2, a1, a0, tol2, tol1, tol0) -> np.ndarray:
    """Verdict for the roots of s³ + a₂ s² + a₁ s + a₀ (real coefficients).

    With one real root r and a pair α ± iβ (discriminant < 0):
    r (α² + β²) = -a₀, so r > 0 iff a₀ < 0; and a₂a₁ - a₀ = -2α ``|r + α + iβ|²``,
    so α > 0 iff the Hurwitz determinant a₂a₁ - a₀ < 0.  With three real
    roots, all are negative iff every coefficient is positive.
    """
    s0 = _sign(a0, tol0)
    hurwitz = a2 * a1 - a0
    sh = _sign(hurwitz, np.abs(a2) * tol1 + np.abs(a1) * tol2 + tol0)
    complex_roots = cubic_discriminant(a2, a1, a0) < 0
    real_positive = ~complex_roots & ((_sign(a2, tol2) < 0) | (_sign(a1, tol1) < 0))
    static = (s0 < 0) | (real_positive & (s0 != 0))
    # three real roots with a₀ ≈ 0: the other two solve s² + a₂ s + a₁
    static |= ~complex_roots & (s0 == 0) & real_positive
    dynamic = complex_roots & (sh < 0)
    marginal = ~(static | dynamic) & ((s0 == 0) | (complex_roots & (sh == 0)))
    return (static * STATIC | dynamic * DYNAMIC | marginal * MARGINAL).astype(np.uint8)


def hurwitz_verdicts(mass_ratio, length, drag_weight, ballistic_ratio=1.0):
    """Verdicts from the closed-form deflated characteristic polynomials.

    Returns
    -------
    longitudinal, lateral : ndarray of uint8
    """
    m, l, t, b = model._broadcast(mass_ratio, length, drag_weight, ballistic_ratio)
    a2, a1, a0 = model.longitudinal_coefficients(m, l, t, b)
    c1, c0 = model.lateral_coefficients(m, l, t, b)
    tol2, tol1, tol0, tolc1, tolc0 = _paper_bands(m, l, t, b)
    lon = cubic_verdict(a2, a1, a0, tol2, tol1, tol0)
    lat = quadratic_verdict(c1, c0, tolc1, tolc0)
    return lon, lat


def _paper_bands(m, l, t, b):
    """Round-off bands of a₂, a₁, a₀, c₁, c₀ from the magnitudes of the terms summed."""
    s, c, t = model._trig(t)
    opm = 1.0 + m
    w2 = opm / (l * c)
    tol2 = _ROUNDOFF * (2.0 * t * (b + m * (s * s + b * c * c)) / opm + m * t + t * (1.0 + c * c))
    tol1 = _ROUNDOFF * (w2 + (s * s * (4.0 * b * opm + 2.0 * b * t * t * np.abs(m - 1.0) + m * (3.0 + t * t)) + 3.0 * m * m * t * t) / opm)
    tol0 = _ROUNDOFF * 2.0 * t * ((b + m) * w2 + m * s * s * (1.0 + b * t * t) + m * m * t * t) / opm
    return tol2, tol1, tol0, _ROUNDOFF * t * (1.0 + m), _ROUNDOFF * (w2 + m * t * t)


ENGINES = {"hurwitz": hurwitz_verdicts, "eig": eig_verdicts}


# --------------------------------------------------------------------------
# Closed form on a tensor grid: ℓ̂-independent work hoisted, ℓ̂ in blocks
# --------------------------------------------------------------------------
#: Grid points per block of :func:`grid_verdicts`: the ~90 ufunc calls a block costs (about
#: 1 µs each) are amortized, the buffers stay in the L2/L3 caches (measured best on 2-core EPYC).
GRID_BLOCK = 32768
# 0-d operands: a ufunc converts a Python scalar on every call (half a microsecond, ~90 calls a block)
_F0, _F4, _F27, _FR = (np.asarray(x) for x in (0.0, 4.0, 27.0, _ROUNDOFF))
_U0, _U1, _U4, _U_GROWS = (np.asarray(x, dtype=np.uint8) for x in (0, 1, MARGINAL, STATIC | DYNAMIC))


def _grid_rows(m, t, b):
    """ℓ̂-independent parts of the deflated polynomials and bands, one row per (D/W, b, m̂).

    Same operations in the same order as :func:`slingstab.kernels._grid_body`
    (so the same floats); the ℓ̂ stiffness is w² = k/ℓ̂.  Shapes (n_rows, 1).
    """
    t, b, m = (x.reshape(-1, 1) for x in np.meshgrid(t, b, m, indexing="ij"))
    c = 1.0 / np.sqrt(1.0 + t * t)
    s = t * c
    s2, c2, t2 = s * s, c * c, t * t
    opm = 1.0 + m
    a2 = 2.0 * t * (b + m * (s2 + b * c2)) / opm - m * t + t * (1.0 + c2)
    g0 = 2.0 * t / opm
    c1 = t * (1.0 - m)
    R = _ROUNDOFF
    return {
        "k": opm / c, "k1": (s2 * (4.0 * b * opm - 2.0 * b * t2 * (m - 1.0) - m * (3.0 - t2)) - 3.0 * m * m * t2) / opm,
        "g0": g0, "Rg0": R * g0, "bm": b + m, "k0": m * s2 * (1.0 + b * t2) + m * m * t2, "a2": a2,
        "abs_a2": np.abs(a2), "a2_18": 18.0 * a2, "a2_4": 4.0 * a2 * a2 * a2, "a2a2": a2 * a2,
        "tol2": R * (2.0 * t * (b + m * (s2 + b * c2)) / opm + m * t + t * (1.0 + c2)),
        "t1": (s2 * (4.0 * b * opm + 2.0 * b * t2 * np.abs(m - 1.0) + m * (3.0 + t2)) + 3.0 * m * m * t2) / opm,
        "c1c1": c1 * c1, "c1c1_4": 0.25 * (c1 * c1), "quarter_exact": 4.0 * (0.25 * (c1 * c1)) == c1 * c1,
        "mt2": m * t2,
        # row-constant signs: sign(a₂, tol₂) < 0 and the lateral c₁ = tan θe (1 - m̂) against its band
        "a2neg": a2 < -(R * (2.0 * t * (b + m * (s2 + b * c2)) / opm + m * t + t * (1.0 + c2))),
        "c1neg": c1 < -(R * t * (1.0 + m)), "c1zero": ~((c1 > R * t * (1.0 + m)) | (c1 < -(R * t * (1.0 + m)))),
    }


class _GridBuffers:
    """Preallocated work arrays of one block, shape (rows, n_ℓ̂): no allocation per block."""

    FLOATS = ("w2", "a1", "bw", "a0", "tol0", "ntol", "tol1", "h", "th", "x", "y", "disc")
    BOOLS = ("p", "n", "z0", "n0", "rneg", "nh", "zh", "cplx", "st", "dy", "mg")

    def __init__(self, rows, n_l):
        for name in self.FLOATS:
            setattr(self, name, np.empty((rows, n_l)))
        for name in self.BOOLS:  # zeros: rows a pass leaves alone must still hold real booleans (0/1 bytes)
            setattr(self, name, np.zeros((rows, n_l), dtype=bool))
        self.u8 = np.empty((rows, n_l), dtype=np.uint8)
        self.u8b = np.empty((rows, n_l), dtype=np.uint8)
        self.row = np.empty(rows, dtype=bool)

    def view(self, rows):
        """The first ``rows`` rows of every buffer (the last, shorter block)."""
        out = object.__new__(_GridBuffers)
        for name in self.FLOATS + self.BOOLS + ("u8", "u8b", "row"):
            setattr(out, name, getattr(self, name)[:rows])
        return out


def _sign_into(x, tol, w, pos, neg):
    """pos = x > tol, neg = x < -tol (the kernels' ``_sign``), in place; ``w.ntol`` is scratch."""
    np.greater(x, tol, out=pos)
    np.negative(tol, out=w.ntol)
    np.less(x, w.ntol, out=neg)


def _neither_into(pos, neg, out):
    """out = not (pos or neg).

    Booleans here are combined with the logical ufuncs only: numpy 1.24's comparisons of boolean
    arrays (``==``, ``>``, ``>=``) can store bytes other than 0 and 1 (254 for True), which the
    uint8 views that assemble the codes would read as verdicts (README, "Library findings").
    """
    np.logical_or(pos, neg, out=out)
    np.logical_not(out, out=out)


def _codes_into(st, dy, mg, w, out):
    """out = STATIC·st + DYNAMIC·dy + MARGINAL·mg as uint8, where mg counts only if st, dy are both False."""
    np.logical_or(st, dy, out=w.p)
    np.logical_not(w.p, out=w.p)
    np.logical_and(mg, w.p, out=mg)  # marginal only when nothing grows
    np.add(dy.view(np.uint8), dy.view(np.uint8), out=w.u8)  # DYNAMIC = 2
    np.bitwise_or(st.view(np.uint8), w.u8, out=out)
    np.multiply(mg.view(np.uint8), _U4, out=w.u8)
    np.bitwise_or(out, w.u8, out=out)


def _grid_cubic_block(r, inv_l, w, out):
    """Longitudinal verdicts of one block (:func:`cubic_verdict` with the kernel's floats)."""
    np.multiply(r["k"], inv_l, out=w.w2)
    np.add(w.w2, r["k1"], out=w.a1)
    np.multiply(r["bm"], w.w2, out=w.bw)
    np.subtract(w.bw, r["k0"], out=w.x)
    np.multiply(r["g0"], w.x, out=w.a0)
    np.add(w.bw, r["k0"], out=w.x)
    np.multiply(r["Rg0"], w.x, out=w.tol0)
    _sign_into(w.a0, w.tol0, w, w.p, w.n0)
    _neither_into(w.p, w.n0, w.z0)  # neither > tol nor < -tol
    np.add(w.w2, r["t1"], out=w.x)
    np.multiply(_FR, w.x, out=w.tol1)
    np.negative(w.tol1, out=w.ntol)
    np.less(w.a1, w.ntol, out=w.rneg)
    np.logical_or(w.rneg, r["a2neg"], out=w.rneg)
    # Hurwitz determinant a₂a₁ - a₀ and its band |a₂|tol₁ + |a₁|tol₂ + tol₀
    np.multiply(r["a2"], w.a1, out=w.h)
    np.subtract(w.h, w.a0, out=w.h)
    np.multiply(r["abs_a2"], w.tol1, out=w.th)
    np.absolute(w.a1, out=w.x)
    np.multiply(w.x, r["tol2"], out=w.x)
    np.add(w.th, w.x, out=w.th)
    np.add(w.th, w.tol0, out=w.th)
    _sign_into(w.h, w.th, w, w.p, w.nh)
    _neither_into(w.p, w.nh, w.zh)
    _grid_complex_into(r, w)
    np.logical_not(w.cplx, out=w.st)
    np.logical_and(w.rneg, w.st, out=w.st)  # three real roots, one of a₂, a₁ < 0
    np.logical_or(w.st, w.n0, out=w.st)
    np.logical_and(w.cplx, w.nh, out=w.dy)
    np.logical_and(w.cplx, w.zh, out=w.mg)
    np.logical_or(w.mg, w.z0, out=w.mg)
    _codes_into(w.st, w.dy, w.mg, w, out)


def _grid_complex_into(r, w):
    """w.cplx = discriminant < 0, on the rows where it can matter (elsewhere left as is).

    The pair's kind decides only where a₁ or a₂ is negative or the Hurwitz
    determinant is not positive (``w.p`` = H > band on entry); on the benchmark's
    grid a quarter of the (D/W, b, m̂) rows, so those rows are gathered first.
    """
    np.logical_not(w.p, out=w.mg)
    np.logical_or(w.rneg, w.mg, out=w.mg)  # rneg or not H > band (mg is scratch here)
    np.any(w.mg, axis=1, out=w.row)
    sel = np.flatnonzero(w.row)
    if sel.size > 0.6 * w.row.size:
        _discriminant_into(r["a2_18"], r["a2_4"], r["a2a2"], w.a1, w.a0, w.x, w.y, w.disc)
        np.less(w.disc, _F0, out=w.cplx)
    elif sel.size:
        k = sel.size  # the band buffers (bw, tol0, tol1, th, h) are free by now
        a1, a0 = np.take(w.a1, sel, axis=0, out=w.bw[:k]), np.take(w.a0, sel, axis=0, out=w.tol0[:k])
        d = _discriminant_into(r["a2_18"][sel], r["a2_4"][sel], r["a2a2"][sel], a1, a0, w.tol1[:k], w.th[:k],
                               w.h[:k])
        w.cplx[sel] = d < _F0


def _discriminant_into(a2_18, a2_4, a2a2, a1, a0, x, y, d):
    """d = 18a₂a₁a₀ - 4a₂³a₀ + a₂²a₁² - 4a₁³ - 27a₀², term by term as the kernel rounds it; returns d.

    ``a2_18``, ``a2_4``, ``a2a2`` are the row constants 18a₂, 4a₂³, a₂²; x, y scratch.
    """
    np.multiply(a2_18, a1, out=d)
    np.multiply(d, a0, out=d)
    np.multiply(a2_4, a0, out=x)
    np.subtract(d, x, out=d)
    np.multiply(a2a2, a1, out=x)
    np.multiply(x, a1, out=x)
    np.add(d, x, out=d)
    np.multiply(_F4, a1, out=x)
    np.multiply(x, a1, out=x)
    np.multiply(x, a1, out=x)
    np.subtract(d, x, out=d)
    np.multiply(_F27, a0, out=y)
    np.multiply(y, a0, out=y)
    np.subtract(d, y, out=d)
    return d


def _grid_quadratic_block(r, w, out):
    """Lateral verdicts of one block (:func:`quadratic_verdict`); needs ``w.w2`` from the cubic.

    With c₁'s sign fixed per row the quadratic's verdict is short: c₁ < 0 gives
    STATIC + (complex roots), else STATIC·(c₀ < 0) + MARGINAL·(c₀ ≈ 0, or complex
    roots with c₁ ≈ 0) (complex roots need c₀ > 0).
    """
    np.subtract(w.w2, r["mt2"], out=w.a1)  # c₀ (a₁'s buffer is free now)
    np.add(w.w2, r["mt2"], out=w.x)
    np.multiply(_FR, w.x, out=w.tol0)
    _sign_into(w.a1, w.tol0, w, w.p, w.n0)
    _neither_into(w.p, w.n0, w.z0)
    if r["quarter_exact"].all():  # c₁² < 4c₀ exactly as c₁²/4 < c₀: one pass fewer
        np.less(r["c1c1_4"], w.a1, out=w.cplx)
    else:
        np.multiply(_F4, w.a1, out=w.x)
        np.less(r["c1c1"], w.x, out=w.cplx)
    np.logical_and(w.cplx, r["c1zero"], out=w.mg)
    np.logical_or(w.mg, w.z0, out=w.mg)
    np.multiply(w.mg.view(np.uint8), _U4, out=out)
    np.bitwise_or(out, w.n0.view(np.uint8), out=out)
    np.add(w.cplx.view(np.uint8), _U1, out=w.u8)  # the rows with c₁ < 0
    np.copyto(out, w.u8, where=r["c1neg"])


def _combine_into(lon, lat, w, out):
    """out = :func:`combine` (lon, lat): the growing flags, else the marginal one."""
    np.bitwise_or(lon, lat, out=out)
    np.bitwise_and(out, _U_GROWS, out=w.u8)
    np.equal(w.u8, _U0, out=w.p)
    np.multiply(w.p.view(np.uint8), _U4, out=w.u8b)  # MARGINAL where nothing grows, else 0
    np.bitwise_or(w.u8, w.u8b, out=w.u8b)
    np.bitwise_and(out, w.u8b, out=out)


def grid_verdicts(mass_ratio, length, drag_weight, ballistic_ratio=1.0, out=None, block=GRID_BLOCK, threads=1):
    """Closed-form verdicts on the tensor grid of four 1-D axes, ℓ̂-independent work hoisted.

    The numpy counterpart of :func:`slingstab.kernels.classify_grid` (τ̂ = 0):
    per (D/W, b, m̂) the polynomial parts and bands that do not depend on ℓ̂
    are computed once (:func:`_grid_rows`), then the ℓ̂-dependent tests run in
    blocks of about ``block`` points through preallocated buffers.  The floats
    are the kernel's, so the verdicts are the kernel's (and those of
    :func:`hurwitz_verdicts` on the meshgrid).

    Parameters
    ----------
    mass_ratio, length, drag_weight, ballistic_ratio : array_like, 1-D
        Axis values of m̂, ℓ̂, D/W, b [-] (length-1 axes for fixed values).
    out : tuple of three uint8 arrays, shape (n_D/W, n_b, n_m̂, n_ℓ̂), optional
        Where to write (longitudinal, lateral, combined); C-contiguous, or at least
        viewable as (rows, n_ℓ̂) without a copy (else ValueError).
    block : int
        Points per block (rounded to whole ℓ̂ rows).
    threads : int or None
        Threads sharing the blocks (numpy releases the GIL in its loops); None: one
        per core.  Default 1: a second thread was slower on this project's 2 busy
        cores.  The result does not depend on it.

    Returns
    -------
    longitudinal, lateral, combined : ndarray of uint8, shape (n_m̂, n_ℓ̂, n_D/W, n_b)
        Views in the argument order (stored with ℓ̂ innermost), as the kernel's.
    """
    m, l, t, b = (np.ascontiguousarray(np.atleast_1d(np.asarray(a, dtype=float))) for a in
                  (mass_ratio, length, drag_weight, ballistic_ratio))
    shape = (t.size, b.size, m.size, l.size)
    if out is None:
        out = tuple(np.empty(shape, np.uint8) for _ in range(3))
    flat = [a.reshape(-1, l.size) for a in out]
    if not all(np.may_share_memory(f, a) for f, a in zip(flat, out)):  # reshape copied: results would be lost
        raise ValueError("grid_verdicts: out must be viewable as (rows, n_ℓ̂) without a copy (C-contiguous)")
    rows = _grid_rows(m, t, b)
    n_rows, step = flat[0].shape[0], max(1, int(block) // l.size)
    starts = range(0, n_rows, step)
    n_threads = (os.cpu_count() or 1) if threads is None else int(threads)
    n_threads = max(1, min(len(starts), n_threads))
    job = functools.partial(_grid_blocks, rows, (1.0 / l)[None, :], flat, step)
    if n_threads == 1:
        job(starts)
    else:
        import concurrent.futures  # only with threads: the point commands import this module too

        with concurrent.futures.ThreadPoolExecutor(n_threads) as pool:
            for done in [pool.submit(job, starts[i::n_threads]) for i in range(n_threads)]:
                done.result()  # re-raises a worker's exception
    return tuple(a.transpose(2, 3, 0, 1) for a in out)


def _grid_blocks(rows, inv_l, flat, step, starts):
    """Classify the blocks of rows starting at ``starts`` (one thread's share) into ``flat``."""
    n_rows, n_l = flat[0].shape
    buffers = _GridBuffers(min(step, n_rows), n_l)
    with np.errstate(all="ignore"):  # per thread: numpy's error state is thread-local
        for start in starts:
            stop = min(start + step, n_rows)
            w = buffers if stop - start == buffers.w2.shape[0] else buffers.view(stop - start)
            r = {k: v[start:stop] for k, v in rows.items()}
            lon, lat, both = (a[start:stop] for a in flat)
            _grid_cubic_block(r, inv_l, w, lon)
            _grid_quadratic_block(r, w, lat)
            _combine_into(lon, lat, w, both)


# --------------------------------------------------------------------------
# Thrust lag τ̂ > 0: deflated quartic (longitudinal) and cubic (lateral)
# --------------------------------------------------------------------------
def deflated_matrices_lag(mass_ratio, length, drag_weight, ballistic_ratio=1.0, thrust_lag=np.inf):
    """Deflated longitudinal (..., 4, 4) and lateral (..., 3, 3) matrices with a thrust lag τ̂ > 0."""
    A = model.longitudinal_matrix_lag(mass_ratio, length, drag_weight, ballistic_ratio, thrust_lag)
    L = model.lateral_matrix_lag(mass_ratio, length, drag_weight, ballistic_ratio, thrust_lag)
    v_lon = model.longitudinal_rigid_mode_lag(mass_ratio, drag_weight, ballistic_ratio)
    v_lat = model.lateral_rigid_mode_lag(L.shape[:-2])
    return model.deflate(A, np.broadcast_to(v_lon, A.shape[:-1])), model.deflate(L, v_lat)


def _rem(P, Q):
    """Remainder of P (degree n, highest first) by Q (degree n-1), lists of arrays."""
    r = list(P)
    for k in range(2):  # quotient of degree 1: two elimination steps
        f = r[k] / Q[0]
        for j in range(len(Q)):
            r[k + j] = r[k + j] - f * Q[j]
    return r[2:]


def _sturm(coeffs):
    """Sturm sequence of a polynomial (lists of coefficient arrays, highest first)."""
    n = len(coeffs) - 1
    seq = [list(coeffs), [(n - i) * coeffs[i] for i in range(n)]]
    with np.errstate(divide="ignore", invalid="ignore"):
        while len(seq[-1]) > 1:
            seq.append([-x for x in _rem(seq[-2], seq[-1])])
    return seq


def _sign_changes(values):
    count = np.zeros(np.shape(values[0]), dtype=np.int8)
    last = np.zeros(np.shape(values[0]), dtype=np.int8)
    for v in values:
        sg = np.sign(np.nan_to_num(v)).astype(np.int8)
        count += (sg != 0) & (last != 0) & (sg != last)
        last = np.where(sg != 0, sg, last)
    return count


def positive_real_roots(coeffs):
    """Number of distinct real roots in (0, ∞) by a Sturm sequence (exact in exact arithmetic).

    Parameters
    ----------
    coeffs : list of ndarrays
        Polynomial coefficients, highest first, leading one > 0.
    """
    seq = _sturm(coeffs)
    return _sign_changes([p[-1] for p in seq]) - _sign_changes([p[0] for p in seq])


def real_roots(coeffs):
    """Number of distinct real roots (Sturm sequence from -∞ to ∞)."""
    seq = _sturm(coeffs)
    at_minus_inf = [p[0] * (-1) ** (len(p) - 1) for p in seq]
    return _sign_changes(at_minus_inf) - _sign_changes([p[0] for p in seq])


def quartic_verdict(a3, a2, a1, a0, tol3, tol2, tol1, tol0) -> np.ndarray:
    """Verdict for the roots of s⁴ + a₃s³ + a₂s² + a₁s + a₀ (real coefficients).

    Routh's theorem counts the roots with Re > 0 from the signs of the Hurwitz
    determinants H₁ = a₃, H₂ = a₃a₂ - a₁, H₃ = a₁H₂ - a₃²a₀, H₄ = a₀H₃; a Sturm
    sequence counts the real positive ones (static).  Any other root with
    Re > 0 belongs to a growing complex pair (dynamic).  A determinant within
    round-off of zero is marginal when nothing else grows (a root at 0 for
    a₀, an imaginary pair for H₃), exactly as for the cubic.
    """
    args = (a3, a2, a1, a0, tol3, tol2, tol1, tol0)
    if all(np.ndim(x) == 0 for x in args):  # one point (modes): the masked assignments below need arrays
        return _quartic_verdict(*(np.atleast_1d(x) for x in args))[0]
    return _quartic_verdict(*args)


def _quartic_verdict(a3, a2, a1, a0, tol3, tol2, tol1, tol0):
    h2 = a3 * a2 - a1
    t2 = np.abs(a3) * tol2 + np.abs(a2) * tol3 + tol1 + _ROUNDOFF * (np.abs(a3 * a2) + np.abs(a1))
    h3 = a1 * h2 - a3 * a3 * a0
    t3 = (np.abs(a1) * t2 + np.abs(h2) * tol1 + 2.0 * np.abs(a3 * a0) * tol3 + a3 * a3 * tol0
          + _ROUNDOFF * (np.abs(a1 * h2) + np.abs(a3 * a3 * a0)))
    signs = [np.ones(np.shape(a0), np.int8), _sign(a3, tol3), _sign(h2, t2), _sign(h3, t3), _sign(a0, tol0)]
    # Routh's first column: H₁, H₂/H₁, H₃/H₂, H₄/H₃ = a₀
    column = [signs[0], signs[1], signs[2] * signs[1], signs[3] * signs[2], signs[4]]
    degenerate = np.any(np.array(signs) == 0, axis=0)
    rhp = sum((column[i] * column[i + 1] < 0).astype(np.int8) for i in range(4))
    # Sturm only where Routh leaves the kind open (0 or 1 roots with Re > 0 are real)
    real_pos = rhp.copy()
    open_ = (rhp >= 2) | degenerate
    if np.any(open_):
        real_pos[open_] = positive_real_roots([np.ones(np.count_nonzero(open_)), a3[open_], a2[open_], a1[open_],
                                               a0[open_]])
    s0 = signs[4]
    static = (real_pos > 0) & (s0 != 0) | (s0 < 0)
    dynamic = ~degenerate & (rhp > real_pos)
    # a zero in Routh's column with nonzero a₀: decide the pairs from the eigenvalues of the companion
    if np.any(degenerate & (s0 != 0)):
        idx = np.nonzero(degenerate & (s0 != 0))
        comp = np.zeros(idx[0].shape + (4, 4))
        comp[:, 0, :] = -np.stack([a3[idx], a2[idx], a1[idx], a0[idx]], axis=-1)
        comp[:, 1, 0] = comp[:, 2, 1] = comp[:, 3, 2] = 1.0
        v = classify_eigenvalues(np.linalg.eigvals(comp), np.abs(comp).max(axis=(-2, -1)))
        dynamic[idx] = (v & DYNAMIC) != 0
    marginal = ~(static | dynamic) & ((s0 == 0) | (signs[3] == 0))
    return (static * STATIC | dynamic * DYNAMIC | marginal * MARGINAL).astype(np.uint8)


def hurwitz_verdicts_lag(mass_ratio, length, drag_weight, ballistic_ratio=1.0, thrust_lag=np.inf):
    """Closed-form verdicts with a thrust lag τ̂ > 0 (quartic and cubic of :func:`model.lag_coefficients`)."""
    m, l, t, b, tau = np.broadcast_arrays(*model._broadcast(mass_ratio, length, drag_weight, ballistic_ratio),
                                          np.asarray(thrust_lag, dtype=float))
    (a3, a2, a1, a0), lat = model.lag_coefficients(m, l, t, b, tau)
    k = model.lag_rate(tau)
    # bands: Q∞'s terms are all positive (own scale); κ times the paper's bands
    (e3, e2, e1, e0), (q2, q1, q0) = model.inertial_thrust_coefficients(m, l, t, b)
    tol2, tol1, tol0, tolc1, tolc0 = _paper_bands(m, l, t, b)
    R = _ROUNDOFF
    v_lon = quartic_verdict(a3, a2, a1, a0, R * (e3 + k), R * e2 + k * tol2, R * e1 + k * tol1, R * e0 + k * tol0)
    v_lat = cubic_verdict(*lat, R * (q2 + k), R * q1 + k * tolc1, R * q0 + k * tolc0)
    return v_lon, v_lat


def eig_verdicts_lag(mass_ratio, length, drag_weight, ballistic_ratio=1.0, thrust_lag=np.inf):
    """Verdicts by eigenvalues of the deflated lag matrices (τ̂ > 0)."""
    B_lon, B_lat = deflated_matrices_lag(mass_ratio, length, drag_weight, ballistic_ratio, thrust_lag)
    c_lon, c_lat = model.lag_coefficients(mass_ratio, length, drag_weight, ballistic_ratio, thrust_lag)
    lon = classify_eigenvalues(accurate_eigenvalues(B_lon, c_lon), np.abs(B_lon).max(axis=(-2, -1)))
    lat = classify_eigenvalues(accurate_eigenvalues(B_lat, c_lat), np.abs(B_lat).max(axis=(-2, -1)))
    return lon, lat


LAG_ENGINES = {"hurwitz": hurwitz_verdicts_lag, "eig": eig_verdicts_lag}


def _split_by_lag(paper, lagged, mass_ratio, length, drag_weight, ballistic_ratio, thrust_lag):
    """Evaluate ``paper`` where τ̂ = 0 and ``lagged`` where τ̂ > 0; results in the broadcast shape."""
    m, l, t, b, tau = np.broadcast_arrays(*model._broadcast(mass_ratio, length, drag_weight, ballistic_ratio),
                                          np.asarray(thrust_lag, dtype=float))
    zero = tau == 0
    if zero.all():
        return paper(m, l, t, b)
    if not zero.any():
        return lagged(m, l, t, b, tau)
    out0, out1 = paper(m[zero], l[zero], t[zero], b[zero]), lagged(*(x[~zero] for x in (m, l, t, b, tau)))
    result = []
    for r0, r1 in zip(out0, out1):
        r = np.empty(m.shape, dtype=np.result_type(r0, r1))
        r[zero], r[~zero] = r0, r1
        result.append(r)
    return tuple(result)


def verdicts(mass_ratio, length, drag_weight, ballistic_ratio=1.0, engine="hurwitz", thrust_lag=0.0):
    """Longitudinal, lateral and combined verdicts for arrays of parameters.

    Parameters
    ----------
    mass_ratio, length, drag_weight, ballistic_ratio : array_like
        m̂ > 0, ℓ̂ > 0, D/W ≥ 0, b > 0 [-], broadcast together.
    engine : {"hurwitz", "eig"}
    thrust_lag : array_like
        τ̂ = τ g/v ≥ 0 [-], inf allowed; 0 (default) is the paper, computed
        exactly as without a lag.

    Returns
    -------
    longitudinal, lateral, combined : ndarray of uint8
        Verdict codes (:func:`verdict_name` names them), in the broadcast shape.

    Raises
    ------
    TypeError
        An argument that is not real numbers, or an engine that is not a string.
    ValueError
        A value without meaning (NaN, negative, -inf, …; :func:`slingstab.domain.check_argument`), or an
        unknown engine;
        the messages are the command line's.

    Examples
    --------
    >>> lon, lat, both = verdicts(0.5, 2.0, 1.0)
    >>> verdict_name(lon), verdict_name(lat), verdict_name(both)
    ('stable', 'stable', 'stable')
    >>> verdict_name(verdicts(0.5, 5.0, 1.0)[2])      # beyond ℓ̂c = 4.24 of Eq. (13)
    'static'
    >>> verdicts(-1, 5, 1)
    Traceback (most recent call last):
    ...
    slingstab.errors.InputError: mass_ratio must be > 0 (got -1)
    """
    domain.check_choice("engine", engine, tuple(ENGINES))
    domain.check_arguments(mass_ratio=mass_ratio, length=length, drag_weight=drag_weight,
                           ballistic_ratio=ballistic_ratio, thrust_lag=thrust_lag)
    if np.all(np.asarray(thrust_lag) == 0):
        lon, lat = ENGINES[engine](mass_ratio, length, drag_weight, ballistic_ratio)
    else:
        lon, lat = _split_by_lag(ENGINES[engine], LAG_ENGINES[engine], mass_ratio, length, drag_weight,
                                 ballistic_ratio, thrust_lag)
    return lon, lat, combine(lon, lat)


def growth_rate(mass_ratio, length, drag_weight, ballistic_ratio=1.0, subsystem="both", thrust_lag=0.0):
    """Largest real part of the non-structural eigenvalues [g/v].

    Parameters
    ----------
    mass_ratio, length, drag_weight, ballistic_ratio : array_like
        m̂, ℓ̂, D/W, b [-], broadcast together.
    subsystem : {"longitudinal", "lateral", "both"}
    thrust_lag : array_like
        τ̂ ≥ 0 [-].

    Raises
    ------
    TypeError, ValueError
        As :func:`verdicts`.
    """
    domain.check_choice("subsystem", subsystem, ("longitudinal", "lateral", "both"))
    domain.check_arguments(mass_ratio=mass_ratio, length=length, drag_weight=drag_weight,
                           ballistic_ratio=ballistic_ratio, thrust_lag=thrust_lag)
    if np.all(np.asarray(thrust_lag) == 0):
        B_lon, B_lat = deflated_matrices(mass_ratio, length, drag_weight, ballistic_ratio)
    else:
        def rates(*args):
            return tuple(np.linalg.eigvals(B).real.max(axis=-1) for B in args)
        lon, lat = _split_by_lag(lambda *p: rates(*deflated_matrices(*p)), lambda *p: rates(*deflated_matrices_lag(*p)),
                                 mass_ratio, length, drag_weight, ballistic_ratio, thrust_lag)
        if subsystem == "longitudinal":
            return lon
        return lat if subsystem == "lateral" else np.maximum(lon, lat)
    rates = []
    if subsystem in ("longitudinal", "both"):
        rates.append(np.linalg.eigvals(B_lon).real.max(axis=-1))
    if subsystem in ("lateral", "both"):
        rates.append(np.linalg.eigvals(B_lat).real.max(axis=-1))
    return np.maximum.reduce(rates) if len(rates) > 1 else rates[0]


# --------------------------------------------------------------------------
# Modes: a damp()-style description of one parameter point
# --------------------------------------------------------------------------
@dataclass
class Mode:
    """One eigenvalue with its interpretation (times in the chosen unit).

    Its JSON form is :class:`slingstab.schemas.Eigenvalue` (:meth:`to_record`), which describes
    each field.

    Attributes
    ----------
    eigenvalue : complex
        [1/time].
    name : str
        Physical interpretation ("speed mode", "pendulum mode", ...).
    shape : ndarray, complex
        Eigenvector scaled so its largest component is 1.
    structural : bool
        True for the rigid-motion zero eigenvalue.
    """

    eigenvalue: complex
    name: str
    shape: np.ndarray
    structural: bool = False

    @property
    def natural_frequency(self) -> float:
        """``|λ|`` [rad/time]."""
        return float(abs(self.eigenvalue))

    @property
    def damping_ratio(self) -> float:
        """``-Re λ / |λ|`` [-]; NaN for λ = 0."""
        w = self.natural_frequency
        return float(-self.eigenvalue.real / w) if w > 0 else float("nan")

    @property
    def period(self) -> float:
        """``2π / |Im λ|`` [time]; inf for a real eigenvalue."""
        im = abs(self.eigenvalue.imag)
        return float(2 * np.pi / im) if im > 0 else float("inf")

    @property
    def time_to_double(self) -> float:
        """ln 2 / Re λ for Re λ > 0 [time], else NaN."""
        re = self.eigenvalue.real
        return float(np.log(2) / re) if re > 0 else float("nan")

    @property
    def time_to_half(self) -> float:
        """ln 2 / -Re λ for Re λ < 0 [time], else NaN."""
        re = self.eigenvalue.real
        return float(-np.log(2) / re) if re < 0 else float("nan")

    def to_record(self, states) -> schemas.Eigenvalue:
        """The mode as its JSON record (undefined numbers, NaN or ∞, as None); ``states`` names the shape's components."""
        num = schemas.num
        lam = self.eigenvalue
        return schemas.Eigenvalue(
            real=float(lam.real), imag=float(lam.imag), mode=self.name, structural=self.structural,
            damping_ratio=num(self.damping_ratio), natural_frequency=self.natural_frequency,
            period=num(self.period), time_to_double=num(self.time_to_double), time_to_half=num(self.time_to_half),
            shape={s: schemas.Complex.of(c) for s, c in zip(states, self.shape)},
        )


#: States that are rates: with a time unit of ``time_scale`` seconds they scale by 1/time_scale.
RATE_STATES = {"q", "r"}


@dataclass
class SubsystemModes:
    """All modes of one subsystem, its state names and its verdict.

    The computed form (numpy arrays, :class:`Mode` objects, an integer verdict code); its JSON
    form is :class:`slingstab.schemas.SubsystemModes` (:meth:`to_record`, :meth:`to_dict`), whose
    fields carry the descriptions.

    Attributes
    ----------
    states : tuple of str
        The state vector (meanings: :data:`slingstab.schemas.STATE_MEANINGS`).
    modes : list of Mode
        The structural zero first, then the others by decreasing real part.
    verdict : int
        Verdict code (:func:`verdict_name` gives the record's ``verdict``).
    matrix : ndarray, shape (n, n)
        The record's ``matrix`` as an array [1/time].
    """

    states: tuple[str, ...]
    modes: list[Mode]
    verdict: int
    matrix: np.ndarray = field(repr=False)

    @property
    def stable(self) -> bool:
        """True when nothing grows and nothing is marginal."""
        return self.verdict == STABLE

    @property
    def instability(self) -> list[str]:
        """``["static"]``, ``["dynamic"]``, both, or ``[]``."""
        return instability_kinds(self.verdict)

    @property
    def eigenvalues(self) -> np.ndarray:
        """The modes' eigenvalues, structural zero first [1/time], complex."""
        return np.array([m.eigenvalue for m in self.modes], dtype=complex)

    def to_record(self, matrix: bool = False) -> schemas.SubsystemModes:
        """The subsystem as its JSON record, in its own time unit (``matrix``: with the state matrix).

        Eigenvalues, frequencies and the rate components of the mode shapes (q, r) are per v/g as
        :func:`modes` gives them, per second after :meth:`in_time_unit` (v/g [s]).
        """
        return schemas.SubsystemModes(
            states=list(self.states), eigenvalues=[m.to_record(self.states) for m in self.modes],
            stable=self.stable, instability=self.instability, verdict=verdict_name(self.verdict),
            matrix=[[float(a) for a in row] for row in self.matrix] if matrix else None,
        )

    def to_dict(self, matrix: bool = False) -> dict:
        """:meth:`to_record` as the plain dict of the ``modes --json`` document's ``longitudinal``/``lateral``."""
        return schemas.to_dict(self.to_record(matrix))

    def in_time_unit(self, time_scale: float) -> SubsystemModes:
        """The same modes with time in units of ``time_scale`` [s] (v/g for seconds; 1 keeps v/g).

        Eigenvalues and the state matrix are divided by ``time_scale``; the rate components
        (q, r) of each shape too, before it is scaled again to a largest component of 1.
        """
        modes = [Mode(m.eigenvalue / time_scale, m.name, self._shape_in_unit(m.shape, time_scale), m.structural)
                 for m in self.modes]
        d = np.array([1.0 / time_scale if s in RATE_STATES else 1.0 for s in self.states])
        A = np.asarray(self.matrix, dtype=float)
        return SubsystemModes(self.states, modes, self.verdict, A * d[:, None] / d[None, :] / time_scale)

    def _shape_in_unit(self, shape, time_scale):
        """A shape with its rate components divided by ``time_scale``, scaled to a largest component of 1."""
        scaled = [c / time_scale if s in RATE_STATES else c for s, c in zip(self.states, shape)]
        k = max(range(len(scaled)), key=lambda i: abs(scaled[i]))  # the first of equals
        return np.array([c / scaled[k] for c in scaled])


def _normalize(vec):
    k = np.argmax(np.abs(vec))
    return vec / vec[k]


def _eigenvector(A, lam):
    """Null vector of (A - λI) by SVD: robust for one eigenvalue at a time."""
    n = A.shape[0]
    _, _, vh = np.linalg.svd(A - lam * np.eye(n))
    return _normalize(vh[-1].conj())


#: The motions a mode shape can be made of, per subsystem: (state, what it moves).  Rates (q, r) follow
#: their angles (q = dδ/dt, r = dε/dt) and are not compared.
MODE_GROUPS = {
    "longitudinal": (("u", "speed"), ("gamma", "flight-path"), ("delta", "pendulum"), ("gamma_T", "thrust")),
    "lateral": (("phi", "heading"), ("epsilon", "pendulum"), ("psi_T", "thrust")),
}


def _dominant(shape, states, kind) -> str:
    """The motion a mode shape moves most (:data:`MODE_GROUPS`)."""
    return max(((abs(shape[states.index(st)]), label) for st, label in MODE_GROUPS[kind] if st in states))[1]


def _name_modes(eigs, shapes, states, kind):
    """Name the non-structural modes of a subsystem from their eigenvalues and shapes.

    A complex pair is the pendulum swing, a growing real mode the pendulum's static divergence
    (beyond a static boundary the tether trails away) unless the thrust axes dominate it.  A decaying
    real mode dominated by the thrust axes (γ_T, ψ_T) is the thrust realignment (≈ -1/τ̂), one
    dominated by γ or φ alone the flight-path or heading mode (τ̂ = ∞: both at -1); of the other
    longitudinal ones the most speed-like is the speed mode (exactly -2 tan θe with shape
    [1, 0, 0, 0] when b = 1); the rest are pendulum subsidences.
    """
    prefix = "pendulum" if kind == "longitudinal" else "lateral pendulum"
    dominant = [_dominant(shape, states, kind) for shape in shapes]
    names = [None] * len(eigs)
    for i, lam in enumerate(eigs):
        if lam.imag != 0:
            names[i] = f"{prefix} oscillation"
        elif dominant[i] == "thrust":
            names[i] = "thrust realignment" if lam.real <= 0 else "thrust-axis divergence"
        elif lam.real > 0:
            names[i] = f"{prefix} divergence"
        elif dominant[i] in ("flight-path", "heading"):
            names[i] = f"{dominant[i]} mode"
    rest = [i for i, n in enumerate(names) if n is None]
    speed = None
    if kind == "longitudinal" and rest:
        speed = max(rest, key=lambda i: abs(shapes[i][states.index("u")]) / np.linalg.norm(shapes[i]))
    for i in rest:
        names[i] = "speed mode" if i == speed else f"{prefix} subsidence"
    return names


def _subsystem_modes(A, B, coefficients, v0, verdict, states, kind, rigid_name):
    eigs = accurate_eigenvalues(B, coefficients)
    eigs = eigs[np.lexsort((-eigs.imag, -eigs.real))]
    shapes = [_eigenvector(A, lam) for lam in eigs]
    names = _name_modes(eigs, shapes, states, kind)
    modes = [Mode(0j, rigid_name, _normalize(v0.astype(complex)), structural=True)]
    modes += [Mode(complex(lam), name, shape) for lam, name, shape in zip(eigs, names, shapes)]
    return SubsystemModes(states=states, modes=modes, verdict=int(verdict), matrix=A)


def modes(mass_ratio, length, drag_weight, ballistic_ratio=1.0, thrust_lag=0.0):
    """Modes of both subsystems at one parameter point (paper's time unit v/g).

    With a thrust lag τ̂ > 0 the states gain the thrust axes γ_T and ψ_T
    (``gamma_T``, ``psi_T``); at τ̂ = inf they are constants.

    Returns
    -------
    longitudinal, lateral : SubsystemModes
    """
    p = (float(mass_ratio), float(length), float(drag_weight), float(ballistic_ratio))
    tau = float(thrust_lag)
    if tau == 0:
        A = model.longitudinal_matrix(*p)
        L = model.lateral_matrix(*p)
        v_lon = model.longitudinal_rigid_mode(p[0], p[2], p[3])
        v_lat = model.lateral_rigid_mode()
        lon_v, lat_v = hurwitz_verdicts(*p)
        c_lon, c_lat = model.longitudinal_coefficients(*p), model.lateral_coefficients(*p)
        lon_states, lat_states = ("u", "gamma", "q", "delta"), ("phi", "r", "epsilon")
    else:
        A = model.longitudinal_matrix_lag(*p, tau)
        L = model.lateral_matrix_lag(*p, tau)
        v_lon = model.longitudinal_rigid_mode_lag(p[0], p[2], p[3])
        v_lat = model.lateral_rigid_mode_lag()
        lon_v, lat_v = hurwitz_verdicts_lag(*p, tau)
        c_lon, c_lat = model.lag_coefficients(*p, tau)
        lon_states, lat_states = ("u", "gamma", "q", "delta", "gamma_T"), ("phi", "r", "epsilon", "psi_T")
    lon = _subsystem_modes(
        A, model.deflate(A, v_lon), c_lon, v_lon, lon_v, lon_states, "longitudinal",
        "rigid speed/descent mode",
    )
    lat = _subsystem_modes(
        L, model.deflate(L, v_lat), c_lat, v_lat, lat_v, lat_states, "lateral",
        "heading (rigid rotation)",
    )
    return lon, lat
