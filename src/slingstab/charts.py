"""Figures (matplotlib object API; no pyplot, no global state, no physics).

Every function takes data computed by :mod:`slingstab.sweep` and returns a
:class:`matplotlib.figure.Figure`; :func:`save` writes it at :data:`DPI` with
the slingstab version as its creator and no dates, so that the same input
gives byte-identical PNG and SVG.
"""
from __future__ import annotations

import contextlib
import contextvars
import io
import math
from pathlib import Path

import matplotlib
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402
from matplotlib.colors import BoundaryNorm, ListedColormap, Normalize  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from matplotlib.image import AxesImage  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402

from . import outputs, raster  # noqa: E402
from .critical import longitudinal_governs  # noqa: E402
from .domain import SYMBOLS  # noqa: E402
from .vehicle import FOOT, KNOT  # noqa: E402
from .sweep import PARAMETERS, SpeedCurves, SweepResult  # noqa: E402

STYLE = Path(__file__).with_name("slingstab.mplstyle")

#: Axis labels: the paper's symbols in Unicode (m̂, ℓ̂, τ̂, as in the titles and the command line); mathtext
#: only where Unicode has no form (the subscripts H and L).
LABELS = {
    "mass_ratio": f"mass ratio {SYMBOLS['mass_ratio']} = m/M",
    "length": f"tether length {SYMBOLS['length']} = ℓg/v²",
    "drag_weight": f"load drag/weight {SYMBOLS['drag_weight']} = tan θₑ",
    "ballistic_ratio": f"ballistic ratio {SYMBOLS['ballistic_ratio']} = $(K_H/M)/(K_L/m)$",
    "thrust_lag": f"thrust lag {SYMBOLS['thrust_lag']} = τg/v",
}
# region fills: index = verdict code (0 stable, 1 static, 2 dynamic, 3 both, 4 marginal)
REGION_NAMES = ("stable", "static", "dynamic", "static+dynamic", "marginal")
REGION_COLORS = ("#d9f0d3", "#fdd49e", "#c6dbef", "#d4b9da", "#bdbdbd")
STATIC_COLOR = "#000000"
DYNAMIC_COLOR = "#08519c"
ANALYTIC_COLOR = "#d62728"
SPLIT_COLOR = "#636363"

OURS_COLOR = "#7b3294"

# boundary fields per subsystem: (field, kind)
BOUNDARIES = {
    "longitudinal": (("a0", "static"), ("hurwitz", "dynamic"), ("lon_split", "split")),
    "lateral": (("c0", "static"), ("c1", "dynamic"), ("lat_split", "split")),
}
BOUNDARIES["combined"] = BOUNDARIES["longitudinal"] + BOUNDARIES["lateral"]


#: (width [in], height [in], base text size [pt]) of the figures being made; None: the chart's own.
_LAYOUT = contextvars.ContextVar("slingstab_layout", default=(None, None, None))
#: The style file's text sizes, scaled together when a chart sets its ``font_size``.
_SIZE_KEYS = ("font.size", "axes.titlesize", "axes.labelsize", "legend.fontsize", "xtick.labelsize",
              "ytick.labelsize")


def _font_rc(points):
    """rc settings giving base text size ``points`` [pt], the style's other sizes in proportion."""
    if points is None:
        return {}
    own = matplotlib.rc_params_from_file(str(STYLE), use_default_template=False)
    base = float(own["font.size"])
    return {k: float(own[k]) * points / base for k in _SIZE_KEYS}


def style(points: float | None = None):
    """Context manager applying the slingstab style file, with base text size ``points`` [pt] when given
    (else the one :func:`layout` set, else the style's 9 pt)."""
    return matplotlib.rc_context(fname=str(STYLE), rc=_font_rc(points if points is not None else _LAYOUT.get()[2]))


@contextlib.contextmanager
def layout(width: float | None = None, height: float | None = None, points: float | None = None):
    """Make the figures inside ``width`` × ``height`` [in] with base text size ``points`` [pt].

    A missing height keeps each chart's own aspect ratio, a missing width its own width.
    Titles, axis labels, legends and ticks keep the style's proportions to ``points``;
    the figure remembers it for :func:`render`.
    """
    token = _LAYOUT.set((width, height, points))
    try:
        yield
    finally:
        _LAYOUT.reset(token)


def _make_figure(figsize) -> Figure:
    """A Figure of the chart's own ``figsize`` [in], or of the size :func:`layout` asks for."""
    width, height, points = _LAYOUT.get()
    fig = Figure(figsize=raster.sized(figsize, width, height))
    fig.slingstab_font_size = points  # render() lays ticks out with it again at draw time
    return fig


DPI = raster.DPI  # default raster resolution [dpi], declared with the raster budget


def _metadata(fmt):
    """The slingstab version as the file's creator; no dates, so that output is byte-stable."""
    from . import __version__

    creator = f"slingstab {__version__}"
    return {
        "png": {"Software": creator},
        "svg": {"Date": None, "Creator": creator},
        "pdf": {"Creator": creator, "Producer": None, "CreationDate": None},
    }[fmt]


def save(fig: Figure, path, fileset=None, dpi: int | None = None) -> Path:
    """Atomically save ``fig`` (format from the suffix) with the version in its metadata and no dates.

    Parameters
    ----------
    fileset : slingstab.outputs.FileSet, optional
        The figure is then part of a set renamed together.
    dpi : int, optional
        Raster resolution [dots per inch]; default :data:`DPI`.
    """
    path = Path(path)
    fmt = path.suffix.lstrip(".").lower()
    if fmt == "png":  # bytes first, then written like any other file (atomic; devices, FIFOs)
        content = render(fig, fmt, dpi)
        return (fileset or outputs).write_bytes(path, content)
    with style(getattr(fig, "slingstab_font_size", None)):
        if fileset is not None:
            return fileset.save_figure(fig, path, metadata=_metadata(fmt), dpi=dpi or DPI)
        return outputs.save_figure(fig, path, metadata=_metadata(fmt), dpi=dpi or DPI)


#: zlib level of the PNG files (lossless at every level; Pillow's option): 3 deflates about as fast as
#: 1, for files within 10 % of the default 6.
PNG_COMPRESSION = 3


def render(fig: Figure, fmt: str, dpi: int | None = None) -> bytes:
    """The bytes :func:`save` writes for format ``fmt`` (also used by the drawing worker processes)."""
    dpi = dpi or DPI
    if fmt == "png":
        raster.check(*fig.get_size_inches(), dpi)  # before Agg allocates its buffer
    with style(getattr(fig, "slingstab_font_size", None)):
        if fmt == "png":
            return _png(fig, dpi)
        buf = io.BytesIO()
        fig.savefig(buf, format=fmt, metadata=_metadata(fmt), dpi=dpi)
        return buf.getvalue()


def _png(fig: Figure, dpi: int) -> bytes:
    """PNG of ``fig`` from a single Agg draw, pixel for pixel what ``savefig`` gives, encoded by Pillow.

    ``savefig`` draws a figure with a layout engine twice (a layout pass without
    output, then the picture); one ``FigureCanvasAgg.draw`` runs the layout and
    draws once, which saves ~13 % of a chart's drawing time.  The pixels are then
    written as ``print_png`` writes them (:func:`matplotlib.image.imsave`, Pillow).
    Face and edge colours come from ``savefig.*`` as in ``savefig``; ``dpi`` [dots per inch].
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.image import imsave

    saved = fig.dpi, fig.get_facecolor(), fig.get_edgecolor()
    rc = matplotlib.rcParams
    try:
        fig.set_dpi(dpi)
        for setter, key, own in ((fig.set_facecolor, "savefig.facecolor", saved[1]),
                                 (fig.set_edgecolor, "savefig.edgecolor", saved[2])):
            setter(own if str(rc[key]) == "auto" else rc[key])
        canvas = FigureCanvasAgg(fig)
        canvas.draw()
        buf = io.BytesIO()
        imsave(buf, np.asarray(canvas.buffer_rgba()), format="png", origin="upper", dpi=dpi,
               metadata=_metadata("png"), pil_kwargs={"compress_level": PNG_COMPRESSION})
        return buf.getvalue()
    finally:
        fig.set_dpi(saved[0])
        fig.set_facecolor(saved[1])
        fig.set_edgecolor(saved[2])


def _short(x) -> str:
    """A parameter's value as titles and legends show it: 4 significant digits."""
    return f"{x:.4g}"


def region_codes(verdict) -> np.ndarray:
    """Verdict flags → fill index 0..4 (marginal wins only when nothing grows)."""
    v = np.asarray(verdict)
    return np.where(v & 4, 4, v & 3)


def _panels(result: SweepResult, x: str, y: str):
    """[(title, index tuple)] for every combination of the non-axis parameters."""
    others = [p for p in result.parameters if p not in (x, y)]
    lists = [p for p in others if len(result.axes[p]) > 1]
    rows, cols = raster.panel_shape([len(result.axes[p]) for p in lists])
    panels = []
    for r in range(rows):
        for c in range(cols):
            k = {lists[0]: (c if len(lists) == 1 else r)} if lists else {}
            if len(lists) > 1:
                k[lists[1]] = c
            idx = tuple(slice(None) if p in (x, y) else k.get(p, 0) for p in result.parameters)
            title = ", ".join(f"{SYMBOLS[p]} = {_short(result.axes[p][k[p]])}" for p in lists)
            panels.append((title, idx))
    # τ̂ = 0 is the paper's default and is not named
    fixed = ", ".join(f"{SYMBOLS[p]} = {_short(result.axes[p][0])}" for p in others
                      if p not in lists and not (p == "thrust_lag" and result.axes[p][0] == 0))
    return panels, rows, cols, fixed


def _grid2d(arr, idx, x, y):
    """Slice ``arr`` at ``idx`` and order it [y, x]."""
    a = arr[idx]
    return a if PARAMETERS.index(y) < PARAMETERS.index(x) else a.T


#: The narrowest panel [em of the base text]: both axes' tick labels and a plot between them.
MIN_PANEL_EM = 14


def _flow(rows: int, cols: int) -> tuple[int, int]:
    """One row of panels re-flowed into several where the width :func:`layout` asks for leaves each too narrow."""
    width, _, points = _LAYOUT.get()
    if rows != 1 or cols < 2 or width is None:
        return rows, cols
    fit = max(1, int(width * 72 // (MIN_PANEL_EM * (points or matplotlib.rcParams["font.size"]))))
    return (rows, cols) if fit >= cols else (-(-cols // fit), fit)


def _new_figure(rows, cols, kind):
    """A figure of ``rows`` x ``cols`` panels of chart ``kind``'s panel size (:mod:`slingstab.raster`).

    A single row is re-flowed (:func:`_flow`) into a narrow width; returns the figure, the
    ``rows * cols`` panels' axes in order (row by row) and the number of columns drawn.
    """
    n = rows * cols
    rows, cols = _flow(rows, cols)
    fig = _make_figure(raster.grid_inches(rows, cols, raster.PANEL_INCHES[kind]))
    grid = fig.subplots(rows, cols, squeeze=False, sharex=True, sharey=True).ravel()
    for ax in grid[n:]:  # the last row's empty places
        ax.remove()
    for ax in grid[max(n - cols, 0):n]:  # each column's lowest panel shows its x tick labels
        ax.xaxis.set_tick_params(labelbottom=True)
    return fig, grid[:n], cols


def _separating(codes, reach: int = 1) -> np.ndarray:
    """True at the grid points within ``reach`` cells of a point with another verdict.

    A boundary line is drawn only there: where it separates regions of differing
    verdicts, not where it runs through one region (Eq. (16)'s m̂ = 1 across the
    static region, a dynamic boundary inside a region that is unstable anyway).
    """
    from scipy.ndimage import maximum_filter, minimum_filter

    c = np.asarray(codes)
    size = 2 * reach + 1
    return maximum_filter(c, size=size, mode="nearest") != minimum_filter(c, size=size, mode="nearest")


def _zero_contour(ax, X, Y, Z, color, width: float, dashes=None) -> bool:
    """Draw Z = 0 (contourpy's lines, linear between the grid points); NaN: no line beside that point.

    ``X``, ``Y``: the grid's coordinates, shaped like ``Z`` [y, x]; ``width`` [pt]; ``dashes``: a
    matplotlib dash pattern (None: solid).  Returns whether any line was drawn.  contourpy is
    matplotlib's own contour engine; called directly it skips the masked-array copies of
    ``Axes.contour``, a third of a refined panel's drawing.
    """
    import contourpy

    Z = np.asarray(Z, dtype=float)
    finite = Z[np.isfinite(Z)]
    if not (finite.size and finite.min() < 0 < finite.max()):
        return False
    segments = [s for s in contourpy.contour_generator(X, Y, Z, line_type="Separate").lines(0.0) if len(s) > 1]
    if segments:  # both signs can occur without ever being side by side
        ax.add_collection(LineCollection(segments, colors=color, linewidths=width, linestyles=dashes or "solid"),
                          autolim=False)
    return bool(segments)


#: Closed forms of the paper itself (b = 1, τ̂ = 0): the only ones labelled "paper".
PAPER_FORMS = ("eq13", "eq12", "eq16")
LINE_STYLES = {  # kind -> (colour, width, dashes, legend label)
    "static": (STATIC_COLOR, 1.5, None, "static boundary (computed)"),
    "dynamic": (DYNAMIC_COLOR, 1.5, None, "dynamic boundary (computed)"),
    "split": (SPLIT_COLOR, 0.8, None, "divergence / oscillation divide"),
    "paper": (ANALYTIC_COLOR, 1.2, (0, (4, 3)), "paper (analytic, b = 1)"),
    "ours": (OURS_COLOR, 1.2, (0, (1.5, 1.5)), "closed form, b ≠ 1 (not in the paper)"),
    "lag": (ANALYTIC_COLOR, 1.2, (0, (4, 3)), "closed form (static, with lag)"),
    "eq18": (ANALYTIC_COLOR, 1.2, (0, (4, 3)), r"critical length $\ell_c(v)$, Eq. (18) (paper)"),
}


def _analytic_fields(subsystem, b, lagged=False):
    """[(sweep field, line kind)] of the closed-form boundaries a panel can show."""
    if lagged:  # with a thrust lag only the static boundaries have closed forms
        lon = [("eq13_lag", "lag")] if b == 1 else [("lon_static_lag", "lag")]
        lat = [("eq13_lag", "lag")]
    else:
        lon = [("eq13", "paper"), ("eq12", "paper")] if b == 1 else [("lon_static", "ours")]
        lat = [("eq13", "paper"), ("eq16", "paper")]
    chosen = {"longitudinal": lon, "lateral": lat}.get(subsystem, lon + lat)
    return list(dict.fromkeys(chosen))


def _lerp(a, b, w):
    """a (1 - w) + b w, exactly ``a`` at w = 0 and ``b`` at w = 1 (a NaN at the other end stays out)."""
    with np.errstate(invalid="ignore"):
        return np.where(w == 0, a, np.where(w == 1, b, a * (1 - w) + b * w))


def _to_fine(Z, shape, where):
    """Bilinear interpolation (in index space) of a [y, x] field onto a grid refined by integer factors.

    Evaluated at the fine points ``where`` (bool, ``shape``) only, NaN elsewhere.  The refined
    axes (:func:`slingstab.refine.fine_axis`) insert their points at equal index fractions, so
    this is the field the contour of the coarse grid interpolates anyway; the grid's own points
    keep their values, and a NaN (an undefined field) spreads to the fine points beside it.
    """
    Z = np.asarray(Z, dtype=float)
    at = np.nonzero(where)
    corners = []
    for k, n, m in zip(at, shape, Z.shape):
        pos = k * (m - 1) / (n - 1) if n > 1 else np.zeros(k.shape)  # exact at the grid's own points
        i = np.minimum(pos.astype(int), max(m - 2, 0))
        corners.append((i, np.minimum(i + 1, m - 1), pos - i))
    (y0, y1, wy), (x0, x1, wx) = corners
    out = np.full(shape, np.nan)
    out[at] = _lerp(_lerp(Z[y0, x0], Z[y0, x1], wx), _lerp(Z[y1, x0], Z[y1, x1], wx), wy)
    return out


#: Fine cells on either side of a boundary line within which the verdicts must differ for it to be drawn
#: (at least; and at least half a grid cell, the error of a contour interpolated on the grid).
SEPARATION_REACH = 2


def _draw_boundaries(ax, grids, fields, names, lines):
    """Zero contours of ``fields[name]`` ([y, x] on the coarse grid) where they separate differing verdicts.

    ``grids``: (X, Y, codes) of the coarse grid and, when refined, of the fine one; the lines are
    then traced on the fine grid, so that a line beside a thin region is judged by the region's
    refined verdicts.  Legend handles go into ``lines``.
    """
    X, Y, codes = grids[-1]
    factor = min((n - 1) // max(m - 1, 1) for n, m in zip(codes.shape, grids[0][2].shape))
    near = _separating(codes, max(SEPARATION_REACH, factor // 2) if len(grids) > 1 else 1)
    for name, kind in names:
        if name not in fields:
            continue
        color, lw, dashes, label = LINE_STYLES[kind]
        if _zero_contour(ax, X, Y, _to_fine(fields[name], codes.shape, near), color, lw, dashes):
            lines.setdefault(kind, Line2D([], [], color=color, lw=lw, ls=dashes or "-", label=label))


def _evenly_spaced_on_axis(axis, values) -> bool:
    """Whether ``values`` step evenly on ``axis``'s own scale, from one view limit to the other.

    A linear sequence on a linear axis, a geometric one on a log axis, between the limits
    the axis has been given: the grid is then evenly spaced on the screen.
    """
    values = np.asarray(values, dtype=float)
    if values.size < 2:
        return False
    scale = axis.get_transform()
    at = scale.transform(values.reshape(-1, 1)).ravel()
    lo, hi = scale.transform(np.reshape(axis.get_view_interval(), (-1, 1))).ravel()
    return bool(np.allclose((at - lo) / (hi - lo), np.linspace(0.0, 1.0, values.size), rtol=0, atol=1e-9))


def _fill(ax, X, Y, codes, cmap, norm):
    """Cells coloured by ``codes`` [y, x], centred on the grid points (X, Y); after the scales and limits are set.

    A grid evenly spaced on the screen (:func:`_evenly_spaced_on_axis`, every chart's Range axes)
    is an image in axes coordinates, resampled by Agg in milliseconds; an uneven one (a list of
    values) is a QuadMesh, which costs about 0.1 s per 641 × 641 refined panel.
    """
    xs, ys = X[0], Y[:, 0]
    if not (_evenly_spaced_on_axis(ax.xaxis, xs) and _evenly_spaced_on_axis(ax.yaxis, ys)):
        ax.pcolormesh(X, Y, codes, cmap=cmap, norm=norm, shading="nearest", rasterized=True)
        return
    hx, hy = 0.5 / (len(xs) - 1), 0.5 / (len(ys) - 1)  # half a cell beyond the outer points, as "nearest"
    image = AxesImage(ax, interpolation="nearest", origin="lower", extent=(-hx, 1 + hx, -hy, 1 + hy),
                      transform=ax.transAxes)
    # the codes are categories: each is coloured once (norm, cmap), every cell then takes its code's colour
    palette = cmap(norm(np.arange(int(codes.max()) + 1)), bytes=True)
    image.set_data(palette[codes])
    image.set_clip_path(ax.patch)
    ax.add_image(image)


def _legend_width(columns, font) -> float:
    """Width [pt] of a frameless legend whose columns hold these labels (matplotlib's own text metrics)."""
    from matplotlib.textpath import text_to_path

    rc, em = matplotlib.rcParams, font.get_size_in_points()
    widest = [max(text_to_path.get_text_width_height_descent(text, font, ismath=False)[0] for text in column)
              for column in columns]
    handle = (rc["legend.handlelength"] + rc["legend.handletextpad"]) * em
    return sum(widest) + len(widest) * handle + (len(widest) - 1) * rc["legend.columnspacing"] * em


def _legend_layout(fig, patches, lines):
    """(handles, ncol) of the widest legend layout that fits across ``fig``: three columns, else the
    verdicts in one column and the lines in another, else one column.

    matplotlib fills the columns one after the other, the first ones longer by one where the
    handles do not divide evenly (as ``numpy.array_split``).
    """
    rc = matplotlib.rcParams
    font = matplotlib.font_manager.FontProperties(size=rc["legend.fontsize"])
    margin = rc["legend.borderaxespad"] + rc["legend.borderpad"]  # each side [em]
    room = fig.get_figwidth() * 72 - 2 * margin * font.get_size_in_points()  # [pt]
    handles = patches + lines
    rows = max(len(patches), len(lines))
    pad = [Line2D([], [], linestyle="none", label=" ") for _ in range(2 * rows - len(handles))]
    two = patches + pad[:rows - len(patches)] + lines + pad[rows - len(patches):]
    for layout, ncol in ((handles, min(3, len(handles))), (two, 2)):
        labels = [h.get_label() for h in layout]
        if ncol > 1 and _legend_width(np.array_split(np.array(labels, dtype=object), ncol), font) <= room:
            return layout, ncol
    return handles, 1


def _region_legend(fig, present, lines):
    """Patches of the verdicts that appear and the lines that were drawn, nothing else.

    As many columns (at most 3) as fit across the figure at the legend's text size.
    """
    patches = [Patch(facecolor=REGION_COLORS[i], edgecolor="0.4", lw=0.5, label=REGION_NAMES[i])
               for i in range(len(REGION_NAMES)) if i in present]
    handles, ncol = _legend_layout(fig, patches, [lines[k] for k in LINE_STYLES if k in lines])
    fig.legend(handles=handles, loc="outside lower center", ncol=ncol, frameon=False)


def _set_scales(ax, xscale, yscale):
    ax.set_xscale(xscale)
    ax.set_yscale(yscale)


REGION_CMAP = ListedColormap(REGION_COLORS)
REGION_NORM = BoundaryNorm(np.arange(-0.5, len(REGION_COLORS) + 0.5), len(REGION_COLORS))


def stability_region_plot(result: SweepResult, x: str, y: str, subsystem: str = "combined", *,
                          overlay_analytic: bool = True, title: str | None = None,
                          xscale: str = "linear", yscale: str = "linear", limit=None,
                          fine: SweepResult | None = None) -> Figure:
    """Stable / static / dynamic / static+dynamic regions on the (x, y) plane.

    ``limit``: optional (label, result) of a sweep at a limiting value of the
    y parameter (e.g. τ̂ = inf) over the same x axis, drawn as a strip above
    each panel, so that a limit a log axis cannot reach is still shown.
    ``fine``: the same verdicts refined near the boundaries
    (:func:`slingstab.refine.refine_panels`), drawn instead of the grid's own.

    The fill comes from the verdicts; the boundaries are zero contours of
    continuous fields of ``result`` (``a0``, ``hurwitz``, ``c0``, ``c1``, and
    the analytic ``eq13``, ``eq12``, ``eq16``, ``lon_static`` when
    ``overlay_analytic``), so they are smooth curves, not pixel edges, drawn
    only where they separate differing verdicts.  The legend lists only the
    regions and lines that appear.
    """
    with style():
        panels, rows, cols, fixed = _panels(result, x, y)
        fig, axes, cols = _new_figure(rows, cols, "stability-region")
        X, Y = np.meshgrid(result.axes[x], result.axes[y])
        fine_mesh = None if fine is None else np.meshgrid(fine.axes[x], fine.axes[y])
        present, lines = set(), {}
        lagged = "thrust_lag" in result.parameters
        for ax, (ptitle, idx) in zip(axes, panels):
            grids = [(X, Y, _grid2d(region_codes(result.verdict(subsystem)), idx, x, y))]
            if fine is not None:
                grids.append((*fine_mesh, _grid2d(region_codes(fine.verdict(subsystem)), idx, x, y)))
            present |= set(np.unique(grids[-1][2]).tolist())
            _finish_panel(ax, result, x, y, xscale, yscale, ptitle)
            _fill(ax, *grids[-1], REGION_CMAP, REGION_NORM)
            names = list(BOUNDARIES[subsystem])
            if overlay_analytic:
                b = float(result.axes["ballistic_ratio"][idx[3]]) if not isinstance(idx[3], slice) else None
                names += _analytic_fields(subsystem, b, lagged)
            fields = {n: _grid2d(result.fields[n], idx, x, y) for n, _ in names if n in result.fields}
            _draw_boundaries(ax, grids, fields, names, lines)
            if limit is not None:
                _limit_strip(ax, limit, subsystem, idx, x, y, REGION_CMAP, REGION_NORM, present)
        _label_edges(axes, cols, x, y)
        _region_legend(fig, present, lines)
        fig.suptitle(title or f"{subsystem.capitalize()} stability" + (f", {fixed}" if fixed else ""), wrap=True)
    return fig


def _limit_strip(ax, limit, subsystem, idx, x, y, cmap, norm, present):
    """The verdicts at the limiting y value as a strip above the panel, labelled."""
    label, res = limit
    sub = tuple(0 if p == y else i for p, i in zip(res.parameters, idx))
    codes = np.atleast_1d(region_codes(res.verdict(subsystem))[sub])
    present |= set(np.unique(codes).tolist())
    strip = ax.inset_axes([0.0, 1.015, 1.0, 0.07], sharex=ax)
    xs = res.axes[x]
    strip.pcolormesh(xs, [0, 1], np.vstack([codes, codes]), cmap=cmap, norm=norm, shading="nearest", rasterized=True)
    strip.set_yticks([0.5], [label])
    strip.tick_params(axis="x", labelbottom=False, bottom=False)
    if np.all(codes == 0):
        strip.text(0.5, 0.5, "stable for every " + SYMBOLS[x], transform=strip.transAxes, ha="center",
                   va="center", fontsize="small")


def _finish_panel(ax, result, x, y, xscale, yscale, title):
    _set_scales(ax, xscale, yscale)
    ax.set_xlim(result.axes[x].min(), result.axes[x].max())
    ax.set_ylim(result.axes[y].min(), result.axes[y].max())
    for axis, scale in ((ax.xaxis, xscale), (ax.yaxis, yscale)):
        if scale == "log":  # numbers written out, as on the critical-length charts
            _readable_log_axis(axis)
    if title:
        ax.set_title(title)


def _label_edges(axes, cols, x, y):
    """Axis labels on each column's lowest panel, and on the left column: one beside all its rows.

    A label per row would be longer than a panel is high, and run into the next.
    """
    for ax in axes[-cols:]:
        ax.set_xlabel(LABELS[x])
    if len(axes) > cols:
        axes[0].get_figure().supylabel(LABELS[y], fontsize=matplotlib.rcParams["axes.labelsize"])
    else:
        axes[0].set_ylabel(LABELS[y])


def growth_rate_plot(result: SweepResult, x: str, y: str, subsystem: str = "combined", *,
                     title: str | None = None, xscale: str = "linear", yscale: str = "linear") -> Figure:
    """Largest real part of the non-structural eigenvalues, diverging colours centred at 0."""
    name = {"combined": "growth_rate", "longitudinal": "growth_rate_longitudinal",
            "lateral": "growth_rate_lateral"}[subsystem]
    field = result.fields[name]
    with style():
        panels, rows, cols, fixed = _panels(result, x, y)
        fig, axes, cols = _new_figure(rows, cols, "growth-rate")
        X, Y = np.meshgrid(result.axes[x], result.axes[y])
        finite = np.abs(field[np.isfinite(field)])
        vmax = float(np.percentile(finite, 99)) if finite.size else 1.0
        norm = Normalize(-max(vmax, 1e-12), max(vmax, 1e-12))
        mesh = None
        for ax, (ptitle, idx) in zip(axes, panels):
            Z = _grid2d(field, idx, x, y)
            mesh = ax.pcolormesh(X, Y, Z, cmap="RdBu_r", norm=norm, shading="nearest", rasterized=True)
            _zero_contour(ax, X, Y, Z, "k", 1.2)
            _finish_panel(ax, result, x, y, xscale, yscale, ptitle)
        _label_edges(axes, cols, x, y)
        cb = fig.colorbar(mesh, ax=list(axes), extend="both", shrink=0.9)
        cb.set_label(r"largest Re $\lambda$ [g/v]  (black: 0)")
        fig.suptitle(title or f"{subsystem.capitalize()} growth rate" + (f", {fixed}" if fixed else ""), wrap=True)
    return fig


def _positive(y):
    """``y`` with 0 (no safe length) and inf (no loss up to the limit) masked: neither is a point on a log axis."""
    y = np.asarray(y, dtype=float)
    return np.where((y > 0) & np.isfinite(y), y, np.nan)


def _no_stable_length(ax, x, zero, color):
    """Mark the x where a curve has no stable tether length (ℓ̂c = 0) along the bottom edge."""
    if zero.any():
        ax.plot(x[zero], np.full(int(zero.sum()), 0.015), ls="none", marker="x", ms=4, color=color,
                transform=ax.get_xaxis_transform(), clip_on=False)


def _curve_tag(curves, k):
    """The label of curve ``k``: its m̂, and b and τ̂ when they vary or differ from the paper's."""
    m, b, tau = curves.mass_ratio[k], curves.ballistic_ratio[k], curves.thrust_lag[k]
    tag = f"{SYMBOLS['mass_ratio']} = {_short(m)}"
    if len(set(curves.ballistic_ratio.tolist())) > 1 or b != 1:
        tag += f", b = {_short(b)}"
    if len(set(curves.thrust_lag.tolist())) > 1 or tau != 0:
        tag += f", {SYMBOLS['thrust_lag']} = {'∞' if np.isinf(tau) else _short(tau)}"
    return tag


def critical_length_plot(curves, subsystem: str = "combined", *, overlay_analytic: bool = True,
                         title: str | None = None) -> Figure:
    """ℓ̂c against D/W on log axes (Fig. 3), one colour per (m̂, b, τ̂) curve.

    ``curves`` is :class:`slingstab.critical.DragCurves`.  Each line is a critical length (every
    shorter tether stable): lateral solid, longitudinal dashed when b ≠ 1 ("combined" draws both);
    dots where stability is lost dynamically, × along the bottom where no tether length is
    stable.  With ``overlay_analytic`` the closed-form static boundary is drawn thin and dotted
    where it is not the critical length.
    """
    with style():
        fig = _make_figure(raster.FIGURE_INCHES["critical-length"])
        ax = fig.subplots()
        colors = matplotlib.rcParams["axes.prop_cycle"].by_key()["color"]
        t = curves.drag_weight
        shown = {"dynamic": False, "zero": False, "static": False}
        for k, b in enumerate(curves.ballistic_ratio):
            c = colors[k % len(colors)]
            tag = _curve_tag(curves, k)
            if subsystem != "combined":
                subs = [(subsystem, subsystem, "-" if subsystem == "lateral" or b == 1 else (0, (5, 3)))]
            elif b == 1:  # one static boundary (Eq. 13); the dynamic limits (Eqs. 12, 16) differ
                same = np.allclose(curves.lateral[k], curves.longitudinal[k], rtol=1e-9, atol=0)
                subs = [("governing", "lateral = longitudinal (b = 1)" if same else "governing (b = 1)", "-")]
            else:
                subs = [(s, s, ls) for s, ls in (("lateral", "-"), ("longitudinal", (0, (5, 3))))
                        if subsystem in (s, "combined")]
            for name, what, ls in subs:
                y = curves.critical_length[k] if name == "governing" else getattr(curves, name)[k]
                kind = (curves.lateral_kind if name != "longitudinal" else curves.longitudinal_kind)[k]
                if name == "governing":
                    kind = np.where(curves.governed_by[k] == "lateral", curves.lateral_kind[k],
                                    curves.longitudinal_kind[k])
                ax.plot(t, _positive(y), color=c, ls=ls, label=f"{tag}: {what}")
                dyn = np.array(["dynamic" in str(x) for x in kind])
                if dyn.any():
                    ax.plot(t[dyn], _positive(y)[dyn], ls="none", marker="o", ms=3, color=c)
                    shown["dynamic"] = True
                zero = np.asarray(y) == 0
                _no_stable_length(ax, t, zero, c)
                shown["zero"] |= bool(zero.any())
                static = getattr(curves, ("lateral" if name == "governing" else name) + "_static")[k]
                differs = ~np.isclose(static, y, rtol=1e-9, atol=0)
                if overlay_analytic and differs.any():
                    ax.plot(t, np.where(differs, _positive(static), np.nan), color=c, lw=0.8, ls=":")
                    shown["static"] = True
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlim(t.min(), t.max())
        _readable_log_axis(ax.xaxis)
        _readable_log_axis(ax.yaxis)
        ax.set_xlabel(LABELS["drag_weight"])
        ax.set_ylabel(r"critical length $\hat{\ell}_c = \ell_c g/v^2$")
        ax.grid(True, which="both", lw=0.3, color="0.85")
        above = "statically unstable" if not shown["dynamic"] else "unstable"
        ax.text(0.97, 0.95, f"each curve: {above} just above,\nevery shorter tether stable below",
                transform=ax.transAxes, ha="right", va="top")
        handles, _ = ax.get_legend_handles_labels()
        handles += _critical_marks(shown)
        ax.legend(handles=handles, loc="lower left", bbox_to_anchor=(0.0, 0.04), frameon=False)
        ms = sorted(set(curves.mass_ratio.tolist()))
        fig.suptitle(title or "Critical length vs drag-to-weight ratio" +
                     (f", {SYMBOLS['mass_ratio']} = {_short(ms[0])}" if len(ms) == 1 else ""), wrap=True)
    return fig


def _critical_marks(shown) -> list:
    """Legend entries for the marks a critical-length chart drew (only those)."""
    out = []
    if shown.get("static"):
        out.append(Line2D([], [], color="0.3", lw=0.8, ls=":", label="static boundary (closed form), not reached"))
    if shown.get("dynamic"):
        out.append(Line2D([], [], color="0.3", ls="none", marker="o", ms=3, label="lost dynamically"))
    if shown.get("zero"):
        out.append(Line2D([], [], color="0.3", ls="none", marker="x", ms=4, label="no stable tether length"))
    return out


def critical_length_lag_plot(curves, *, title: str | None = None) -> Figure:
    """Governing ℓ̂c against the thrust lag τ̂ (log-log), one curve per m̂.

    ``curves`` is :class:`slingstab.critical.LagCurves`.  A point where stability is first lost
    dynamically is marked; × along the bottom marks τ̂ with no stable tether length; the static
    law (the closed-form static boundary) is drawn dashed only where it is not the critical
    length; the right edge says what τ̂ → ∞ does (no critical length: thrust fixed in inertial axes).
    """
    with style():
        fig = _make_figure(raster.FIGURE_INCHES["critical-length-lag"])
        ax = fig.subplots()
        colors = matplotlib.rcParams["axes.prop_cycle"].by_key()["color"]
        tau = curves.thrust_lag
        shown = {"dynamic": False, "zero": False}
        for k, m in enumerate(curves.mass_ratio):
            c = colors[k % len(colors)]
            crit = curves.critical_length[k]
            y = _positive(crit)
            ax.plot(tau, y, color=c, lw=1.6, label=f"{SYMBOLS['mass_ratio']} = {_short(m)}")
            dyn = np.array([("dynamic" in str(x)) for x in curves.kind[k]])
            if dyn.any():
                ax.plot(tau[dyn], y[dyn], ls="none", marker="o", ms=3, color=c)
                shown["dynamic"] = True
            zero = crit == 0
            _no_stable_length(ax, tau, zero, c)
            shown["zero"] |= bool(zero.any())
            differs = ~zero & ~np.isclose(curves.static_boundary[k], crit, rtol=1e-9, atol=0)
            if differs.any():
                ax.plot(tau, np.where(differs, _positive(curves.static_boundary[k]), np.nan), color=c, lw=0.9,
                        ls=(0, (4, 3)))
                shown["static"] = True
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlim(tau.min(), tau.max())
        _readable_log_axis(ax.xaxis)
        _readable_log_axis(ax.yaxis)
        ax.set_xlabel(LABELS["thrust_lag"])
        ax.set_ylabel(r"critical length $\hat{\ell}_c = \ell_c g/v^2$ (governing)")
        ax.grid(True, which="both", lw=0.3, color="0.85")
        ax.text(0.98, 0.04, f"{SYMBOLS['thrust_lag']} → ∞: no critical length\n(thrust fixed in inertial axes)",
                transform=ax.transAxes, ha="right", va="bottom", fontsize="small")
        ax.text(0.02, 0.96, "each curve: unstable above, every shorter tether stable below", transform=ax.transAxes,
                ha="left", va="top", fontsize="small", wrap=True)
        handles, _ = ax.get_legend_handles_labels()
        if shown.pop("static", False):
            handles.append(Line2D([], [], color="0.3", lw=0.9, ls=(0, (4, 3)),
                                  label=r"static law $\hat{\ell}_c(0)(1+\hat{\tau}\tan\theta_e(b+\hat{m})/(1+\hat{m}))$,"
                                        "\nwhere it is not the critical length (not reached)"))
        handles += _critical_marks(shown)
        ax.legend(handles=handles, loc="lower right", bbox_to_anchor=(1.0, 0.14), frameon=False, fontsize="small")
        fig.suptitle(title or f"Critical length vs thrust lag, D/W = {_short(curves.drag_weight)}, "
                              f"b = {_short(curves.ballistic_ratio)}", wrap=True)
    return fig


#: Metres per unit of the lengths a vehicle chart can show.
LENGTH_UNITS = {"ft": FOOT, "m": 1.0}


def _label_offset(x, y, x0, y0):
    """Offset [points] and vertical alignment of a point's label: on the side of the curve it leaves free.

    A label to the right of the point sits below a curve that rises to the right and above one that
    falls, so that the text never crosses its own curve.
    """
    ahead = np.interp(x0 + 0.15 * (x.max() - x.min()), x, y)
    return ((8, -8), "top") if ahead > y0 else ((8, 6), "bottom")


#: Widest log axis [decades] labelled at 1, 2 and 5 of each decade; a wider one is labelled at its decades.
READABLE_DECADES = 3.5


def _readable_log_axis(axis):
    """A log axis labelled in numbers written out (20,000 and 0.05, not 2×10⁴ and 5×10⁻²); once its limits are set.

    At 1, 2 and 5 of every decade over up to :data:`READABLE_DECADES` decades, at the decades
    over more (where matplotlib's locator may step by several); the other integers unlabelled.
    """
    from matplotlib.ticker import AutoLocator, FuncFormatter, LogLocator, NullFormatter

    lo, hi = sorted(axis.get_view_interval())
    subs = (1.0, 2.0, 5.0) if lo > 0 and math.log10(hi / lo) <= READABLE_DECADES else (1.0,)
    if len(subs) > 1 and len(_in_view(LogLocator(base=10, subs=subs), lo, hi)) < 2:
        subs = tuple(float(k) for k in range(1, 10))  # under a decade wide: one label alone gives no scale
    major = LogLocator(base=10, subs=subs)
    axis.set_major_locator(major if len(_in_view(major, lo, hi)) >= 2 else AutoLocator())  # narrower still
    axis.set_minor_locator(LogLocator(base=10, subs=tuple(float(k) for k in range(2, 10) if k not in subs)))
    axis.set_major_formatter(FuncFormatter(lambda v, _: _written_out(v)))
    axis.set_minor_formatter(NullFormatter())


def _in_view(locator, lo, hi):
    """The ticks ``locator`` places between ``lo`` and ``hi``."""
    ticks = locator.tick_values(lo, hi)
    return ticks[(ticks >= lo) & (ticks <= hi)]


def _written_out(v) -> str:
    """A tick value written out: 20,000 for a whole number, else its shortest decimals (1.025, 0.00001),
    never 2×10⁴ or 1e-05; 6 significant digits at most, which hides the float noise of a locator's steps."""
    if v >= 1 and abs(v - round(v)) <= 1e-9 * v:
        return f"{round(v):,}"
    return np.format_float_positional(v, precision=6, unique=True, fractional=False, trim="-")


def _shown_label(lengths, label: str) -> str:
    """``label`` for the legend when the curve of critical ``lengths`` shows somewhere on its log axis, else none."""
    return label if np.any(np.asarray(lengths) > 0) else "_" + label  # matplotlib leaves "_..." out of legends


def critical_length_speed_plot(curves: SpeedCurves, *, label: str = "vehicle", subsystem: str = "combined",
                               overlay_analytic: bool = True, title: str | None = None,
                               length_unit: str = "ft") -> Figure:
    """Dimensional ℓc [ft or m] against airspeed [kt], Eq. (18), with its asymptote and the vehicle's point."""
    unit = LENGTH_UNITS[length_unit]
    with style():
        fig = _make_figure(raster.FIGURE_INCHES["critical-length-speed"])
        ax = fig.subplots()
        v = curves.speed / KNOT
        b1 = curves.ballistic_ratio == 1.0
        if subsystem in ("lateral", "combined") or b1:
            ax.plot(v, curves.lateral / unit, color="C0", label=_shown_label(
                curves.lateral, "Eq. (18): lateral" + (" = longitudinal (b = 1)" if b1 and subsystem != "lateral" else "")))
        if not b1 and subsystem in ("longitudinal", "combined"):
            ax.plot(v, curves.longitudinal / unit, color="C1", ls=(0, (5, 3)),
                    label=_shown_label(curves.longitudinal, f"longitudinal, b = {_short(curves.ballistic_ratio)}"))
        if overlay_analytic:
            ax.axhline(curves.asymptote / unit, color="0.35", ls=(0, (4, 3)), lw=1.0,
                       label=f"asymptote (M+m)/$K_L$ = {curves.asymptote / unit:,.0f} {length_unit}")
        ref_v = curves.reference_speed / KNOT
        governs = "longitudinal" if longitudinal_governs(curves.reference_lateral, curves.reference_longitudinal) \
            else "lateral"
        points = [(curves.reference_lateral, curves.lateral, "C0", "lateral")]
        if not b1 and subsystem in ("longitudinal", "combined"):
            points.append((curves.reference_longitudinal, curves.longitudinal, "C1", "longitudinal"))
        if subsystem == "longitudinal" and not b1:
            points = points[1:]
        zeros = 0
        for value, curve, color, which in points:
            _no_stable_length(ax, v, curve == 0, color)
            if value == 0:  # no stable tether at this speed: say so, no point on a log axis
                ax.text(0.03, 0.06 + 0.06 * zeros, f"{label}, {ref_v:.0f} kt: no stable tether length ({which})",
                        transform=ax.transAxes, fontsize="small", color=color)
                zeros += 1
                continue
            ax.plot([ref_v], [value / unit], "o", color=color, ms=6, mec="k", mew=0.6)
            tag = "" if b1 else (f" ({which}, governs)" if which == governs and len(points) > 1 else f" ({which})")
            offset, va = _label_offset(v, curve / unit, ref_v, value / unit)
            ax.annotate(f"{label}, {ref_v:.0f} kt: {value / unit:,.0f} {length_unit}{tag}", (ref_v, value / unit),
                        xytext=offset, textcoords="offset points", fontsize="small", va=va)
        ax.set_yscale("log")
        _readable_log_axis(ax.yaxis)
        ax.set_xlim(v.min(), v.max())
        ax.set_xlabel("airspeed v [kt]")
        ax.set_ylabel(rf"critical tether length $\ell_c$ [{length_unit}]")
        ax.grid(True, which="both", lw=0.3, color="0.85")
        handles, _ = ax.get_legend_handles_labels()
        handles += _critical_marks({"zero": any(np.any(c == 0) for _, c, _, _ in points)})
        ax.legend(handles=handles, loc="upper right", frameon=False)
        fig.suptitle(title or f"Critical length vs airspeed, {label}, b = {_short(curves.ballistic_ratio)}", wrap=True)
    return fig


def stability_region_speed_plot(grid, *, fine=None, label: str = "vehicle", subsystem: str = "combined",
                                overlay_analytic: bool = True, title: str | None = None, length_unit: str = "ft",
                                log_tether: bool = False) -> Figure:
    """Stable / static / dynamic regions of one vehicle over airspeed [kt] × tether length [ft or m].

    ``grid``: a :class:`slingstab.dimensional.VehicleGrid`; ``fine``: (speeds [m/s], tethers [m],
    codes [tether, speed]) refined near the boundaries (:func:`slingstab.refine.refine_codes`).
    The critical length, Eq. (18) (the zero of ``eq13``; ``lon_static`` for b ≠ 1), and the
    computed boundaries are drawn where they separate differing verdicts.
    """
    unit = LENGTH_UNITS[length_unit]
    with style():
        fig, axes, _ = _new_figure(1, 1, "stability-region-speed")
        ax = axes[0]
        X, Y = np.meshgrid(grid.speed / KNOT, grid.tether / unit)
        grids = [(X, Y, region_codes(grid.verdict(subsystem)).T)]
        if fine is not None:
            fv, fl, fcodes = fine
            grids.append((*np.meshgrid(fv / KNOT, fl / unit), region_codes(fcodes)))
        ax.set_xlim(X.min(), X.max())
        ax.set_ylim(Y.min(), Y.max())
        if log_tether:
            ax.set_yscale("log")
            _readable_log_axis(ax.yaxis)
        _fill(ax, *grids[-1], REGION_CMAP, REGION_NORM)
        b = grid.ballistic_ratio
        names = list(BOUNDARIES[subsystem])
        if overlay_analytic:
            names += [("eq18", "eq18") if n == "eq13" else (n, k) for n, k in _analytic_fields(subsystem, b)]
        fields = {("eq18" if n == "eq13" else n): f.T for n, f in grid.fields.items()}
        lines = {}
        _draw_boundaries(ax, grids, fields, names, lines)
        ax.set_xlabel("airspeed v [kt]")
        ax.set_ylabel(f"tether length ℓ [{length_unit}]")
        _region_legend(fig, set(np.unique(grids[-1][2]).tolist()), lines)
        ref = grid.reference_speed / KNOT
        dw = float(np.interp(grid.reference_speed, grid.speed, grid.drag_weight)) if X.min() <= ref <= X.max() \
            else None
        where = f"D/W = {_short(dw)} at {ref:.0f} kt" if dw is not None else \
            f"D/W = {_short(grid.drag_weight[0])} … {_short(grid.drag_weight[-1])}"
        fig.suptitle(title or f"{label}: {subsystem} stability, {SYMBOLS['mass_ratio']} = {_short(grid.mass_ratio)}, "
                              f"b = {_short(b)}, {where}", wrap=True)
    return fig


@contextlib.contextmanager
def closing(fig):
    """Release a figure's memory after use (no pyplot registry to clear)."""
    try:
        yield fig
    finally:
        fig.clear()


def verdict_map(axes: dict, codes, fixed: dict | None = None, subsystem: str = "combined", *, ax=None) -> Figure:
    """Verdict regions over one or two parameter axes (the fill of :func:`stability_region_plot`).

    Parameters
    ----------
    axes : dict of str to ndarray
        One or two parameters (:data:`LABELS` keys) and their 1-D values [-]: x, then y.
    codes : ndarray of uint8, shape (len(x),) or (len(x), len(y))
        Verdict codes.
    fixed : dict of str to float, optional
        The other parameters, named in the title (τ̂ = 0, the paper's default, is not).
    subsystem : str
        Named in the title.
    ax : matplotlib.axes.Axes, optional
        Where to draw; default a new :class:`~matplotlib.figure.Figure` (no pyplot).

    Returns
    -------
    matplotlib.figure.Figure
        ``ax``'s figure.
    """
    names = list(axes)
    with style():
        if ax is None:
            ax = Figure(figsize=(6.0, 4.6) if len(names) == 2 else (6.0, 2.2), layout="constrained").subplots()
        cmap = ListedColormap(REGION_COLORS)
        norm = BoundaryNorm(np.arange(-0.5, 5.5), cmap.N)
        c = region_codes(codes)
        x = axes[names[0]]
        if len(names) == 2:
            ax.pcolormesh(x, axes[names[1]], c.T, cmap=cmap, norm=norm, shading="nearest", rasterized=True)
            ax.set_ylabel(LABELS[names[1]])
        else:
            ax.pcolormesh(x, [0.0, 1.0], np.vstack([c, c]), cmap=cmap, norm=norm, shading="nearest", rasterized=True)
            ax.set_yticks([])
        ax.set_xlabel(LABELS[names[0]])
        ax.legend(handles=[Patch(facecolor=REGION_COLORS[i], edgecolor="0.4", lw=0.5, label=REGION_NAMES[i])
                           for i in sorted(set(np.unique(c).tolist()))], loc="best", fontsize="small")
        shown = ", ".join(f"{SYMBOLS[p]} = {_short(v)}" for p, v in (fixed or {}).items()
                          if not (p == "thrust_lag" and v == 0))
        ax.set_title(f"{subsystem.capitalize()} stability" + (f", {shown}" if shown else ""))
    return ax.figure
