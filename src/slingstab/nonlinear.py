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
* the tether as a holonomic constraint |r_L - r_H| = ℓ whose tension is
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

from dataclasses import dataclass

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
        K_H, K_L: drag = K |V| V [mass/length].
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


def _frames(gamma, phi, theta, lam):
    cg, sg, cp, sp = np.cos(gamma), np.sin(gamma), np.cos(phi), np.sin(phi)
    ct, st, cl, sl = np.cos(theta), np.sin(theta), np.cos(lam), np.sin(lam)
    zero = 0.0 * cg
    e_t = np.array([cg * cp, cg * sp, -sg])
    e_n = -np.array([sg * cp, sg * sp, cg])  # up, normal to the path in the vertical plane
    e_o = np.array([-sp, cp, zero])
    e_r = np.array([st * cl, st * sl, ct])  # helicopter -> load
    e_th = np.array([ct * cl, ct * sl, -st])
    e_la = np.array([-sl, cl, zero + 0.0 * sl])
    return e_t, e_n, e_o, e_r, e_th, e_la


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
        Unit vectors (e_t, e_n, e_o, e_r, e_θ, e_λ).
    """
    v, gamma, phi, theta, lam, theta_dot, lam_dot = y[:7]
    frames = _frames(gamma, phi, theta, lam)
    e_t, e_n, e_o, e_r, e_th, e_la = frames
    M, m, ell, g = sys.helicopter_mass, sys.load_mass, sys.tether_length, sys.gravity
    down = np.array([0.0, 0.0, 1.0])

    rel = ell * e_r
    rel_dot = ell * (theta_dot * e_th + lam_dot * np.sin(theta) * e_la)
    v_load = v * e_t + rel_dot
    # sqrt of the dot product, not abs(): keeps the function analytic for the complex step
    speed_load = np.sqrt(v_load @ v_load)

    if len(y) == 7:  # thrust in flight-path axes (the paper)
        f_heli = (sys.thrust_tangential - sys.helicopter_drag * v * v) * e_t + sys.thrust_normal * e_n + M * g * down
    else:  # thrust in the lagging axes [γ_T, ψ_T]
        f_t, f_n = _frames(y[7], y[8], theta, lam)[:2]
        f_heli = (sys.thrust_tangential * f_t + sys.thrust_normal * f_n - sys.helicopter_drag * v * v * e_t
                  + M * g * down)
    f_load = -sys.load_drag * speed_load * v_load + m * g * down
    # d²/dt² |rel|²/2 = 0 fixes the tension
    tension = (rel @ (f_load / m - f_heli / M) + rel_dot @ rel_dot) / (ell * (1.0 / m + 1.0 / M))
    a_heli = (f_heli + tension * e_r) / M
    a_load = (f_load - tension * e_r) / m
    return a_heli, a_load, tension, frames


def rhs(t, y, sys: SlungLoad):
    """Time derivative of ``[v, γ, φ, θ, λ, θ̇, λ̇]`` (for ``solve_ivp``).

    With the lag states ``[γ_T, ψ_T]`` (9 components, ``sys.thrust_lag`` > 0)
    their derivatives (γ − γ_T)/τ, (φ − ψ_T)/τ follow (0 for τ = inf).
    Valid while v > 0, |γ| < π/2 and 0 < θ < π (spherical tether angles are
    singular with the load straight below).
    """
    v, gamma, phi, theta, lam, theta_dot, lam_dot = y[:7]
    a_heli, a_load, _, (e_t, e_n, e_o, e_r, e_th, e_la) = forces(sys, y)
    ell = sys.tether_length
    st, ct = np.sin(theta), np.cos(theta)
    rel_acc = a_load - a_heli
    dy = [
        a_heli @ e_t,
        (a_heli @ e_n) / v,
        (a_heli @ e_o) / (v * np.cos(gamma)),
        theta_dot,
        lam_dot,
        (rel_acc @ e_th) / ell + st * ct * lam_dot**2,
        ((rel_acc @ e_la) / ell - 2.0 * ct * theta_dot * lam_dot) / st,
    ]
    if len(y) > 7:
        rate = 1.0 / sys.thrust_lag  # 0 for τ = inf: thrust fixed in inertial axes
        dy += [(gamma - y[7]) * rate, (phi - y[8]) * rate]
    return np.array(dy)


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
