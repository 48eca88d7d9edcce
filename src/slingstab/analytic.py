"""The paper's closed forms, corrected where the OCR garbled them.

All functions are nondimensional (paper's units: M, v_e, g) except
:func:`critical_length_dimensional` (Eq. 18).  θe enters through
D/W = tan θe everywhere.

The closed forms are written once, in arithmetic that works for plain numbers
and for arrays alike: given only plain numbers they return floats and need no
numpy (``critical-length`` starts without it); given any array they broadcast
as numpy does.  Division by zero gives ±inf (as numpy with ``divide="ignore"``)
either way.
"""
from __future__ import annotations

import math


def _value(x):
    """``x`` as a float if it is a plain number (numpy scalars included), else as a float ndarray."""
    if isinstance(x, (int, float)):
        return float(x)
    import numpy as np

    return np.asarray(x, dtype=float)


def _sqrt(x):
    """√x of a float (math) or of an array (numpy); both are IEEE square roots, correctly rounded."""
    if isinstance(x, float):
        return math.sqrt(x)
    import numpy as np

    return np.sqrt(x)


def _divide(num, den):
    """num / den, with ±inf where den = 0 (nan for 0/0), for floats as for arrays."""
    if isinstance(num, float) and isinstance(den, float):
        if den != 0:
            return num / den
        if num == 0 or math.isnan(num):
            return math.nan
        return math.copysign(math.inf, num) * math.copysign(1.0, den)
    import numpy as np

    with np.errstate(divide="ignore"):
        return num / den


def trig(drag_weight):
    """sin θe, cos θe, tan θe from D/W = tan θe, without arctan round trips.

    Parameters
    ----------
    drag_weight : float or array_like
        D/W [-].

    Returns
    -------
    sin, cos, tan : float or ndarray
        [-]; floats for a plain number.
    """
    t = _value(drag_weight)
    c = 1.0 / _sqrt(1.0 + t * t)
    return t * c, c, t


def case1_quadratic(mass_ratio, length, drag_weight):
    """Pendulum quadratic s² + p s + q of Eq. (11) (Case I, b = 1).

    The full characteristic polynomial is s (s + 2 tan θe)(s² + p s + q) with
    p = tan θe (1 + cos² θe - m̂) and q = (1+m̂)/(ℓ̂ cos θe) - m̂ tan² θe.
    (The paper's printed linear coefficient is garbled.)

    Returns
    -------
    p, q : float or ndarray
        [g/v], [(g/v)²]; floats for plain numbers.
    """
    s, c, t = trig(drag_weight)
    m, l = _value(mass_ratio), _value(length)
    return t * (1.0 + c * c - m), _divide(1.0 + m, l * c) - m * t * t


def longitudinal_coefficients(mass_ratio, length, drag_weight, ballistic_ratio=1.0):
    """Deflated longitudinal characteristic polynomial s³ + a₂ s² + a₁ s + a₀ (paper's thrust law).

    det(sI - A) = s (s³ + a₂ s² + a₁ s + a₀) for every parameter set, A the
    longitudinal matrix of Eqs. (4)-(10).  For b = 1 the cubic factors as
    (s + 2 tan θe)(s² + p s + q), the corrected form of Eq. (11)
    (:func:`case1_quadratic`).  Each coefficient is affine in 1/ℓ̂ (through
    the pendulum stiffness w² = (1+m̂)/(ℓ̂ cos θe)).

    Returns
    -------
    a2, a1, a0 : float or ndarray
        Coefficients [-] (time unit v/g); floats for plain numbers.
    """
    s, c, t = trig(drag_weight)
    m, l, b = _value(mass_ratio), _value(length), _value(ballistic_ratio)
    opm = 1.0 + m
    s2 = s * s
    c2 = c * c
    w2 = _divide(opm, l * c)  # pendulum stiffness (1+m̂)/(ℓ̂ cos θe)
    a2 = 2.0 * t * (b + m * (s2 + b * c2)) / opm - m * t + t * (1.0 + c2)
    a1 = w2 + (s2 * (4.0 * b * opm - 2.0 * b * t * t * (m - 1.0) - m * (3.0 - t * t)) - 3.0 * m * m * t * t) / opm
    a0 = 2.0 * t * ((b + m) * w2 - m * s2 * (1.0 + b * t * t) - m * m * t * t) / opm
    return a2, a1, a0


def lateral_coefficients(mass_ratio, length, drag_weight):
    """Deflated lateral characteristic polynomial s² + c₁ s + c₀, Eq. (15) (any b).

    Returns
    -------
    c1, c0 : float or ndarray
        c₁ = tan θe (1 - m̂) [g/v],  c₀ = (1+m̂)/(ℓ̂ cos θe) - m̂ tan² θe [(g/v)²].
    """
    s, c, t = trig(drag_weight)
    m, l = _value(mass_ratio), _value(length)
    return t * (1.0 - m), _divide(1.0 + m, l * c) - m * t * t


def case1_characteristic(mass_ratio, length, drag_weight):
    """Coefficients (highest first) of the quartic of Eq. (11), b = 1."""
    import numpy as np

    p, q = case1_quadratic(mass_ratio, length, drag_weight)
    t = np.asarray(drag_weight, dtype=float)
    # s (s + 2t)(s² + p s + q)
    return np.array([1.0 + 0.0 * t, p + 2 * t, q + 2 * t * p, 2 * t * q, 0.0 * t])


def speed_mode_eigenvalue(drag_weight):
    """Real speed-mode root s = -2 tan θe of Eq. (11), b = 1 [g/v]."""
    return -2.0 * _value(drag_weight)


def critical_mass_ratio_longitudinal(drag_weight):
    """Condition (12): for b = 1 the pendulum is damped only if m̂ < 1 + cos² θe."""
    s, c, t = trig(drag_weight)
    return 1.0 + c * c


#: Condition (16): the lateral pendulum is damped only if m̂ < 1.
CRITICAL_MASS_RATIO_LATERAL = 1.0


def critical_length(mass_ratio, drag_weight):
    """Critical tether length ℓ̂c = (1+m̂) / (m̂ sin θe tan θe), Eqs. (13), (17).

    The lateral static boundary for every b, and the longitudinal one for
    b = 1.  Infinite for D/W = 0 (Case II has no static boundary).

    Returns
    -------
    length : float or ndarray
        ℓ̂c = ℓc g / v² [-]; a float for plain numbers.
    """
    s, c, t = trig(drag_weight)
    m = _value(mass_ratio)
    return _divide(1.0 + m, m * s * t)


def critical_length_longitudinal(mass_ratio, drag_weight, ballistic_ratio=1.0):
    """Longitudinal static boundary for any b (not in the paper).

    The constant term of the deflated longitudinal cubic,
    a₀ = 2 tan θe/(1+m̂) [(b+m̂)(1+m̂)/(ℓ̂ cos θe) - m̂ sin²θe (1 + b tan²θe) - m̂² tan²θe],
    vanishes at

        ℓ̂c,lon = (1+m̂)(b+m̂) / (m̂ sin θe tan θe (m̂ + cos²θe + b sin²θe)),

    which reduces to Eq. (13) for b = 1.  For b < 1 it is shorter than the
    lateral ℓ̂c, so the longitudinal divergence comes first.
    """
    s, c, t = trig(drag_weight)
    m, b = _value(mass_ratio), _value(ballistic_ratio)
    return _divide((1.0 + m) * (b + m), m * s * t * (m + c * c + b * s * s))


def case2_frequency(mass_ratio, length):
    """Case II (θe = 0) pendulum frequency √((1+m̂)/ℓ̂), Eq. (14) [g/v].

    Dimensionally √((M+m) g / (M ℓ)).
    """
    return _sqrt(_divide(1.0 + _value(mass_ratio), _value(length)))


def lateral_characteristic(mass_ratio, length, drag_weight):
    """Coefficients (highest first) of Eq. (15): s [s² + tanθe(1-m̂) s + (1+m̂)/(ℓ̂ cosθe) - m̂ tan²θe]."""
    import numpy as np

    s, c, t = trig(drag_weight)
    m = np.asarray(mass_ratio, dtype=float)
    l = np.asarray(length, dtype=float)
    return np.array([1.0 + 0 * t, t * (1.0 - m), (1.0 + m) / (l * c) - m * t * t, 0.0 * t])


def critical_length_dimensional(helicopter_mass, load_mass, load_drag_constant, speed, gravity):
    """Dimensional critical length, Eq. (18).

    ℓc = [(M+m)/K_L] √(κ² + 1) / κ with κ = K_L v² / (m g) = D/W.

    Parameters
    ----------
    helicopter_mass, load_mass : array_like
        M, m [kg].
    load_drag_constant : array_like
        K_L [kg/m].
    speed : array_like
        v [m/s].
    gravity : float
        g [m/s²].

    Returns
    -------
    length : ndarray
        ℓc [m].
    """
    import numpy as np

    kappa = load_drag_constant * np.asarray(speed, dtype=float) ** 2 / (load_mass * gravity)
    with np.errstate(divide="ignore"):
        return (helicopter_mass + load_mass) / load_drag_constant * np.sqrt(kappa**2 + 1.0) / kappa


def critical_length_asymptote(helicopter_mass, load_mass, load_drag_constant):
    """High-speed limit of Eq. (18): ℓc → (M+m)/K_L [m]."""
    return (helicopter_mass + load_mass) / load_drag_constant


def static_length_factor(mass_ratio, drag_weight, ballistic_ratio=1.0, thrust_lag=0.0):
    """Factor by which a thrust lag τ̂ lengthens both static boundaries (not in the paper).

    The constant terms of the lag polynomials (:func:`slingstab.model.lag_coefficients`)
    are e₀ + κa₀ and q₀ + κc₀, both affine in 1/ℓ̂; they vanish at

        ℓ̂c(τ̂) = ℓ̂c(0) [1 + τ̂ tan θe (b+m̂)/(1+m̂)],

    ℓ̂c(0) being Eq. (13) (lateral) or :func:`critical_length_longitudinal`.
    τ̂ = inf moves them to infinity: with thrust fixed in inertial axes there
    is no divergence at any length.
    """
    m, t, b = _value(mass_ratio), _value(drag_weight), _value(ballistic_ratio)
    return 1.0 + _value(thrust_lag) * t * (b + m) / (1.0 + m)
