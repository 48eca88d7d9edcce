"""Command-line interface: parsing, validation and printing only.

Every command funnels bad input into :class:`slingstab.errors.InputError`,
which :func:`main` prints as one line with exit code 2.

Conventions (README "Command line"): commands that write files take
``--out-dir/-o DIR`` (several files) or ``--output FILE`` (one file, ``-`` for
stdout), print the paths they wrote on stdout, one per line, and their status
on stderr (silenced by ``-q``).  ``--json`` documents are built from the
dataclasses of :mod:`slingstab.schemas`.  Exit codes: 0 done, 1 unstable
(only with ``--fail-if-unstable``), 2 refused input, 74 an output not written,
71 out of memory, 130 interrupted (128 + the signal number for other signals).
"""
from __future__ import annotations

import os
import sys

from .errors import InputError, install_signal_handlers

# The signal handlers are installed by the entry points (slingstab.entry, slingstab.__main__, main below)
# before the heavy imports; importing this module (a library user, a test) changes nothing.

import functools  # noqa: E402
import inspect  # noqa: E402
import math  # noqa: E402
from enum import Enum  # noqa: E402
from typing import Annotated, Optional  # noqa: E402

import typer  # noqa: E402

from . import __version__  # noqa: E402
from .schemas import STATES_HELP  # noqa: E402

EXIT_UNSTABLE = 1
COMPLETE_VAR = "_SLINGSTAB_COMPLETE"
EPILOG = ("Exit codes: 0 done; 1 unstable (only with --fail-if-unstable); 2 refused input; "
          "74 an output could not be written; 71 out of memory; 130 interrupted (128 + signal). Run 'slingstab COMMAND -h' for a command's options.")

app = typer.Typer(
    name="slingstab",
    help="Stability of a helicopter with a slung load (Cliff & Bailey, J. Aircraft 12(10), 1975).",
    epilog=EPILOG,
    add_completion=True,
    no_args_is_help=False,  # the root callback prints the usual help instead of an error line
    pretty_exceptions_enable=False,
    rich_markup_mode=None,  # plain help: rich's formatter costs ~0.1 s of start-up
    context_settings={"help_option_names": ["-h", "--help"]},
)


def _version(value: bool):
    if value:
        print(f"slingstab {__version__}")
        raise typer.Exit(0)


@app.callback(invoke_without_command=True)
def _root(
    ctx: typer.Context,
    version: Annotated[bool, typer.Option("--version", callback=_version, is_eager=True,
                                          help="Print the version and exit.")] = False,
):
    if ctx.invoked_subcommand is None:
        print(ctx.get_help())
        raise typer.Exit(0)


# --------------------------------------------------------------------------
# Choices
# --------------------------------------------------------------------------
class Engine(str, Enum):
    """``--engine``: how grid verdicts are computed (:func:`slingstab.stability.verdicts`); all agree."""

    auto = "auto"
    compiled = "compiled"
    hurwitz = "hurwitz"
    eig = "eig"


class Method(str, Enum):
    """``simulate --method``: the :func:`scipy.integrate.solve_ivp` method."""

    DOP853 = "DOP853"
    RK45 = "RK45"
    RK23 = "RK23"
    Radau = "Radau"
    BDF = "BDF"
    LSODA = "LSODA"


class SchemaName(str, Enum):
    """``schema NAME``: the input config or one of the ``--json`` documents."""

    config = "config"
    modes = "modes"
    critical_length = "critical-length"
    simulate = "simulate"


class ExampleName(str, Enum):
    """``example NAME``: the shipped example configs."""

    paper = "paper"
    ch54 = "ch54"
    general_b = "general-b"
    thrust_lag = "thrust-lag"


FIGURE_FORMATS = ("png", "svg", "pdf")

# --------------------------------------------------------------------------
# Options shared by the point commands (modes, critical-length, simulate).
# Declared once; ``POINT_OPTIONS`` adds them all to each point command, so a
# new shared option is one entry there (and its use in ``resolve_point``).
# --------------------------------------------------------------------------
Q = "QUANTITY"


def _number(text: str) -> float:
    """A number option, by the one number grammar (:data:`slingstab.units.NUMBER`)."""
    from . import units

    if isinstance(text, float):  # a default, converted by click like a typed value
        return text
    try:
        return units.parse_number(text)
    except ValueError as exc:
        raise typer.BadParameter(str(exc)) from None


def _length_limit(text) -> float:
    """``--length-limit``: a number of the grammar, and an ℓ̂ inside ℓ̂'s domain."""
    from . import domain

    value = _number(text)
    why = domain.problem("length", value)
    if why is not None:
        raise typer.BadParameter(why)
    return value


MassRatioOpt = Annotated[Optional[float], typer.Option("--mass-ratio", metavar="NUMBER", parser=_number,
                                                       help="m̂ = m/M, load over helicopter mass.")]
LengthOpt = Annotated[Optional[float], typer.Option("--length", metavar="NUMBER", parser=_number,
                                                    help="ℓ̂ = ℓ g / v², dimensionless tether length.")]
DragWeightOpt = Annotated[Optional[float], typer.Option("--drag-weight", metavar="NUMBER", parser=_number,
                                                        help="D/W = tan θe of the load.")]
BallisticOpt = Annotated[Optional[float], typer.Option("--ballistic-ratio", "-b", metavar="NUMBER", parser=_number,
                                                       help="b = (K_H/M)/(K_L/m); 1 if not given.")]
HeliMassOpt = Annotated[Optional[str], typer.Option("--helicopter-mass", metavar=Q, help="M, e.g. 620slug.")]
LoadMassOpt = Annotated[Optional[str], typer.Option("--load-mass", metavar=Q, help="m, e.g. 46.6slug.")]
SpeedOpt = Annotated[Optional[str], typer.Option("--speed", metavar=Q, help="Airspeed v, e.g. 100kt.")]
TetherOpt = Annotated[Optional[str], typer.Option("--tether", metavar=Q, help="Tether length ℓ, e.g. 200ft.")]
LoadAreaOpt = Annotated[Optional[str], typer.Option("--load-drag-area", metavar=Q,
                                                    help="Load drag area C_D·S, e.g. 64ft^2.")]
HeliAreaOpt = Annotated[Optional[str], typer.Option("--helicopter-drag-area", metavar=Q,
                                                    help="Helicopter drag area f, e.g. 50ft^2 (gives b).")]
DensityOpt = Annotated[Optional[str], typer.Option("--air-density", metavar=Q,
                                                   help="Air density, default sea-level ISA (1.225 kg/m^3).")]
Ch54Opt = Annotated[bool, typer.Option("--ch54", help="The paper's CH-54 with an empty conex box at 100 kt.")]

#: name -> (annotated type, default) of every point option, in help order
POINT_OPTIONS = {
    "mass_ratio": (MassRatioOpt, None),
    "length": (LengthOpt, None),
    "drag_weight": (DragWeightOpt, None),
    "ballistic_ratio": (BallisticOpt, None),
    "helicopter_mass": (HeliMassOpt, None),
    "load_mass": (LoadMassOpt, None),
    "speed": (SpeedOpt, None),
    "tether": (TetherOpt, None),
    "load_drag_area": (LoadAreaOpt, None),
    "helicopter_drag_area": (HeliAreaOpt, None),
    "air_density": (DensityOpt, None),
    "ch54": (Ch54Opt, False),
}

JsonOpt = Annotated[bool, typer.Option("--json", help="Print one JSON document (see 'slingstab schema').")]
FailOpt = Annotated[bool, typer.Option("--fail-if-unstable", help="Exit with code 1 when the verdict is unstable.")]
QuietOpt = Annotated[bool, typer.Option("--quiet", "-q", help="No status on stderr (errors and warnings remain).")]
OutDirOpt = Annotated[str, typer.Option("--out-dir", "-o", metavar="DIR", help="Directory for the files written.")]
FORMAT_HELP = "Figure formats, comma-separated: png, svg, pdf (default: {})."
FormatOpt = Annotated[Optional[str], typer.Option(
    "--format", metavar="FMT[,FMT]", help=FORMAT_HELP.format("a chart config's formats, else png"))]
SimulateFormatOpt = Annotated[Optional[str], typer.Option(
    "--format", metavar="FMT[,FMT]", help=FORMAT_HELP.format("png"))]
# below 10 dpi an 8-point label is under one pixel per em, which FreeType refuses to render
DpiOpt = Annotated[Optional[int], typer.Option("--dpi", min=10, max=2400, metavar="DPI",
                                               help="Raster resolution of PNG figures (default 200).")]

ThrustLagOpt = Annotated[Optional[str], typer.Option(
    "--thrust-lag", metavar="TAU",
    help="τ̂ = τ g/v, lag of the thrust axes behind the flight path: 0 = the paper (default), inf = thrust fixed "
         "in inertial axes; a time such as 2s with dimensional inputs.")]


def thrust_lag_value(text, p, veh) -> float:
    """``--thrust-lag`` as τ̂ [-]: a number or inf, or with dimensional inputs a time with a unit."""
    if text is None:
        return 0.0
    from . import units

    t = str(text).strip()
    if units.is_infinity(t):
        return math.inf

    try:
        value = units.parse_number(t)
    except units.OutOfRange as exc:
        raise InputError(f"--thrust-lag: {exc}") from None
    except ValueError:
        value = None
    if value is not None:
        if veh is not None and value != 0:
            raise InputError(f"--thrust-lag: with dimensional inputs give a time with a unit, e.g. 2s (got {t!r})")
    elif veh is None:
        raise InputError(f"--thrust-lag: give a number >= 0 or inf (got {t!r}); a time with a unit needs "
                         "dimensional inputs")
    else:
        seconds = units.parse(t, "time", "--thrust-lag")
        value = seconds / p.unit_time
        if (value == 0) != (seconds == 0) or not math.isfinite(value):  # τ̂ under- or overflowed: not what was given
            raise InputError(f"--thrust-lag {t}: τ̂ = τ g/v = {units.shown(seconds)} s / {p.unit_time:.4g} s "
                             f"is not a representable number")
    from . import domain

    domain.check("thrust_lag", value, "--thrust-lag" if veh is None else f"--thrust-lag {t} (τ̂ = τ g/v)")
    return value + 0.0  # -0 is 0


def _lag_json(tau):
    return "inf" if math.isinf(tau) else tau


def point_command(name=None, *, short_help, help_extra=""):
    """Register ``fn(point, **other)`` as a command taking every option of :data:`POINT_OPTIONS`.

    ``help_extra`` is appended to the command's help (its docstring).
    """

    def register(fn):
        own = [p for n, p in inspect.signature(fn, eval_str=True).parameters.items() if n != "point"]
        shared = [inspect.Parameter(n, inspect.Parameter.KEYWORD_ONLY, annotation=t, default=d)
                  for n, (t, d) in POINT_OPTIONS.items()]

        @functools.wraps(fn)
        def command(**kwargs):
            point = {n: kwargs.pop(n) for n in POINT_OPTIONS}
            return fn(point, **kwargs)

        del command.__wrapped__  # typer must see the combined signature below, not fn's
        if help_extra:
            command.__doc__ = f"{inspect.cleandoc(fn.__doc__ or '')}\n\n{help_extra}"
        params = shared + [p.replace(kind=inspect.Parameter.KEYWORD_ONLY) for p in own]
        command.__signature__ = inspect.Signature(params)
        command.__annotations__ = {p.name: p.annotation for p in params}
        return app.command(name, short_help=short_help)(command)

    return register


def _check(name, value, *, allow_zero=False):
    """A nondimensional option inside its documented domain (:mod:`slingstab.domain`)."""
    if value is None:
        return
    from . import domain

    domain.check(name.replace("-", "_"), value, f"--{name}")


def _check_point(p, dimensional):
    """The nondimensional point, however it was given, inside the domain (one line naming its source)."""
    from . import domain

    domain.check_point(p.params, dimensional)


def _freeze_imports() -> None:
    """Move everything imported so far out of the garbage collector's generations (``gc.freeze``).

    The modules of matplotlib and friends live as long as the process; while they sit in the
    generations, every full collection during drawing scans them again (~0.1 s of a
    figure command).  Only the CLI does this, once its imports are done: a library user's heap is
    left alone.  It also keeps forked workers from writing to the pages they share.
    """
    import gc

    gc.freeze()


def _status(quiet, *lines):
    """Status for people: stderr, unless ``-q``."""
    if not quiet:
        for line in lines:
            print(line, file=sys.stderr)


def _formats(text):
    """``"png,svg"`` -> ("png", "svg"); None stays None (the config decides)."""
    if text is None:
        return None
    fmts = tuple(dict.fromkeys(f.strip().lower() for f in text.split(",") if f.strip()))
    bad = [f for f in fmts if f not in FIGURE_FORMATS]
    if bad or not fmts:
        raise InputError(f"--format: {', '.join(map(repr, bad)) or 'nothing given'}: "
                         f"choose from {', '.join(FIGURE_FORMATS)}")
    return fmts


def _positive(text, kind, field) -> float:
    """A dimensional option in SI, refused unless > 0, naming the option and the value as typed."""
    from . import units

    value = units.parse(text, kind, field)
    if not value > 0:
        raise InputError(f"{field} must be > 0 (got {text!r})")
    return value


def resolve_point(
    *, mass_ratio=None, length=None, drag_weight=None, ballistic_ratio=None, helicopter_mass=None,
    load_mass=None, speed=None, tether=None, load_drag_area=None, helicopter_drag_area=None,
    air_density=None, ch54=False, need_length=True,
):
    """Turn the command-line options into (Nondimensional, Vehicle or None)."""
    from . import scaling, vehicle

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
        kw = {}
        if tether is not None:
            kw["tether_length"] = _positive(tether, "length", "--tether")
        if helicopter_drag_area is not None:
            kw["helicopter_drag_area"] = _positive(helicopter_drag_area, "area", "--helicopter-drag-area")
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
                kw["load_drag_area"] = _positive(load_drag_area, "area", "--load-drag-area")
            if air_density is not None:
                kw["air_density"] = _positive(air_density, "density", "--air-density")
            veh = vehicle.Vehicle(
                helicopter_mass=_positive(helicopter_mass, "mass", "--helicopter-mass"),
                load_mass=_positive(load_mass, "mass", "--load-mass"),
                speed=_positive(speed, "speed", "--speed"),
                drag_weight=math.nan if drag_weight is None else drag_weight,
                **kw,
            )
        p = veh.nondimensional()
        if ballistic_ratio is not None:
            p = scaling.Nondimensional(p.mass_ratio, p.length, p.drag_weight, ballistic_ratio,
                                       p.unit_length, p.unit_time)
        if need_length and math.isnan(p.length):
            raise InputError("--tether is needed (the tether length)")
        _check_point(p, dimensional=True)
        return p, veh
    missing = [n for n, v in (("--mass-ratio", mass_ratio), ("--length", length), ("--drag-weight", drag_weight))
               if v is None and (n != "--length" or need_length)]
    if missing:
        raise InputError(f"missing {', '.join(missing)} (or give dimensional inputs, see --help)")
    p = scaling.Nondimensional(mass_ratio, math.nan if length is None else length, drag_weight,
                               1.0 if ballistic_ratio is None else ballistic_ratio)
    return p, None



def check_stem(name, option):
    """A plain file stem: no directory part, no leading dot, no control characters, fits NAME_MAX."""
    from .stems import NAME_RE, MAX_NAME_LENGTH

    if not NAME_RE.fullmatch(name or "") or len(name) > MAX_NAME_LENGTH:
        raise InputError(f"{option} must be a plain file stem of at most {MAX_NAME_LENGTH} letters, digits, "
                         f"'_', '-', '.' (got {name[:40]!r})")


@point_command(short_help="Eigenvalues, damping, mode shapes and verdicts at a point.", help_extra=STATES_HELP)
def modes(
    point,
    matrices: Annotated[bool, typer.Option("--matrices", help="Add the longitudinal and lateral state matrices "
                                                              "(JSON and text).")] = False,
    thrust_lag: ThrustLagOpt = None,
    as_json: JsonOpt = False,
    fail_if_unstable: FailOpt = False,
):
    """Eigenvalues, damping, frequencies, mode shapes and verdicts at one point (a damp()-style table).

    Give either the four nondimensional numbers or dimensional inputs with units (then times are in seconds).
    """
    p, veh = resolve_point(**point)
    tau = thrust_lag_value(thrust_lag, p, veh)
    from . import modal

    result = modal.point_modes(p, veh, tau)
    print(result.document(matrices).dump() if as_json else result.to_text(matrices))
    if fail_if_unstable and result.instability:
        raise typer.Exit(EXIT_UNSTABLE)


@point_command("critical-length", short_help="Longest ℓ with every shorter tether stable; any b, τ̂.",
               help_extra=STATES_HELP)
def critical_length(point, thrust_lag: ThrustLagOpt = None, length_limit: Annotated[Optional[float], typer.Option(
        "--length-limit", metavar="NUMBER", parser=_length_limit, help="The longest ℓ̂ searched (default: 1e4 with --thrust-lag; "
                                                 "with the paper's thrust law the search is exact to ∞).")] = None,
        as_json: JsonOpt = False, fail_if_unstable: Annotated[bool, typer.Option(
        "--fail-if-unstable", help="With --tether or --length: exit with code 1 when that tether is unstable "
                                   "(static or dynamic verdict at that length).")] = False):
    """Critical length: the longest tether ℓc such that every shorter tether is stable (static or dynamic loss
    alike), with the stable ℓ̂ intervals of each subsystem, how stability is lost at each end, and the closed-form
    static boundaries, Eqs. (13), (17), (18) and the b ≠ 1 one, beside it.  0 when even the shortest tether is
    unstable (no safe length).

    With --tether or --length, also the verdict at that length.
    """
    p, veh = resolve_point(**point, need_length=False)
    import dataclasses

    from . import critical, report
    from .assumptions import ballistic_source

    if fail_if_unstable and math.isnan(p.length):
        raise InputError("--fail-if-unstable needs a tether length (--tether or --length) to judge")
    tau = thrust_lag_value(thrust_lag, p, veh)
    if length_limit is not None:
        _number_in("length-limit", length_limit, critical.LENGTH_MIN, 1e6)
    res = critical.critical_length(p.mass_ratio, p.drag_weight, p.ballistic_ratio, tau, length_limit=length_limit)
    res = dataclasses.replace(res, ballistic_source=ballistic_source(point["ballistic_ratio"], veh))
    doc = report.critical_length_document(res, veh=veh, p=p, length=p.length)
    print(doc.dump() if as_json else report.critical_length_text(doc))
    if fail_if_unstable and doc.instability:
        raise typer.Exit(EXIT_UNSTABLE)


def _number_in(name, value, low, high):
    from . import units

    if not (math.isfinite(value) and low < value <= high):
        raise InputError(f"--{name} must be above {low:g} and at most {high:g} (got {units.shown(value)})")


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


def _load_config(path):
    """Load and validate a config; every validation error is printed, one line each, then exit 2."""
    from . import config as cfg

    try:
        return cfg.load(path)
    except cfg.ConfigErrors as exc:
        for message in exc.messages:
            print(f"slingstab: error: {message}", file=sys.stderr)
        raise typer.Exit(2) from None


ConfigArg = Annotated[str, typer.Argument(metavar="CONFIG", help="YAML config file, e.g. configs/paper.yaml.")]


@app.command(short_help="Check a chart config without running it; every error.")
def validate(config: ConfigArg):
    """Check a chart config (schema, values, units) without running it.

    Every error is listed, one line each (file:line: field: problem), and the exit code is 2.
    """
    conf, _ = _load_config(config)
    from . import pipeline

    pipeline.check_sizes(conf)  # the same refusals as chart: validate OK means chart runs
    kinds = ", ".join(f"{c.name} ({c.kind})" for c in conf.charts)
    print(f"{config}: OK, {len(conf.charts)} chart(s): {kinds}")


@app.command(short_help="Draw a config's charts: figures, CSV data, config copies.")
def chart(
    config: ConfigArg,
    out_dir: OutDirOpt = "outputs",
    formats: FormatOpt = None,
    dpi: DpiOpt = None,
    jobs: Annotated[Optional[int], typer.Option(
        "--jobs", "-j", min=1, metavar="N",
        help="Processes drawing charts side by side (default: one per CPU this process may use, at most "
             "one per chart; 1: all in this process). A config with a large grid (whose sweep uses every "
             "core already) is drawn in this process.")] = None,
    quiet: QuietOpt = False,
):
    """Draw every chart of a config: its figures, a CSV of the plotted data and a copy of its config.

    The paths written go to stdout, one per line.
    """
    from . import charts, outputs, pipeline  # noqa: F401  (charts: matplotlib, loaded before the heap is frozen)

    _freeze_imports()
    fmts = _formats(formats)
    conf, raw = _load_config(config)  # validates every chart before anything is computed or written
    pipeline.check_sizes(conf, dpi)  # every refusal before the first status line or directory
    pipeline.check_targets(pipeline.with_formats(conf, fmts), out_dir, (config,))  # every target too
    outputs.ensure_directory(out_dir)
    sizes = [pipeline.grid_size(c) for c in conf.charts]
    _status(quiet, f"{config}: {len(conf.charts)} chart(s) into {out_dir}/")
    with _progress_bar(sum(sizes)) as update:
        progress = None
        if update is not None:
            base = [sum(sizes[:i]) for i in range(len(sizes))]
            progress = lambda i, done, n: update(base[i] + done)  # noqa: E731
        pipeline.run(conf, raw, out_dir, progress=progress, log=print, protected=(config,), formats=fmts,
                     dpi=dpi, jobs=jobs)


RangeHelp = "a number (fixed) or START:STOP:NUM[:log]"
RANGE = "START:STOP:NUM"


@app.command(short_help="Verdicts on a parameter grid as CSV, without a figure.")
def sweep(
    config: Annotated[Optional[str], typer.Argument(metavar="CONFIG",
                                                    help="YAML config with one grid chart (or use the flags).")] = None,
    mass_ratio: Annotated[Optional[str], typer.Option("--mass-ratio", metavar=RANGE, help=f"m̂: {RangeHelp}.")] = None,
    length: Annotated[Optional[str], typer.Option("--length", metavar=RANGE, help=f"ℓ̂: {RangeHelp}.")] = None,
    drag_weight: Annotated[Optional[str], typer.Option("--drag-weight", metavar=RANGE,
                                                       help=f"D/W: {RangeHelp}.")] = None,
    ballistic_ratio: Annotated[Optional[str], typer.Option("--ballistic-ratio", "-b", metavar=RANGE,
                                                           help=f"b: {RangeHelp}; default 1.")] = None,
    chart_name: Annotated[Optional[str], typer.Option("--chart", metavar="NAME",
                                                      help="Which chart of the config (default: the only one).")] = None,
    output: Annotated[str, typer.Option("--output", metavar="FILE",
                                        help="CSV file to write ('-' for stdout).")] = "sweep.csv",
    growth: Annotated[bool, typer.Option("--growth-rate", help="Add a growth_rate column (eigenvalues; slower).")] = False,
    engine: Annotated[Engine, typer.Option("--engine", help="auto: compiled (numba) for large grids when installed, "
                                                            "else hurwitz; all give the same verdicts.")] = Engine.auto,
    thrust_lag: Annotated[Optional[str], typer.Option(
        "--thrust-lag", metavar=RANGE, help=f"τ̂ = τ g/v: {RangeHelp}, or inf; adds a thrust_lag column. "
                                            "Default 0 (the paper).")] = None,
    ch54: Ch54Opt = False,
    helicopter_mass: HeliMassOpt = None,
    load_mass: LoadMassOpt = None,
    load_drag_area: LoadAreaOpt = None,
    helicopter_drag_area: HeliAreaOpt = None,
    air_density: DensityOpt = None,
    speed: Annotated[Optional[str], typer.Option(
        "--speed", metavar="QUANTITY[:QUANTITY:NUM[:log]]",
        help="With a vehicle: airspeeds, e.g. 20kt:120kt:51 (default: the vehicle's own).")] = None,
    tether: Annotated[Optional[str], typer.Option(
        "--tether", metavar="QUANTITY[:QUANTITY:NUM[:log]]",
        help="With a vehicle: tether lengths, e.g. 50ft:5000ft:60:log.")] = None,
    quiet: QuietOpt = False,
):
    """Verdicts on a grid as CSV, one row per point, without a figure.

    The grid comes from a config's grid chart, from the parameter flags, or from a vehicle (--ch54 or
    --helicopter-mass, --load-mass, ...) over --speed × --tether in your units (columns speed_kt,
    speed_m_s, tether_ft, tether_m, then the nondimensional point). The engine that ran is said on stderr.
    """
    from . import sweep as sw

    flags = {"mass_ratio": mass_ratio, "length": length, "drag_weight": drag_weight,
             "ballistic_ratio": ballistic_ratio}
    vehicle_options = {"helicopter_mass": helicopter_mass, "load_mass": load_mass, "load_drag_area": load_drag_area,
                       "helicopter_drag_area": helicopter_drag_area, "air_density": air_density}
    if ch54 or any(v is not None for v in (*vehicle_options.values(), speed, tether)):
        vehicle_options["ch54"] = ch54
        if config is not None or thrust_lag is not None or any(v is not None for v in flags.values()):
            raise InputError("a vehicle sweep (--ch54 or --helicopter-mass ..., --speed, --tether) takes no config, "
                             "--mass-ratio, --length, --drag-weight, --ballistic-ratio or --thrust-lag")
        return _vehicle_sweep(vehicle_options, speed, tether, output, growth, quiet)
    if config is not None:
        if any(v is not None for v in flags.values()):
            raise InputError("give a config or the parameter flags, not both")
        _refuse_overwriting_input(output, config)
        values = _config_grid(config, chart_name, growth)
        if not isinstance(values, list):  # a stability-region-speed chart: its vehicle over speed × tether
            if thrust_lag is not None:
                raise InputError("a vehicle sweep takes no --thrust-lag")
            return _write_vehicle_sweep(values.vehicle.build(), values.speed.values(), values.tether.values(),
                                        output, growth, quiet)
    else:
        values = _sweep_axes(flags, growth)
    if thrust_lag is not None:
        if config is not None:
            raise InputError("give the thrust lag in the config's grid (thrust_lag), not as a flag with a config")
        values.append(_lag_axis(thrust_lag))
        sw.check_size(math.prod(len(v) for v in values), 1 if growth else 0)  # five axes, not the four checked
    _check_csv_output(output)
    _grid_sweep(values, output, growth, engine, quiet)


def _check_csv_output(output: str) -> None:
    """Refuse, before the work, an ``--output`` that is empty, a directory, a directory path, or a file
    a rename could not replace (:func:`slingstab.outputs.check_target`)."""
    from . import outputs

    if output == "":
        raise InputError("--output is '' (empty); give a CSV file name, or '-' for stdout")
    if output != "-" and output.endswith(("/", os.sep)):
        raise InputError(f"--output {output!r} ends in '/', a directory path; give a CSV file name")
    if output != "-":  # a directory in the way, flags, control characters, a name too long
        outputs.check_target(output)


def _grid_sweep(values, output, growth, engine, quiet):
    """Sweep the nondimensional axes ``values`` and write the CSV (stdout for ``-``)."""
    from . import outputs
    from . import sweep as sw

    total = math.prod(len(v) for v in values)
    fields = ("growth_rate",) if growth else ()
    ran = sw.engine_for(engine.value, total, fields)
    from pathlib import Path

    path = None if output == "-" else Path(output)
    if path is not None:
        outputs.ensure_directory(path.parent if str(path.parent) else ".")
    fallback = engine == Engine.auto and total >= sw.COMPILED_THRESHOLD and ran != "compiled"
    why = f"engine {ran}" + (" (numba is not installed: pip install 'slingstab[fast]')"
                             if fallback and not _have_numba() else "")
    if total >= PROGRESS_MIN_POINTS or fallback:  # small sweeps are quick: only the summary below
        _status(quiet, f"sweeping {total:,} points, {why}")
    with _progress_bar(total) as update:
        progress = None if update is None else (lambda done, n: update(done))
        result = sw.sweep_response(*values, fields=fields, progress=progress, engine=ran)
    if path is None:
        sw.write_grid_csv(sys.stdout, result, fields=fields)
        return
    with outputs.atomic_path(path) as tmp, open(tmp, "w", encoding="utf-8", newline="") as fh:
        rows = sw.write_grid_csv(fh, result, fields=fields)
    print(output)
    _status(quiet, f"{output}: {rows} rows, {why}")


def _vehicle_sweep(options, speed, tether, output, growth, quiet):
    """``sweep`` over airspeed × tether length of one vehicle, written as CSV in the user's units."""
    from . import dimensional

    if tether is None:
        raise InputError("--tether is needed with a vehicle (lengths, e.g. 50ft:5000ft:60:log)")
    speeds = None if speed is None else dimensional.quantity_range(speed, "speed", "--speed")
    tethers = dimensional.quantity_range(tether, "length", "--tether")
    if speeds is None and not options["ch54"]:
        raise InputError("dimensional inputs need --speed (airspeeds, e.g. 20kt:120kt:51)")
    first = None if options["ch54"] else speed.split(":")[0]
    _, veh = resolve_point(**options, speed=first, need_length=False)
    _write_vehicle_sweep(veh, [veh.speed] if speeds is None else speeds, tethers, output, growth, quiet)


def _write_vehicle_sweep(veh, speeds, tethers, output, growth, quiet):
    """The vehicle's verdicts at every speed × tether [SI] as CSV (stdout for ``-``)."""
    from . import dimensional, outputs
    from . import sweep as sw

    sw.check_size(len(speeds) * len(tethers), 1 if growth else 0)
    _check_csv_output(output)
    fields = ("growth_rate",) if growth else ()
    grid = dimensional.vehicle_sweep(veh, speeds, tethers, fields=fields)
    if output == "-":
        dimensional.write_csv(sys.stdout, grid, fields)
        return
    from pathlib import Path

    outputs.ensure_directory(Path(output).parent if str(Path(output).parent) else ".")
    with outputs.atomic_path(Path(output)) as tmp, open(tmp, "w", encoding="utf-8", newline="") as fh:
        rows = dimensional.write_csv(fh, grid, fields)
    print(output)
    _status(quiet, f"{output}: {rows} rows, engine hurwitz")


def _refuse_overwriting_input(output: str, config: str) -> None:
    """``sweep CONFIG --output CONFIG`` would replace the config by its CSV: refuse, as chart does."""
    if output == "-":
        return
    same = os.path.realpath(output) == os.path.realpath(config)
    if not same and os.path.exists(output):
        try:
            same = os.path.samefile(output, config)
        except OSError:
            pass
    if same:
        raise InputError(f"--output {output!r} would overwrite the input config {config!r}; choose another --output")


def _chart_kinds(conf) -> str:
    kinds = sorted({getattr(c, "kind", "other") for c in conf.charts})
    return ", ".join(f"{k} charts" for k in kinds) or "no charts"


def _have_numba():
    from . import kernels

    return kernels.available()


def _config_grid(config, chart_name, growth):
    """The axes of the config's grid chart, or the stability-region-speed chart named by ``--chart``."""
    from . import config as cfg
    from . import pipeline
    from . import sweep as sw

    conf, _ = _load_config(config)
    grids = [c for c in conf.charts if isinstance(c, cfg.GridChart)]
    if chart_name is not None:
        named = [c for c in conf.charts if c.name == chart_name and isinstance(c, cfg.StabilityRegionSpeedChart)]
        if named:
            sw.check_size(named[0].speed.num * named[0].tether.num, 1 if growth else 0)
            return named[0]
        grids = [c for c in grids if c.name == chart_name]
        named = [c for c in conf.charts if c.name == chart_name]
        if named and not grids:
            raise InputError(f"{config}: chart {chart_name!r} is a {named[0].kind} chart, not a grid chart; "
                             f"sweep needs a chart with a grid of m̂, ℓ̂, D/W, b (stability-region, growth-rate)")
        if not grids:
            raise InputError(f"{config}: no chart named {chart_name!r}")
    elif not grids:
        raise InputError(f"{config}: has no grid chart (only {_chart_kinds(conf)}); sweep needs "
                         f"a chart with a grid of m̂, ℓ̂, D/W, b")
    elif len(grids) != 1:
        raise InputError(f"{config}: has {len(grids)} grid charts; choose one with --chart NAME")
    sw.check_size(pipeline.grid_size(grids[0]), 1 if growth else 0)  # counted before anything is allocated
    values = [pipeline.axis_values(getattr(grids[0].grid, p)) for p in cfg.PARAMETERS]
    if getattr(grids[0].grid, "thrust_lag", None) is not None:
        values.append(pipeline.axis_values(grids[0].grid.thrust_lag))
    return values


def _lag_axis(text):
    """``sweep --thrust-lag``: a number, inf or start:stop:num[:log] → 1-D array of τ̂ ≥ 0."""
    import numpy as np

    from . import sweep as sw
    from . import units

    t = str(text).strip()
    if units.is_infinity(t):
        return np.array([np.inf])
    try:
        values = np.atleast_1d(sw.range_values(sw.parse_range_spec(t, "thrust-lag")))
    except ValueError as exc:
        raise InputError(str(exc)) from None
    from . import domain

    domain.check_values("thrust_lag", values, "--thrust-lag")
    return values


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
        for v in specs[name][:2]:  # the ends first: refused before any allocation
            domain.check(name, v, option)
    sw.check_size(math.prod(spec[2] for spec in specs.values()), 1 if growth else 0)  # Python ints
    values = []
    for name, spec in specs.items():
        try:
            values.append(np.atleast_1d(sw.range_values(spec)))
        except ValueError as exc:
            raise InputError(f"--{name.replace('_', '-')}: {exc}") from None
        domain.check_values(name, values[-1], f"--{name.replace('_', '-')}")  # a range from 0 can step into a gap
    return values


@point_command(short_help="Nonlinear time response; measured vs predicted eigenvalue.")
def simulate(
    point,
    perturb: Annotated[Optional[list[str]], typer.Option(
        "--perturb", metavar="NAME=VALUE",
        help="Repeatable or comma-separated: u (Δv/v), gamma, phi, delta (θ−θe), epsilon (λ−π) [rad], "
             "q, r [rad per v/g, or rad/s with dimensional inputs]. Default delta=0.001.")] = None,
    duration: Annotated[Optional[float], typer.Option(
        "--duration", metavar="TIME", parser=_number,
        help="Length of the run [v/g, or s with dimensional inputs]; default from the modes.")] = None,
    method: Annotated[Method, typer.Option("--method", help=(
        "Integration method of scipy.integrate.solve_ivp."))] = Method.DOP853,
    rtol: Annotated[float, typer.Option("--rtol", metavar="NUMBER", parser=_number,
                                        help="Relative tolerance of the integrator.")
                    ] = 1e-10,
    atol: Annotated[float, typer.Option("--atol", metavar="NUMBER", parser=_number,
                                             help="Absolute tolerance of the integrator.")
                    ] = 1e-12,
    out_dir: OutDirOpt = "outputs",
    name: Annotated[str, typer.Option("--name", metavar="STEM", help="File stem of the outputs.")] = "simulate",
    formats: SimulateFormatOpt = None,
    dpi: DpiOpt = None,
    as_json: JsonOpt = False,
    fail_if_unstable: Annotated[bool, typer.Option(
        "--fail-if-unstable", help="Exit with code 1 when the measured motion grows (also when it grew until "
                                   "the run had to stop).")] = False,
    quiet: QuietOpt = False,
    thrust_lag: ThrustLagOpt = None,
):
    """Nonlinear time response from trim plus a perturbation; measured vs predicted dominant eigenvalue.

    Writes STEM.png (or --format) and STEM.csv into --out-dir and prints their paths on stdout;
    the comparison goes to stderr (or, with --json, into the JSON document on stdout).
    """
    p, veh = resolve_point(**point)
    tau = thrust_lag_value(thrust_lag, p, veh)
    from . import outputs, simulation

    pert = simulation.parse_perturbations(perturb)
    fmts = _formats(formats) or ("png",)
    check_stem(name, "--name")
    simulation.check_options(duration=duration, method=method.value, rtol=rtol, atol=atol,
                             time_scale=p.unit_time if veh is not None else 1.0)
    outputs.check_directory(out_dir)  # refused before the run, but created only after it succeeded
    outputs.check_targets(os.path.join(out_dir, f"{name}.{ext}") for ext in (*fmts, "csv"))  # flags, links
    if "png" in fmts:  # the figure's raster budget, before the run
        from . import raster

        raster.check(*raster.FIGURE_INCHES["simulate"], dpi or raster.DPI)
    run = functools.partial(simulation.simulate_response, *p.params, tau, perturb=pert, duration=duration,
                            method=method.value, rtol=rtol, atol=atol, vehicle=veh)
    from .workers import in_background

    with in_background(run, what="the simulation worker") as result:
        from . import charts  # matplotlib loads here while the worker imports scipy.integrate and integrates

        res = result()
    _freeze_imports()
    directory = outputs.ensure_directory(out_dir)
    paths = [directory / f"{name}.{fmt}" for fmt in fmts] + [directory / f"{name}.csv"]
    fig = res.plot()  # one figure, and the process ends after it: not cleared (that costs ~40 ms)
    with outputs.FileSet() as fileset:  # figures and CSV are one set: all new or all old
        for path in paths[:-1]:
            charts.save(fig, path, fileset=fileset, dpi=dpi)
        fileset.write_text(paths[-1], simulation.history_csv(res))
    for w in res.warnings:
        print(f"slingstab: warning: {w}", file=sys.stderr)
    if as_json:
        print(res.document(paths).dump())
    else:
        print("\n".join(str(path) for path in paths))
        _status(quiet, res.text())
    if fail_if_unstable and res.verdict.unstable:
        raise typer.Exit(EXIT_UNSTABLE)


# --------------------------------------------------------------------------
# schema, example
# --------------------------------------------------------------------------
@app.command(short_help="JSON Schema of a config or of a --json document.")
def schema(what: Annotated[SchemaName, typer.Argument(metavar="NAME", help="config, or the command whose --json document to describe.")]):
    """Print the JSON Schema (draft 2020-12) of a chart config or of the --json document of a command,
    generated from the models that build them.

    NAME is one of: config, modes, critical-length, simulate.
    """
    import json

    from . import schemas

    print(json.dumps(schemas.json_schema(what.value), indent=2, ensure_ascii=False))


@app.command(short_help="Write a shipped example config to start from.")
def example(
    which: Annotated[ExampleName, typer.Argument(metavar="NAME", help="Which example.")],
    out_dir: Annotated[str, typer.Option("--out-dir", "-o", metavar="DIR", help="Directory to write it to.")] = ".",
    force: Annotated[bool, typer.Option("--force", help="Replace an existing file of that name.")] = False,
    quiet: QuietOpt = False,
):
    """Write a shipped example config, e.g. 'slingstab example paper && slingstab chart paper.yaml'.

    NAME is one of: paper (Figs. 2, 3, 5), ch54 (ℓc vs airspeed), general-b (b ≠ 1),
    thrust-lag (beyond the paper: the thrust lag τ̂).

    The file is NAME.yaml in --out-dir; its path goes to stdout. An existing file (any directory entry,
    a dangling link included) is kept unless --force.
    """
    from . import examples, outputs

    directory = outputs.ensure_directory(out_dir)
    path = directory / f"{which.value}.yaml"
    if os.path.lexists(path) and not force:  # a link is an entry too: never followed to create its target
        raise InputError(f"{str(path)!r} exists; use --force to replace it")
    outputs.write_text(path, examples.text(which.value))
    try:
        print(path, flush=True)
    except OSError as exc:
        if isinstance(exc, BrokenPipeError):
            raise
        raise StdoutError(f"{path} was written, but stdout failed: {exc.strerror or exc}") from None
    _status(quiet, f"next: slingstab validate {path} && slingstab chart {path}")


class StdoutError(Exception):
    """Writing to stdout failed after the files were written (exit 74, the message says what was written)."""


# --------------------------------------------------------------------------
# explore
# --------------------------------------------------------------------------
@app.command(short_help="The stability map in the browser (extra: explore).")
def explore(
    port: Annotated[int, typer.Option("--port", min=0, max=65535, metavar="PORT",
                                      help="Port to serve on; 0 (default): a free one.")] = 0,
    host: Annotated[str, typer.Option("--host", metavar="ADDRESS", help="Address to bind (default 127.0.0.1, this "
                                      "machine only); another one serves the explorer to the network.")] = "127.0.0.1",
    no_browser: Annotated[bool, typer.Option("--no-browser",
                                             help="Print the URL only; do not open a browser.")] = False,
    view: Annotated[Optional[str], typer.Option("--view", metavar="QUERY", help="Start view as a link's query, e.g. "
                                                "'x=length&y=mass_ratio&drag_weight=1'.")] = None,
):
    """Serve an interactive stability map (Bokeh) and open it in the browser; Ctrl-C stops it.

    Needs the optional extra: pip install 'slingstab[explore]'. Prints the page's URL on stdout.
    """
    from . import explore_server

    why = explore_server.missing_extra()
    if why is not None:
        raise InputError(why)
    if view is not None:
        from urllib.parse import parse_qsl

        from . import explore as ex

        ex.parse_query(dict(parse_qsl(view.lstrip("?"), keep_blank_values=True)))
    if host != explore_server.LOOPBACK:
        _say(f"warning: serving on {host}: anyone who can reach this address can use the explorer")
    explore_server.serve(host, port, open_browser=not no_browser, query=(view or "").lstrip("?"))


def _names(exc) -> set:
    """Class names along the MRO: click's exceptions are matched by name, whichever click typer vendors."""
    return {c.__name__ for c in type(exc).__mro__}


def _say(text: str) -> None:
    """One line on stderr; a closed stderr is not worth a second failure."""
    line = f"slingstab: {' '.join(text.split())}"
    try:
        print(line, file=sys.stderr, flush=True)
    except UnicodeEncodeError:  # an ASCII-only stderr (PYTHONIOENCODING=ascii): escape, do not lose the line
        _say_raw(line.encode("ascii", "backslashreplace").decode("ascii"))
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

    workers = sys.modules.get(f"{__package__}.workers")  # never imported: no worker can have died
    WorkerDied = workers.WorkerDied if workers is not None else ()
    names = _names(exc)
    if isinstance(exc, SystemExit):
        return exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
    if isinstance(exc, Interrupted):
        _say(errors.interrupted_message(exc.signum).split(": ", 1)[1])
        return exc.exit_code
    if isinstance(exc, KeyboardInterrupt):
        _say("interrupted")
        return 130
    if isinstance(exc, WorkerDied):  # e.g. killed by the OOM killer: the signal is named, not a bug
        _say(str(exc))
        return exc.exit_code
    if isinstance(exc, InputError):
        _say(f"error: {exc}")
        return 2
    if isinstance(exc, (OutputError, StdoutError)):
        if isinstance(exc, StdoutError):
            _silence_stdout()
        _say(f"error: {exc}")
        return errors.EXIT_OUTPUT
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
        return errors.EXIT_OUTPUT
    if isinstance(exc, OSError):
        _say(f"error: {exc.strerror or exc}: {exc.filename}")
        return errors.EXIT_OUTPUT
    if isinstance(exc, MemoryError) or _out_of_memory(exc):
        _say(f"error: out of memory{': ' + str(exc) if isinstance(exc, MemoryError) and str(exc) else ''}")
        return errors.EXIT_MEMORY
    if os.environ.get("SLINGSTAB_DEBUG"):
        import traceback

        traceback.print_exception(exc)
    else:
        _say(f"internal error: {type(exc).__name__}: {exc} (set SLINGSTAB_DEBUG=1 for the traceback)")
    return 3


def _out_of_memory(exc) -> bool:
    """A library that could not be loaded for want of memory (``failed to map segment``, ENOMEM)."""
    import errno

    return (isinstance(exc, (ImportError, OSError)) and
            (getattr(exc, "errno", None) == errno.ENOMEM or "failed to map segment" in str(exc)))


#: Least address space (``ulimit -v``) slingstab starts in: below it OpenBLAS ends the process with
#: exit 1 while numpy loads, which must not read as --fail-if-unstable's "unstable".
MIN_ADDRESS_SPACE = 256 << 20


def _check_address_space() -> None:
    """Refuse to start (out of memory, exit 71) under an address-space limit too small to load numpy."""
    try:
        import resource

        soft = resource.getrlimit(resource.RLIMIT_AS)[0]
    except (ImportError, AttributeError, OSError, ValueError):
        return
    if soft != resource.RLIM_INFINITY and soft < MIN_ADDRESS_SPACE:
        raise MemoryError(f"the address-space limit (ulimit -v) is {soft >> 20} MiB, "
                          f"below the {MIN_ADDRESS_SPACE >> 20} MiB slingstab needs to start")


def _say_raw(text: str) -> None:
    try:
        print(text, file=sys.stderr, flush=True)
    except (OSError, ValueError):
        pass


class _ClosedStdout:
    """Stands in for a closed stdout (``>&-``): writing to it is a closed pipe (quiet, exit 141)."""

    def write(self, text):
        import errno

        raise BrokenPipeError(errno.EPIPE, "stdout is closed")

    def flush(self):
        pass

    def fileno(self):
        raise OSError("stdout is closed")


def _guard_closed_streams() -> None:
    """Fill closed fds 0-2 with /dev/null (so no output file gets fd 1 or 2) and stand-in streams.

    A closed stdout behaves as a closed pipe; a closed stderr swallows the messages: nothing meant
    for stderr may reach stdout (``print(file=None)`` would write there).
    """
    for fd in (0, 1, 2):
        try:
            os.fstat(fd)
        except OSError:
            try:
                os.open(os.devnull, os.O_RDWR)  # the lowest free fd: this one, as lower ones are open
            except OSError:
                pass
    if sys.stdout is None:
        sys.stdout = _ClosedStdout()
    if sys.stderr is None:
        sys.stderr = open(os.devnull, "w")


#: The shells whose completion typer provides, and the instructions of click's protocol.
COMPLETION_SHELLS = ("bash", "zsh", "fish", "powershell", "pwsh")
COMPLETION_INSTRUCTIONS = ("source", "complete")


def _complete(command, args) -> None:
    """Answer the shell-completion protocol (``_SLINGSTAB_COMPLETE=complete_bash …``); a bad request is one line."""
    value = os.environ[COMPLETE_VAR]
    instruction, _, shell = value.partition("_")
    if instruction not in COMPLETION_INSTRUCTIONS or shell not in COMPLETION_SHELLS:
        raise InputError(f"{COMPLETE_VAR}={value!r} is not a completion request: give "
                         f"{'|'.join(COMPLETION_INSTRUCTIONS)}_SHELL, SHELL one of {', '.join(COMPLETION_SHELLS)}")
    try:
        command.main(args=args, prog_name="slingstab", complete_var=COMPLETE_VAR)
    except (KeyError, ValueError, IndexError) as exc:  # the shell's COMP_* variables missing or malformed
        what = f"{exc.args[0]} is not set" if isinstance(exc, KeyError) else str(exc)
        raise InputError(f"shell completion ({value}): {what}; the shell sets these, see --show-completion") from None


#: ASCII for the symbols slingstab prints, used when stdout or stderr cannot encode them.
ASCII_FALLBACK = {
    "\u0302": "^", "ℓ": "l", "τ": "tau", "θ": "theta", "²": "^2", "³": "^3", "°": " deg", "Δ": "d",
    "λ": "lambda", "π": "pi", "ω": "omega", "ζ": "zeta", "γ": "gamma", "φ": "phi", "δ": "delta",
    "ε": "epsilon", "ψ": "psi", "σ": "sigma", "ρ": "rho", "·": "*", "≠": "!=", "≥": ">=", "≤": "<=",
    "−": "-", "×": "x", "…": "...", "√": "sqrt", "±": "+/-", "→": "->", "≈": "~", "–": "-", "—": "-",
    "∞": "inf", "’": "'", "‖": "||", "─": "-", "½": "1/2", "∠": "@",
}


def _to_ascii(exc):
    """Codec error handler: :data:`ASCII_FALLBACK` (θe is theta_e), else a backslash escape."""
    if not isinstance(exc, UnicodeEncodeError):
        raise exc
    text, out = exc.object, []
    for i in range(exc.start, exc.end):
        c = text[i]
        if c == "θ" and text[i + 1:i + 2] == "e":
            out.append("theta_")
        else:
            out.append(ASCII_FALLBACK.get(c) or c.encode("ascii", "backslashreplace").decode("ascii"))
    return "".join(out), exc.end


def _degrade_to_ascii() -> None:
    """A stream that cannot encode slingstab's symbols (PYTHONIOENCODING=ascii, the C locale) gets ASCII."""
    import codecs

    codecs.register_error("slingstab-ascii", _to_ascii)
    for stream in (sys.stdout, sys.stderr):
        try:
            "m̂ℓ̂τ̂θ²".encode(stream.encoding)
        except UnicodeEncodeError:
            stream.reconfigure(errors="slingstab-ascii")
        except (AttributeError, LookupError, TypeError, ValueError):  # a stand-in or detached stream
            pass


def main(argv=None):
    """Entry point: runs the app; every failure is one line and an exit code (see :mod:`slingstab.errors`)."""
    from . import errors

    import warnings

    # slingstab's dense linear algebra is on small matrices, where a multi-threaded OpenBLAS only
    # contends for the cores (20x slower on a loaded 2-core machine); set before numpy loads.
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    _guard_closed_streams()
    _degrade_to_ascii()
    previous = install_signal_handlers()  # a no-op when the module's top already did it
    warnings.filterwarnings("ignore", category=RuntimeWarning)  # numerics are checked by domain, not warnings
    warnings.filterwarnings("ignore", category=UserWarning)  # library chatter is not the user's business
    errors._caught = None
    errors.finishing = False
    errors.running = True  # from here a signal unwinds (temporary files are removed on the way)
    try:
        _check_address_space()
        command = typer.main.get_command(app)
        args = sys.argv[1:] if argv is None else [str(a) for a in argv]
        if COMPLETE_VAR in os.environ:  # shell completion (--install-completion): the library's own protocol
            _complete(command, args)
        with command.make_context("slingstab", args) as ctx:  # public click API, no standalone handling
            code = command.invoke(ctx)
        sys.stdout.flush()  # a closed or full stdout fails here, inside the handler
        errors.raise_if_interrupted()  # a signal whose exception something swallowed is not lost
        code = code if isinstance(code, int) else 0
        errors.finishing = True
    except BaseException as exc:  # noqa: B036 -- everything becomes one line and a code
        errors.finishing = True  # from here a second signal would only contradict the first's line
        errors.kill_children()  # a worker whose set never ended must not write after the line
        if errors._caught is not None and not isinstance(exc, errors.Interrupted):
            exc = errors.Interrupted(errors._caught)  # whatever followed a swallowed signal is its echo
        code = _exit_code(exc)
    finally:
        errors.running = False
        # a signal at a file set's very edge (a function's first instruction, before its cleanup's
        # try) unwinds past it: what is still registered goes now, before the process ends
        errors.remove_temporaries()
        errors.restore_signal_handlers(previous)  # in-process callers (tests) get their own handlers back
    raise SystemExit(code)


if __name__ == "__main__":
    main()
