"""The domain of each nondimensional parameter: where slingstab's numbers are right.

Outside it the closed forms still exist but the floating-point arithmetic
does not: above D/W ≈ 1.3e154, ``t*t`` overflows and cos θe = 1/√(1+t²)
becomes 0, turning a static instability into "marginal"; near 1e-308 the
critical length (1+m̂)/(m̂ sin θe tan θe) overflows to infinity.  Six decades
either side of 1 keep every intermediate (products of up to four parameters,
the cubic's discriminant with terms up to ~t⁶ m̂² ℓ̂² b²) far from overflow and
underflow, and cover every physical slung load by orders of magnitude
(the paper's charts span m̂ 0.05-3, ℓ̂ 0.5-30, D/W 0-3, b ~ 0.05-20).

=================  =================================  =====================
parameter          domain                             why the edge
=================  =================================  =====================
m̂ (mass ratio)     1e-6 … 1e6                         masses are positive
ℓ̂ (length)         1e-6 … 1e6                         lengths are positive
D/W (drag/weight)  0 or 1e-6 … 1e6                    0 is Case II (exact)
b (ballistic)      1e-6 … 1e6                         drags are positive
τ̂ (thrust lag)     0, 1e-6 … 1e6 or ∞                 0 is the paper's thrust law, ∞ thrust
                                                      fixed in inertial axes (both exact)
=================  =================================  =====================
"""
from __future__ import annotations

import math

from .errors import InputError

LOW, HIGH = 1e-6, 1e6
#: parameter -> (lowest, highest, zero allowed, +infinity allowed); the four of the paper first
DOMAINS = {
    "mass_ratio": (LOW, HIGH, False, False),
    "length": (LOW, HIGH, False, False),
    "drag_weight": (LOW, HIGH, True, False),
    "ballistic_ratio": (LOW, HIGH, False, False),
    "thrust_lag": (LOW, HIGH, True, True),
}
#: The parameters, in the order of every grid's axes: the paper's four, then τ̂.
PARAMETERS = tuple(DOMAINS)
#: Most points on one axis of a grid, from a config or the ``sweep`` flags (an axis, its CSV text and
#: its index arrays cost about 100 bytes a point; the whole grid is checked against memory separately).
MAX_AXIS_POINTS = 1_000_000
SYMBOLS = {"mass_ratio": "m̂", "length": "ℓ̂", "drag_weight": "D/W", "ballistic_ratio": "b", "thrust_lag": "τ̂"}


def describe(name: str) -> str:
    """The domain of ``name`` in words, e.g. ``"0 or from 1e-06 to 1e+06"``."""
    lo, hi, zero, inf = DOMAINS[name]
    if inf:
        return f"0, from {lo:g} to {hi:g}, or inf" if zero else f"from {lo:g} to {hi:g}, or inf"
    return f"{'0 or ' if zero else ''}from {lo:g} to {hi:g}"


def problem(name: str, value) -> str | None:
    """Why ``value`` is outside the domain of ``name`` (None when inside)."""
    lo, hi, zero, inf = DOMAINS[name]
    x = float(value)
    if (zero and x == 0.0) or (inf and x == math.inf) or (math.isfinite(x) and lo <= x <= hi):
        return None
    if math.isnan(x) or x < 0 or (x == 0 and not zero):
        return f"must be {'>= 0' if zero else '> 0'} (got {x:g})"
    return f"must be {describe(name)}, slingstab's domain for it (got {x:g})"


def check(name: str, value, where: str) -> None:
    """Refuse one value outside the domain with a one-line :class:`InputError`."""
    why = problem(name, value)
    if why is not None:
        raise InputError(f"{where} {why}")


def check_values(name: str, values, where: str) -> None:
    """Refuse the first of ``values`` (iterable or array) outside the domain."""
    try:
        items = values.ravel().tolist()
    except AttributeError:
        items = list(values) if isinstance(values, (list, tuple)) else [values]
    for x in items:
        check(name, x, where)


def check_argument(name: str, value) -> None:
    """Refuse a library argument that is not real numbers (:class:`TypeError`) or has no meaning.

    ``value`` is a number or an array_like of numbers (checked at once, with numpy).  Refused:
    NaN, negative values, 0 unless the parameter allows it, ±inf unless it allows +inf, with the
    command line's message naming the keyword argument instead of the option.  Finite values
    beyond :data:`DOMAINS`' range are the caller's to judge (the command line and configs refuse
    them; the closed forms keep their signs there until floating point over- or underflows).

    Parameters
    ----------
    name : str
        One of :data:`DOMAINS`, as the keyword argument is spelled.
    value : float or array_like
        The argument as given [-].

    Raises
    ------
    TypeError
        A string, a bool, None, complex numbers or anything else that is not real numbers.
    InputError
        A value outside the domain (an :class:`InputError` is a :class:`ValueError`).

    Examples
    --------
    >>> check_argument("mass_ratio", -1)
    Traceback (most recent call last):
    ...
    slingstab.errors.InputError: mass_ratio must be > 0 (got -1)
    """
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        if not _meaningful(name, float(value)):
            check(name, value, name)
        return
    if value is None or isinstance(value, (bool, str, bytes)):
        raise TypeError(f"{name} must be a real number or an array of them (got {type(value).__name__})")
    import numpy as np

    try:
        a = np.asarray(value)
    except (TypeError, ValueError):  # ragged nesting
        raise TypeError(f"{name} must be a real number or an array of them (got {type(value).__name__})") from None
    if a.dtype.kind not in "iuf":
        raise TypeError(f"{name} must be real numbers (got an array of {a.dtype})")
    _, _, zero, inf = DOMAINS[name]
    a = a.astype(float, copy=False)
    with np.errstate(invalid="ignore"):
        ok = ((a >= 0) if zero else (a > 0)) & ((a <= np.inf) if inf else (a < np.inf))
    if not ok.all():
        check(name, a[~ok].flat[0], name)


def _meaningful(name: str, x: float) -> bool:
    """``x`` is a value the parameter can take at all (see :func:`check_argument`)."""
    _, _, zero, inf = DOMAINS[name]
    return (x >= 0 if zero else x > 0) and (x <= math.inf if inf else x < math.inf)


def check_arguments(**values) -> None:
    """:func:`check_argument` for each keyword (``mass_ratio=…, length=…``), in the order given."""
    for name, value in values.items():
        check_argument(name, value)


def check_choice(name: str, value, choices) -> None:
    """Refuse ``value`` unless it is one of ``choices``, in the words click uses for an option.

    Raises
    ------
    TypeError
        ``value`` is not a string.
    ValueError
        It is none of ``choices``.
    """
    if not isinstance(value, str):
        raise TypeError(f"{name} must be a string, one of {', '.join(map(repr, choices))} "
                        f"(got {type(value).__name__})")
    if value not in choices:
        raise ValueError(f"{name}: {value!r} is not one of {', '.join(map(repr, choices))}")


def check_scalar(name: str, value) -> float:
    """One real number that ``name`` can take, as a float (:func:`check_argument` for one number).

    Raises
    ------
    TypeError
        Not one real number (an array, a string, None).
    InputError
        A value without meaning for ``name`` (NaN, negative, …).
    """
    import numbers

    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name} must be a real number (got {type(value).__name__})")
    check_argument(name, float(value))
    return float(value) + 0.0  # -0 is 0


def check_point(params, dimensional: bool) -> None:
    """(m̂, ℓ̂, D/W, b) inside the domain; from dimensional inputs the message says so (ℓ̂ NaN: not given)."""
    for name, value in zip(DOMAINS, params):
        if name == "length" and math.isnan(value):
            continue
        where = (f"the {name.replace('_', ' ')} {SYMBOLS[name]} from the dimensional inputs" if dimensional
                 else f"--{name.replace('_', '-')}")
        check(name, value, where)
