"""Command-line interface: parsing, validation and printing only.

Every command funnels bad input into :class:`slingstab.errors.InputError`,
which :func:`main` prints as one line with exit code 2.
"""
from __future__ import annotations

import os
import sys

from .errors import InputError, install_signal_handlers

# Run as the console script or with -m: catch Ctrl-C/SIGTERM/SIGHUP before the heavy imports below
# (typer, then numpy), so that a signal at any moment is one line, not a traceback.
if __name__ == "__main__" or os.path.basename(sys.argv[0] if sys.argv else "") == "slingstab":
    install_signal_handlers()

import json  # noqa: E402
import math  # noqa: E402
from typing import Optional  # noqa: E402

import typer  # noqa: E402

app = typer.Typer(
    name="slingstab",
    help="Stability of a helicopter with a slung load (Cliff & Bailey, J. Aircraft 12(10), 1975).",
    add_completion=False,
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,  # plain help: rich's formatter costs ~0.1 s of start-up
)

# Options shared by the point commands --------------------------------------
MassRatio = typer.Option(None, "--mass-ratio", help="m̂ = m/M, load over helicopter mass.")
Length = typer.Option(None, "--length", help="ℓ̂ = ℓ g / v², dimensionless tether length.")
DragWeight = typer.Option(None, "--drag-weight", help="D/W = tan θe of the load.")
Ballistic = typer.Option(None, "--ballistic-ratio", "-b", help="b = (K_H/M)/(K_L/m); 1 if not given.")
HeliMass = typer.Option(None, "--helicopter-mass", help="M with a unit, e.g. 620slug.")
LoadMass = typer.Option(None, "--load-mass", help="m with a unit, e.g. 46.6slug.")
Speed = typer.Option(None, "--speed", help="Airspeed with a unit, e.g. 100kt.")
Tether = typer.Option(None, "--tether", help="Tether length with a unit, e.g. 200ft.")
LoadArea = typer.Option(None, "--load-drag-area", help="Load drag area C_D·S, e.g. 64ft^2.")
HeliArea = typer.Option(None, "--helicopter-drag-area", help="Helicopter drag area f, e.g. 50ft^2 (gives b).")
Density = typer.Option(None, "--air-density", help="Air density, default sea-level ISA (1.225 kg/m^3).")
Ch54 = typer.Option(False, "--ch54", help="The paper's CH-54 with an empty conex box at 100 kt.")
Json = typer.Option(False, "--json", help="Print one JSON object instead of text.")
ThrustLag = typer.Option(None, "--thrust-lag", help="τ̂ = τ g/v, lag of the thrust axes behind the flight path; "
                         "0 = the paper (default), inf = thrust fixed in inertial axes; a time (2s) with "
                         "dimensional inputs.")


def thrust_lag_value(text, p, veh) -> float:
    """``--thrust-lag`` as τ̂ [-]: a number (or inf), or with dimensional inputs a time with a unit."""
    if text is None:
        return 0.0
    t = str(text).strip()
    try:
        value = float(t)
    except ValueError:
        value = None
    if value is None or (veh is not None and math.isfinite(value) and value != 0):
        if veh is None:
            raise InputError(f"--thrust-lag: cannot read {t!r}; give a number >= 0 or inf "
                             "(a time with a unit needs dimensional inputs)")
        from . import units

        try:
            value = units.parse(t, "time", "--thrust-lag") / p.unit_time
        except InputError:
            raise InputError(f"--thrust-lag: give a time with a unit with dimensional inputs, e.g. 2s "
                             f"(got {t!r}); or 0 or inf") from None
    if math.isnan(value) or value < 0:
        raise InputError(f"--thrust-lag must be >= 0 or inf (got {t})")
    return value


def _check(name, value, *, allow_zero=False):
    """A nondimensional option inside its documented domain (:mod:`slingstab.domain`)."""
    if value is None:
        return
    from . import domain

    domain.check(name.replace("-", "_"), value, f"--{name}")


def _check_point(p, dimensional):
    """The nondimensional point, however it was given, inside the domain (one line naming its source)."""
    from . import domain

    for name, value in zip(domain.DOMAINS, p.params):
        if name == "length" and math.isnan(value):
            continue
        where = (f"the {name.replace('_', ' ')} {domain.SYMBOLS[name]} from the dimensional inputs" if dimensional
                 else f"--{name.replace('_', '-')}")
        domain.check(name, value, where)


def resolve_point(
    *, mass_ratio=None, length=None, drag_weight=None, ballistic_ratio=None, helicopter_mass=None,
    load_mass=None, speed=None, tether=None, load_drag_area=None, helicopter_drag_area=None,
    air_density=None, ch54=False, need_length=True,
):
    """Turn the command-line options into (Nondimensional, Vehicle or None)."""
    from . import model, vehicle

    _check("mass-ratio", mass_ratio)
    _check("length", length)
    _check("drag-weight", drag_weight, allow_zero=True)
    _check("ballistic-ratio", ballistic_ratio)
    dimensional = [helicopter_mass, load_mass, speed, tether, load_drag_area, helicopter_drag_area, air_density]
    if ch54 or any(x is not None for x in dimensional):
        if mass_ratio is not None or length is not None:
            raise InputError("give either nondimensional (--mass-ratio, --length) or dimensional inputs, not both")
        if ballistic_ratio is not None and helicopter_drag_area is not None:
            raise InputError("give either --ballistic-ratio or --helicopter-drag-area, not both")
        from . import units

        kw = {}
        if tether is not None:
            kw["tether_length"] = units.parse(tether, "length", "--tether")
        if helicopter_drag_area is not None:
            kw["helicopter_drag_area"] = units.parse(helicopter_drag_area, "area", "--helicopter-drag-area")
        if ch54:
            if any(x is not None for x in (helicopter_mass, load_mass, speed, load_drag_area, air_density)):
                raise InputError("--ch54 fixes masses, speed and load drag; only --tether, "
                                 "--helicopter-drag-area or --ballistic-ratio may be added")
            veh = vehicle.ch54(**kw)
            if drag_weight is not None:
                veh = vehicle.Vehicle(**{**veh.__dict__, "drag_weight": drag_weight})
        else:
            missing = [n for n, v in (("--helicopter-mass", helicopter_mass), ("--load-mass", load_mass),
                                      ("--speed", speed)) if v is None]
            if missing:
                raise InputError(f"dimensional inputs need {', '.join(missing)}")
            if load_drag_area is not None:
                kw["load_drag_area"] = units.parse(load_drag_area, "area", "--load-drag-area")
            if air_density is not None:
                kw["air_density"] = units.parse(air_density, "density", "--air-density")
            veh = vehicle.Vehicle(
                helicopter_mass=units.parse(helicopter_mass, "mass", "--helicopter-mass"),
                load_mass=units.parse(load_mass, "mass", "--load-mass"),
                speed=units.parse(speed, "speed", "--speed"),
                drag_weight=math.nan if drag_weight is None else drag_weight,
                **kw,
            )
        p = veh.nondimensional()
        if ballistic_ratio is not None:
            p = model.Nondimensional(p.mass_ratio, p.length, p.drag_weight, ballistic_ratio,
                                     p.unit_length, p.unit_time)
        if need_length and math.isnan(p.length):
            raise InputError("--tether is needed (the tether length)")
        _check_point(p, dimensional=True)
        return p, veh
    missing = [n for n, v in (("--mass-ratio", mass_ratio), ("--length", length), ("--drag-weight", drag_weight))
               if v is None and (n != "--length" or need_length)]
    if missing:
        raise InputError(f"missing {', '.join(missing)} (or give dimensional inputs, see --help)")
    p = model.Nondimensional(mass_ratio, math.nan if length is None else length, drag_weight,
                             1.0 if ballistic_ratio is None else ballistic_ratio)
    return p, None


def _json(obj) -> str:
    """JSON text without NaN or Infinity (they are not JSON): undefined numbers become null."""
    def clean(x):
        if isinstance(x, float) and not math.isfinite(x):
            return None
        if isinstance(x, dict):
            return {k: clean(v) for k, v in x.items()}
        if isinstance(x, (list, tuple)):
            return [clean(v) for v in x]
        return x

    return json.dumps(clean(obj), indent=2, allow_nan=False)


def check_stem(name, option):
    """A plain file stem: no directory part, no leading dot, no control characters, fits NAME_MAX."""
    from .config import NAME_RE, MAX_NAME_LENGTH

    if not NAME_RE.match(name or "") or len(name) > MAX_NAME_LENGTH:
        raise InputError(f"{option} must be a plain file stem of at most {MAX_NAME_LENGTH} letters, digits, "
                         f"'_', '-', '.' (got {name[:40]!r})")


@app.command()
def modes(
    mass_ratio: Optional[float] = MassRatio, length: Optional[float] = Length,
    drag_weight: Optional[float] = DragWeight, ballistic_ratio: Optional[float] = Ballistic,
    helicopter_mass: Optional[str] = HeliMass, load_mass: Optional[str] = LoadMass, speed: Optional[str] = Speed,
    tether: Optional[str] = Tether, load_drag_area: Optional[str] = LoadArea,
    helicopter_drag_area: Optional[str] = HeliArea, air_density: Optional[str] = Density,
    ch54: bool = Ch54, as_json: bool = Json, thrust_lag: Optional[str] = ThrustLag,
):
    """Eigenvalues, damping, frequencies, mode shapes and verdicts at one point."""
    p, veh = resolve_point(**{k: v for k, v in locals().items() if k not in ("as_json", "thrust_lag")})
    tau = thrust_lag_value(thrust_lag, p, veh)
    from . import report, stability

    lon, lat = stability.modes(*p.params, thrust_lag=tau)
    scale, unit = (p.unit_time, "s") if veh is not None else (1.0, "v/g")
    out = {
        "parameters": report.parameters_dict(p),
        "time_unit": unit,
        "longitudinal": report.modes_dict(lon, scale),
        "lateral": report.modes_dict(lat, scale),
    }
    if tau != 0:
        out["thrust_lag"] = tau if math.isfinite(tau) else "inf"
    combined = stability.combine(lon.verdict, lat.verdict)
    out["stable"] = bool(combined == stability.STABLE)
    out["instability"] = stability.instability_kinds(combined)
    out["verdict"] = stability.verdict_name(combined)
    if as_json:
        print(_json(out))
        return
    print(report.parameters_text(p))
    if tau != 0:
        print(f"thrust lag τ̂ = {tau:.4g}" + (" (thrust fixed in inertial axes)" if math.isinf(tau) else "")
              + (f" = {tau * p.unit_time:.4g} s" if veh is not None and math.isfinite(tau) else ""))
    if veh is not None:
        print(f"time unit: s (v/g = {p.unit_time:.4g} s), length unit v²/g = {p.unit_length:.4g} m")
    print()
    print(report.modes_table("Longitudinal", out["longitudinal"], unit))
    print()
    print(report.modes_table("Lateral", out["lateral"], unit))
    print()
    kinds = " and ".join(out["instability"])
    print(f"vehicle: {'UNSTABLE (' + kinds + ')' if kinds else out['verdict'].upper()}")


@app.command("critical-length")
def critical_length(
    mass_ratio: Optional[float] = MassRatio, drag_weight: Optional[float] = DragWeight,
    ballistic_ratio: Optional[float] = Ballistic, helicopter_mass: Optional[str] = HeliMass,
    load_mass: Optional[str] = LoadMass, speed: Optional[str] = Speed, load_drag_area: Optional[str] = LoadArea,
    helicopter_drag_area: Optional[str] = HeliArea, air_density: Optional[str] = Density,
    ch54: bool = Ch54, as_json: bool = Json, thrust_lag: Optional[str] = ThrustLag,
    length_limit: float = typer.Option(1e4, "--length-limit", help="With --thrust-lag: longest ℓ̂ searched."),
):
    """Longest tether for static stability, Eqs. (13), (17), (18) and the b ≠ 1 boundary."""
    p, veh = resolve_point(**{k: v for k, v in locals().items() if k not in ("as_json", "thrust_lag", "length_limit")},
                           need_length=False)
    from . import analytic

    if p.drag_weight == 0:
        raise InputError("D/W = 0 (Case II) has no critical length: the pendulum is neutrally stable at any length")
    tau = thrust_lag_value(thrust_lag, p, veh)
    if thrust_lag is not None:
        return _critical_length_lag(p, veh, tau, length_limit, as_json)
    lat = float(analytic.critical_length(p.mass_ratio, p.drag_weight))
    lon = float(analytic.critical_length_longitudinal(p.mass_ratio, p.drag_weight, p.ballistic_ratio))
    out = {
        "mass_ratio": p.mass_ratio,
        "drag_weight": p.drag_weight,
        "theta_e_deg": math.degrees(math.atan(p.drag_weight)),
        "ballistic_ratio": p.ballistic_ratio,
        "critical_length": lat,
        "critical_length_longitudinal": lon,
        "critical_length_governing": min(lat, lon),
        "governed_by": "lateral" if lat <= lon else "longitudinal",
        "asymptote": (1 + p.mass_ratio) / (p.mass_ratio * p.drag_weight),
    }
    if veh is not None:
        from .vehicle import FOOT, KNOT

        unit = p.unit_length
        asym = analytic.critical_length_asymptote(veh.helicopter_mass, veh.load_mass, veh.load_drag_constant)
        eq18 = analytic.critical_length_dimensional(veh.helicopter_mass, veh.load_mass, veh.load_drag_constant,
                                                    veh.speed, veh.gravity)
        out.update(
            {
                "speed_kt": veh.speed / KNOT,
                "speed_m_s": veh.speed,
                "drag_weight_quoted": None if math.isnan(veh.drag_weight) else veh.drag_weight,
                "drag_weight_from_area": None if math.isnan(veh.load_drag_area) else veh.drag_weight_from_area,
                "drag_weight_source": "quoted" if not math.isnan(veh.drag_weight) else "drag area",
                "ballistic_ratio_source": "helicopter drag area" if veh.helicopter_drag_constant is not None
                and ballistic_ratio is None else ("given" if ballistic_ratio is not None else "assumed b = 1"),
                "critical_length_ft": lat * unit / FOOT,
                "critical_length_m": lat * unit,
                "critical_length_eq18_ft": float(eq18) / FOOT,
                "critical_length_longitudinal_ft": lon * unit / FOOT,
                "critical_length_longitudinal_m": lon * unit,
                "asymptote_ft": asym / FOOT,
                "asymptote_m": asym,
            }
        )
    if as_json:
        print(_json(out))
        return
    print(f"mass ratio m̂ = {p.mass_ratio:.5g}")
    if veh is not None and out["drag_weight_from_area"] is not None and out["drag_weight_quoted"] is not None:
        print(f"load D/W = {p.drag_weight:.4g} (quoted, used); from the drag area at ρ = {veh.air_density:.4g} kg/m³: "
              f"{out['drag_weight_from_area']:.4g}")
    else:
        print(f"load D/W = {p.drag_weight:.4g}")
    print(f"trail angle θe = {out['theta_e_deg']:.2f}°")
    src = f" ({out['ballistic_ratio_source']})" if veh is not None else ("" if ballistic_ratio else " (assumed)")
    print(f"ballistic ratio b = {p.ballistic_ratio:.4g}{src}")
    if veh is not None:
        print(f"speed v = {out['speed_kt']:.4g} kt ({veh.speed:.4g} m/s); unit length v²/g = {p.unit_length / FOOT:.5g} ft")
    rows = [("lateral, Eqs. (13)/(17)", lat, "critical_length"),
            ("longitudinal" + (", Eq. (13)" if p.ballistic_ratio == 1 else ", b ≠ 1"), lon,
             "critical_length_longitudinal")]
    for label, value, key in rows:
        line = f"critical length ({label}): ℓ̂c = {value:.4g}"
        if veh is not None:
            line += f" = {out[key + '_ft']:.5g} ft = {out[key + '_m']:.5g} m"
        print(line)
    print(f"governing: {out['governed_by']} (ℓ̂c = {out['critical_length_governing']:.4g})")
    if veh is not None:
        print(f"high-speed asymptote (M+m)/K_L, Eq. (18): {out['asymptote_ft']:.5g} ft = {out['asymptote_m']:.5g} m")
    else:
        print(f"high-speed asymptote (M+m)/K_L, Eq. (18): ℓ̂ = {out['asymptote']:.4g} in units of v²/g at this speed")


def _critical_length_lag(p, veh, tau, length_limit, as_json):
    """``critical-length --thrust-lag``: stable intervals along ℓ̂ by root-finding (critical.py)."""
    from . import critical

    if not (math.isfinite(length_limit) and critical.LENGTH_MIN < length_limit <= 1e6):
        raise InputError(f"--length-limit must be from {critical.LENGTH_MIN:g} to 1e6 (got {length_limit:g})")
    res = critical.critical_lengths(p.mass_ratio, p.drag_weight, p.ballistic_ratio, tau, length_limit=length_limit)
    unit = p.unit_length if veh is not None else None

    def sub(s):
        d = {"subsystem": s.subsystem, "critical_length": s.critical_length,
             "stable_intervals": [list(iv) for iv in s.stable_intervals],
             "losses": [{"length": ell, "kind": kind} for ell, kind in s.losses]}
        if unit is not None:
            d["critical_length_m"] = s.critical_length * unit
        return d

    out = {"mass_ratio": p.mass_ratio, "drag_weight": p.drag_weight, "ballistic_ratio": p.ballistic_ratio,
           "thrust_lag": tau if math.isfinite(tau) else "inf", "length_limit": length_limit, "critical_length_governing": res.critical_length,
           "governed_by": res.governing.subsystem, "subsystems": [sub(s) for s in res.subsystems]}
    if as_json:
        print(_json(out))
        return
    print(f"m̂ = {p.mass_ratio:.5g}   D/W = {p.drag_weight:.4g}   b = {p.ballistic_ratio:.4g}   thrust lag τ̂ = {tau:.4g}"
          + (" (thrust fixed in inertial axes)" if math.isinf(tau) else ""))
    for s in res.subsystems:
        ell = s.critical_length
        text = "stable up to the limit" if math.isinf(ell) else f"ℓ̂c = {ell:.6g}"
        if unit is not None and math.isfinite(ell):
            from .vehicle import FOOT

            text += f" = {ell * unit / FOOT:.5g} ft = {ell * unit:.5g} m"
        print(f"{s.subsystem}: {text}")
        ivs = ", ".join(f"[{a:.4g}, {b:.4g}]" for a, b in s.stable_intervals) or "none"
        print(f"  stable ℓ̂ intervals up to ℓ̂ = {length_limit:g}: {ivs}")
        for ell_loss, kind in s.losses:
            print(f"  stability lost at ℓ̂ = {ell_loss:.6g} ({kind})")
    print(f"governing: {res.governing.subsystem}")


# --------------------------------------------------------------------------
# Config-driven commands: validate, chart, sweep
# --------------------------------------------------------------------------
PROGRESS_MIN_POINTS = 1_000_000


def _progress_bar(total_points):
    """A rich progress callback when stderr is a TTY and the grid is large, else None."""
    import contextlib

    if total_points < PROGRESS_MIN_POINTS or not sys.stderr.isatty():
        return contextlib.nullcontext(None)
    from rich.progress import Progress

    @contextlib.contextmanager
    def bar():
        from rich.console import Console

        with Progress(console=Console(stderr=True), transient=True) as prog:
            task = prog.add_task("sweeping", total=total_points)
            yield lambda completed: prog.update(task, completed=completed)

    return bar()


@app.command()
def validate(config: str = typer.Argument(..., help="YAML config file.")):
    """Check a chart config (schema, values, units) without running it."""
    from . import config as cfg

    conf, _ = cfg.load(config)
    from . import pipeline

    pipeline.check_sizes(conf)  # the same refusals as chart: validate OK means chart runs
    kinds = ", ".join(f"{c.name} ({c.kind})" for c in conf.charts)
    print(f"{config}: OK, {len(conf.charts)} chart(s): {kinds}")


@app.command()
def chart(
    config: str = typer.Argument(..., help="YAML config file, e.g. configs/paper.yaml."),
    out: str = typer.Option("outputs", "--out", "-o", help="Output directory."),
    quiet: bool = typer.Option(False, "--quiet", "-q", help="Do not list the files written."),
):
    """Draw every chart of a config: figures, a CSV of the plotted data and a config copy each."""
    from . import config as cfg
    from . import pipeline

    conf, raw = cfg.load(config)  # validates every chart before anything is computed or written
    sizes = [pipeline.grid_size(c) for c in conf.charts]
    with _progress_bar(sum(sizes)) as update:
        progress = None
        if update is not None:
            base = [sum(sizes[:i]) for i in range(len(sizes))]
            progress = lambda i, done, n: update(base[i] + done)  # noqa: E731
        pipeline.run(conf, raw, out, progress=progress, log=None if quiet else print, protected=(config,))


RangeOpt = "a number (fixed) or start:stop:num[:log]"


def _sweep_axes(flags, growth):
    """The four axes of a flag-driven sweep: parsed, range-checked and size-checked before allocating."""
    import numpy as np

    from . import domain
    from . import sweep as sw

    specs = {}
    for name, text in flags.items():
        option = f"--{name.replace('_', '-')}"
        if text is None:
            if name != "ballistic_ratio":
                raise InputError(f"{option} is needed (a number or start:stop:num)")
            text = "1"
        try:
            specs[name] = sw.parse_range_spec(text, name.replace("_", "-"))
        except ValueError as exc:
            raise InputError(str(exc)) from None
        for v in specs[name][:2]:  # both ends inside the domain: every point between them is too
            domain.check(name, v, option)
    sw.check_size(math.prod(spec[2] for spec in specs.values()), 1 if growth else 0)  # Python ints
    values = []
    for name, spec in specs.items():
        try:
            values.append(np.atleast_1d(sw.range_values(spec)))
        except ValueError as exc:
            raise InputError(f"--{name.replace('_', '-')}: {exc}") from None
    return values


def _lag_axis(text):
    """``--thrust-lag`` of a sweep: a number, inf or start:stop:num[:log] → 1-D array of τ̂ ≥ 0."""
    import numpy as np

    from . import sweep as sw

    t = str(text).strip()
    if t.lower() in ("inf", "+inf", "infinity"):
        return np.array([np.inf])
    try:
        values = np.atleast_1d(sw.parse_range(t, "thrust-lag"))
    except ValueError as exc:
        raise InputError(str(exc)) from None
    if np.any(values < 0):
        raise InputError(f"--thrust-lag must be >= 0 (got {t})")
    return values


@app.command()
def sweep(
    config: Optional[str] = typer.Argument(None, help="YAML config with one grid chart (or use the flags)."),
    mass_ratio: Optional[str] = typer.Option(None, "--mass-ratio", help=f"m̂: {RangeOpt}."),
    length: Optional[str] = typer.Option(None, "--length", help=f"ℓ̂: {RangeOpt}."),
    drag_weight: Optional[str] = typer.Option(None, "--drag-weight", help=f"D/W: {RangeOpt}."),
    ballistic_ratio: Optional[str] = typer.Option(None, "--ballistic-ratio", "-b", help=f"b: {RangeOpt}; default 1."),
    chart_name: Optional[str] = typer.Option(None, "--chart", help="Which chart of the config (default: the only one)."),
    out: str = typer.Option("sweep.csv", "--out", "-o", help="CSV file to write ('-' for stdout)."),
    growth: bool = typer.Option(False, "--growth-rate", help="Add a growth_rate column (eigenvalues; slower)."),
    engine: str = typer.Option("auto", "--engine", help="auto, compiled, hurwitz or eig (all give the same verdicts)."),
    thrust_lag: Optional[str] = typer.Option(
        None, "--thrust-lag", help=f"τ̂ = τ g/v: {RangeOpt}, or inf; adds a thrust_lag column. Default 0 (the paper)."),
):
    """Verdicts on a grid as CSV, without a figure."""
    import numpy as np

    from . import outputs
    from . import sweep as sw

    flags = {"mass_ratio": mass_ratio, "length": length, "drag_weight": drag_weight,
             "ballistic_ratio": ballistic_ratio}
    if config is not None:
        if any(v is not None for v in flags.values()):
            raise InputError("give a config or the parameter flags, not both")
        from . import config as cfg
        from . import pipeline

        conf, _ = cfg.load(config)
        grids = [c for c in conf.charts if isinstance(c, cfg.GridChart)]
        if chart_name is not None:
            grids = [c for c in grids if c.name == chart_name]
            if not grids:
                raise InputError(f"{config}: no grid chart named {chart_name!r}")
        elif len(grids) != 1:
            raise InputError(f"{config}: has {len(grids)} grid charts; choose one with --chart NAME")
        fields = ("growth_rate",) if growth else ()
        sw.check_size(pipeline.grid_size(grids[0]), len(fields))  # counted before anything is allocated
        values = [pipeline.axis_values(getattr(grids[0].grid, p)) for p in cfg.PARAMETERS]
        if grids[0].grid.thrust_lag is not None:
            values.append(pipeline.axis_values(grids[0].grid.thrust_lag))
    else:
        values = _sweep_axes(flags, growth)
    if thrust_lag is not None:
        if config is not None:
            raise InputError("give --thrust-lag in the config's grid (thrust_lag), not as a flag with a config")
        values.append(_lag_axis(thrust_lag))
    if engine not in ("auto", "compiled", "hurwitz", "eig"):
        raise InputError(f"--engine must be auto, compiled, hurwitz or eig (got {engine!r})")
    total = math.prod(len(v) for v in values)
    fields = ("growth_rate",) if growth else ()
    if total >= PROGRESS_MIN_POINTS:
        print(f"sweeping {total:,} points", file=sys.stderr, flush=True)
    with _progress_bar(total) as update:
        progress = None if update is None else (lambda done, n: update(done))
        result = sw.sweep_response(*values, fields=fields, progress=progress, engine=engine)
    if out == "-":
        sw.write_grid_csv(sys.stdout, result, fields=fields)
        return
    from pathlib import Path

    path = Path(out)
    outputs.ensure_directory(path.parent if str(path.parent) else ".")
    with outputs.atomic_path(path) as tmp, open(tmp, "w", encoding="utf-8", newline="") as fh:
        rows = sw.write_grid_csv(fh, result, fields=fields)
    print(f"{out}: {rows} rows", file=sys.stderr)
@app.command()
def simulate(
    mass_ratio: Optional[float] = MassRatio, length: Optional[float] = Length,
    drag_weight: Optional[float] = DragWeight, ballistic_ratio: Optional[float] = Ballistic,
    helicopter_mass: Optional[str] = HeliMass, load_mass: Optional[str] = LoadMass, speed: Optional[str] = Speed,
    tether: Optional[str] = Tether, load_drag_area: Optional[str] = LoadArea,
    helicopter_drag_area: Optional[str] = HeliArea, air_density: Optional[str] = Density,
    ch54: bool = Ch54,
    perturb: Optional[list[str]] = typer.Option(
        None, "--perturb", help="NAME=VALUE, repeatable or comma-separated: u (Δv/v), gamma, phi, delta (θ−θe), "
        "epsilon (λ−π) [rad], q, r [rad per v/g, or rad/s with dimensional inputs]. Default delta=0.001."),
    duration: Optional[float] = typer.Option(
        None, "--duration", help="Length of the run [v/g, or s with dimensional inputs]; default from the modes."),
    method: str = typer.Option("DOP853", "--method", help="solve_ivp method: DOP853, RK45, RK23, Radau, BDF, LSODA."),
    rtol: float = typer.Option(1e-10, "--rtol", help="Relative tolerance of the integrator."),
    atol: float = typer.Option(1e-12, "--atol", help="Absolute tolerance of the integrator."),
    out: str = typer.Option("outputs", "--out", help="Directory for the PNG and CSV."),
    name: str = typer.Option("simulate", "--name", help="File stem of the outputs."),
    as_json: bool = Json,
):
    """Nonlinear time response from trim plus a perturbation; measured vs predicted dominant eigenvalue."""
    point = {k: v for k, v in locals().items() if k in (
        "mass_ratio", "length", "drag_weight", "ballistic_ratio", "helicopter_mass", "load_mass", "speed", "tether",
        "load_drag_area", "helicopter_drag_area", "air_density", "ch54")}
    p, veh = resolve_point(**point)
    from . import outputs, report, simulation, simverdict

    pert = simulation.parse_perturbations(perturb)
    check_stem(name, "--name")
    simulation.check_options(duration=duration, method=method, rtol=rtol, atol=atol,
                             time_scale=p.unit_time if veh is not None else 1.0)
    directory = outputs.ensure_directory(out)  # only once every input is known to be good
    res = simulation.simulate_response(p, pert, duration=duration, method=method, rtol=rtol, atol=atol,
                                       dimensional=veh is not None)
    from . import timeplot

    fig = timeplot.response_figure(res)
    csv_path, png_path = directory / f"{name}.csv", directory / f"{name}.png"
    with outputs.FileSet() as fileset:  # the PNG and the CSV are one set: both new or both old
        fileset.write_text(csv_path, simulation.history_csv(res))
        fileset.save_figure(fig, png_path, dpi=110)
    files = [str(png_path), str(csv_path)]

    for w in res.warnings:
        print(f"slingstab: warning: {w}", file=sys.stderr)
    unit = res.time_unit
    ts = res.time_scale

    def lam(z):
        return None if z is None else {"real": z.real / ts, "imag": abs(z.imag) / ts}

    fits = {}
    for sub, f in res.fits.items():
        fits[sub] = {
            "measured": None if f.measured is None else {"rate": f.measured.real / ts,
                                                         "frequency": abs(f.measured.imag) / ts},
            "predicted": lam(f.predicted),
            "predicted_mode": f.predicted_mode,
            "relative_error": report._num(f.relative_error),
            "rate_error": report._num(f.rate_error),
            "frequency_error": report._num(f.frequency_error),
            "identified": [lam(z) for z in f.identified],
            "predicted_all": [lam(z) for z in f.predicted_all],
            "fit_residual": report._num(f.residual),
            "excitation_share": report._num(f.participation),
            "fit_discarded": f.discarded,
        }
    head = fits[res.dominant]
    result = {
        "parameters": report.parameters_dict(p),
        "time_unit": unit,
        "subsystem": res.dominant,
        "measured": head["measured"] or {"rate": None, "frequency": None},
        "predicted": head["predicted"],
        "predicted_mode": head["predicted_mode"],
        "relative_error": head["relative_error"],
        "stable_in_simulation": simverdict.stable_in_simulation(res),
        "verdict": res.verdict.as_dict(),
        "subsystems": fits,
        "perturbation": res.perturbation,
        "duration": res.time[-1] * ts,
        "duration_requested": res.duration * ts,
        "method": res.method, "rtol": res.rtol, "atol": res.atol,
        "tension_min": res.tension_min,
        "tension_max": res.tension_max,
        "tension_trim": res.trim_tension / res.load_weight,
        "tension_unit": "load weight m g",
        "slack": res.slack,
        "slack_time": None if res.slack_time is None else res.slack_time * ts,
        "stop_reason": res.stop_reason,
        "warnings": res.warnings,
        "files": files,
    }
    if as_json:
        print(_json(result))
        return
    print(report.parameters_text(p))
    if veh is not None:
        print(f"time unit: s (v/g = {p.unit_time:.4g} s), length unit v²/g = {p.unit_length:.4g} m")
    print(f"perturbation: {', '.join(f'{k}={v:g}' for k, v in res.perturbation.items())}; "
          f"{res.method}, rtol={res.rtol:g}, atol={res.atol:g}; ran {result['duration']:.4g} {unit}")
    for sub, f in fits.items():
        pr = f["predicted"]
        print(f"{sub}:")
        print(f"  predicted  ({f['predicted_mode']}): rate {pr['real']:+.6g} 1/{unit}, "
              f"frequency {pr['imag']:.6g} rad/{unit}")
        if f["fit_discarded"]:
            print(f"  measured   : none ({f['fit_discarded']})")
        elif f["measured"] is None:
            print("  measured   : none (no non-structural motion)")
        else:
            me = f["measured"]
            print(f"  measured   (nonlinear sim.) : rate {me['rate']:+.6g} 1/{unit}, "
                  f"frequency {me['frequency']:.6g} rad/{unit}")
            print(f"  relative error |Δλ|/|λ| = {f['relative_error']:.2g} "
                  f"(rate {f['rate_error']:+.2g}, frequency {f['frequency_error']:+.2g}); "
                  f"fit residual {f['fit_residual']:.2g}")
    print(f"tension T/(m g): min {res.tension_min:.4g}, max {res.tension_max:.4g}, trim {result['tension_trim']:.4g}"
          + ("  SLACK: the rigid-link model is invalid from there" if res.slack else ""))
    print(f"simulation: {simverdict.verdict_text(res)}")
    for f_ in files:
        print(f"wrote {f_}")


def _names(exc) -> set:
    """Class names along the MRO: click's exceptions are matched by name, whichever click typer vendors."""
    return {c.__name__ for c in type(exc).__mro__}


def _say(text: str) -> None:
    """One line on stderr; a closed stderr is not worth a second failure."""
    try:
        print(f"slingstab: {' '.join(text.split())}", file=sys.stderr, flush=True)
    except (OSError, ValueError):
        pass


def _silence_stdout() -> None:
    """Point fd 1 at /dev/null, so the interpreter's final flush cannot fail a second time."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)
    except (OSError, ValueError, AttributeError):
        pass


def _exit_code(exc: BaseException) -> int:
    """Report ``exc`` in (at most) one line and return the exit code (see :mod:`slingstab.errors`)."""
    from . import errors
    from .errors import Interrupted, OutputError

    names = _names(exc)
    if isinstance(exc, SystemExit):
        return exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
    if isinstance(exc, Interrupted):
        _say(errors.interrupted_message(exc.signum).split(": ", 1)[1])
        return exc.exit_code
    if isinstance(exc, KeyboardInterrupt):
        _say("interrupted")
        return 130
    if isinstance(exc, InputError):
        _say(f"error: {exc}")
        return 2
    if isinstance(exc, OutputError):
        _say(f"error: {exc}")
        return 1
    if isinstance(exc, BrokenPipeError):  # stdout's reader went away (| head): quiet, as SIGPIPE would be
        _silence_stdout()
        return 141
    if "NoArgsIsHelpError" in names:  # the help text itself, as click prints it
        _say_raw(exc.format_message())
        return 2
    if "Exit" in names and hasattr(exc, "exit_code"):  # typer.Exit, --help
        return int(exc.exit_code)
    if "Abort" in names:  # typer.Abort, EOF at a prompt
        _say("aborted")
        return 1
    if {"UsageError", "ClickException"} & names and hasattr(exc, "format_message"):
        _say(f"error: {exc.format_message()}")
        return int(getattr(exc, "exit_code", 2))
    if isinstance(exc, OSError) and exc.filename is None and exc.errno is not None:
        _silence_stdout()  # only stdout is written without a path: files go through outputs.OutputError
        _say(f"error: cannot write to stdout: {exc.strerror}")
        return 1
    if isinstance(exc, OSError):
        _say(f"error: {exc.strerror or exc}: {exc.filename}")
        return 1
    if isinstance(exc, MemoryError):
        _say("error: out of memory")
        return 1
    if os.environ.get("SLINGSTAB_DEBUG"):
        import traceback

        traceback.print_exception(exc)
    else:
        _say(f"internal error: {type(exc).__name__}: {exc} (set SLINGSTAB_DEBUG=1 for the traceback)")
    return 3


def _say_raw(text: str) -> None:
    try:
        print(text, file=sys.stderr, flush=True)
    except (OSError, ValueError):
        pass


def main(argv=None):
    """Entry point: runs the app; every failure is one line and an exit code (see :mod:`slingstab.errors`)."""
    from . import errors

    import warnings

    # slingstab's dense linear algebra is on small matrices, where a multi-threaded OpenBLAS only
    # contends for the cores (20x slower on a loaded 2-core machine); set before numpy loads.
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    previous = install_signal_handlers()  # a no-op when the module's top already did it
    warnings.filterwarnings("ignore", category=RuntimeWarning)  # numerics are checked by domain, not warnings
    warnings.filterwarnings("ignore", category=UserWarning)  # library chatter is not the user's business
    errors.running = True  # from here a signal unwinds (temporary files are removed on the way)
    try:
        command = typer.main.get_command(app)
        args = sys.argv[1:] if argv is None else [str(a) for a in argv]
        with command.make_context("slingstab", args) as ctx:  # public click API, no standalone handling
            code = command.invoke(ctx)
        sys.stdout.flush()  # a closed or full stdout fails here, inside the handler
        code = code if isinstance(code, int) else 0
    except BaseException as exc:  # noqa: B036 -- everything becomes one line and a code
        code = _exit_code(exc)
    finally:
        errors.running = False
        errors.restore_signal_handlers(previous)  # in-process callers (tests) get their own handlers back
    raise SystemExit(code)


if __name__ == "__main__":
    main()
