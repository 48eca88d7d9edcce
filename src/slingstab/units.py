"""Parsing dimensional inputs such as ``620slug``, ``100kt`` or ``64ft^2`` (pint).

pint is imported on first use only, so the nondimensional paths and the
``--ch54`` preset start fast.
"""
from __future__ import annotations

import math
from functools import lru_cache

from .errors import InputError

# name of the kind of quantity -> (pint dimensionality, SI unit)
KINDS = {
    "mass": ("[mass]", "kg"),
    "length": ("[length]", "m"),
    "speed": ("[length] / [time]", "m/s"),
    "area": ("[length] ** 2", "m**2"),
    "density": ("[mass] / [length] ** 3", "kg/m**3"),
    "acceleration": ("[length] / [time] ** 2", "m/s**2"),
}


@lru_cache(maxsize=1)
def registry():
    import pint

    return pint.UnitRegistry()


def parse(text: str, kind: str, field: str) -> float:
    """Parse ``text`` as a quantity of ``kind`` and return it in SI units.

    Parameters
    ----------
    text : str
        A number with a unit, e.g. ``"620 slug"``, ``"100kt"``, ``"64 ft^2"``.
    kind : str
        One of :data:`KINDS`.
    field : str
        Option name used in error messages.

    Raises
    ------
    InputError
        Unparsable text, a missing unit, or a unit of the wrong kind.
    """
    dim, si = KINDS[kind]
    ureg = registry()
    try:
        q = ureg.Quantity(text.strip().replace("²", "**2").replace("³", "**3"))
    except Exception as exc:  # pint raises several unrelated types
        raise InputError(f"{field}: cannot read {text!r} as a {kind} ({type(exc).__name__})") from None
    if not isinstance(q, ureg.Quantity) or q.dimensionless:
        raise InputError(f"{field}: {text!r} needs a unit of {kind}, e.g. {_example(kind)}")
    if q.dimensionality != ureg.get_dimensionality(dim):
        raise InputError(f"{field}: {text!r} is not a {kind} (it has dimension {q.dimensionality})")
    value = float(q.to(si).magnitude)
    if not math.isfinite(value):
        raise InputError(f"{field}: {text!r} is not a finite {kind}")
    return value


def _example(kind):
    return {"mass": "620slug", "length": "200ft", "speed": "100kt", "area": "64ft^2",
            "density": "0.002377slug/ft^3", "acceleration": "9.81m/s^2"}[kind]
