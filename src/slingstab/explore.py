"""The explorer's view: what the page shows, read from a URL and written as a config.

A :class:`View` is the state of ``slingstab explore`` (two axes, the other
parameters, the subsystem, or a dimensional vehicle).  It is read from the
page's query string (:func:`parse_query`, keys as in a config's grid), written
back to one (:func:`to_query`) and exported as the YAML config that
``slingstab chart`` renders as the same chart (:func:`to_config`).  The
numbers behind the page come from the library: :func:`region_map` (verdicts
by :func:`slingstab.sweep.sweep_response`, boundary lines as zero contours of
its continuous fields), :func:`point_report` (:func:`slingstab.stability.modes`)
and :func:`critical_curve` (:func:`slingstab.critical.critical_length`).
No Bokeh here: the page is :mod:`slingstab.explore_app`.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np

from . import domain, units
from .errors import InputError
from .sweep import PARAMETERS

SUBSYSTEMS = ("combined", "longitudinal", "lateral")
#: Points per axis of the map when a query does not say (the issue's 400 × 400).
DEFAULT_POINTS = 400
#: Points per axis of the coarser grid whose continuous fields give the boundary lines (interpolated
#: zero contours: smooth at a fraction of the cost of the fields on the full map).
BOUNDARY_POINTS = 80
#: Values of the other axis at which the critical-length curve is solved (root-finding each).
CURVE_POINTS = 24
MAX_POINTS = 1000
#: Slider span and scale of each parameter: log where it spans decades.
SLIDERS = {
    "mass_ratio": (0.01, 10.0, "log"),
    "length": (0.1, 1000.0, "log"),
    "drag_weight": (0.01, 10.0, "log"),
    "ballistic_ratio": (0.05, 20.0, "log"),
    "thrust_lag": (0.0, 5.0, "linear"),
}
#: A parameter's value when it leaves an axis for a slider.
SLIDER_DEFAULTS = {"mass_ratio": 0.5, "length": 10.0, "drag_weight": 1.0, "ballistic_ratio": 1.0, "thrust_lag": 0.0}
DEFAULT_QUERY = {"x": "length", "y": "mass_ratio", "length": "0.3:20", "mass_ratio": "0.05:3",
                 "drag_weight": "1", "ballistic_ratio": "1", "thrust_lag": "0", "subsystem": "combined"}
#: Dimensional mode: airspeed axis [kt] and tether-length axis (ft or m) defaults.
DEFAULT_SPEED = (20.0, 200.0)
DEFAULT_TETHER = {"ft": (100.0, 15000.0), "m": (30.0, 4500.0)}
VEHICLE_KEYS = ("preset", "helicopter_mass", "load_mass", "load_drag_area", "helicopter_drag_area")


def number_text(x: float) -> str:
    """The shortest text that reads back as exactly ``x`` (``1`` for 1.0, ``0.3`` for 0.3)."""
    short = f"{x:g}"
    return short if float(short) == x else repr(float(x))


@dataclass(frozen=True)
class Axis:
    """One map axis: ``num`` points from ``start`` to ``stop`` [-], linear or log."""

    name: str
    start: float
    stop: float
    num: int = DEFAULT_POINTS
    spacing: str = "linear"

    def values(self, num: int | None = None) -> np.ndarray:
        """The axis' points [-]: ``num`` of them (default: the axis' own number)."""
        n = self.num if num is None else num
        if self.spacing == "log":
            return np.geomspace(self.start, self.stop, n)
        return np.linspace(self.start, self.stop, n)

    def text(self) -> str:
        """``START:STOP[:NUM][:log]``, the query's spelling."""
        out = f"{number_text(self.start)}:{number_text(self.stop)}" + (
            "" if self.num == DEFAULT_POINTS else f":{self.num}")
        return out + (":log" if self.spacing == "log" else "")


@dataclass(frozen=True)
class Vehicle:
    """Dimensional mode: a vehicle spec (strings with units, as a config's ``vehicle``) and the axes."""

    spec: dict
    speed: tuple = DEFAULT_SPEED  # [kt]
    tether: tuple = DEFAULT_TETHER["ft"]  # in ``length_unit``
    length_unit: str = "ft"
    num: int = DEFAULT_POINTS


@dataclass(frozen=True)
class View:
    """What the page shows: axes ``x`` and ``y``, the other parameters' values, the subsystem."""

    x: Axis
    y: Axis
    fixed: dict = field(default_factory=dict)
    subsystem: str = "combined"
    vehicle: Vehicle | None = None


def _number(key: str, text: str) -> float:
    """A number of the query, by the command line's one grammar (:func:`slingstab.units.parse_number`).

    ``thrust_lag`` also takes the word ``inf``, exactly as ``--thrust-lag`` does
    (:func:`slingstab.units.is_infinity`).  No ``1_000``, ``٣``, ``nan`` or ``Infinity``.

    Raises
    ------
    InputError
        One line naming the key.
    """
    try:
        return units.parse_number(text)
    except units.OutOfRange as exc:
        raise InputError(f"{key}={text!r}: {exc}") from None
    except ValueError:
        pass
    if key == "thrust_lag" and units.is_infinity(text):
        return math.inf
    raise InputError(f"{key}={text!r}: not a number (digits 0-9, e.g. 0.5 or 1e-3"
                     f"{', or inf' if key == 'thrust_lag' else ''})") from None


def check_value(key: str, x: float) -> float:
    """``x`` when inside the domain of parameter ``key`` (:mod:`slingstab.domain`), else InputError."""
    why = domain.problem(key, x)
    if why is not None:
        raise InputError(f"{key} {why}")
    return x


def parse_axis(key: str, text: str) -> Axis:
    """``START:STOP[:NUM][:log]`` → :class:`Axis`, every number in the parameter's domain.

    Raises
    ------
    InputError
        One line naming the key.
    """
    parts = text.split(":")
    spacing = "log" if parts[-1] == "log" else "linear"
    parts = parts[:-1] if spacing == "log" else parts
    if len(parts) not in (2, 3):
        raise InputError(f"{key}={text!r}: give START:STOP, START:STOP:NUM or START:STOP:NUM:log")
    start, stop = (check_value(key, _number(key, p)) for p in parts[:2])
    num = DEFAULT_POINTS
    if len(parts) == 3:
        try:
            num = units.parse_count(parts[2], 2, MAX_POINTS)  # digits 0-9, as the command line's ranges
        except ValueError:
            raise InputError(f"{key}={text!r}: NUM must be an integer from 2 to {MAX_POINTS}") from None
    if not start < stop < math.inf:
        raise InputError(f"{key}={text!r}: START must be below STOP (both finite)")
    if spacing == "log" and min(start, stop) <= 0:
        raise InputError(f"{key}={text!r}: a log axis needs START and STOP > 0")
    return Axis(key, start, stop, num, spacing)


def parse_query(args: dict) -> View:
    """A view from query arguments (``{key: text}``, unknown keys refused), defaults for the rest.

    Raises
    ------
    InputError
        The first bad key, in one line.
    """
    known = set(DEFAULT_QUERY) | {"mode", "tether_unit", "speed", "tether_length", *VEHICLE_KEYS}
    unknown = sorted(set(args) - known)
    if unknown:
        raise InputError(f"unknown key {unknown[0]!r} (valid: {', '.join(sorted(known))})")
    if args.get("mode", "nondimensional") == "dimensional":
        return _dimensional_view(args)
    if args.get("mode", "nondimensional") != "nondimensional":
        raise InputError(f"mode={args['mode']!r}: use nondimensional or dimensional")
    q = {**DEFAULT_QUERY, **args}
    x, y = q["x"], q["y"]
    for key in ("x", "y"):
        if q[key] not in PARAMETERS:
            raise InputError(f"{key}={q[key]!r}: use one of {', '.join(PARAMETERS)}")
    if x == y:
        raise InputError(f"x and y are both {x!r}; choose two different parameters")
    if q["subsystem"] not in SUBSYSTEMS:
        raise InputError(f"subsystem={q['subsystem']!r}: use one of {', '.join(SUBSYSTEMS)}")
    axes = {}
    for key in (x, y):
        text = q[key] if ":" in q[key] else default_range(key)
        axes[key] = parse_axis(key, text)
    fixed = {}
    for key in PARAMETERS:
        if key not in (x, y):
            text = q[key]
            fixed[key] = check_value(key, _number(key, text.split(":")[0]))
    return View(axes[x], axes[y], fixed, q["subsystem"])


def default_range(key):
    """An axis chosen without a range: the default's, else the slider's span (log from a decade up)."""
    if ":" in DEFAULT_QUERY.get(key, ""):
        return DEFAULT_QUERY[key]
    lo, hi, scale = SLIDERS[key]
    return f"{lo:g}:{hi:g}" + (":log" if scale == "log" else "")


def _dimensional_view(args) -> View:
    unit = args.get("tether_unit", "ft")
    if unit not in DEFAULT_TETHER:
        raise InputError(f"tether_unit={unit!r}: use ft or m")
    spec = {k: args[k] for k in VEHICLE_KEYS if args.get(k)}
    if not spec:
        spec = {"preset": "ch54"}
    speed = _positive_pair("speed", args.get("speed"), DEFAULT_SPEED)
    tether = _positive_pair("tether_length", args.get("tether_length"), DEFAULT_TETHER[unit])
    subsystem = args.get("subsystem", "combined")
    if subsystem not in SUBSYSTEMS:
        raise InputError(f"subsystem={subsystem!r}: use one of {', '.join(SUBSYSTEMS)}")
    vehicle = Vehicle(spec, speed, tether, unit)
    build_vehicle(vehicle)  # refuse a bad spec now, in one line
    return View(Axis("speed", *speed), Axis("tether_length", *tether), {}, subsystem, vehicle)


def _positive_pair(key, text, default):
    if not text:
        return default
    parts = text.split(":")
    if len(parts) != 2:
        raise InputError(f"{key}={text!r}: give START:STOP")
    a, b = (_number(key, p) for p in parts)
    if not (0 < a < b < math.inf):
        raise InputError(f"{key}={text!r}: need 0 < START < STOP")
    return (a, b)


def vehicle_spec(vehicle: Vehicle) -> dict:
    """The config ``vehicle`` of a dimensional view: typed values get the map's lowest airspeed as the
    reference speed a config needs (the map is drawn at every airspeed, the load's drag area fixed)."""
    spec = dict(vehicle.spec)
    if "preset" not in spec and "speed" not in spec:
        spec["speed"] = f"{number_text(vehicle.speed[0])}kt"
    return spec


def build_vehicle(vehicle: Vehicle):
    """The :class:`slingstab.vehicle.Vehicle` of a dimensional view (validated as a config's ``vehicle``)."""
    from pydantic import ValidationError

    from . import config

    try:
        return config.VehicleSpec(**vehicle_spec(vehicle)).build()
    except ValidationError as exc:
        err = exc.errors()[0]
        loc = tuple(err["loc"]) + tuple((err.get("ctx") or {}).get("loc", ()))  # a located error names its field
        where = ".".join(str(p) for p in loc) or "vehicle"
        raise InputError(f"{where}: {err['msg']}") from None


def to_query(view: View) -> str:
    """The query string (without ``?``) that reproduces ``view``."""
    from urllib.parse import urlencode

    if view.vehicle is not None:
        v = view.vehicle
        items = {"mode": "dimensional", **v.spec, "speed": ":".join(map(number_text, v.speed)),
                 "tether_length": ":".join(map(number_text, v.tether)), "tether_unit": v.length_unit,
                 "subsystem": view.subsystem}
        return urlencode(items, safe=":^")
    items = {"x": view.x.name, "y": view.y.name, view.x.name: view.x.text(), view.y.name: view.y.text()}
    items.update({k: number_text(v) for k, v in view.fixed.items()})
    items["subsystem"] = view.subsystem
    return urlencode(items, safe=":")


# --------------------------------------------------------------------------
# The numbers behind the page
# --------------------------------------------------------------------------
@dataclass
class RegionMap:
    """The map of a view: region fill codes and boundary lines.

    Attributes
    ----------
    x, y : ndarray
        Axis values (dimensional mode: airspeed [kt], tether length [ft or m]).
    codes : ndarray of uint8, shape (len(y), len(x))
        Fill index per point (:func:`slingstab.charts.region_codes`: 0 stable, 1 static,
        2 dynamic, 3 static+dynamic, 4 marginal).
    lines : dict[str, tuple[list, list]]
        Boundary kind ("static", "dynamic", "split") → (xs, ys) polylines.
    """

    x: np.ndarray
    y: np.ndarray
    codes: np.ndarray
    lines: dict


def _sweep_args(view: View, num=None):
    """sweep_response's five arguments for the view (τ̂ None when it is 0 and not an axis)."""
    axes = {view.x.name: view.x.values(num), view.y.name: view.y.values(num)}
    args = [axes.get(p, view.fixed.get(p)) for p in PARAMETERS]
    if args[4] is not None and np.ndim(args[4]) == 0 and args[4] == 0:
        args[4] = None
    return args


def _plane(result, view, arr):
    """``arr`` of a sweep on the view's axes as [y, x]."""
    idx = tuple(slice(None) if p in (view.x.name, view.y.name) else 0 for p in result.parameters)
    a = arr[idx]
    return a if PARAMETERS.index(view.y.name) < PARAMETERS.index(view.x.name) else a.T


def _verdict_engine(args) -> str:
    """The compiled kernel for lagged maps when numba is installed (20× the numpy lag path), else hurwitz."""
    lagged = args[4] is not None and np.any(np.asarray(args[4]) != 0)
    if not lagged:
        return "hurwitz"  # τ̂ = 0: the numpy tensor grid is as quick, and numba's import is not paid
    from . import kernels

    return "compiled" if kernels.available() else "hurwitz"


def region_map(view: View) -> RegionMap:
    """Fill codes on the view's grid and its boundary lines (zero contours on a coarser grid)."""
    from . import charts, sweep

    if view.vehicle is not None:
        return _dimensional_map(view)
    args = _sweep_args(view)
    result = sweep.sweep_response(*args, engine=_verdict_engine(args))
    codes = _plane(result, view, charts.region_codes(result.verdict(view.subsystem))).astype(np.uint8)
    coarse = _sweep_args(view, BOUNDARY_POINTS)
    names = tuple(name for name, _ in charts.BOUNDARIES[view.subsystem])
    fields = sweep.sweep_response(*coarse, fields=names, engine="hurwitz")
    lines = {}
    for name, kind in charts.BOUNDARIES[view.subsystem]:
        xs, ys = zero_contour(coarse[PARAMETERS.index(view.x.name)], coarse[PARAMETERS.index(view.y.name)],
                              _plane(fields, view, fields.fields[name]))
        lines.setdefault(kind, ([], []))
        lines[kind][0].extend(xs)
        lines[kind][1].extend(ys)
    return RegionMap(view.x.values(), view.y.values(), np.ascontiguousarray(codes), lines)


def zero_contour(x, y, z):
    """Polylines of z = 0 (``z`` shaped [y, x], NaN masked) by contourpy: (xs, ys) lists."""
    import contourpy

    z = np.ma.masked_invalid(np.asarray(z, dtype=float))
    gen = contourpy.contour_generator(np.asarray(x), np.asarray(y), z, line_type="Separate")
    lines = gen.lines(0.0)
    return [seg[:, 0].tolist() for seg in lines], [seg[:, 1].tolist() for seg in lines]


def _dimensional_points(view: View):
    """(m̂, ℓ̂ [y, x], D/W [x], b) on the (airspeed, tether length) grid of a dimensional view."""
    from .dimensional import speed_points
    from .vehicle import KNOT

    speeds = np.linspace(*view.vehicle.speed, view.vehicle.num)
    lengths = np.linspace(*view.vehicle.tether, view.vehicle.num)
    m, dw, b, unit_length = speed_points(build_vehicle(view.vehicle), speeds * KNOT)
    ell = (lengths[:, None] * _length_metre(view.vehicle.length_unit)) / unit_length[None, :]
    return speeds, lengths, float(m[0]), ell, dw, float(b[0])


def _length_metre(unit):
    return units.parse(f"1{unit}", "length", "tether_unit")


def _dimensional_map(view: View) -> RegionMap:
    from . import charts, stability

    speeds, lengths, m, ell, dw, b = _dimensional_points(view)
    lon, lat, comb = stability.verdicts(m, ell, dw[None, :], b)
    verdict = {"longitudinal": lon, "lateral": lat, "combined": comb}[view.subsystem]
    return RegionMap(speeds, lengths, charts.region_codes(verdict).astype(np.uint8), {})


def point_parameters(view: View, x: float, y: float) -> tuple[float, float, float, float, float]:
    """(m̂, ℓ̂, D/W, b, τ̂) at the map position (x, y) [axis units]."""
    if view.vehicle is not None:
        from .vehicle import KNOT

        veh = build_vehicle(view.vehicle)
        fast = veh.at_speed(x * KNOT)
        p = dataclasses.replace(fast, tether_length=y * _length_metre(view.vehicle.length_unit)).nondimensional()
        return p.mass_ratio, p.length, p.drag_weight, p.ballistic_ratio, 0.0
    values = {**view.fixed, view.x.name: x, view.y.name: y}
    for name in (view.x.name, view.y.name):
        check_value(name, values[name])
    return tuple(float(values[p]) for p in PARAMETERS)


def dominant_eigenvalue(view: View, params) -> complex:
    """The non-structural eigenvalue of largest real part of the view's subsystem(s) [g/v]."""
    from . import stability

    lon, lat = stability.modes(*params[:4], thrust_lag=params[4])
    subs = {"longitudinal": (lon,), "lateral": (lat,), "combined": (lon, lat)}[view.subsystem]
    eigs = [md.eigenvalue for sub in subs for md in sub.modes if not md.structural]
    return max(eigs, key=lambda lam: (lam.real, abs(lam.imag)))


def point_report(params) -> tuple[str, str]:
    """(verdict name, the mode tables of ``slingstab modes``) at (m̂, ℓ̂, D/W, b, τ̂)."""
    from . import report, stability

    lon, lat = stability.modes(*params[:4], thrust_lag=params[4])
    verdict = stability.verdict_name(stability.combine(lon.verdict, lat.verdict))
    tables = [report.modes_table(title, sub.to_dict(), "v/g")
              for title, sub in (("Longitudinal", lon), ("Lateral", lat))]
    return str(verdict), "\n\n".join(tables)


def critical_curve(view: View, num: int | None = None):
    """ℓ̂c along the view's other axis when one axis is ℓ̂ (else None): (other values, ℓ̂c) [-].

    ℓ̂c of :func:`slingstab.critical.critical_length` (the subsystem's, or the governing one for
    "combined"; 0: no stable tether length); NaN where it is not finite or undefined (D/W = 0).  In
    dimensional mode: (airspeed [kt], ℓc of Eq. (18) [ft or m]).  ``num``: points (default
    :data:`CURVE_POINTS`; dimensional: the map's airspeeds).
    """
    from . import critical

    if view.vehicle is not None:  # closed form: one point per column of the map
        return _dimensional_curve(view, num or view.vehicle.num)
    if "length" not in (view.x.name, view.y.name):
        return None
    num = num or CURVE_POINTS
    other = view.y if view.x.name == "length" else view.x
    values = other.values(num)
    out = np.full(num, np.nan)
    for i, v in enumerate(values):
        p = {**view.fixed, other.name: float(v)}
        if p["drag_weight"] == 0:
            continue
        res = critical.critical_length(p["mass_ratio"], p["drag_weight"], p["ballistic_ratio"], p["thrust_lag"])
        sub = res.governing if view.subsystem == "combined" else next(
            s for s in res.subsystems if s.subsystem == view.subsystem)
        out[i] = sub.critical_length if math.isfinite(sub.critical_length) else np.nan
    return values, out


def _dimensional_curve(view, num):
    """Eq. (18) ℓc against airspeed (the critical length of the exported stability-region-speed chart), in the
    view's length unit."""
    from . import sweep
    from .vehicle import KNOT

    speeds = np.linspace(*view.vehicle.speed, num)
    curves = sweep.critical_length_vs_speed(build_vehicle(view.vehicle), speeds * KNOT)
    lc = {"lateral": curves.lateral, "longitudinal": curves.longitudinal,
          "combined": np.minimum(curves.lateral, curves.longitudinal)}[view.subsystem]
    return speeds, lc / _length_metre(view.vehicle.length_unit)


def to_config(view: View, name: str = "explore") -> str:
    """The YAML config that ``slingstab chart`` renders as the view's chart.

    A stability-region chart on the view's grid; in dimensional mode the stability-region-speed
    chart of the vehicle on the view's airspeed × tether-length plane, with its critical length.
    """
    import yaml

    if view.vehicle is not None:
        v = view.vehicle
        chart = {"name": name, "kind": "stability-region-speed", "subsystem": view.subsystem,
                 "vehicle": vehicle_spec(v),
                 "speed": {"start": f"{v.speed[0]:g}kt", "stop": f"{v.speed[1]:g}kt", "num": 181},
                 "tether": {"start": f"{v.tether[0]:g}{v.length_unit}", "stop": f"{v.tether[1]:g}{v.length_unit}",
                            "num": 161},
                 "length_unit": v.length_unit, "formats": ["png"]}
    else:
        grid = {}
        for p in PARAMETERS:
            axis = {view.x.name: view.x, view.y.name: view.y}.get(p)
            if axis is not None:
                grid[p] = {"start": axis.start, "stop": axis.stop, "num": axis.num, "spacing": axis.spacing}
            elif p != "thrust_lag" or view.fixed[p] != 0:
                grid[p] = float(view.fixed[p])
        chart = {"name": name, "kind": "stability-region", "subsystem": view.subsystem, "grid": grid,
                 "x": view.x.name, "y": view.y.name, "formats": ["png"]}
    return "# slingstab explore: the view as a config; render it with: slingstab chart FILE\n" + yaml.safe_dump(
        {"version": 1, "charts": [chart]}, sort_keys=False, allow_unicode=True)


def render_png(view: View) -> bytes:
    """The PNG ``slingstab chart`` draws from :func:`to_config` (the same pipeline, in memory)."""
    from . import charts, config, pipeline

    chart = config.validate(config.parse_yaml(to_config(view), "explore.yaml")).charts[0]
    fig = pipeline.figure(chart, pipeline.compute(chart))
    with charts.closing(fig):
        return charts.render(fig, "png")
