"""Parsing dimensional inputs such as ``620slug``, ``100kt`` or ``64ft^2``.

The text is read by a small, bounded grammar of our own, never evaluated::

    quantity := number [spaces] unit
    number   := [+-] digits [. digits] [e|E [+-] digits]   (ASCII digits 0-9 only)
    unit     := factor ((* | / | spaces) factor)*
    factor   := (name | "(" unit ")") [(^ | **) [+-] digit]   exponents -4 … 4, parentheses 2 deep
    name     := letters and underscores (a pint unit name: slug, kt, ft, kg, m, s, …)

``²`` and ``³`` stand for ``^2`` and ``^3``.  At most :data:`MAX_LENGTH`
characters.  pint only looks up and converts the unit names; arithmetic such as
``10**10**10 kt`` is refused by the grammar, not evaluated.  Digits of other
scripts (``٣``) are refused: a number is what the user sees as one everywhere.

The units people type here (``slug``, ``kt``, ``ft``, ``ft^2``, ``m/s``, …)
are looked up in :data:`TABLE` without pint; any other unit expression, and
every refusal (unknown unit, wrong kind of quantity), goes through pint, so the
table changes only how fast an answer comes, never the answer.  pint is
imported on first use only, and its registry is loaded from pint's on-disk
cache when the cache can be used (a read-only or missing cache falls back to
building the registry).
"""
from __future__ import annotations

import math
import re
import sys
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
    "time": ("[time]", "s"),
}
#: Longest quantity text accepted.
MAX_LENGTH = 100
#: Largest absolute exponent of a unit factor, and deepest nesting of parentheses.
MAX_EXPONENT = 4
MAX_DEPTH = 2

#: Unit expression (as :func:`_key` normalizes it) -> (factor to the SI unit of its kind, kind).
#: The factors are pint's own ``Quantity(1.0, unit).to(SI unit)``, to the last bit, so that a value
#: converted here is the same float as converted by pint (tests/test_units.py holds every entry to pint).
TABLE = {
    "slug": (14.59390293720637, "mass"),
    "kg": (1.0, "mass"),
    "g": (0.001, "mass"),
    "lb": (0.4535923700000001, "mass"),
    "ft": (0.30479999999999996, "length"),
    "m": (1.0, "length"),
    "km": (1000.0, "length"),
    "in": (0.0254, "length"),
    "mi": (1609.344, "length"),
    "nmi": (1852.0, "length"),
    "kt": (0.5144444444444445, "speed"),
    "knot": (0.5144444444444445, "speed"),
    "mph": (0.44704, "speed"),
    "m/s": (1.0, "speed"),
    "ft/s": (0.30479999999999996, "speed"),
    "km/h": (0.2777777777777778, "speed"),
    "ft^2": (0.09290303999999999, "area"),
    "sq_ft": (0.09290303999999999, "area"),
    "m^2": (1.0, "area"),
    "in^2": (0.00064516, "area"),
    "kg/m^3": (1.0, "density"),
    "slug/ft^3": (515.3788183931964, "density"),
    "lb/ft^3": (16.01846337396015, "density"),
    "m/s^2": (1.0, "acceleration"),
    "ft/s^2": (0.30479999999999996, "acceleration"),
    "s": (1.0, "time"),
    "min": (60.0, "time"),
    "h": (3600.0, "time"),
}

#: The one number grammar of every option, range and YAML value: decimal or scientific, ASCII digits
#: (no ``1_0``, no ``٣``, no NaN or inf spelled out: ``inf`` is a word where a parameter allows it).
NUMBER = r"[+-]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]+)?"
_NUMBER = re.compile(NUMBER)
_WHOLE_NUMBER = re.compile(rf"\s*{NUMBER}\s*\Z")
_NONZERO_DIGIT = re.compile(r"[1-9]")


class OutOfRange(ValueError):
    """A number of the grammar that a double cannot hold (it would be read as infinity or zero)."""


def number_value(text: str) -> float:
    """The float of ``text``, a match of :data:`NUMBER`, refusing what a double cannot hold.

    Raises
    ------
    OutOfRange
        The number overflows to infinity (``1e999``) or underflows to zero or to a subnormal
        (``1e-999``, ``5e-324``), where it keeps fewer than 53 bits: not the number written.
    """
    value = float(text)
    if math.isinf(value):
        raise OutOfRange(f"{text.strip()} is too large for a double (overflows to infinity)")
    mantissa = text.strip().lower().split("e")[0]
    if abs(value) < sys.float_info.min and _NONZERO_DIGIT.search(mantissa):
        raise OutOfRange(f"{text.strip()} is too small for a double (underflows to "
                         f"{'zero' if value == 0 else 'a subnormal'})")
    return value + 0.0  # -0 is 0


def parse_number(text: str) -> float:
    """A whole-text number by :data:`NUMBER` (spaces around allowed), as :func:`number_value`.

    Raises
    ------
    ValueError
        Not a number of the grammar (``1_0e-4``, ``٣e-4``, ``nan``), or out of a double's range.
    """
    if not isinstance(text, str) or not _WHOLE_NUMBER.match(text):
        raise ValueError(f"{text!r} is not a number (digits 0-9, e.g. 0.5 or 1e-3)")
    return number_value(text)


_WHOLE_COUNT = re.compile(r"\s*[0-9]{1,12}\s*\Z")


def parse_count(text: str, lowest: int = 0, highest: int | None = None) -> int:
    """A count, such as a range's number of points: digits 0-9 only (at most 12), spaces around allowed.

    Parameters
    ----------
    lowest, highest : int, optional
        The counts allowed, both included (default: any).

    Raises
    ------
    ValueError
        Anything else (``1e3``, ``٣٠``, ``²``, ``-2``), or a count outside ``lowest`` to ``highest``.
    """
    if not isinstance(text, str) or not _WHOLE_COUNT.match(text):
        raise ValueError(f"{text!r} is not a whole number (digits 0-9)")
    count = int(text)
    if count < lowest or (highest is not None and count > highest):
        raise ValueError(f"{count} is not from {lowest} to {highest}")
    return count


def is_infinity(text) -> bool:
    """True for the word that gives a thrust lag τ̂ = ∞ (thrust fixed in inertial axes): ``inf`` or ``+inf``.

    Any case, spaces around allowed; ``Infinity`` and ``-inf`` are not it.
    """
    return isinstance(text, str) and text.strip().lower() in ("inf", "+inf")


def shown(x: float) -> str:
    """``x`` as its shortest round-trip decimal, so a message prints the number as given (1000001, 1e-07)."""
    text = repr(float(x))
    return text[:-2] if text.endswith(".0") else text
_TOKEN = re.compile(r"\s*(?:(?P<name>[A-Za-z][A-Za-z_]*)|(?P<pow>\*\*|\^)|(?P<op>[*/])|(?P<open>\()|(?P<close>\))"
                    r"|(?P<int>[+-]?[0-9]+))")


@lru_cache(maxsize=1)
def registry():
    """pint's UnitRegistry, from pint's cache folder when it can be used."""
    import pint

    try:
        return pint.UnitRegistry(cache_folder=":auto:")
    except Exception:  # no writable cache (read-only home), or a damaged cache file
        return pint.UnitRegistry()


def _tokens(text):
    pos, out = 0, []
    while pos < len(text):
        m = _TOKEN.match(text, pos)
        if m is None or m.end() == pos:
            if text[pos:].strip() == "":
                break
            raise ValueError(f"unexpected {text[pos]!r}")
        kind = m.lastgroup
        out.append((kind, m.group(kind)))
        pos = m.end()
    return out


def _key(tokens) -> str:
    """The unit tokens as one :data:`TABLE` key: ``**`` written ``^``, a product by spaces written ``*``.

    ``"ft**2"``, ``"ft²"`` and ``"ft ^ 2"`` are all ``"ft^2"``; ``"m in"`` is ``"m*in"`` (not ``"min"``).
    """
    out, previous = [], None
    for kind, value in tokens:
        if kind in ("name", "open") and previous in ("name", "close", "int"):
            out.append("*")
        out.append("^" if kind == "pow" else value)
        previous = kind
    return "".join(out)


class _Parser:
    """Recursive descent over the unit tokens; builds a pint Unit by multiplying looked-up names."""

    def __init__(self, tokens, ureg):
        self.t, self.i, self.ureg = tokens, 0, ureg

    def peek(self):
        return self.t[self.i] if self.i < len(self.t) else (None, None)

    def take(self):
        tok = self.peek()
        self.i += 1
        return tok

    def unit(self, depth=0):
        result = self.factor(depth)
        while True:
            kind, value = self.peek()
            if kind == "op":
                self.take()
                rhs = self.factor(depth)
                result = result * rhs if value == "*" else result / rhs
            elif kind in ("name", "open"):  # "kg m": a space multiplies, as in pint
                result = result * self.factor(depth)
            else:
                return result

    def factor(self, depth):
        kind, value = self.take()
        if kind == "name":
            try:
                base = self.ureg.Unit(value)
            except Exception:
                raise ValueError(f"unknown unit {value!r}") from None
        elif kind == "open":
            if depth >= MAX_DEPTH:
                raise ValueError(f"parentheses nested more than {MAX_DEPTH} deep")
            base = self.unit(depth + 1)
            if self.take()[0] != "close":
                raise ValueError("missing ')'")
        else:
            raise ValueError("expected a unit name" + (f" before {value!r}" if value else ""))
        if self.peek()[0] == "pow":
            self.take()
            kind, value = self.take()
            if kind != "int" or abs(int(value)) > MAX_EXPONENT:
                raise ValueError(f"an exponent must be an integer from -{MAX_EXPONENT} to {MAX_EXPONENT}")
            base = base ** int(value)
        return base


def split(text: str):
    """``"620 slug"`` → (620.0, "slug"): the number and the unit text, by the grammar above.

    Raises
    ------
    ValueError
        Not a number followed by a unit expression (the message says why).
    """
    if len(text) > MAX_LENGTH:
        raise ValueError(f"longer than {MAX_LENGTH} characters")
    s = text.strip().replace("²", "^2").replace("³", "^3")
    m = _NUMBER.match(s)
    if m is None:
        raise ValueError("it does not start with a number (digits 0-9)")
    return number_value(m.group()), s[m.end():].strip()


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
    text = str(text)
    shown = text if len(text) <= 40 else text[:37] + "..."
    try:
        value, unit_text = split(text)
        if not unit_text:
            raise InputError(f"{field}: {shown!r} needs a unit of {kind}, e.g. {_example(kind)}")
        tokens = _tokens(unit_text)
    except ValueError as exc:
        if isinstance(exc, InputError):
            raise
        raise _unreadable(field, shown, kind, exc) from None
    factor, unit_kind = TABLE.get(_key(tokens), (None, None))
    if unit_kind == kind:
        si_value = value * factor  # as pint computes it: the magnitude times the conversion factor
    else:  # another unit, or a refusal: pint decides, and words it
        si_value = _pint_value(value, tokens, kind, field, shown)
    if not math.isfinite(si_value):
        raise InputError(f"{field}: {shown!r} is not a finite {kind}")
    return si_value


def _unreadable(field, shown, kind, exc) -> InputError:
    return InputError(f"{field}: cannot read {shown!r} as {_a(kind)}: {exc} "
                      f"(give a number and a unit, e.g. {_example(kind)})")


def _pint_value(value: float, tokens, kind: str, field: str, shown: str) -> float:
    """``value`` in the unit of ``tokens`` converted by pint to the SI unit of ``kind``.

    Parameters
    ----------
    value : float
        The number as typed [the unit of ``tokens``].
    tokens : list
        The unit expression, from :func:`_tokens`.
    kind, field, shown : str
        One of :data:`KINDS`, the option name and the text as typed, for the messages.

    Returns
    -------
    float
        The quantity [SI unit of ``kind``], possibly not finite.

    Raises
    ------
    InputError
        An unknown unit, a grammar error, or a unit of the wrong kind.
    """
    dim, si = KINDS[kind]
    try:
        ureg = registry()
        parser = _Parser(tokens, ureg)
        unit = parser.unit()
        if parser.i != len(parser.t):
            raise ValueError(f"unexpected {parser.peek()[1]!r}")
    except ValueError as exc:
        raise _unreadable(field, shown, kind, exc) from None
    try:
        q = ureg.Quantity(value, unit)
        if q.dimensionless:
            raise InputError(f"{field}: {shown!r} needs a unit of {kind}, e.g. {_example(kind)}")
        if q.dimensionality != ureg.get_dimensionality(dim):
            raise InputError(f"{field}: {shown!r} is not {_a(kind)} (it has dimension {q.dimensionality})")
        return float(q.to(si).magnitude)
    except InputError:
        raise
    except (ArithmeticError, ValueError, TypeError, KeyError, AttributeError) as exc:  # pint's errors among them
        why = ("an offset unit (degC, degF) cannot be multiplied or divided; use K"
               if "offset" in str(exc).lower() else f"{type(exc).__name__}")
        raise InputError(f"{field}: cannot use {shown!r} as {_a(kind)}: {why}") from None


#: One value of each kind as people type it, for the messages (every kind of :data:`KINDS`).
EXAMPLES = {"mass": "620slug", "length": "200ft", "speed": "100kt", "area": "64ft^2",
            "density": "0.002377slug/ft^3", "acceleration": "9.81m/s^2", "time": "2s"}


def _a(kind):
    """The kind with its article: a mass, an area."""
    return ("an " if kind[0] in "aeiou" else "a ") + kind


def _example(kind):
    return EXAMPLES[kind]


def to_si(value, kind: str, field: str) -> float:
    """A quantity given as an SI float, a string with a unit or a pint Quantity, in SI units.

    Parameters
    ----------
    value : float, str or pint.Quantity
        A float is taken as SI already; a string is read by :func:`parse`; a
        Quantity (of any registry) is converted by its own registry.
    kind : str
        One of :data:`KINDS`.
    field : str
        The argument's name, for the messages.

    Returns
    -------
    float
        [SI unit of ``kind``]; NaN stays NaN (a quantity left out).

    Raises
    ------
    InputError
        A string that :func:`parse` refuses, or a Quantity of another kind.
    TypeError
        Anything else (None, a bool, a list).

    Examples
    --------
    >>> to_si("100 kt", "speed", "speed")
    51.44444444444445
    """
    import numbers

    if isinstance(value, numbers.Real) and not isinstance(value, bool):  # numpy's numbers too
        return float(value)
    if isinstance(value, str):
        return parse(value, kind, field)
    if hasattr(value, "dimensionality") and hasattr(value, "to"):  # a pint Quantity: no pint import needed
        dim, si = KINDS[kind]
        if not value.check(dim):
            raise InputError(f"{field}: {value} is not {_a(kind)} (it has dimension {value.dimensionality})")
        return float(value.to(si).magnitude)
    raise TypeError(f"{field} must be a number in SI units, a string with a unit (e.g. {_example(kind)!r}) "
                    f"or a pint Quantity (got {type(value).__name__})")
