"""Config → sweep → figure and sidecar files (the glue behind ``slingstab chart``).

For every chart ``NAME`` in a validated config this writes, in the output
directory, ``NAME.<fmt>`` for each requested format, ``NAME.csv`` (the
plotted data) and ``NAME.yaml`` (a standalone config of that one chart).
All files are written atomically.
"""
from __future__ import annotations

import contextlib
import math
from pathlib import Path

import numpy as np

from . import config as cfg
from . import outputs, sweep
from .errors import InputError

REGION_FIELDS = {
    "longitudinal": ("a0", "hurwitz", "lon_split", "eq13", "eq12", "lon_static"),
    "lateral": ("c0", "c1", "lat_split", "eq13", "eq16"),
    "combined": ("a0", "hurwitz", "lon_split", "c0", "c1", "lat_split", "eq13", "eq12", "eq16", "lon_static"),
}
GROWTH_FIELD = {"combined": "growth_rate", "longitudinal": "growth_rate_longitudinal",
                "lateral": "growth_rate_lateral"}


def axis_values(spec):
    """A grid spec (number, list or Range) → 1-D array."""
    if isinstance(spec, cfg.Range):
        return spec.values()
    return np.atleast_1d(np.asarray(spec, dtype=float))


def _count(spec) -> int:
    if isinstance(spec, cfg.Range):
        return int(spec.num)
    return len(spec) if isinstance(spec, list) else 1


def grid_size(chart) -> int:
    """Number of grid points a chart evaluates (Python integers: no overflow, nothing allocated)."""
    if isinstance(chart, cfg.GridChart):
        return math.prod(_count(getattr(chart.grid, p)) for p in chart.grid.parameters())
    if isinstance(chart, cfg.StabilityRegionSpeedChart):
        return chart.speed.num * chart.tether.num
    return 0


def compute(chart, progress=None):
    """The numbers behind one chart (no matplotlib)."""
    if isinstance(chart, cfg.GridChart):
        fields = chart_fields(chart)
        values = [axis_values(getattr(chart.grid, p)) for p in chart.grid.parameters()]
        return sweep.sweep_response(*values, fields=fields, progress=progress)
    if isinstance(chart, cfg.CriticalLengthChart):
        from . import critical

        g = chart.grid
        return critical.critical_length_vs_drag(axis_values(g.drag_weight), axis_values(g.mass_ratio),
                                                axis_values(g.ballistic_ratio),
                                                axis_values(0.0 if g.thrust_lag is None else g.thrust_lag))
    if isinstance(chart, cfg.CriticalLengthSpeedChart):
        return sweep.critical_length_vs_speed(chart.vehicle.build(), chart.speed.values())
    if isinstance(chart, cfg.StabilityRegionSpeedChart):
        from . import dimensional

        return dimensional.vehicle_sweep(chart.vehicle.build(), chart.speed.values(), chart.tether.values(),
                                         fields=region_fields(chart.subsystem, chart.overlay_analytic))
    if isinstance(chart, cfg.CriticalLengthLagChart):
        from . import critical

        g = chart.grid
        return critical.critical_length_vs_lag(axis_values(g.mass_ratio), float(g.drag_weight),
                                               float(g.ballistic_ratio), axis_values(g.thrust_lag))
    raise TypeError(type(chart))  # pragma: no cover


def _lag_limit(chart, x, y):
    """With τ̂ on the y axis: the verdicts at τ̂ = inf (thrust fixed in inertial axes), for a strip above it."""
    if y != "thrust_lag":
        return None
    values = [axis_values(getattr(chart.grid, p)) for p in chart.grid.parameters()]
    values[-1] = np.array([np.inf])
    from .domain import SYMBOLS

    return f"{SYMBOLS['thrust_lag']} = ∞", sweep.sweep_response(*values)


def _scale(spec):
    return "log" if isinstance(spec, cfg.Range) and spec.spacing == "log" else "linear"


def figure(chart, data):
    """The matplotlib Figure of one chart, at the size and text size of its ``figure`` settings."""
    from . import charts

    spec = chart.figure
    with charts.layout(spec.inches("width"), spec.inches("height"), spec.font_size):
        return _draw(chart, data)


def _draw(chart, data):
    """The chart kind's figure at its own size."""
    from . import charts

    if isinstance(chart, cfg.GridChart):
        x, y = chart.axes()
        kw = dict(title=chart.title, xscale=_scale(getattr(chart.grid, x)), yscale=_scale(getattr(chart.grid, y)))
        if chart.kind == "stability-region":
            from .refine import refine_panels

            return charts.stability_region_plot(data, x, y, chart.subsystem, overlay_analytic=chart.overlay_analytic,
                                                limit=_lag_limit(chart, x, y),
                                                fine=refine_panels(data, chart.subsystem, x, y), **kw)
        return charts.growth_rate_plot(data, x, y, chart.subsystem, **kw)
    if isinstance(chart, cfg.CriticalLengthChart):
        return charts.critical_length_plot(data, chart.subsystem, overlay_analytic=chart.overlay_analytic,
                                           title=chart.title)
    if isinstance(chart, cfg.CriticalLengthLagChart):
        return charts.critical_length_lag_plot(data, title=chart.title)
    label = "CH-54" if chart.vehicle.preset == "ch54" else "vehicle"
    kw = dict(label=label, subsystem=chart.subsystem, overlay_analytic=chart.overlay_analytic, title=chart.title,
              length_unit=chart.unit())
    if isinstance(chart, cfg.StabilityRegionSpeedChart):
        from . import dimensional, refine

        fine = refine.refine_codes(data.verdict(chart.subsystem).T, data.speed, data.tether,
                                   dimensional.verdicts_at(chart.vehicle.build(), chart.subsystem))
        return charts.stability_region_speed_plot(data, fine=fine, log_tether=chart.tether.spacing == "log", **kw)
    return charts.critical_length_speed_plot(data, **kw)


def governing(lateral, longitudinal) -> np.ndarray:
    """Which boundary is the shorter: "longitudinal" or "lateral" (the latter when equal, b = 1)."""
    from .critical import longitudinal_governs

    return np.where(longitudinal_governs(np.asarray(lateral), np.asarray(longitudinal)), "longitudinal", "lateral")


def write_csv(path, chart, data, fileset=None) -> Path:
    """The plotted data of one chart as CSV (atomic, or part of ``fileset``)."""
    with contextlib.ExitStack() as stack:
        files = fileset if fileset is not None else stack.enter_context(outputs.FileSet())
        tmp = stack.enter_context(files.writing(path))
        fh = stack.enter_context(open(tmp, "w", encoding="utf-8", newline=""))
        csv_to(fh, chart, data)
    return Path(path)


def csv_to(fh, chart, data) -> None:
    """Write the plotted data of one chart as CSV to the text stream ``fh`` (no newline translation)."""
    if isinstance(chart, cfg.GridChart):
        extra = () if chart.kind == "stability-region" else (GROWTH_FIELD[chart.subsystem],)
        sweep.write_grid_csv(fh, data, fields=extra)
    elif isinstance(chart, cfg.StabilityRegionSpeedChart):
        from . import dimensional

        dimensional.write_csv(fh, data)
    elif isinstance(chart, cfg.CriticalLengthChart):
        k, n = data.lateral.shape
        sweep.write_rows_csv(fh, {
            "drag_weight": np.tile(data.drag_weight, k),
            "mass_ratio": np.repeat(data.mass_ratio, n),
            "ballistic_ratio": np.repeat(data.ballistic_ratio, n),
            "thrust_lag": np.repeat(data.thrust_lag, n),
            "critical_length": data.critical_length.ravel(),  # every shorter tether stable; 0: none is
            "governing": data.governed_by.ravel().astype(str),
            "critical_length_lateral": data.lateral.ravel(),
            "critical_length_longitudinal": data.longitudinal.ravel(),
            "lost_by_lateral": _kinds(data.lateral_kind),
            "lost_by_longitudinal": _kinds(data.longitudinal_kind),
            "static_boundary_lateral": data.lateral_static.ravel(),
            "static_boundary_longitudinal": data.longitudinal_static.ravel(),
        })
    elif isinstance(chart, cfg.CriticalLengthLagChart):
        k, n = data.critical_length.shape
        sweep.write_rows_csv(fh, {
            "thrust_lag": np.tile(data.thrust_lag, k),
            "mass_ratio": np.repeat(data.mass_ratio, n),
            "drag_weight": np.full(k * n, data.drag_weight),
            "ballistic_ratio": np.full(k * n, data.ballistic_ratio),
            "critical_length": data.critical_length.ravel(),
            "governed_by": data.governed_by.ravel().astype(str),
            "lost_by": _kinds(data.kind),
            "static_boundary": data.static_boundary.ravel(),
        })
    else:
        from .vehicle import FOOT, KNOT

        n = data.speed.size
        shortest = np.minimum(data.lateral, data.longitudinal)
        sweep.write_rows_csv(fh, {
            "speed_kt": data.speed / KNOT,
            "speed_m_s": data.speed,
            "drag_weight": data.drag_weight,
            "ballistic_ratio": np.full(n, data.ballistic_ratio),
            "critical_length_ft": shortest / FOOT,  # the governing (shortest, safe) length
            "critical_length_m": shortest,
            "governing": governing(data.lateral, data.longitudinal),
            "critical_length_lateral_ft": data.lateral / FOOT,
            "critical_length_longitudinal_ft": data.longitudinal / FOOT,
            "critical_length_lateral_m": data.lateral,
            "critical_length_longitudinal_m": data.longitudinal,
            "asymptote_ft": np.full(n, data.asymptote / FOOT),
        })


def _kinds(kind) -> np.ndarray:
    """How stability is lost at each critical length, "none" where it is not (0: no safe length; inf)."""
    return np.array([x or "none" for x in kind.ravel()], dtype=object)


def check_sizes(config: cfg.Config, dpi=None) -> None:
    """Refuse, before anything is computed or written, a config any of whose grids would not fit in
    memory or any of whose PNG figures would exceed the raster budget at ``dpi`` (:mod:`slingstab.raster`)."""
    from . import raster

    for chart in config.charts:
        total = grid_size(chart)
        if total:
            sweep.check_size(total, len(chart_fields(chart)))
        if "png" in chart.formats:
            raster.check(*figure_inches(chart), dpi or raster.DPI, what=f"chart {chart.name!r}")


def figure_inches(chart) -> tuple[float, float]:
    """The size [in] the chart's figure will have: its kind's own size, or its ``figure`` settings."""
    from . import raster

    if isinstance(chart, cfg.GridChart):
        x, y = chart.axes()
        counts = [_count(getattr(chart.grid, p)) for p in chart.grid.parameters() if p not in (x, y)]
        own = raster.grid_inches(*raster.panel_shape(counts), raster.PANEL_INCHES[chart.kind])
    elif chart.kind in raster.PANEL_INCHES:
        own = raster.grid_inches(1, 1, raster.PANEL_INCHES[chart.kind])
    else:
        own = raster.FIGURE_INCHES[chart.kind]
    return raster.sized(own, chart.figure.inches("width"), chart.figure.inches("height"))


def region_fields(subsystem: str, overlay_analytic: bool) -> tuple[str, ...]:
    """The continuous fields a stability-region chart at τ̂ = 0 contours."""
    fields = REGION_FIELDS[subsystem]
    if not overlay_analytic:
        fields = tuple(f for f in fields if f in ("a0", "hurwitz", "c0", "c1", "lon_split", "lat_split"))
    return fields


def chart_fields(chart) -> tuple[str, ...]:
    """The continuous fields a grid chart's sweep computes."""
    if chart.kind == "stability-region-speed":
        return region_fields(chart.subsystem, chart.overlay_analytic)
    if chart.kind != "stability-region":
        return (GROWTH_FIELD[chart.subsystem],)
    fields = REGION_FIELDS[chart.subsystem]
    if chart.grid.thrust_lag is not None:  # the paper's closed forms hold at τ̂ = 0 only: the lag versions
        fields = tuple(f for f in fields if f not in ("eq13", "eq12", "eq16", "lon_static")) + \
            {"longitudinal": ("eq13_lag", "lon_static_lag"), "lateral": ("eq13_lag",),
             "combined": ("eq13_lag", "lon_static_lag")}[chart.subsystem]
    if not chart.overlay_analytic:
        fields = tuple(f for f in fields if f in ("a0", "hurwitz", "c0", "c1", "lon_split", "lat_split"))
    return fields


def chart_files(config: cfg.Config, out_dir) -> list[list[Path]]:
    """The files each chart writes: figures, CSV, config copy."""
    out = Path(out_dir)
    return [[out / f"{c.name}.{fmt}" for fmt in c.formats] + [out / f"{c.name}.csv", out / f"{c.name}.yaml"]
            for c in config.charts]


def with_formats(config: cfg.Config, formats=None) -> cfg.Config:
    """``config`` with the command line's ``--format`` overriding every chart's own."""
    if not formats:
        return config
    return config.model_copy(update={"charts": [c.model_copy(update={"formats": list(formats)})
                                                for c in config.charts]})


def check_targets(config: cfg.Config, out_dir, protected=()) -> None:
    """Refuse a run that would write over one of the ``protected`` files (the input config).

    Every target is checked before the first chart is written
    (:func:`slingstab.outputs.check_target`: a directory in the way, a device/FIFO that cannot be
    opened for writing, immutable or append-only files and directories, names too long): an
    :class:`~slingstab.errors.OutputError` naming it, with nothing written.
    """
    import os

    keep = [Path(p) for p in protected]
    for files in chart_files(config, out_dir):
        for f in files:
            outputs.check_target(f)  # what a rename could not replace (flags, directories, devices)
            for p in keep:
                same = os.path.realpath(f) == os.path.realpath(p)
                if not same and f.exists() and p.exists():
                    same = os.path.samefile(f, p)
                if same:
                    raise InputError(f"{f}: would overwrite the input config {str(p)!r}; "
                                     f"choose another --out-dir or chart name")


def run(config: cfg.Config, raw, out_dir, progress=None, log=None, protected=(), jobs=None, formats=None,
        dpi=None) -> list[Path]:
    """Compute and write every chart of an already validated config.

    Each chart's files are a set: all are written to temporary files, then
    renamed together (:class:`slingstab.outputs.FileSet`), so an interrupted
    run leaves each chart's complete old or complete new files.

    Parameters
    ----------
    formats : sequence of {"png", "svg", "pdf"}, optional
        Figure formats of every chart, overriding the config's ``formats``.
    dpi : int, optional
        Raster resolution [dpi], default :data:`slingstab.charts.DPI`.
    progress : callable(chart_index, done, total), optional
    log : callable(str), optional
        Told about each file written.
    protected : iterable of paths
        Files never to write over (the input config).
    jobs : int, optional
        Worker processes that draw the charts side by side (see
        :func:`parallel_jobs`; default: one per CPU this process may use, up
        to the number of charts; 1: all in this process).  The workers only
        compute and render into memory; every file is written here, in chart order.
    """
    config = with_formats(config, formats)
    check_sizes(config)
    check_targets(config, out_dir, protected)
    out = outputs.ensure_directory(out_dir)
    all_files = chart_files(config, out)
    n_jobs = parallel_jobs(config, jobs)
    written = []
    if n_jobs > 1:
        from . import charts  # noqa: F401  (imported once here, inherited by the workers)
        from .workers import in_order

        # the workers end on leaving, an exception included: before the run reports it
        with in_order(lambda i: _render(config, raw, i, dpi), len(config.charts), n_jobs,
                      what="a chart-drawing worker", order=drawing_order(config)) as drawn:
            for i, contents in drawn:
                with outputs.FileSet() as fileset:
                    for f, content in zip(all_files[i], contents):
                        with fileset.writing(f) as tmp, open(tmp, "wb") as fh:
                            fh.write(content)
                _done(i, all_files[i], written, progress, log, grid_size(config.charts[i]))
        return written
    from . import charts

    for i, (chart, files) in enumerate(zip(config.charts, all_files)):
        cb = None if progress is None else (lambda done, total, i=i: progress(i, done, total))
        data = compute(chart, progress=cb)
        fig = figure(chart, data)
        with charts.closing(fig), outputs.FileSet() as fileset:
            for f in files[:-2]:
                charts.save(fig, f, fileset=fileset, dpi=dpi)
            write_csv(files[-2], chart, data, fileset=fileset)
            fileset.write_text(files[-1], cfg.chart_yaml(raw, i, chart.formats))
        _done(i, files, written, None, log, 0)
    return written


def drawing_order(config: cfg.Config) -> list[int]:
    """The order :func:`run`'s workers are handed the charts: the costliest first, so none is left to the end.

    A chart's grid points measure the cost of a grid chart; charts without a grid (the
    critical-length kinds: a root search per curve point, drawn on log axes with their minor
    ticks) have no such measure and go first, since one long task handed out last keeps
    one worker busy while the others wait.  Ties keep the config's order.
    """
    sizes = [grid_size(c) for c in config.charts]
    return sorted(range(len(sizes)), key=lambda i: (sizes[i] > 0, -sizes[i]))


def _done(i, files, written, progress, log, size):
    written.extend(files)
    if progress is not None and size:
        progress(i, size, size)
    if log is not None:
        for p in files:
            log(str(p))


#: Grids up to this many points are drawn in worker processes: there the figure, not
#: the sweep, is the work, and results travel between processes as bytes in memory.
PARALLEL_MAX_POINTS = 250_000


def parallel_jobs(config: cfg.Config, jobs: int | None = None) -> int:
    """How many worker processes :func:`run` uses (1: draw in this process).

    ``jobs`` (default: the CPUs this process may use,
    :func:`slingstab.workers.usable_cpus`), never more than there are charts.
    One process where workers cannot help or are unsafe: a grid larger than
    :data:`PARALLEL_MAX_POINTS` (its sweep uses every core in the compiled
    kernel already, and its results would cross between processes), or no safe
    ``fork`` (the workers inherit the imported libraries instead of importing
    them again, see :func:`slingstab.workers.fork_is_safe`).
    """
    import multiprocessing

    from .workers import fork_is_safe, usable_cpus

    jobs = min(usable_cpus() if jobs is None else int(jobs), len(config.charts))
    if jobs <= 1 or not fork_is_safe() or "fork" not in multiprocessing.get_all_start_methods():
        return 1
    if any(grid_size(c) > PARALLEL_MAX_POINTS for c in config.charts):
        return 1
    return jobs


def _render(config, raw, i, dpi=None):
    """Chart ``i`` of the config as bytes: each figure format, the CSV, the config copy."""
    import io

    from . import charts

    chart = config.charts[i]
    data = compute(chart)
    fig = figure(chart, data)
    with charts.closing(fig):
        contents = [charts.render(fig, fmt.lower(), dpi=dpi) for fmt in chart.formats]
    buf = io.StringIO(newline="")
    csv_to(buf, chart, data)
    contents.append(buf.getvalue().encode("utf-8"))
    contents.append(cfg.chart_yaml(raw, i, chart.formats).encode("utf-8"))
    return contents
