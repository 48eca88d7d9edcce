"""Chart configurations: a typed (pydantic v2) schema read from YAML.

The YAML is read with a :class:`yaml.SafeLoader` subclass that records the
line of every mapping key and sequence item, so that every error names its
file, line and field in one line::

    paper.yaml:14: charts[1].grid.length: must be > 0
    paper.yaml:9: charts[0].grid.drag_wieght: unknown key, did you mean 'drag_weight'?

:func:`load` validates *every* chart (units included) before anything is
computed or written, and raises :class:`~slingstab.errors.InputError`.
"""
from __future__ import annotations

import difflib
import math
import os
import re
import stat
import types
from pathlib import Path
from typing import Annotated, Any, ClassVar, Literal, Optional, Union, get_args, get_origin

import yaml
from pydantic import (
    AfterValidator,
    BaseModel,
    ConfigDict,
    Discriminator,
    Field,
    Tag,
    ValidationError,
    field_validator,
    model_validator,
)
from pydantic.json_schema import SkipJsonSchema
from pydantic_core import PydanticCustomError

from . import domain, units
from .errors import InputError
from .stems import MAX_NAME_LENGTH, NAME_PATTERN, NAME_RE  # noqa: F401  (public names re-exported)

SUPPORTED_VERSION = 1
#: The grid parameters every chart gives (τ̂, ``thrust_lag``, is optional).
PARAMETERS = domain.PARAMETERS[:4]
MAX_PANELS = 12


# --------------------------------------------------------------------------
# YAML with line numbers
# --------------------------------------------------------------------------
class LineDict(dict):
    """A mapping that remembers its own line and the line of each key."""

    line: int = 0
    key_lines: dict


class LineList(list):
    """A sequence that remembers its own line and the line of each item."""

    line: int = 0
    item_lines: list


class LineLoader(yaml.SafeLoader):
    """SafeLoader that returns :class:`LineDict` / :class:`LineList`, with YAML 1.2 numbers.

    YAML 1.1 (pyyaml's default) reads ``1:30`` as the sexagesimal 90, ``017`` as
    octal 15 and ``1_000`` as 1000, and ``1e3`` as a string; here only YAML 1.2
    core numbers are numbers (``1e3`` included) and everything else is a string.
    """


_INT_TAG, _FLOAT_TAG = "tag:yaml.org,2002:int", "tag:yaml.org,2002:float"
LineLoader.yaml_implicit_resolvers = {
    first: [(tag, rx) for tag, rx in resolvers if tag not in (_INT_TAG, _FLOAT_TAG)]
    for first, resolvers in yaml.SafeLoader.yaml_implicit_resolvers.items()
}
LineLoader.add_implicit_resolver(_INT_TAG, re.compile(r"^(?:[-+]?[0-9]+|0o[0-7]+|0x[0-9a-fA-F]+)$"),
                                 list("-+0123456789"))
LineLoader.add_implicit_resolver(
    _FLOAT_TAG, re.compile(rf"^(?:{units.NUMBER}|[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN))$"),
    list("-+0123456789."))
#: Longest integer literal read (Python refuses to convert more than 4300 digits anyway).
MAX_INT_DIGITS = 30


def _construct_int(loader, node):
    text = loader.construct_scalar(node)
    digits = text.lstrip("+-")
    if len(digits) > MAX_INT_DIGITS:
        raise yaml.constructor.ConstructorError(None, None, f"an integer of {len(digits)} digits is too long "
                                                f"(at most {MAX_INT_DIGITS})", node.start_mark)
    if digits[:2] in ("0o", "0x"):
        return int(text, 0)
    return int(text, 10)


class Unrepresentable(str):
    """A YAML number a double cannot hold (``1e999``, ``1e-999``); :func:`validate` refuses it, located."""

    why: str


def _construct_float(loader, node):
    """A YAML 1.2 float; a literal a double cannot hold is kept as :class:`Unrepresentable`, never inf or 0."""
    text = loader.construct_scalar(node)
    if re.fullmatch(units.NUMBER, text):
        try:
            return units.number_value(text)
        except units.OutOfRange as exc:
            out = Unrepresentable(text)
            out.why = str(exc)
            return out
    return yaml.SafeLoader.construct_yaml_float(loader, node)


def _unrepresentable(raw, path=()) -> list:
    """The locations of every :class:`Unrepresentable` number in ``raw``."""
    if isinstance(raw, Unrepresentable):
        return [(path, raw.why)]
    items = raw.items() if isinstance(raw, dict) else enumerate(raw) if isinstance(raw, list) else ()
    return [found for k, v in items for found in _unrepresentable(v, path + (k,))]


def _construct_mapping(loader, node):
    explicit = {id(k) for k, _ in node.value if k.tag != "tag:yaml.org,2002:merge"}
    loader.flatten_mapping(node)  # merge keys (<<: *base): merged pairs first, then this mapping's own
    out = LineDict()
    out.line = node.start_mark.line + 1
    out.key_lines = {}
    own = set()
    for key_node, value_node in node.value:
        key = loader.construct_object(key_node, deep=True)
        try:
            hash(key)
        except TypeError:
            raise yaml.constructor.ConstructorError(None, None, "unhashable key", key_node.start_mark) from None
        if key in own and id(key_node) in explicit:
            raise InputError(f"{{file}}:{key_node.start_mark.line + 1}: duplicate key {key!r}")
        if id(key_node) in explicit:
            own.add(key)  # a key of this mapping overrides a merged one, as YAML says
        out[key] = loader.construct_object(value_node, deep=True)
        out.key_lines[key] = key_node.start_mark.line + 1
    return out


def _construct_sequence(loader, node):
    out = LineList(loader.construct_object(child, deep=True) for child in node.value)
    out.line = node.start_mark.line + 1
    out.item_lines = [child.start_mark.line + 1 for child in node.value]
    return out


LineLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping)
LineLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_SEQUENCE_TAG, _construct_sequence)
LineLoader.add_constructor(_INT_TAG, _construct_int)
LineLoader.add_constructor(_FLOAT_TAG, _construct_float)


def plain(obj):
    """LineDict/LineList → dict/list (for yaml.safe_dump)."""
    if isinstance(obj, dict):
        return {k: plain(v) for k, v in obj.items()}
    if isinstance(obj, list):
        return [plain(v) for v in obj]
    return obj


# --------------------------------------------------------------------------
# Schema
# --------------------------------------------------------------------------
class Strict(BaseModel):
    """Base: unknown keys are errors (all of a model's errors are reported together, with hints)."""

    model_config = ConfigDict(extra="forbid", frozen=True, strict=True)  # true and "1e3" are not numbers


class Range(Strict):
    """A grid axis: ``num`` points from ``start`` to ``stop``, linear or log.

    Each parameter has its own subclass (:func:`range_of`), whose every value, not only its ends,
    must lie inside the parameter's domain.
    """

    #: The parameter whose domain every value must lie in ("" for a plain range).
    parameter: ClassVar[str] = ""
    start: float = Field(description="First value of the axis (finite).")
    stop: float = Field(description="Last value of the axis (finite, ≠ start).")
    num: int = Field(101, ge=2, le=domain.MAX_AXIS_POINTS, description="Number of points, both ends included.")
    spacing: Literal["linear", "log"] = Field(
        "linear", description="Even steps (linear) or even ratios (log, needs start, stop > 0).")

    @field_validator("start", "stop")
    @classmethod
    def _finite(cls, v):
        if not math.isfinite(v):
            raise ValueError("must be a finite number")
        return v

    @model_validator(mode="after")
    def _check(self):
        if self.start == self.stop:
            raise ValueError("start and stop must differ")
        if self.spacing == "log" and (self.start <= 0 or self.stop <= 0):
            raise ValueError("log spacing needs start > 0 and stop > 0")
        if self.parameter:
            values = self.values()
            i = domain.first_outside(self.parameter, values)  # a linear range from 0 can step into a gap
            if i is not None:
                raise ValueError(f"value {i} of the range, {units.shown(values[i])}, is outside the domain "
                                 f"({domain.describe(self.parameter).replace(', or inf', ', or .inf')})")
        return self

    def values(self):
        """The axis's ``num`` values from ``start`` to ``stop``, both included.

        Returns
        -------
        numpy.ndarray
            Evenly spaced (``linear``) or geometrically spaced (``log``) floats, in the
            parameter's own units.
        """
        import numpy as np

        if self.spacing == "log":
            return np.geomspace(self.start, self.stop, self.num)
        return np.linspace(self.start, self.stop, self.num)


def _spec_kind(v):
    if isinstance(v, dict):
        return "range"
    if isinstance(v, list):
        return "list"
    return "value"


def _in_domain(name: str, zero: bool | None = None):
    """A validator refusing a number outside ``name``'s domain (:mod:`slingstab.domain`)."""
    def check(v):
        why = domain.problem(name, v)
        if why is None and zero is False and v == 0:
            why = "must be > 0: with no load drag there is no critical length (Case II)"
        if why is not None:
            raise ValueError(why.replace(", or inf", ", or .inf"))  # YAML spells infinity .inf
        return v + 0.0  # -0 is 0, in titles and CSVs too

    return check


def domain_number(name: str, zero: bool | None = None):
    """A float inside the domain of ``name``: the validator and the JSON Schema both from :data:`domain.DOMAINS`."""
    return Annotated[float, AfterValidator(_in_domain(name, zero)),
                     Field(json_schema_extra=domain.json_schema(name, zero))]


def range_of(name: str) -> type:
    """The :class:`Range` of parameter ``name``: ends typed by its domain, every value checked."""
    number = domain_number(name)
    title = "".join(w.title() for w in name.split("_")) + "Range"
    ends = {end: Field(description=Range.model_fields[end].description) for end in ("start", "stop")}
    return type(title, (Range,), {"__module__": __name__, "__qualname__": title, "parameter": name, **ends,
                                  "__annotations__": {"start": number, "stop": number},
                                  "__doc__": f"A grid axis of {name}: every value inside its domain."})


def param_spec(name: str):
    """A grid parameter: one number, a list (panels) or a range (axis), each value in ``name``'s domain."""
    number = domain_number(name)
    return Annotated[
        Union[Annotated[number, Tag("value")],
              Annotated[list[number], Field(min_length=1, max_length=MAX_PANELS), Tag("list")],
              Annotated[range_of(name), Tag("range")]],
        Discriminator(_spec_kind),
    ]


def spec_values(spec) -> list[float]:
    """Every number a spec mentions (for range checks)."""
    if isinstance(spec, Range):
        return [spec.start, spec.stop]
    if isinstance(spec, list):
        return list(spec)
    return [spec]


class Grid(Strict):
    """The four nondimensional parameters: a number, a list (panels) or a range (axis)."""

    mass_ratio: Optional[param_spec("mass_ratio")] = Field(
        None, description="m̂ = m/M, load over helicopter mass [-].")
    length: Optional[param_spec("length")] = Field(
        None, description="ℓ̂ = ℓ g/v², tether length in units of v²/g [-].")
    drag_weight: Optional[param_spec("drag_weight")] = Field(
        None, description="D/W = tan θe, the load's drag over its weight [-].")
    ballistic_ratio: param_spec("ballistic_ratio") = Field(
        1.0, description="b = (K_H/M)/(K_L/m), helicopter over load ballistic coefficient [-]; 1 is the paper's"
                         " Case I.")
    thrust_lag: Optional[param_spec("thrust_lag")] = Field(
        None, description="τ̂ = τ g/v, lag of the thrust axes behind the flight path [-]; absent = 0, the "
                          "paper; .inf = thrust fixed in inertial axes.")

    def parameters(self) -> list[str]:
        """The grid's parameters: the four, and ``thrust_lag`` when given."""
        return list(PARAMETERS) + (["thrust_lag"] if self.thrust_lag is not None else [])

    def ranges(self) -> list[str]:
        """The names of the parameters given as a range (the plot's axes), in :meth:`parameters` order."""
        return [p for p in self.parameters() if isinstance(getattr(self, p), Range)]

    def lists(self) -> list[str]:
        """The names of the parameters given as a list (one panel per value), in :meth:`parameters` order."""
        return [p for p in self.parameters() if isinstance(getattr(self, p), list)]


Format = Literal["png", "svg", "pdf"]


#: Longest title: one line above a figure (a 900 000-character title took minutes to lay out).
MAX_TITLE_LENGTH = 200


def check_mathtext(text: str) -> None:
    """Raise ValueError if matplotlib would fail to draw ``text`` (a ``$…$`` that is not valid mathtext)."""
    unescaped = re.sub(r"\\\$", "", text)
    if unescaped.count("$") < 2:
        return  # plain text: matplotlib draws a lone $ as is
    from matplotlib.mathtext import MathTextParser

    parts = unescaped.split("$")
    if len(parts) % 2 == 0:
        return  # an odd number of '$': matplotlib draws the text as it is, no mathtext
    parser = MathTextParser("path")
    for math_part in parts[1::2]:
        try:
            parser.parse(f"${math_part}$")
        except Exception as exc:  # matplotlib raises ValueError with a multi-line caret diagram
            first = next((ln.strip() for ln in str(exc).splitlines() if ln.strip()), "")
            raise ValueError(f"is not valid mathtext: ${math_part[:40]}$ ({first[:60]})") from None


#: Smallest and largest figure width or height [m] (20 mm: a thumbnail; 1 m: a poster).
FIGURE_EXTENT = (0.02, 1.0)
#: Smallest and largest base text size [pt].
FONT_SIZES = (4.0, 36.0)


class FigureSpec(Strict):
    """A chart's printed size and text size, e.g. a journal column: ``{width: 89mm, font_size: 8}``.

    ``width``, ``height``: lengths with their unit (``3.5in``, ``89mm``, ``8.9cm``); a missing height
    keeps the chart's own aspect ratio; a row of panels that would each be narrower than 14 em of
    the base text flows into rows first.  ``font_size``: the base text size [pt]; titles, labels,
    legends and ticks keep their proportions to it.  The pixel size of a PNG is the size times the dpi.
    """

    width: Optional[str] = Field(None, description="Figure width, a length with its unit (3.5in, 89mm, 8.9cm); "
                                                   "default: the chart's own (6 to 6.4 in, wider with panels); "
                                                   "a row of panels too narrow at this width flows into rows.")
    height: Optional[str] = Field(None, description="Figure height, a length with its unit; default: the chart's "
                                                    "own aspect ratio at the given width.")
    font_size: Optional[float] = Field(None, description="Base text size [pt], 4 to 36 (default 9); titles, "
                                                         "labels, legends and ticks keep their proportions to it.")

    @field_validator("width", "height", mode="before")
    @classmethod
    def _extent(cls, v, info):
        if v is None:
            return v
        value = _parse_unit(v, "length", info.field_name)
        lo, hi = FIGURE_EXTENT
        if not lo <= value <= hi:
            raise ValueError(f"must be from {lo * 1000:g} mm to {hi * 1000:g} mm (got {v!r})")
        return str(v)

    @field_validator("font_size")
    @classmethod
    def _points(cls, v):
        lo, hi = FONT_SIZES
        if v is not None and not lo <= v <= hi:
            raise ValueError(f"must be from {lo:g} to {hi:g} (points) (got {v!r})")
        return v

    def inches(self, name: str) -> Optional[float]:
        """``width`` or ``height`` [in], None when not given."""
        from . import units

        text = getattr(self, name)
        return None if text is None else units.parse(text, "length", name) / units.TABLE["in"][0]


class ChartBase(Strict):
    """The fields every chart has, whatever its kind: its name (a file stem), title and formats."""

    name: str = Field(
        pattern=NAME_PATTERN, max_length=MAX_NAME_LENGTH,
        description="File stem of the chart's outputs: letters, digits, _ - . (at most 200 characters), unique "
                    "in the config.")
    title: Optional[str] = Field(
        None, max_length=MAX_TITLE_LENGTH, description="One-line figure title (matplotlib mathtext allowed); "
                                                       "default: generated from the parameters.")
    formats: list[Format] = Field(
        default_factory=lambda: ["png"], min_length=1, description="Figure formats to write (default "
                                                                   "[\"png\"]), no repeats.")
    figure: FigureSpec = Field(default_factory=FigureSpec, description="Printed size and text size of the "
                                                                       "figure (FigureSpec).")

    @field_validator("title")
    @classmethod
    def _title(cls, v):
        if v is not None:
            if any(ord(c) < 32 for c in v):
                raise ValueError("must be one line of text (no control characters)")
            check_mathtext(v)
        return v

    @field_validator("formats")
    @classmethod
    def _unique(cls, v):
        if len(set(v)) != len(v):
            raise ValueError("formats must not repeat")
        return v


Subsystem = Literal["longitudinal", "lateral", "combined"]
SUBSYSTEM_HELP = "Which motion: longitudinal [u, γ, q, δ], lateral [φ, r, ε], or combined (the worse of the two)."
OVERLAY_HELP = "Draw the paper's closed-form boundaries (red dashed) over the computed ones."


class GridChart(ChartBase):
    """Charts over a two-axis grid of (m̂, ℓ̂, D/W, b), with optional panels."""

    subsystem: Subsystem = Field("combined", description=SUBSYSTEM_HELP)
    grid: Grid = Field(description="The parameters: two ranges (the axes), the others numbers or lists (panels).")
    x: Optional[Literal["mass_ratio", "length", "drag_weight", "ballistic_ratio", "thrust_lag"]] = Field(
        None, description="Parameter on the horizontal axis; default: the first range of the grid.")
    y: Optional[Literal["mass_ratio", "length", "drag_weight", "ballistic_ratio", "thrust_lag"]] = Field(
        None, description="Parameter on the vertical axis; default: the other range (≠ x).")
    overlay_analytic: bool = Field(True, description=OVERLAY_HELP)

    @model_validator(mode="after")
    def _axes(self):
        ranges = self.grid.ranges()
        missing = [p for p in PARAMETERS if getattr(self.grid, p) is None]
        if missing:
            raise PydanticCustomError("located", "{field}: missing (give a number, a list or a range)",
                                      {"loc": ("grid",), "field": missing[0]})
        if len(ranges) != 2:
            raise PydanticCustomError(
                "located", "exactly two parameters must be ranges (start/stop/num), got {n}{which}",
                {"loc": ("grid",), "n": len(ranges), "which": f" ({', '.join(ranges)})" if ranges else ""})
        if self.x is not None and self.x == self.y:
            raise PydanticCustomError("located", "x and y are both '{name}'; give two different ranges",
                                      {"loc": ("y",), "name": self.x})
        for axis in ("x", "y"):
            name = getattr(self, axis)
            if name is not None and name not in ranges:
                raise PydanticCustomError("located", "'{name}' is not a range in grid (ranges: {r})",
                                          {"loc": (axis,), "name": name, "r": ", ".join(ranges)})
        npanels = 1
        for p in self.grid.lists():
            npanels *= len(getattr(self.grid, p))
        if len(self.grid.lists()) > 2 or npanels > MAX_PANELS:
            raise PydanticCustomError("located", "at most two list-valued parameters and {m} panels",
                                      {"loc": ("grid",), "m": MAX_PANELS})
        return self

    def axes(self) -> tuple[str, str]:
        """(x, y) parameter names; by default m̂ goes on y when it is a range."""
        ranges = self.grid.ranges()
        x, y = self.x, self.y
        if x is None and y is None:
            y = "mass_ratio" if "mass_ratio" in ranges else ranges[1]
        if x is None:
            x = next(p for p in ranges if p != y)
        if y is None:
            y = next(p for p in ranges if p != x)
        return x, y


class StabilityRegionChart(GridChart):
    """The verdict (stable, static, dynamic, …) at each grid point (Figs. 2 and 5)."""

    kind: Literal["stability-region"] = Field(description="The chart type.")


class GrowthRateChart(GridChart):
    """The largest real part of the eigenvalues at each grid point [1/(v/g)]."""

    kind: Literal["growth-rate"] = Field(description="The chart type.")


class CriticalLengthChart(ChartBase):
    """ℓ̂c against D/W (Fig. 3); one curve per (m̂, b, τ̂) (:func:`slingstab.critical.critical_length_vs_drag`)."""

    kind: Literal["critical-length"] = Field(description="The chart type.")
    subsystem: Subsystem = Field("combined", description=SUBSYSTEM_HELP)
    grid: Grid = Field(
        description="drag_weight a range (the axis), mass_ratio and ballistic_ratio numbers or lists (one curve"
                    " each), no length.")
    overlay_analytic: bool = Field(True, description=OVERLAY_HELP)

    @model_validator(mode="after")
    def _axes(self):
        g = self.grid
        if not isinstance(g.drag_weight, Range):
            raise PydanticCustomError("located", "must be a range (start/stop/num) for a critical-length chart",
                                      {"loc": ("grid", "drag_weight")})
        if g.length is not None:
            raise PydanticCustomError("located", "not used by a critical-length chart (ℓ̂c is the result)",
                                      {"loc": ("grid", "length")})
        if g.mass_ratio is None:
            raise PydanticCustomError("located", "missing (a number or a list)", {"loc": ("grid", "mass_ratio")})
        for p in ("mass_ratio", "ballistic_ratio", "thrust_lag"):
            if isinstance(getattr(g, p), Range):
                raise PydanticCustomError("located", "must be a number or a list here (one curve per value)",
                                          {"loc": ("grid", p)})
        return self


def _parse_unit(text, kind, where):
    from . import units

    try:
        return units.parse(str(text), kind, where)
    except InputError as exc:
        # units.parse prefixes the field; keep only its explanation
        raise ValueError(str(exc).split(": ", 1)[-1]) from None


class VehicleSpec(Strict):
    """A dimensional vehicle: strings with units, or ``preset: ch54`` plus overrides."""

    preset: Optional[Literal["ch54"]] = Field(
        None, description="Start from the paper's CH-54 with an empty conex box; the other keys override it.")
    helicopter_mass: Optional[str] = Field(None, description="M with a unit, e.g. \"620 slug\".")
    load_mass: Optional[str] = Field(None, description="m with a unit, e.g. \"46.6 slug\".")
    speed: Optional[str] = Field(
        None, description="Reference airspeed v with a unit, e.g. \"100 kt\" (a quoted drag_weight applies at "
                          "it).")
    load_drag_area: Optional[str] = Field(None, description="Load drag area C_D·S with a unit, e.g. \"64 ft^2\".")
    helicopter_drag_area: Optional[str] = Field(
        None, description="Helicopter drag area f with a unit (gives b); absent: b = 1.")
    drag_weight: Optional[domain_number("drag_weight", zero=False)] = Field(
        None, description="Load D/W at speed, instead of load_drag_area [-].")
    air_density: Optional[str] = Field(
        None, description="Air density ρ with a unit; default sea-level ISA, 1.225 kg/m^3.")

    @field_validator("helicopter_mass", "load_mass", "speed", "load_drag_area", "helicopter_drag_area",
                     "air_density", mode="before")
    @classmethod
    def _units(cls, v, info):
        if v is None:
            return v
        kind = {"helicopter_mass": "mass", "load_mass": "mass", "speed": "speed", "load_drag_area": "area",
                "helicopter_drag_area": "area", "air_density": "density"}[info.field_name]
        value = _parse_unit(v, kind, info.field_name)
        if not value > 0:
            raise ValueError(f"must be > 0 (got {v!r})")
        return str(v)

    @model_validator(mode="after")
    def _complete(self):
        if self.preset is None:
            missing = [f for f in ("helicopter_mass", "load_mass", "speed") if getattr(self, f) is None]
            if missing:
                raise PydanticCustomError("located", "missing (or use preset: ch54)", {"loc": (missing[0],)})
            if self.load_drag_area is None and self.drag_weight is None:
                raise PydanticCustomError("located", "missing: give load_drag_area or drag_weight",
                                          {"loc": ("load_drag_area",)})
        else:
            fixed = [f for f in ("helicopter_mass", "load_mass", "speed", "load_drag_area", "air_density")
                     if getattr(self, f) is not None]
            if fixed:
                raise PydanticCustomError("located", "fixed by preset: ch54 (only helicopter_drag_area and "
                                          "drag_weight may be added)", {"loc": (fixed[0],)})
        return self

    def length_unit(self) -> str:
        """"ft" for the preset or a vehicle given in imperial units (slug, lb, ft²), else "m"."""
        from . import units

        if self.preset is not None:
            return "ft"
        for text in (self.load_mass, self.helicopter_mass, self.load_drag_area, self.helicopter_drag_area):
            if text is not None and re.search(r"slug|lb|ft|in|sq_ft", units.split(text)[1]):
                return "ft"
        return "m"

    def build(self):
        """The :class:`~slingstab.vehicle.Vehicle` in SI units."""
        from . import units, vehicle

        kw = {}
        if self.helicopter_drag_area is not None:
            kw["helicopter_drag_area"] = units.parse(self.helicopter_drag_area, "area", "helicopter_drag_area")
        if self.preset == "ch54":
            veh = vehicle.ch54(**kw)
            if self.drag_weight is not None:
                veh = vehicle.Vehicle(**{**veh.__dict__, "drag_weight": self.drag_weight})
            return veh
        if self.load_drag_area is not None:
            kw["load_drag_area"] = units.parse(self.load_drag_area, "area", "load_drag_area")
        if self.air_density is not None:
            kw["air_density"] = units.parse(self.air_density, "density", "air_density")
        return vehicle.Vehicle(
            helicopter_mass=units.parse(self.helicopter_mass, "mass", "helicopter_mass"),
            load_mass=units.parse(self.load_mass, "mass", "load_mass"),
            speed=units.parse(self.speed, "speed", "speed"),
            drag_weight=math.nan if self.drag_weight is None else self.drag_weight,
            **kw,
        )


class QuantityRange(Strict):
    """``num`` values from ``start`` to ``stop``, quantities with units of the class's ``KIND``."""

    KIND: ClassVar[str] = "speed"
    start: str = Field(description="First value with a unit, e.g. \"40 kt\" or \"50 ft\" (> 0).")
    stop: str = Field(description="Last value with a unit (> start).")
    num: int = Field(200, ge=2, le=domain.MAX_AXIS_POINTS, description="Number of values, both ends included.")
    spacing: Literal["linear", "log"] = Field("linear", description="Even steps (linear) or even ratios (log).")

    @field_validator("start", "stop", mode="before")
    @classmethod
    def _quantity(cls, v, info):
        if not _parse_unit(v, cls.KIND, info.field_name) > 0:
            raise ValueError(f"must be > 0 (got {v!r})")
        return str(v)

    @model_validator(mode="after")
    def _order(self):
        from . import units

        if units.parse(self.start, self.KIND, "start") >= units.parse(self.stop, self.KIND, "stop"):
            raise PydanticCustomError("located", "must be greater than start", {"loc": ("stop",)})
        return self

    def ends(self) -> tuple[float, float]:
        """(start, stop) in SI units."""
        from . import units

        return units.parse(self.start, self.KIND, "start"), units.parse(self.stop, self.KIND, "stop")

    def values(self):
        """The values in SI units [m/s or m]."""
        import numpy as np

        return (np.geomspace if self.spacing == "log" else np.linspace)(*self.ends(), self.num)


class SpeedRange(QuantityRange):
    """Airspeeds, e.g. ``{start: 20kt, stop: 120kt, num: 101}``."""

    KIND: ClassVar[str] = "speed"


class TetherRange(QuantityRange):
    """Tether lengths, e.g. ``{start: 50ft, stop: 20000ft, num: 161, spacing: log}``."""

    KIND: ClassVar[str] = "length"
    num: int = Field(161, ge=2, le=domain.MAX_AXIS_POINTS, description="Number of lengths, both ends included.")


def _vehicle_domain(spec, speed: SpeedRange, tether: Optional[TetherRange] = None):
    """Refuse a vehicle chart whose m̂, D/W, b (and ℓ̂) at the ends of its ranges leave their domains."""
    from . import domain, units

    try:
        veh = spec.build()
    except InputError as exc:
        raise PydanticCustomError("located", "{msg}", {"loc": ("vehicle",), "msg": str(exc)}) from None
    lengths = [] if tether is None else [("tether", end, getattr(tether, end)) for end in ("start", "stop")]
    for end in ("start", "stop"):
        text = getattr(speed, end)
        try:
            p = veh.at_speed(units.parse(text, "speed", end)).nondimensional()
        except InputError as exc:
            raise PydanticCustomError("located", "{msg}", {"loc": ("speed", end), "msg": str(exc)}) from None
        checks = [(name, getattr(p, name), ("speed", end), text) for name in
                  ("mass_ratio", "drag_weight", "ballistic_ratio")]
        checks += [("length", units.parse(t, "length", e) / p.unit_length, (key, e), f"{t} and {text}")
                   for key, e, t in lengths]
        for name, value, loc, at in checks:
            why = domain.problem(name, value)
            if why is not None:
                raise PydanticCustomError("located", "{what} at {at} is outside its domain: {why}",
                                          {"loc": loc, "what": name.replace("_", " "), "at": at, "why": why})


LengthUnit = Literal["ft", "m"]


class VehicleChart(ChartBase):
    """Charts of one dimensional vehicle over a range of airspeeds."""

    subsystem: Subsystem = Field("combined", description=SUBSYSTEM_HELP)
    vehicle: VehicleSpec = Field(description="The helicopter and load, dimensional.")
    speed: SpeedRange = Field(description="The airspeed axis.")
    overlay_analytic: bool = Field(True, description=OVERLAY_HELP)
    length_unit: Optional[LengthUnit] = Field(
        None, description="Unit of the tether lengths drawn: ft or m; default: the vehicle's own (ft for the preset "
                          "and for slug, lb or ft² inputs, else m).")

    def unit(self) -> str:
        """The length unit of the figure: ``length_unit``, else the vehicle's own."""
        return self.length_unit or self.vehicle.length_unit()


class CriticalLengthSpeedChart(VehicleChart):
    """Dimensional ℓc (ft or m) against airspeed (kt), Eq. (18)."""

    kind: Literal["critical-length-speed"] = Field(description="The chart type.")

    @model_validator(mode="after")
    def _in_domain(self):
        """m̂, D/W at both ends of the speed range and b inside their domains (what chart will compute)."""
        _vehicle_domain(self.vehicle, self.speed)
        return self


class StabilityRegionSpeedChart(VehicleChart):
    """Stability regions of one vehicle over airspeed (kt) × tether length (ft or m), critical length on it."""

    kind: Literal["stability-region-speed"] = Field(description="The chart type.")
    tether: TetherRange = Field(description="The tether-length axis.")

    @model_validator(mode="after")
    def _in_domain(self):
        """m̂, D/W, b and ℓ̂ at the corners of the speed × tether plane inside their domains."""
        _vehicle_domain(self.vehicle, self.speed, self.tether)
        return self


class CriticalLengthLagChart(ChartBase):
    """ℓ̂c against the thrust lag τ̂; one curve per m̂ (critical.py, root-finding)."""

    kind: Literal["critical-length-lag"] = Field(description="The chart type.")
    grid: Grid = Field(
        description="thrust_lag a range (the axis), mass_ratio a number or list (one curve each), drag_weight "
                    "and ballistic_ratio one number, no length.")

    @model_validator(mode="after")
    def _axes(self):
        g = self.grid
        if not isinstance(g.thrust_lag, Range):
            raise PydanticCustomError("located", "must be a range (start/stop/num) for a critical-length-lag chart",
                                      {"loc": ("grid", "thrust_lag")})
        if g.length is not None:
            raise PydanticCustomError("located", "not used by a critical-length-lag chart (ℓ̂c is the result)",
                                      {"loc": ("grid", "length")})
        if g.mass_ratio is None or isinstance(g.mass_ratio, Range):
            raise PydanticCustomError("located", "give a number or a list", {"loc": ("grid", "mass_ratio")})
        for p in ("drag_weight", "ballistic_ratio"):
            v = getattr(g, p)
            if v is None or isinstance(v, (Range, list)) or (p == "drag_weight" and v == 0):
                raise PydanticCustomError("located", "must be one number (> 0) here", {"loc": ("grid", p)})
        return self


KINDS = ("stability-region", "critical-length", "critical-length-speed", "growth-rate", "critical-length-lag",
         "stability-region-speed")
#: Top-level keys matching this are the user's (a place for anchors to merge with ``<<: *name``).
USER_KEYS = "^x-"


class UnknownChart(ChartBase):
    """A chart whose kind is missing or matches no kind: its common fields are still validated."""

    model_config = ConfigDict(extra="allow", frozen=True, strict=True)
    kind: str

    @field_validator("kind", mode="before")
    @classmethod
    def _unknown(cls, v):
        raise ValueError(f"unknown chart kind {v!r} (one of: {', '.join(KINDS)})")


def _chart_kind(v) -> str:
    """The kind a chart is validated as: its own, else the closest one (so its other errors show), else unknown."""
    kind = v.get("kind") if isinstance(v, dict) else None
    if kind in KINDS:
        return kind
    close = difflib.get_close_matches(str(kind), KINDS, n=1, cutoff=0.5) if isinstance(kind, str) else []
    return close[0] if close else "unknown"


Chart = Annotated[
    Union[Annotated[StabilityRegionChart, Tag("stability-region")], Annotated[GrowthRateChart, Tag("growth-rate")],
          Annotated[CriticalLengthChart, Tag("critical-length")],
          Annotated[CriticalLengthSpeedChart, Tag("critical-length-speed")],
          Annotated[CriticalLengthLagChart, Tag("critical-length-lag")],
          Annotated[StabilityRegionSpeedChart, Tag("stability-region-speed")],
          Annotated[SkipJsonSchema[UnknownChart], Tag("unknown")]],
    Discriminator(_chart_kind),
]


class Config(Strict):
    """A chart config: its format version and the charts to draw (top-level ``x-`` keys are the user's)."""

    model_config = ConfigDict(extra="forbid", frozen=True, strict=True,
                              json_schema_extra={"patternProperties": {USER_KEYS: {}}})
    version: int = Field(ge=1, le=SUPPORTED_VERSION,
                         description=f"Config format version; this slingstab reads {SUPPORTED_VERSION}.")
    charts: list[Chart] = Field(min_length=1, description="The charts, each selected by its kind; names unique.")

    @field_validator("version", mode="before")
    @classmethod
    def _version(cls, v):
        if isinstance(v, bool) or not isinstance(v, int):
            raise ValueError(f"must be the integer {SUPPORTED_VERSION}")
        return v

    @model_validator(mode="after")
    def _names(self):
        seen = set()
        for i, chart in enumerate(self.charts):
            if chart.name in seen:
                raise PydanticCustomError("located", "duplicate chart name '{name}'",
                                          {"loc": ("charts", i, "name"), "name": chart.name})
            seen.add(chart.name)
        return self


# --------------------------------------------------------------------------
# Loading and error reporting
# --------------------------------------------------------------------------
_TAGS = set(KINDS) | {"value", "list", "range", "unknown"}


def _locate(raw, loc):
    """Walk ``raw`` along a pydantic ``loc``; return (field path, line)."""
    node, line, parts = raw, getattr(raw, "line", 1), []
    for elem in loc:
        if isinstance(node, dict) and elem in node:
            line = node.key_lines.get(elem, line) if isinstance(node, LineDict) else line
            parts.append(f".{elem}" if parts else str(elem))
            node = node[elem]
        elif isinstance(node, list) and isinstance(elem, int) and 0 <= elem < len(node):
            line = node.item_lines[elem] if isinstance(node, LineList) else line
            parts.append(f"[{elem}]")
            node = node[elem]
        elif isinstance(elem, str) and (elem in _TAGS or "[" in elem):
            continue  # a union member's tag, not a key
        else:
            parts.append(f".{elem}" if parts else str(elem))  # a missing key: name it
            node = None
    return "".join(parts), line


def _leaves(t) -> list:
    """The types an annotation may hold: Annotated, Optional and Union unwrapped."""
    if get_origin(t) is Annotated or isinstance(t, SkipJsonSchema):
        return _leaves(get_args(t)[0] if get_origin(t) is Annotated else t.__class__)
    if get_origin(t) in (Union, types.UnionType):
        return [leaf for a in get_args(t) for leaf in _leaves(a)]
    return [t]


def _models(t) -> list:
    """The pydantic models among the types an annotation may hold (:func:`_leaves`)."""
    # get_origin first: Python 3.10 counts a generic alias such as list[float] as a type
    return [leaf for leaf in _leaves(t) if get_origin(leaf) is None and isinstance(leaf, type)
            and issubclass(leaf, BaseModel)]


def valid_keys(loc) -> list[str]:
    """The keys of the model at a pydantic error location (union tags followed), for "did you mean"."""
    here = [Config]
    for elem in loc:
        step = []
        for t in here:
            for model in _models(t):
                kind = model.model_fields.get("kind")
                if elem in model.model_fields:
                    step.append(model.model_fields[elem].annotation)
                elif elem == "range" or (elem in KINDS and kind is not None and get_args(kind.annotation) == (elem,)):
                    step.append(model)  # a union's tag: the member it names
            if isinstance(elem, int) or elem == "list":
                step += [get_args(leaf)[0] for leaf in _leaves(t) if get_origin(leaf) is list]
        here = step
    return [k for t in here for m in _models(t) for k in m.model_fields]


def _unknown_key(loc) -> str:
    key, valid = loc[-1], valid_keys(loc[:-1])
    close = difflib.get_close_matches(str(key), valid, n=1, cutoff=0.5)
    return "unknown key" + (f", did you mean {close[0]!r}?" if close else f" (valid keys: {', '.join(valid)})")


#: Messages of pydantic's constraint errors on fields whose constraint is declared as a Field.
_FIELD_MESSAGES = {
    ("version", "less_than_equal"): "{input} is newer than this slingstab supports (version {v}); upgrade slingstab",
    ("version", "greater_than_equal"): "must be {v}",
    ("name", "string_pattern_mismatch"): "must be a file-name stem: letters, digits, '_', '-', '.' (no '/' or spaces)",
    ("name", "string_too_long"): "must be at most {n} characters (got {length})",
}


def _message(err) -> tuple[tuple, str]:
    typ, loc, msg, ctx = err["type"], tuple(err["loc"]), err["msg"], err.get("ctx") or {}
    if typ == "extra_forbidden":
        return loc, _unknown_key(loc)
    if loc and (loc[-1], typ) in _FIELD_MESSAGES:
        value = err.get("input")
        shown = str(value) if isinstance(value, int) and abs(value) < 10**6 else "a number"
        return loc, _FIELD_MESSAGES[loc[-1], typ].format(
            input=shown, v=SUPPORTED_VERSION, n=MAX_NAME_LENGTH, length=len(value) if isinstance(value, str) else 0)
    if loc and loc[-1] == "kind" and typ in ("literal_error", "missing"):
        if typ == "missing":
            return loc, f"missing (one of: {', '.join(KINDS)})"
        return loc, f"unknown chart kind {err.get('input')!r}, did you mean {ctx.get('expected')}?"
    if typ == "located":
        extra = tuple(ctx.get("loc", ()))
        if "field" in ctx:
            extra = extra + (ctx["field"],)
            msg = msg.split(": ", 1)[1]
        return loc + extra, msg
    if typ in ("union_tag_invalid", "union_tag_not_found"):
        tag = ctx.get("tag")
        if tag is None:
            return loc + ("kind",), f"missing (one of: {', '.join(KINDS)})"
        close = difflib.get_close_matches(str(tag), KINDS, n=1, cutoff=0.5)
        hint = f", did you mean {close[0]!r}?" if close else f" (one of: {', '.join(KINDS)})"
        return loc + ("kind",), f"unknown chart kind {tag!r}{hint}"
    if typ == "missing":
        return loc, "missing"
    if typ == "literal_error" and "expected" in ctx:
        return loc, f"must be {ctx['expected']} (got {err.get('input')!r})"
    if typ.endswith("_type") and "input" in err:  # strict types: say what was there instead
        shown = repr(err["input"])
        msg = f"{msg} (got {shown if len(shown) <= 40 else shown[:37] + '...'}" + (
            ", a boolean" if isinstance(err["input"], bool) else
            ", a string: write numbers unquoted" if isinstance(err["input"], str) and typ in ("float_type", "int_type")
            else "") + ")"
    msg = re.sub(r"^(Value error|Assertion failed), ", "", msg)
    if msg and msg[0].isupper() and not msg[:2].isupper():
        msg = msg[0].lower() + msg[1:]
    return loc, msg


#: A config larger than this is refused before it is parsed.
MAX_CONFIG_BYTES = 1 << 20
#: Most YAML nodes a config may expand to once aliases are followed.
MAX_NODES = 100_000


#: Deepest nesting of mappings and sequences a config may have.
MAX_DEPTH = 64


def _check_nodes(root) -> None:
    """Refuse, before anything is built, a composed YAML graph that is cyclic, too deep or too large.

    Counts nodes as they would be after alias expansion, without expanding
    (memoized on node identity); iterative, so no nesting depth can exhaust the stack.
    """
    sizes: dict[int, int] = {}
    open_nodes: set[int] = set()  # on the current path: meeting one again is a self-referencing alias
    stack = [(root, False, 1)]
    while stack:
        node, done, depth = stack.pop()
        if id(node) in sizes:
            continue
        if isinstance(node, yaml.MappingNode):
            children = [n for pair in node.value for n in pair]
        elif isinstance(node, yaml.SequenceNode):
            children = list(node.value)
        else:
            sizes[id(node)] = 1
            continue
        if done:
            open_nodes.discard(id(node))
            sizes[id(node)] = min(1 + sum(sizes[id(c)] for c in children), MAX_NODES + 1)
            continue
        if depth > MAX_DEPTH:
            raise InputError(f"{{file}}:{node.start_mark.line + 1}: nested more than {MAX_DEPTH} levels deep; refused")
        open_nodes.add(id(node))
        stack.append((node, True, depth))
        for c in children:
            if id(c) in open_nodes:
                raise InputError(f"{{file}}:{c.start_mark.line + 1}: an alias refers to the node that contains "
                                 f"it (a recursive structure); refused")
            if id(c) not in sizes:
                stack.append((c, False, depth + 1))
    if sizes[id(root)] > MAX_NODES:
        raise InputError(f"{{file}}:{root.start_mark.line + 1}: the config expands to more than {MAX_NODES:,} "
                         f"YAML nodes (nested aliases?); refused")


def _load_yaml(text: str):
    loader = LineLoader(text)
    try:
        node = loader.get_single_node()
        if node is None:
            return None
        _check_nodes(node)
        return loader.construct_document(node)
    finally:
        loader.dispose()


#: What a config that is not a mapping (a list, a number) is told.
NOT_A_MAPPING = "the config must be a mapping with 'version' and 'charts'"


def parse_yaml(text: str, filename: str = "<config>"):
    """YAML text → LineDict; syntax errors become located InputErrors.

    Safe loading only (no Python tags); alias bombs are refused after
    composing, before anything is built.
    """
    try:
        raw = _load_yaml(text)
    except RecursionError:  # pyyaml's composer recurses once per nesting level
        raise InputError(f"{filename}: nested too deeply to read (at most {MAX_DEPTH} levels); refused") from None
    except InputError as exc:
        raise InputError(str(exc).replace("{file}", filename)) from None
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line = mark.line + 1 if mark else 1
        raise InputError(f"{filename}:{line}: invalid YAML: {exc.problem or exc.context}") from None
    except yaml.reader.ReaderError as exc:
        line = text[: exc.position].count("\n") + 1
        raise InputError(f"{filename}:{line}: invalid YAML: {exc.reason} (character {exc.character!r})") from None
    except yaml.YAMLError as exc:
        raise InputError(f"{filename}: invalid YAML: {' '.join(str(exc).split())}") from None
    if not isinstance(raw, dict):
        raise InputError(f"{filename}:1: {NOT_A_MAPPING}")
    return raw


class ConfigErrors(InputError):
    """Every validation error of a config, one located message each (``messages``).

    ``str()`` is the first message plus the count of the others, for one-line reports.
    """

    def __init__(self, messages: list[str]):
        self.messages = list(messages)
        more = f" (and {len(messages) - 1} more)" if len(messages) > 1 else ""
        super().__init__(messages[0] + more)


def validate(raw, filename: str = "<config>") -> Config:
    """Validate a parsed config; errors become a :class:`ConfigErrors` listing each, in file order.

    Parameters
    ----------
    raw : dict
        The parsed YAML (:func:`parse_yaml`), or a dict of the same keys.
    filename : str
        Named in the messages.

    Raises
    ------
    ConfigErrors
        Every error, one located line each; a ``raw`` that is not a mapping is one of them,
        in the words a YAML file that is not a mapping gets.

    Examples
    --------
    >>> validate([1, 2])
    Traceback (most recent call last):
    ...
    slingstab.config.ConfigErrors: <config>:1: the config must be a mapping with 'version' and 'charts'
    """
    if not isinstance(raw, dict):  # as parse_yaml gives it (a LineDict)
        raise ConfigErrors([f"{filename}:1: {NOT_A_MAPPING}"])
    problems = _unrepresentable(raw)
    if not problems:
        try:
            return Config.model_validate({k: v for k, v in raw.items()
                                          if not (isinstance(k, str) and re.match(USER_KEYS, k))})
        except ValidationError as exc:
            problems = _problems(exc.errors(include_url=False))
    located = []
    for loc, msg in problems:
        field, line = _locate(raw, loc)
        text = f"{filename}:{line}: {field or 'config'}: {msg}"
        located.append((line, " ".join(text.split())))  # one line each, whatever the keys hold
    messages = list(dict.fromkeys(m for _, m in sorted(located, key=lambda x: x[0])))
    raise ConfigErrors(messages) from None


def _problems(errors) -> list:
    """(location, message) of each error; a field reported missing beside its misspelling is said once."""
    out = [_message(err) for err in errors]
    misspelt = {loc[:-1] + (m.split("'")[1],) for loc, m in out if m.startswith("unknown key, did you mean")}
    return [(loc, m) for loc, m in out if not (m == "missing" and loc in misspelt)]


def load(path) -> tuple[Config, Any]:
    """Read and validate a YAML config file.

    Returns
    -------
    config : Config
    raw : LineDict
        The parsed YAML (for the per-chart config copies).
    """
    given = str(path) or "''"  # file-level errors name the path as the user typed it
    path = Path(path)
    try:
        with open(path, "rb") as fh:  # a FIFO or /dev/zero works too: never more than the limit is read
            size = os.fstat(fh.fileno()).st_size
            if stat.S_ISREG(os.fstat(fh.fileno()).st_mode) and size > MAX_CONFIG_BYTES:
                raise InputError(f"{given}: {size / 2**20:.1f} MiB is too large for a config "
                                 f"(at most {MAX_CONFIG_BYTES >> 20} MiB)")
            data = fh.read(MAX_CONFIG_BYTES + 1)
        if len(data) > MAX_CONFIG_BYTES:
            raise InputError(f"{given}: more than {MAX_CONFIG_BYTES >> 20} MiB, too large for a config")
        text = data.decode("utf-8")
    except FileNotFoundError:
        raise InputError(f"config file not found: {str(path)!r}") from None
    except UnicodeDecodeError as exc:
        raise InputError(f"{given}: cannot read config: not UTF-8 text (byte {exc.start})") from None
    except OSError as exc:
        raise InputError(f"{given}: cannot read config: {exc.strerror or exc}") from None
    raw = parse_yaml(text, path.name)
    return validate(raw, path.name), raw


def chart_yaml(raw, index: int, formats=None) -> str:
    """A standalone config (version + this one chart) as YAML text.

    ``formats``, the formats the chart was drawn in, is recorded when it differs from the chart's
    own (a ``--format`` on the command line), so that the copy redraws what was written.
    """
    chart = plain(raw["charts"][index])
    own = chart.get("formats", ChartBase.model_fields["formats"].default_factory())
    if formats is not None and list(formats) != list(own):
        chart["formats"] = list(formats)
    return yaml.safe_dump({"version": SUPPORTED_VERSION, "charts": [chart]}, sort_keys=False, allow_unicode=True)
