"""Equilibrium, nondimensionalization and the linear system matrices.

Cliff & Bailey (1975) scale every quantity with the helicopter mass ``M``,
the equilibrium airspeed ``v`` and gravity ``g``: unit length ``v**2/g``,
unit time ``v/g``, unit force ``M g``.  In these units the linearized motion
depends on four numbers only:

* ``mass_ratio``      m̂ = m/M
* ``length``          ℓ̂ = ℓ g / v²
* ``drag_weight``     D/W = tan θe, the load's drag-to-weight ratio (Eq. 3)
* ``ballistic_ratio`` b = (K_H/M) / (K_L/m)

Every function here broadcasts over arrays of any shape, and nothing here
knows about units: dimensional inputs are turned into these four numbers by
:func:`nondimensionalize` (plain SI floats, from :mod:`slingstab.scaling`,
which needs no numpy) after :mod:`slingstab.units` has parsed them.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import analytic
from .analytic import trig

# The scaling (SI floats -> the four numbers) needs no numpy and lives in slingstab.scaling; it is part of
# this module's API as before.
from .scaling import (  # noqa: F401
    SEA_LEVEL_DENSITY,
    STANDARD_GRAVITY,
    Nondimensional,
    drag_constant,
    nondimensionalize,
)


def _broadcast(mass_ratio, length, drag_weight, ballistic_ratio):
    return np.broadcast_arrays(
        np.asarray(mass_ratio, dtype=float),
        np.asarray(length, dtype=float),
        np.asarray(drag_weight, dtype=float),
        np.asarray(ballistic_ratio, dtype=float),
    )


def trail_angle(drag_weight):
    """Equilibrium polar angle of the tether from the vertical, Eq. (3).

    Parameters
    ----------
    drag_weight : array_like
        Load drag-to-weight ratio D/W [-].

    Returns
    -------
    theta_e : ndarray
        tan θe = D/W, θe in [rad].
    """
    return np.arctan(np.asarray(drag_weight, dtype=float))


def _trig(drag_weight):
    """sin θe, cos θe, tan θe computed from D/W without arctan round trips (always arrays)."""
    return trig(np.asarray(drag_weight, dtype=float))


@dataclass(frozen=True)
class Equilibrium:
    """Steady level flight, Eqs. (1)-(3), in the paper's units (M g, v, g).

    Attributes
    ----------
    theta : float
        Tether angle from the vertical θe [rad].
    thrust_tangential : float
        F_t / (M g) = (K_H + K_L) v² / (M g), Eq. (1) [-].
    thrust_normal : float
        F_n / (M g) = 1 + m̂, Eq. (2) [-].
    tension : float
        Tether tension / (M g) = m̂ / cos θe [-].
    load_drag : float
        K_L v² / (M g) = m̂ D/W [-].
    helicopter_drag : float
        K_H v² / (M g) = b D/W [-].
    """

    theta: float
    thrust_tangential: float
    thrust_normal: float
    tension: float
    load_drag: float
    helicopter_drag: float


def equilibrium(mass_ratio, drag_weight, ballistic_ratio=1.0) -> Equilibrium:
    """Steady level-flight equilibrium, Eqs. (1)-(3), nondimensional.

    Parameters
    ----------
    mass_ratio : float
        m̂ = m/M [-].
    drag_weight : float
        D/W = tan θe [-].
    ballistic_ratio : float
        b = (K_H/M)/(K_L/m) [-].
    """
    sin, cos, tan = _trig(drag_weight)
    kl = mass_ratio * tan
    kh = ballistic_ratio * tan
    return Equilibrium(
        theta=float(np.arctan(tan)),
        thrust_tangential=float(kh + kl),
        thrust_normal=float(1.0 + mass_ratio),
        tension=float(mass_ratio / cos),
        load_drag=float(kl),
        helicopter_drag=float(kh),
    )


def longitudinal_matrix(mass_ratio, length, drag_weight, ballistic_ratio=1.0):
    """Longitudinal system matrix A for x = [u, γ, q, δ], ẋ = A x.

    Derived from Eqs. (4), (5), (8), (10) of Cliff & Bailey, read with the
    errata (K_L in Eq. 4; γ̇ and ℓ(1+cos²θe)q in Eq. 8).  The matrix printed
    in the paper is garbled and is not used.

    Parameters
    ----------
    mass_ratio, length, drag_weight, ballistic_ratio : array_like
        m̂, ℓ̂, D/W, b [-], broadcast against each other.

    Returns
    -------
    A : ndarray, shape (..., 4, 4)
        In units of g/v (time) with u = Δv/v, angles [rad].
    """
    m, l, t, b = _broadcast(mass_ratio, length, drag_weight, ballistic_ratio)
    s, c, t = _trig(t)
    A = np.zeros(m.shape + (4, 4))
    opm = 1.0 + m
    A[..., 0, 0] = -2.0 * t * (b + m * (s * s + b * c * c)) / opm
    A[..., 0, 1] = -opm
    A[..., 0, 2] = l * m * s**3 / opm
    A[..., 0, 3] = -m
    A[..., 1, 0] = 2.0 * m * (b - 1.0) * s * s / opm
    A[..., 1, 1] = m * t
    A[..., 1, 2] = l * m * s * s * c / opm
    A[..., 1, 3] = m * t
    A[..., 2, 0] = 2.0 * (1.0 - b) * s / l
    A[..., 2, 1] = -opm / (l * c)
    A[..., 2, 2] = -t * (1.0 + c * c)
    A[..., 2, 3] = -opm / (l * c)
    A[..., 3, 2] = 1.0
    return A


def lateral_matrix(mass_ratio, length, drag_weight, ballistic_ratio=1.0):
    """Lateral/directional system matrix A for x = [φ, r, ε], ẋ = A x.

    From Eqs. (6), (7), (9); independent of the ballistic ratio b, which is
    accepted only so that both subsystems take the same arguments.

    Returns
    -------
    A : ndarray, shape (..., 3, 3)
    """
    m, l, t, b = _broadcast(mass_ratio, length, drag_weight, ballistic_ratio)
    s, c, t = _trig(t)
    A = np.zeros(m.shape + (3, 3))
    k = (1.0 + m) / (l * c)
    A[..., 0, 0] = m * t
    A[..., 0, 2] = -m * t
    A[..., 1, 0] = k
    A[..., 1, 1] = -t
    A[..., 1, 2] = -k
    A[..., 2, 1] = 1.0
    return A


def longitudinal_rigid_mode(mass_ratio, drag_weight, ballistic_ratio=1.0):
    """Null vector of the longitudinal matrix: the structural zero eigenvalue.

    Speeding up by u while descending at γ = -2 D/W (b+m̂)/(1+m̂) u is again a
    steady flight, with the load trailing at δ = 2 D/W (m̂+cos²θe+b sin²θe)/(1+m̂) u.
    (The paper prints δ = -2 tan θe for b = 1; that sign does not satisfy
    its own matrix.)

    Returns
    -------
    v0 : ndarray, shape (..., 4)
        [1, γ/u, 0, δ/u].
    """
    m = np.asarray(mass_ratio, dtype=float)
    b = np.asarray(ballistic_ratio, dtype=float)
    s, c, t = _trig(drag_weight)
    m, b, s, c, t = np.broadcast_arrays(m, b, s, c, t)
    v0 = np.zeros(m.shape + (4,))
    v0[..., 0] = 1.0
    v0[..., 1] = -2.0 * t * (b + m) / (1.0 + m)
    v0[..., 3] = 2.0 * t * (m + c * c + b * s * s) / (1.0 + m)
    return v0


def lateral_rigid_mode(shape=()):
    """Null vector of the lateral matrix: a rigid heading change [1, 0, 1]."""
    v0 = np.zeros(tuple(shape) + (3,))
    v0[..., 0] = 1.0
    v0[..., 2] = 1.0
    return v0


def deflate(A, v0):
    """Remove the known zero eigenvalue of A with null vector v0 exactly.

    With T = [v0, e2, …, en] (v0[0] = 1), T⁻¹ A T has a zero first column, so
    its trailing block carries the other n-1 eigenvalues.  No tolerance is
    involved: the structural zero is never computed, so round-off cannot turn
    it into a spurious growth rate.

    Parameters
    ----------
    A : ndarray, shape (..., n, n)
    v0 : ndarray, shape (..., n)
        Null vector with v0[..., 0] == 1.

    Returns
    -------
    B : ndarray, shape (..., n-1, n-1)
    """
    return A[..., 1:, 1:] - v0[..., 1:, None] * A[..., None, 0, 1:]


def longitudinal_coefficients(mass_ratio, length, drag_weight, ballistic_ratio=1.0):
    """Deflated longitudinal characteristic polynomial s³ + a₂ s² + a₁ s + a₀.

    det(sI - A) = s (s³ + a₂ s² + a₁ s + a₀) for every parameter set.  For
    b = 1 the cubic factors as (s + 2 tan θe)(s² + p s + q), the corrected
    form of Eq. (11), see :func:`slingstab.analytic.case1_quadratic`.

    Returns
    -------
    a2, a1, a0 : ndarray
        Coefficients [-] (time unit v/g).
    """
    m, l, t, b = _broadcast(mass_ratio, length, drag_weight, ballistic_ratio)
    return analytic.longitudinal_coefficients(m, l, t, b)


def lateral_coefficients(mass_ratio, length, drag_weight, ballistic_ratio=1.0):
    """Deflated lateral characteristic polynomial s² + c₁ s + c₀, Eq. (15).

    Returns
    -------
    c1, c0 : ndarray
        c₁ = tan θe (1 - m̂),  c₀ = (1+m̂)/(ℓ̂ cos θe) - m̂ tan² θe.
    """
    m, l, t, b = _broadcast(mass_ratio, length, drag_weight, ballistic_ratio)
    return analytic.lateral_coefficients(m, l, t)


# --------------------------------------------------------------------------
# Thrust lag (not in the paper): the thrust axes follow the flight path with
# a first-order lag, dγ_T/dt = (γ - γ_T)/τ̂, dψ_T/dt = (ψ - ψ_T)/τ̂.
# --------------------------------------------------------------------------
def lag_rate(thrust_lag):
    """κ = 1/τ̂ [g/v]: 0 for τ̂ = inf (thrust fixed in inertial axes), inf for τ̂ = 0 (the paper)."""
    tau = np.asarray(thrust_lag, dtype=float)
    with np.errstate(divide="ignore"):
        return 1.0 / tau


def thrust_rotation_response(mass_ratio, length, drag_weight, ballistic_ratio=1.0):
    """State derivatives per radian of thrust rotation relative to the flight path.

    Rotating the trim thrust (F_t, F_n) = ((b+m̂) D/W, 1+m̂) by Δ = γ_T - γ in
    pitch adds ΔF = Δ (-F_n e_t + F_t e_n) on the helicopter; the tether
    tension changes by -m̂/(1+m̂) e_r·ΔF.  By Δψ = ψ_T - ψ in heading it adds
    ΔF = Δψ F_t e_o and leaves the tension unchanged.

    Returns
    -------
    B_lon : ndarray, shape (..., 4)
        d[u̇, γ̇, q̇, δ̇]/dΔ [g/v per rad].
    B_lat : ndarray, shape (..., 3)
        d[φ̇, ṙ, ε̇]/dΔψ [g/v per rad].
    """
    m, l, t, b = _broadcast(mass_ratio, length, drag_weight, ballistic_ratio)
    s, c, t = _trig(t)
    opm = 1.0 + m
    B_lon = np.zeros(m.shape + (4,))
    B_lon[..., 0] = -opm + m * s * s * (1.0 - b) / opm
    B_lon[..., 1] = (b + m) * t + m * s * c * (1.0 - b) / opm
    B_lon[..., 2] = -(opm * c * c + (b + m) * s * s) / (l * c)
    B_lat = np.zeros(m.shape + (3,))
    B_lat[..., 0] = (b + m) * t
    B_lat[..., 1] = (b + m) / (l * c)
    return B_lon, B_lat


def _with_lag(A, B, col, thrust_lag):
    """Append the lag state to A: thrust rotation (x_T - x[col]) and its lag law, broadcast over τ̂."""
    kappa = lag_rate(thrust_lag)
    A = np.broadcast_to(A, np.broadcast_shapes(A.shape, kappa.shape + (1, 1)))
    B, kappa = np.broadcast_to(B, A.shape[:-1]), np.broadcast_to(kappa, A.shape[:-2])
    n = A.shape[-1]
    out = np.zeros(A.shape[:-2] + (n + 1, n + 1))
    out[..., :n, :n] = A
    out[..., :n, col] -= B
    out[..., :n, n] = B
    out[..., n, col] = kappa
    out[..., n, n] = -kappa
    return out


def longitudinal_matrix_lag(mass_ratio, length, drag_weight, ballistic_ratio=1.0, thrust_lag=np.inf):
    """Longitudinal matrix with a thrust lag, x = [u, γ, q, δ, γ_T].

    γ_T is the thrust pitch in inertial axes: gravity breaks the symmetry in
    pitch, so γ itself stays a state and the lag adds one.  The structural
    zero (rigid speed/descent change with the thrust aligned,
    :func:`longitudinal_rigid_mode_lag`) remains for every τ̂, so four
    non-structural eigenvalues.  For τ̂ = inf the last row vanishes: γ_T is a
    constant and the deflated system is exactly the 4-state model with thrust
    fixed in inertial axes.  τ̂ = 0 is :func:`longitudinal_matrix` (no extra
    state; not this function).

    Parameters
    ----------
    mass_ratio, length, drag_weight, ballistic_ratio : array_like
        m̂, ℓ̂, D/W, b [-].
    thrust_lag : array_like
        τ̂ = τ g/v > 0 [-], inf allowed.

    Returns
    -------
    A : ndarray, shape (..., 5, 5)
    """
    A = longitudinal_matrix(mass_ratio, length, drag_weight, ballistic_ratio)
    B = thrust_rotation_response(mass_ratio, length, drag_weight, ballistic_ratio)[0]
    return _with_lag(A, B, 1, thrust_lag)


def lateral_matrix_lag(mass_ratio, length, drag_weight, ballistic_ratio=1.0, thrust_lag=np.inf):
    """Lateral matrix with a thrust lag, x = [φ, r, ε, ψ_T] (φ: the paper's heading ψ).

    Only differences of headings matter (rotating everything about the
    vertical is a symmetry), so the fewest exact states are the three
    relative ones [r, ε - φ, ψ_T - φ].  They are kept in inertial form here so
    that τ̂ = 0 stays the paper's [φ, r, ε]: the rigid rotation
    [1, 0, 1, 1] (:func:`lateral_rigid_mode_lag`) is the structural zero for
    every τ̂, and :func:`deflate` with it yields exactly the relative-angle
    system.  For τ̂ = inf the last row vanishes (ψ_T constant).

    Returns
    -------
    A : ndarray, shape (..., 4, 4)
    """
    L = lateral_matrix(mass_ratio, length, drag_weight, ballistic_ratio)
    B = thrust_rotation_response(mass_ratio, length, drag_weight, ballistic_ratio)[1]
    return _with_lag(L, B, 0, thrust_lag)


def longitudinal_rigid_mode_lag(mass_ratio, drag_weight, ballistic_ratio=1.0):
    """Null vector of :func:`longitudinal_matrix_lag`: the rigid mode with γ_T = γ, shape (..., 5)."""
    v0 = longitudinal_rigid_mode(mass_ratio, drag_weight, ballistic_ratio)
    return np.concatenate([v0, v0[..., 1:2]], axis=-1)


def lateral_rigid_mode_lag(shape=()):
    """Null vector of :func:`lateral_matrix_lag`: rigid rotation [1, 0, 1, 1]."""
    v0 = np.ones(tuple(shape) + (4,))
    v0[..., 1] = 0.0
    return v0


def inertial_thrust_coefficients(mass_ratio, length, drag_weight, ballistic_ratio=1.0):
    """Characteristic polynomials with thrust fixed in inertial axes (τ̂ = inf).

    Longitudinal: det(sI - A∞), A∞ = A - B eγᵀ (:func:`thrust_rotation_response`),
    derived symbolically (sympy, sums of principal minors) and checked
    against ``numpy.poly`` in the tests; with w² = (1+m̂)/(ℓ̂ cos θe), t = tan θe,
    c = cos θe:

        s⁴ + e₃s³ + e₂s² + e₁s + e₀,
        e₃ = t [b (m̂(1+c²) + 3) + c² + 3m̂ + 1] / (1+m̂),
        e₂ = t² [2(b² + m̂) + 3b(1+m̂)(1+c²)] / (1+m̂) + w²,
        e₁ = (b+m̂) [2b t³ (1+c²)/(1+m̂) + 3t/(ℓ̂ c)],
        e₀ = 2 (b+m̂)² t² / ((1+m̂) ℓ̂ c).

    Lateral: s³ + (1+b) t s² + (b t² + w²) s + (b+m̂) t/(ℓ̂ c); its Hurwitz
    determinant t [(1+b) b t² + (1+b m̂)/(ℓ̂ c)] is positive, so the lateral
    set is stable for every parameter set.  Every term summed is positive,
    so each coefficient is its own round-off scale.

    Returns
    -------
    lon : tuple of 4 ndarrays
        e₃, e₂, e₁, e₀.
    lat : tuple of 3 ndarrays
        The lateral cubic's s², s¹, s⁰ coefficients.
    """
    m, l, t, b = _broadcast(mass_ratio, length, drag_weight, ballistic_ratio)
    s, c, t = _trig(t)
    opm = 1.0 + m
    c2 = c * c
    t2 = t * t
    lc = l * c
    w2 = opm / lc
    bm = b + m
    lon = (
        t * (b * (m * (1.0 + c2) + 3.0) + c2 + 3.0 * m + 1.0) / opm,
        t2 * (2.0 * (b * b + m) + 3.0 * b * opm * (1.0 + c2)) / opm + w2,
        bm * (2.0 * b * t2 * t * (1.0 + c2) / opm + 3.0 * t / lc),
        2.0 * bm * bm * t2 / (opm * lc),
    )
    lat = (t * (1.0 + b), b * t2 + w2, t * bm / lc)
    return lon, lat


def lag_coefficients(mass_ratio, length, drag_weight, ballistic_ratio=1.0, thrust_lag=np.inf):
    """Deflated characteristic polynomials with a thrust lag τ̂ > 0.

    With κ = 1/τ̂ the Schur complement of the lag state and the matrix
    determinant lemma give, for both subsystems,

        P(s) = Q∞(s) + κ C(s),

    Q∞ the polynomial with thrust fixed in inertial axes
    (:func:`inertial_thrust_coefficients`), C the paper's deflated polynomial
    (:func:`longitudinal_coefficients`, :func:`lateral_coefficients`):
    a quartic s⁴ + a₃s³ + a₂s² + a₁s + a₀ and a cubic s³ + c₂s² + c₁s + c₀.
    P/κ → C as τ̂ → 0 and P = Q∞ at τ̂ = inf.

    Returns
    -------
    lon : tuple (a3, a2, a1, a0)
    lat : tuple (c2, c1, c0)
    """
    m, l, t, b, tau = np.broadcast_arrays(*_broadcast(mass_ratio, length, drag_weight, ballistic_ratio),
                                          np.asarray(thrust_lag, dtype=float))
    k = lag_rate(tau)
    (e3, e2, e1, e0), (q2, q1, q0) = inertial_thrust_coefficients(m, l, t, b)
    a2, a1, a0 = longitudinal_coefficients(m, l, t, b)
    c1, c0 = lateral_coefficients(m, l, t, b)
    return (e3 + k, e2 + k * a2, e1 + k * a1, e0 + k * a0), (q2 + k, q1 + k * c1, q0 + k * c0)
