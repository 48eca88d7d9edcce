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
SYMBOLS = {"mass_ratio": "m̂", "length": "ℓ̂", "drag_weight": "D/W", "ballistic_ratio": "b", "thrust_lag": "τ̂"}


def json_schema(name: str, zero: bool | None = None) -> dict:
    """The JSON Schema of one value of ``name`` inside its domain (``zero`` overrides whether 0 is allowed).

    JSON has no infinity: τ̂ = inf (``.inf`` in YAML) is outside what a JSON Schema can state.
    """
    lo, hi, allows_zero, _ = DOMAINS[name]
    inside = {"minimum": lo, "maximum": hi}
    if allows_zero if zero is None else zero:
        return {"type": "number", "anyOf": [{"const": 0}, inside]}
    return {"type": "number", **inside}


def describe(name: str) -> str:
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
    from .units import shown

    if math.isnan(x) or x < 0 or (x == 0 and not zero):
        return f"must be {'>= 0' if zero else '> 0'} (got {shown(x)})"
    return f"must be {describe(name)}, slingstab's domain for it (got {shown(x)})"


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
