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
import re
from pathlib import Path
from typing import Annotated, Any, Literal, Optional, Union

import yaml
from pydantic import (
    BaseModel,
    ConfigDict,
    Discriminator,
    Field,
    Tag,
    ValidationError,
    field_validator,
    model_validator,
)
from pydantic_core import PydanticCustomError

from .errors import InputError

SUPPORTED_VERSION = 1
PARAMETERS = ("mass_ratio", "length", "drag_weight", "ballistic_ratio")
MAX_AXIS_POINTS = 4000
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
    """SafeLoader that returns :class:`LineDict` / :class:`LineList`."""


def _construct_mapping(loader, node):
    loader.flatten_mapping(node)
    out = LineDict()
    out.line = node.start_mark.line + 1
    out.key_lines = {}
    for key_node, value_node in node.value:
        key = loader.construct_object(key_node, deep=True)
        try:
            hash(key)
        except TypeError:
            raise yaml.constructor.ConstructorError(None, None, "unhashable key", key_node.start_mark) from None
        if key in out:
            raise InputError(f"{{file}}:{key_node.start_mark.line + 1}: duplicate key {key!r}")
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
    """Base: unknown keys are errors that suggest the closest valid key."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    @model_validator(mode="before")
    @classmethod
    def _unknown_keys(cls, data):
        if isinstance(data, dict):
            valid = list(cls.model_fields)
            for key in data:
                if key not in valid:
                    close = difflib.get_close_matches(str(key), valid, n=1, cutoff=0.5)
                    hint = f", did you mean {close[0]!r}?" if close else f" (valid keys: {', '.join(valid)})"
                    raise PydanticCustomError("unknown_key", "unknown key{hint}", {"key": key, "hint": hint})
        return data


class Range(Strict):
    """A grid axis: ``num`` points from ``start`` to ``stop``, linear or log."""

    start: float
    stop: float
    num: int = Field(101, ge=2, le=MAX_AXIS_POINTS)
    spacing: Literal["linear", "log"] = "linear"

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
        return self

    def values(self):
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


FiniteList = Annotated[list[float], Field(min_length=1, max_length=MAX_PANELS)]
ParamSpec = Annotated[
    Union[Annotated[float, Tag("value")], Annotated[FiniteList, Tag("list")], Annotated[Range, Tag("range")]],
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

    mass_ratio: Optional[ParamSpec] = None
    length: Optional[ParamSpec] = None
    drag_weight: Optional[ParamSpec] = None
    ballistic_ratio: ParamSpec = 1.0

    @field_validator("mass_ratio", "length", "ballistic_ratio")
    @classmethod
    def _positive(cls, v):
        if v is not None and not all(math.isfinite(x) and x > 0 for x in spec_values(v)):
            bad = next(x for x in spec_values(v) if not (math.isfinite(x) and x > 0))
            raise ValueError(f"must be > 0 (got {bad:g})")
        return v

    @field_validator("drag_weight")
    @classmethod
    def _nonnegative(cls, v):
        if v is not None and not all(math.isfinite(x) and x >= 0 for x in spec_values(v)):
            bad = next(x for x in spec_values(v) if not (math.isfinite(x) and x >= 0))
            raise ValueError(f"must be >= 0 (got {bad:g})")
        return v

    def ranges(self) -> list[str]:
        return [p for p in PARAMETERS if isinstance(getattr(self, p), Range)]

    def lists(self) -> list[str]:
        return [p for p in PARAMETERS if isinstance(getattr(self, p), list)]


#: A chart name is a file stem; \Z, not $, so that "c1\n" is refused.
NAME_RE = re.compile(r"\A[A-Za-z0-9][A-Za-z0-9_.-]*\Z")
#: Longest chart name: ".NAME.<8>.yaml" temporaries must fit the 255-byte NAME_MAX.
MAX_NAME_LENGTH = 200
Format = Literal["png", "svg", "pdf"]


class ChartBase(Strict):
    name: str
    title: Optional[str] = None
    formats: list[Format] = Field(default_factory=lambda: ["png"], min_length=1)

    @field_validator("name")
    @classmethod
    def _name(cls, v):
        if not NAME_RE.match(v):
            raise ValueError("must be a file-name stem: letters, digits, '_', '-', '.' (no '/' or spaces)")
        if len(v) > MAX_NAME_LENGTH:
            raise ValueError(f"must be at most {MAX_NAME_LENGTH} characters (got {len(v)})")
        return v

    @field_validator("formats")
    @classmethod
    def _unique(cls, v):
        if len(set(v)) != len(v):
            raise ValueError("formats must not repeat")
        return v


Subsystem = Literal["longitudinal", "lateral", "combined"]


class GridChart(ChartBase):
    """Charts over a two-axis grid of (m̂, ℓ̂, D/W, b), with optional panels."""

    subsystem: Subsystem = "combined"
    grid: Grid
    x: Optional[Literal["mass_ratio", "length", "drag_weight", "ballistic_ratio"]] = None
    y: Optional[Literal["mass_ratio", "length", "drag_weight", "ballistic_ratio"]] = None
    overlay_analytic: bool = True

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
    kind: Literal["stability-region"]


class GrowthRateChart(GridChart):
    kind: Literal["growth-rate"]


class CriticalLengthChart(ChartBase):
    """ℓ̂c against D/W (Fig. 3); one curve per (m̂, b)."""

    kind: Literal["critical-length"]
    subsystem: Subsystem = "combined"
    grid: Grid
    overlay_analytic: bool = True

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
        for p in ("mass_ratio", "ballistic_ratio"):
            if isinstance(getattr(g, p), Range):
                raise PydanticCustomError("located", "must be a number or a list here", {"loc": ("grid", p)})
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

    preset: Optional[Literal["ch54"]] = None
    helicopter_mass: Optional[str] = None
    load_mass: Optional[str] = None
    speed: Optional[str] = None
    load_drag_area: Optional[str] = None
    helicopter_drag_area: Optional[str] = None
    drag_weight: Optional[float] = Field(None, ge=0)
    air_density: Optional[str] = None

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


class SpeedRange(Strict):
    start: str
    stop: str
    num: int = Field(200, ge=2, le=MAX_AXIS_POINTS)

    @field_validator("start", "stop", mode="before")
    @classmethod
    def _speed(cls, v):
        if not _parse_unit(v, "speed", "speed") > 0:
            raise ValueError(f"must be > 0 (got {v!r})")
        return str(v)

    @model_validator(mode="after")
    def _order(self):
        from . import units

        if units.parse(self.start, "speed", "start") >= units.parse(self.stop, "speed", "stop"):
            raise PydanticCustomError("located", "must be greater than start", {"loc": ("stop",)})
        return self

    def values(self):
        import numpy as np

        from . import units

        return np.linspace(units.parse(self.start, "speed", "start"), units.parse(self.stop, "speed", "stop"),
                           self.num)


class CriticalLengthSpeedChart(ChartBase):
    """Dimensional ℓc (ft) against airspeed (kt), Eq. (18)."""

    kind: Literal["critical-length-speed"]
    subsystem: Subsystem = "combined"
    vehicle: VehicleSpec
    speed: SpeedRange
    overlay_analytic: bool = True


Chart = Annotated[
    Union[StabilityRegionChart, GrowthRateChart, CriticalLengthChart, CriticalLengthSpeedChart],
    Field(discriminator="kind"),
]
KINDS = ("stability-region", "critical-length", "critical-length-speed", "growth-rate")


class Config(Strict):
    version: int
    charts: list[Chart] = Field(min_length=1)

    @field_validator("version", mode="before")
    @classmethod
    def _version(cls, v):
        if isinstance(v, bool) or not isinstance(v, int):
            raise ValueError(f"must be the integer {SUPPORTED_VERSION}")
        if v > SUPPORTED_VERSION:
            raise ValueError(f"{v} is newer than this slingstab supports (version {SUPPORTED_VERSION}); upgrade slingstab")
        if v < 1:
            raise ValueError(f"must be {SUPPORTED_VERSION}")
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
_TAGS = set(KINDS) | {"value", "list", "range"}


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


def _message(err) -> tuple[tuple, str]:
    typ, loc, msg, ctx = err["type"], tuple(err["loc"]), err["msg"], err.get("ctx") or {}
    if typ == "unknown_key":
        return loc + (ctx["key"],), msg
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
    msg = re.sub(r"^(Value error|Assertion failed), ", "", msg)
    if msg and msg[0].isupper() and not msg[:2].isupper():
        msg = msg[0].lower() + msg[1:]
    return loc, msg


#: A config larger than this is refused before it is parsed.
MAX_CONFIG_BYTES = 1 << 20
#: Most YAML nodes a config may expand to once aliases are followed.
MAX_NODES = 100_000


def _expanded_nodes(root) -> int:
    """Number of nodes after alias expansion, without expanding (memoized on node identity)."""
    sizes: dict[int, int] = {}
    stack = [(root, False)]
    while stack:
        node, done = stack.pop()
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
            sizes[id(node)] = min(1 + sum(sizes[id(c)] for c in children), MAX_NODES + 1)
        else:
            stack.append((node, True))
            stack.extend((c, False) for c in children if id(c) not in sizes)
    return sizes[id(root)]


def _load_yaml(text: str):
    loader = LineLoader(text)
    try:
        node = loader.get_single_node()
        if node is None:
            return None
        n = _expanded_nodes(node)
        if n > MAX_NODES:
            raise InputError(f"{{file}}:{node.start_mark.line + 1}: the config expands to more than {MAX_NODES:,} "
                             f"YAML nodes (nested aliases?); refused")
        return loader.construct_document(node)
    finally:
        loader.dispose()


def parse_yaml(text: str, filename: str = "<config>"):
    """YAML text → LineDict; syntax errors become located InputErrors.

    Safe loading only (no Python tags); alias bombs are refused after
    composing, before anything is built.
    """
    try:
        raw = _load_yaml(text)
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
        raise InputError(f"{filename}:1: the config must be a mapping with 'version' and 'charts'")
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
    """Validate a parsed config; errors become a :class:`ConfigErrors` listing each, in file order."""
    try:
        return Config.model_validate(raw)
    except ValidationError as exc:
        located = []
        for err in exc.errors(include_url=False):
            loc, msg = _message(err)
            field, line = _locate(raw, loc)
            text = f"{filename}:{line}: {field or 'config'}: {msg}"
            located.append((line, " ".join(text.split())))  # one line each, whatever the keys hold
        messages = list(dict.fromkeys(m for _, m in sorted(located, key=lambda x: x[0])))
        raise ConfigErrors(messages) from None


def load(path) -> tuple[Config, Any]:
    """Read and validate a YAML config file.

    Returns
    -------
    config : Config
    raw : LineDict
        The parsed YAML (for the per-chart config copies).
    """
    path = Path(path)
    try:
        size = path.stat().st_size
        if size > MAX_CONFIG_BYTES:
            raise InputError(f"{path.name}: {size / 2**20:.1f} MiB is too large for a config "
                             f"(at most {MAX_CONFIG_BYTES >> 20} MiB)")
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InputError(f"config file not found: {str(path)!r}") from None
    except UnicodeDecodeError as exc:
        raise InputError(f"{path.name}: cannot read config: not UTF-8 text (byte {exc.start})") from None
    except OSError as exc:
        raise InputError(f"{path.name}: cannot read config: {exc.strerror or exc}") from None
    raw = parse_yaml(text, path.name)
    return validate(raw, path.name), raw


def chart_yaml(raw, index: int) -> str:
    """A standalone config (version + this one chart) as YAML text."""
    return yaml.safe_dump({"version": SUPPORTED_VERSION, "charts": [plain(raw["charts"][index])]},
                          sort_keys=False, allow_unicode=True)
