"""Config → sweep → figure and sidecar files (the glue behind ``slingstab chart``).

For every chart ``NAME`` in a validated config this writes, in the output
directory, ``NAME.<fmt>`` for each requested format, ``NAME.csv`` (the
plotted data) and ``NAME.yaml`` (a standalone config of that one chart).
All files are written atomically.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from . import config as cfg
from . import outputs, sweep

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


def grid_size(chart) -> int:
    """Number of grid points a chart evaluates."""
    if isinstance(chart, cfg.GridChart):
        return int(np.prod([axis_values(getattr(chart.grid, p)).size for p in cfg.PARAMETERS]))
    return 0


def compute(chart, progress=None):
    """The numbers behind one chart (no matplotlib)."""
    if isinstance(chart, cfg.GridChart):
        fields = REGION_FIELDS[chart.subsystem] if chart.kind == "stability-region" else (GROWTH_FIELD[chart.subsystem],)
        if chart.kind == "stability-region" and not chart.overlay_analytic:
            fields = tuple(f for f in fields if f in ("a0", "hurwitz", "c0", "c1", "lon_split", "lat_split"))
        values = [axis_values(getattr(chart.grid, p)) for p in cfg.PARAMETERS]
        return sweep.sweep_response(*values, fields=fields, progress=progress)
    if isinstance(chart, cfg.CriticalLengthChart):
        g = chart.grid
        return sweep.critical_length_curves(axis_values(g.drag_weight), axis_values(g.mass_ratio),
                                            axis_values(g.ballistic_ratio))
    if isinstance(chart, cfg.CriticalLengthSpeedChart):
        return sweep.critical_length_vs_speed(chart.vehicle.build(), chart.speed.values())
    raise TypeError(type(chart))  # pragma: no cover


def _scale(spec):
    return "log" if isinstance(spec, cfg.Range) and spec.spacing == "log" else "linear"


def figure(chart, data):
    """The matplotlib Figure of one chart."""
    from . import charts

    if isinstance(chart, cfg.GridChart):
        x, y = chart.axes()
        kw = dict(title=chart.title, xscale=_scale(getattr(chart.grid, x)), yscale=_scale(getattr(chart.grid, y)))
        if chart.kind == "stability-region":
            return charts.stability_region_plot(data, x, y, chart.subsystem, overlay_analytic=chart.overlay_analytic,
                                                **kw)
        return charts.growth_rate_plot(data, x, y, chart.subsystem, **kw)
    if isinstance(chart, cfg.CriticalLengthChart):
        return charts.critical_length_plot(data, chart.subsystem, title=chart.title)
    label = "CH-54" if chart.vehicle.preset == "ch54" else "vehicle"
    return charts.critical_length_speed_plot(data, label=label, subsystem=chart.subsystem,
                                             overlay_analytic=chart.overlay_analytic, title=chart.title)


def governing(lateral, longitudinal) -> np.ndarray:
    """Which boundary is the shorter: "longitudinal" or "lateral" (the latter when equal, b = 1)."""
    lat, lon = np.asarray(lateral), np.asarray(longitudinal)
    return np.where(lon < lat * (1 - 1e-12), "longitudinal", "lateral")


def write_csv(path, chart, data) -> Path:
    """The plotted data of one chart as CSV (atomic)."""
    with outputs.atomic_path(path) as tmp, open(tmp, "w", encoding="utf-8", newline="") as fh:
        if isinstance(chart, cfg.GridChart):
            extra = () if chart.kind == "stability-region" else (GROWTH_FIELD[chart.subsystem],)
            sweep.write_grid_csv(fh, data, fields=extra)
        elif isinstance(chart, cfg.CriticalLengthChart):
            k, n = data.lateral.shape
            lat, lon = data.lateral.ravel(), data.longitudinal.ravel()
            sweep.write_rows_csv(fh, {
                "drag_weight": np.tile(data.drag_weight, k),
                "mass_ratio": np.repeat(data.mass_ratio, n),
                "ballistic_ratio": np.repeat(data.ballistic_ratio, n),
                "critical_length": np.minimum(lat, lon),  # the governing (shortest, safe) length
                "governing": governing(lat, lon),
                "critical_length_lateral": lat,
                "critical_length_longitudinal": lon,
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
    return Path(path)


def run(config: cfg.Config, raw, out_dir, progress=None, log=None, formats=None, dpi=None) -> list[Path]:
    """Compute and write every chart of an already validated config.

    Parameters
    ----------
    formats : sequence of {"png", "svg", "pdf"}, optional
        Figure formats of every chart, overriding the config's ``formats``.
    dpi : int, optional
        Raster resolution [dpi], default :data:`slingstab.charts.DPI`.
    progress : callable(chart_index, done, total), optional
    log : callable(str), optional
        Told about each file written.
    """
    from . import charts

    out = outputs.ensure_directory(out_dir)
    written = []
    for i, chart in enumerate(config.charts):
        cb = None if progress is None else (lambda done, total, i=i: progress(i, done, total))
        data = compute(chart, progress=cb)
        fig = figure(chart, data)
        fmts = list(formats or chart.formats)
        with charts.closing(fig):
            for fmt in fmts:
                written.append(charts.save(fig, out / f"{chart.name}.{fmt}", dpi=dpi))
        written.append(write_csv(out / f"{chart.name}.csv", chart, data))
        written.append(outputs.write_text(out / f"{chart.name}.yaml", cfg.chart_yaml(raw, i)))
        if log is not None:
            for p in written[-(len(fmts) + 2):]:
                log(str(p))
    return written
