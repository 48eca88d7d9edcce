"""First-principles nonlinear model: two point masses on a rigid tether.

This module does not use the paper's equations of motion.  It applies
Newton's second law to the helicopter and to the load in 3-D inertial axes
(x forward, y right, z down), with

* square-law drag on each body along its own velocity, no wind,
* thrust of fixed components (F_t, F_n, 0) in the helicopter's flight-path
  axes (e_t along the velocity, e_n up in the vertical plane), or, with a
  thrust lag τ > 0, in axes of pitch γ_T and heading ψ_T that lag the flight
  path's: dγ_T/dt = (γ − γ_T)/τ, dψ_T/dt = (ψ − ψ_T)/τ (τ = inf: thrust fixed
  in inertial axes),
* the tether as a holonomic constraint ``|r_L - r_H| = ℓ`` whose tension is
  solved from the constraint's second derivative,

and writes the result in the minimal coordinates
``[v, γ, φ, θ, λ, θ̇, λ̇]`` (helicopter speed, flight-path and heading angles,
tether polar and azimuth angles and their rates), plus ``[γ_T, ψ_T]`` when
the thrust lags (:data:`LAG_STATE`; φ is the paper's name for the heading ψ).  Linearizing it at the
equilibrium by complex-step differentiation gives an independent check of
:func:`slingstab.model.longitudinal_matrix` and
:func:`slingstab.model.lateral_matrix`; :func:`rhs` is also what the time
simulation integrates.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from types import SimpleNamespace

import numpy as np

#: Names of the minimal state vector.
STATE = ("v", "gamma", "phi", "theta", "lambda", "theta_dot", "lambda_dot")
#: Extra states with a thrust lag: pitch and heading of the thrust axes.
LAG_STATE = ("gamma_T", "psi_T")

# Rows of the 7-state Jacobian in the order [u, γ, q, δ | φ, r, ε].
_LONGITUDINAL = [0, 1, 5, 3]
_LATERAL = [2, 6, 4]
# ... and with the lag states: [u, γ, q, δ, γ_T | φ, r, ε, ψ_T]
_LONGITUDINAL_LAG = [0, 1, 5, 3, 7]
_LATERAL_LAG = [2, 6, 4, 8]


@dataclass(frozen=True)
class SlungLoad:
    """Physical constants of the two-body system (any consistent units).

    Attributes
    ----------
    helicopter_mass, load_mass : float
        M, m [mass].
    tether_length : float
        ℓ [length].
    helicopter_drag, load_drag : float
        K_H, K_L: drag = ``K |V| V`` [mass/length].
    thrust_tangential, thrust_normal : float
        F_t, F_n: constant thrust components in flight-path axes [force].
    gravity : float
        g [length/time²].
    thrust_lag : float
        τ: time constant of the thrust axes following the flight path [time];
        0 = the paper (thrust in flight-path axes, 7 states), inf = thrust
        fixed in inertial axes (the lag states stay constant).
    """

    helicopter_mass: float
    load_mass: float
    tether_length: float
    helicopter_drag: float
    load_drag: float
    thrust_tangential: float
    thrust_normal: float
    gravity: float = 1.0
    thrust_lag: float = 0.0

    @property
    def lagged(self) -> bool:
        """True when the state carries the thrust axes [γ_T, ψ_T] (τ > 0)."""
        return self.thrust_lag > 0

    @cached_property
    def _coefficients(self) -> SimpleNamespace:
        """Constants of :func:`_model`, computed once per system."""
        M, m = self.helicopter_mass, self.load_mass
        return SimpleNamespace(
            helicopter_mass=M, load_mass=m, tether_length=self.tether_length,
            helicopter_drag=self.helicopter_drag, load_drag=self.load_drag,
            thrust_tangential=self.thrust_tangential, thrust_normal=self.thrust_normal,
            weight=M * self.gravity, load_weight=m * self.gravity,
            tension_factor=1.0 / (self.tether_length * (1.0 / m + 1.0 / M)),
            lag_rate=1.0 / self.thrust_lag if self.lagged else 0.0,  # 0 for τ = inf: thrust fixed in inertial axes
        )

    @classmethod
    def from_parameters(cls, mass_ratio, length, drag_weight, ballistic_ratio=1.0, thrust_lag=0.0) -> SlungLoad:
        """The system in the paper's units (M = g = v_e = 1), trimmed by Eqs. (1)-(3).

        ``thrust_lag`` is τ̂ = τ g / v [-] (time unit v/g).
        """
        t = float(drag_weight)
        k_load = mass_ratio * t
        k_heli = ballistic_ratio * t
        return cls(
            helicopter_mass=1.0,
            load_mass=float(mass_ratio),
            tether_length=float(length),
            helicopter_drag=float(k_heli),
            load_drag=float(k_load),
            thrust_tangential=k_heli + k_load,
            thrust_normal=1.0 + mass_ratio,
            gravity=1.0,
            thrust_lag=float(thrust_lag),
        )

    def trim_state(self, speed=1.0) -> np.ndarray:
        """Equilibrium ``[v, γ, φ, θ, λ, θ̇, λ̇]``: level flight, load trailing (λ = π).

        With a thrust lag, ``[γ_T, ψ_T] = [0, 0]`` are appended (thrust aligned).
        """
        theta = np.arctan(self.load_drag * speed**2 / (self.load_mass * self.gravity))
        y = [speed, 0.0, 0.0, theta, np.pi, 0.0, 0.0]
        return np.array(y + [0.0, 0.0] if self.lagged else y)


def _frames(lib, gamma, phi, theta, lam):
    """Unit vectors (e_t, e_n, e_o, e_r, e_θ, e_λ) as 3-tuples, and (cos γ, sin θ, cos θ)."""
    cg, sg, cp, sp = lib.cos(gamma), lib.sin(gamma), lib.cos(phi), lib.sin(phi)
    ct, st, cl, sl = lib.cos(theta), lib.sin(theta), lib.cos(lam), lib.sin(lam)
    e_t = (cg * cp, cg * sp, -sg)
    e_n = (-sg * cp, -sg * sp, -cg)  # up, normal to the path in the vertical plane
    e_o = (-sp, cp, 0.0)
    e_r = (st * cl, st * sl, ct)  # helicopter -> load
    e_th = (ct * cl, ct * sl, -st)
    e_la = (-sl, cl, 0.0)
    return (e_t, e_n, e_o, e_r, e_th, e_la), (cg, st, ct)


def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _model(sys, y, lib):
    """The model's equations on scalars: the one formula source of :func:`forces` and :func:`rhs`.

    ``y`` is a sequence of floats (``lib`` = :mod:`math`, the fast path) or
    of numpy scalars, possibly complex (``lib`` = numpy: complex step, and
    inf/NaN instead of exceptions where the state leaves the model's range).
    Vectors are 3-tuples in inertial axes (x forward, y right, z down).

    Returns
    -------
    a_heli, a_load : tuple
        Inertial accelerations [length/time²].
    tension : scalar
        [force].
    frames : tuple
        (e_t, e_n, e_o, e_r, e_θ, e_λ).
    dy : list
        d/dt of ``y`` (7 or 9 components).
    v_heli : tuple
        Helicopter velocity v e_t [length/time].
    """
    v, gamma, phi, theta, lam, theta_dot, lam_dot = y[:7]
    frames, (cg, st, ct) = _frames(lib, gamma, phi, theta, lam)
    e_t, e_n, e_o, e_r, e_th, e_la = frames
    c = sys._coefficients
    M, m, ell = c.helicopter_mass, c.load_mass, c.tether_length

    # load velocity relative to the helicopter: d(ℓ e_r)/dt = ℓ (θ̇ e_θ + λ̇ sin θ e_λ)
    w = lam_dot * st
    rel_dot = (ell * (theta_dot * e_th[0] + w * e_la[0]), ell * (theta_dot * e_th[1] + w * e_la[1]),
               ell * (theta_dot * e_th[2] + w * e_la[2]))
    v_load = (v * e_t[0] + rel_dot[0], v * e_t[1] + rel_dot[1], v * e_t[2] + rel_dot[2])
    # sqrt of the dot product, not abs(): keeps the function analytic for the complex step
    drag_load = c.load_drag * lib.sqrt(_dot(v_load, v_load))

    drag_heli = c.helicopter_drag * v * v
    F_t, F_n = c.thrust_tangential, c.thrust_normal
    if len(y) == 7:  # thrust in flight-path axes (the paper)
        along = F_t - drag_heli
        f_heli = (along * e_t[0] + F_n * e_n[0], along * e_t[1] + F_n * e_n[1],
                  along * e_t[2] + F_n * e_n[2] + c.weight)
    else:  # thrust in the lagging axes [γ_T, ψ_T]; the drag stays along the flight path
        (f_t, f_n, *_), _ = _frames(lib, y[7], y[8], theta, lam)
        f_heli = (F_t * f_t[0] + F_n * f_n[0] - drag_heli * e_t[0], F_t * f_t[1] + F_n * f_n[1] - drag_heli * e_t[1],
                  F_t * f_t[2] + F_n * f_n[2] - drag_heli * e_t[2] + c.weight)
    f_load = (-drag_load * v_load[0], -drag_load * v_load[1], -drag_load * v_load[2] + c.load_weight)
    # d²/dt² |rel|²/2 = 0 fixes the tension (rel = ℓ e_r)
    specific = (f_load[0] / m - f_heli[0] / M, f_load[1] / m - f_heli[1] / M, f_load[2] / m - f_heli[2] / M)
    tension = (ell * _dot(e_r, specific) + _dot(rel_dot, rel_dot)) * c.tension_factor
    a_heli = ((f_heli[0] + tension * e_r[0]) / M, (f_heli[1] + tension * e_r[1]) / M,
              (f_heli[2] + tension * e_r[2]) / M)
    a_load = ((f_load[0] - tension * e_r[0]) / m, (f_load[1] - tension * e_r[1]) / m,
              (f_load[2] - tension * e_r[2]) / m)

    rel_acc = (a_load[0] - a_heli[0], a_load[1] - a_heli[1], a_load[2] - a_heli[2])
    dy = [
        _dot(a_heli, e_t),
        _dot(a_heli, e_n) / v,
        _dot(a_heli, e_o) / (v * cg),
        theta_dot,
        lam_dot,
        _dot(rel_acc, e_th) / ell + st * ct * lam_dot**2,
        (_dot(rel_acc, e_la) / ell - 2.0 * ct * theta_dot * lam_dot) / st,
    ]
    if len(y) > 7:
        dy += [(gamma - y[7]) * c.lag_rate, (phi - y[8]) * c.lag_rate]
    return a_heli, a_load, tension, frames, dy, (v * e_t[0], v * e_t[1], v * e_t[2])


def _evaluate(sys, y):
    """:func:`_model` on the fast path for real input, on numpy scalars otherwise (or on a math error)."""
    y = np.asarray(y)
    if y.dtype.kind != "c":
        try:
            return _model(sys, y.astype(float, copy=False).tolist(), math)
        except (ValueError, ZeroDivisionError, OverflowError):  # outside the model's range: inf/NaN as numpy gives
            pass
    return _model(sys, list(y), np)


def forces(sys: SlungLoad, y):
    """Accelerations of both bodies and tether tension at state ``y``.

    Parameters
    ----------
    sys : SlungLoad
    y : array_like, shape (7,) or (9,)
        ``[v, γ, φ, θ, λ, θ̇, λ̇]`` (+ ``[γ_T, ψ_T]``, the thrust axes, when
        given); may be complex (complex-step derivatives).

    Returns
    -------
    a_heli, a_load : ndarray, shape (3,)
        Inertial accelerations [length/time²].
    tension : scalar
        Tether tension, > 0 when taut [force].
    frames : tuple
        Unit vectors (e_t, e_n, e_o, e_r, e_θ, e_λ), ndarrays of shape (3,).
    """
    a_heli, a_load, tension, frames, *_ = _evaluate(sys, y)
    return np.array(a_heli), np.array(a_load), tension, tuple(np.array(e) for e in frames)


def tension(sys: SlungLoad, y) -> float:
    """Tether tension at the real state ``y`` [force] (:func:`forces` ``[2]``, for events and histories)."""
    return float(_evaluate(sys, y)[2])


def rhs(t, y, sys: SlungLoad, *, position=False):
    """Time derivative of ``[v, γ, φ, θ, λ, θ̇, λ̇]`` (for ``solve_ivp``).

    With the lag states ``[γ_T, ψ_T]`` (9 components, ``sys.thrust_lag`` > 0)
    their derivatives (γ − γ_T)/τ, (φ − ψ_T)/τ follow (0 for τ = inf).
    With ``position=True`` the helicopter's inertial velocity v e_t
    (x forward, y right, z down) [length/time] is appended: the derivative
    of its position, for integrating the flight path alongside.
    Valid while v > 0, ``|γ|`` < π/2 and 0 < θ < π (spherical tether angles are
    singular with the load straight below).
    """
    *_, dy, v_heli = _evaluate(sys, y)
    return np.array(dy + list(v_heli) if position else dy)


def jacobian(sys: SlungLoad, y0=None, step=1e-30) -> np.ndarray:
    """Jacobian of :func:`rhs` at ``y0`` (default: the trim) by complex step.

    The complex step f(y + i h e_k) has no subtractive cancellation, so the
    derivatives are exact to machine precision.
    """
    y0 = sys.trim_state() if y0 is None else np.asarray(y0, dtype=float)
    n = y0.size
    J = np.empty((n, n))
    for k in range(n):
        yk = y0.astype(complex)
        yk[k] += 1j * step
        J[:, k] = rhs(0.0, yk, sys).imag / step
    return J


def linearize(mass_ratio, length, drag_weight, ballistic_ratio=1.0, thrust_lag=0.0):
    """Linearize the first-principles model at the paper's equilibrium.

    Parameters
    ----------
    thrust_lag : float
        τ̂ = τ g/v [-]; 0 (default) is the paper's thrust law.

    Returns
    -------
    A_long : ndarray, shape (4, 4), or (5, 5) with a thrust lag
        Block for [u, γ, q, δ] (u = Δv / v_e), + γ_T.
    A_lat : ndarray, shape (3, 3), or (4, 4) with a thrust lag
        Block for [φ, r, ε], + ψ_T.
    J : ndarray, shape (7, 7) or (9, 9)
        Full Jacobian in ``STATE`` (+ ``LAG_STATE``) order, including the
        longitudinal/lateral cross terms (which vanish at this equilibrium).
    """
    sys = SlungLoad.from_parameters(mass_ratio, length, drag_weight, ballistic_ratio, thrust_lag)
    J = jacobian(sys)
    lon, lat = (_LONGITUDINAL_LAG, _LATERAL_LAG) if sys.lagged else (_LONGITUDINAL, _LATERAL)
    return J[np.ix_(lon, lon)], J[np.ix_(lat, lat)], J


def eigenvalues(mass_ratio, length, drag_weight, ballistic_ratio=1.0, thrust_lag=0.0) -> np.ndarray:
    """All seven (nine with a thrust lag) eigenvalues of the linearized first-principles model."""
    return np.linalg.eigvals(linearize(mass_ratio, length, drag_weight, ballistic_ratio, thrust_lag)[2])
