"""Figure regression against committed baselines (pytest-mpl, run by plain `python -m pytest`).

Regenerate on purpose with:
    python -m pytest --mpl-generate-path=tests/baseline tests/test_charts.py
"""
import matplotlib
import numpy as np
import pytest

from matplotlib.collections import QuadMesh

from slingstab import analytic, charts, critical, dimensional, refine, stability, sweep, vehicle
from slingstab.pipeline import REGION_FIELDS

# the baselines fix their own resolution, so they stay comparable whatever the default dpi
COMPARE = dict(baseline_dir="baseline", style=str(charts.STYLE), tolerance=2,
               savefig_kwargs={"metadata": {"Software": None}, "dpi": 120})


def _mesh(ax):
    """The values a panel's colour mesh shows, as the [y, x] grid."""
    (mesh,) = [c for c in ax.collections if isinstance(c, QuadMesh)]
    ny, nx = mesh.get_coordinates().shape[:2]
    return np.asarray(mesh.get_array()).reshape(ny - 1, nx - 1)  # cell values between the coordinates


def _legend_labels(fig):
    return {t.get_text() for legend in fig.legends for t in legend.get_texts()}


def _fill_at(fig, ax, points):
    """The drawn RGB colour at each (x, y) data point of ``ax``, as hex."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    rgba = np.asarray(canvas.buffer_rgba())
    out = []
    for x, y in points:
        px, py = ax.transData.transform((x, y))
        r, g, b, _ = rgba[rgba.shape[0] - 1 - int(round(py)), int(round(px))]
        out.append(f"#{r:02x}{g:02x}{b:02x}")
    return out


#: Points of the (ℓ̂, m̂) plane at D/W = 1, each well inside one lateral region: ℓ̂c = (1+m̂)/(m̂ sin θe tan θe)
#: (Eq. (13)) is 4.24 at m̂ = 0.5 and 1.98 at m̂ = 2.5, and the pendulum is undamped above m̂ = 1 (Eq. (16)).
LATERAL_POINTS = {(1.0, 0.5): "stable", (15.0, 0.5): "static", (0.8, 2.5): "dynamic"}


@pytest.mark.mpl_image_compare(filename="region_lateral.png", **COMPARE)
def test_stability_region_lateral():
    res = sweep.sweep_response(np.linspace(0.05, 3, 41), np.linspace(0.2, 20, 41), 1.0, 1.0,
                               fields=REGION_FIELDS["lateral"])
    fig = charts.stability_region_plot(res, "length", "mass_ratio", "lateral", title="lateral, D/W = 1",
                                       fine=refine.refine_panels(res, "lateral", "length", "mass_ratio"))
    for (ell, m), name in LATERAL_POINTS.items():  # the physics first, independently of the chart
        assert stability.verdict_name(stability.verdicts(m, ell, 1.0, 1.0, engine="eig")[1]) == name, (ell, m)
    colors = _fill_at(fig, fig.axes[0], LATERAL_POINTS)
    assert colors == [charts.REGION_COLORS[charts.REGION_NAMES.index(n)] for n in LATERAL_POINTS.values()]
    assert {"stable", "static", "dynamic"} <= _legend_labels(fig)
    return fig


@pytest.mark.mpl_image_compare(filename="region_longitudinal_b.png", **COMPARE)
def test_stability_region_longitudinal_panels():
    b = [0.25, 1.0]
    res = sweep.sweep_response(np.linspace(0.05, 3, 31), np.linspace(0.2, 20, 31), 1.0, b,
                               fields=REGION_FIELDS["longitudinal"])
    fig = charts.stability_region_plot(res, "length", "mass_ratio", "longitudinal",
                                       fine=refine.refine_panels(res, "longitudinal", "length", "mass_ratio"))
    panels = [ax for ax in fig.axes if ax.collections]
    assert len(panels) == 2  # one per ballistic ratio
    for ax, bk in zip(panels, b):
        assert f"b = {bk:g}" in ax.get_title()
        # m̂ = 0.5: stable well below the longitudinal static boundary, statically unstable well above it
        lc = float(analytic.critical_length_longitudinal(0.5, 1.0, bk))
        points = [(0.5 * lc, 0.5), (min(2 * lc, 19.0), 0.5)]
        names = [stability.verdict_name(stability.verdicts(0.5, ell, 1.0, bk, engine="eig")[0]) for ell, _ in points]
        assert names == ["stable", "static"]
        assert _fill_at(fig, ax, points) == [charts.REGION_COLORS[charts.REGION_NAMES.index(n)] for n in names]
    return fig


def _ch54_region(subsystem="combined", area=50 * vehicle.FOOT**2, n=(41, 41)):
    veh = vehicle.ch54(helicopter_drag_area=area)
    speeds, tethers = np.linspace(20, 160, n[0]) * vehicle.KNOT, np.geomspace(50, 50000, n[1]) * vehicle.FOOT
    grid = dimensional.vehicle_sweep(veh, speeds, tethers, fields=REGION_FIELDS[subsystem])
    fine = refine.refine_codes(grid.verdict(subsystem).T, speeds, tethers, dimensional.verdicts_at(veh, subsystem))
    return grid, fine


@pytest.mark.mpl_image_compare(filename="region_speed_ch54.png", **COMPARE)
def test_stability_region_speed():
    grid, fine = _ch54_region(n=(57, 81))
    return charts.stability_region_speed_plot(grid, fine=fine, label="CH-54", log_tether=True)


@pytest.mark.mpl_image_compare(filename="growth_rate.png", **COMPARE)
def test_growth_rate():
    m, l = np.linspace(0.05, 3, 31), np.linspace(0.2, 20, 31)
    res = sweep.sweep_response(m, l, 1.0, 0.7, fields=("growth_rate",))
    fig = charts.growth_rate_plot(res, "length", "mass_ratio", "combined")
    shown = _mesh(fig.axes[0])
    assert np.allclose(shown, stability.growth_rate(m[:, None], l[None, :], 1.0, 0.7), rtol=1e-9, atol=1e-12)
    (mesh,) = [c for c in fig.axes[0].collections if isinstance(c, QuadMesh)]
    assert mesh.norm.vmin == -mesh.norm.vmax  # diverging colours centred at 0: white is neutral
    return fig


@pytest.mark.mpl_image_compare(filename="critical_length.png", **COMPARE)
def test_critical_length():
    dw = np.geomspace(0.01, 10, 60)
    c = critical.critical_length_vs_drag(dw, 0.5, [1.0, 0.25], [0.0, 0.3])
    fig = charts.critical_length_plot(c)
    lines = {ln.get_label(): ln.get_ydata() for ln in fig.axes[0].get_lines() if not ln.get_label().startswith("_")}
    for tau in (0.0, 0.3):  # every curve is a static boundary here: Eq. (13)/(17), the b ≠ 1 one, the lag factor
        mine = {k: y for k, y in lines.items() if f"= {tau:g}:" in k}
        b1 = [y for k, y in mine.items() if "b = 1," in k and "lateral = longitudinal" in k]
        lon = [y for k, y in mine.items() if "b = 0.25" in k and "longitudinal" in k]
        lat = [y for k, y in mine.items() if "b = 0.25" in k and k.endswith("lateral")]
        assert len(b1) == len(lon) == len(lat) == 1
        for b, y in ((1.0, b1[0]), (0.25, lat[0])):
            assert np.allclose(y, analytic.critical_length(0.5, dw) * analytic.static_length_factor(0.5, dw, b, tau),
                               rtol=1e-9)
        f = analytic.static_length_factor(0.5, dw, 0.25, tau)
        assert np.allclose(lon[0], analytic.critical_length_longitudinal(0.5, dw, 0.25) * f, rtol=1e-9)
        assert np.all(lon[0] < lat[0])  # b < 1: the longitudinal divergence comes first
    return fig


@pytest.mark.mpl_image_compare(filename="critical_length_heavy.png", **COMPARE)
def test_critical_length_heavy_loads():
    # m̂ = 1.2 > 1: no stable tether length with the paper's law (Eq. 16), × marks; a small lag
    # stabilizes short tethers, lost dynamically (dots), the closed-form static boundary dotted
    c = critical.critical_length_vs_drag(np.geomspace(0.05, 5, 40), [0.5, 1.2], 1.0, [0.0, 0.01])
    fig = charts.critical_length_plot(c)
    lines = {ln.get_label(): ln.get_ydata() for ln in fig.axes[0].get_lines() if not ln.get_label().startswith("_")}
    heavy = [y for k, y in lines.items() if "= 1.2" in k and "= 0:" in k]
    assert len(heavy) == 1 and np.all(np.isnan(heavy[0]))  # no curve where nothing is stable
    assert "no stable tether length" in [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    return fig


@pytest.mark.mpl_image_compare(filename="critical_length_speed.png", **COMPARE)
def test_critical_length_speed():
    veh = vehicle.ch54(helicopter_drag_area=50 * vehicle.FOOT**2)
    speeds = np.linspace(20, 200, 60) * vehicle.KNOT
    s = sweep.critical_length_vs_speed(veh, speeds)
    fig = charts.critical_length_speed_plot(s, label="CH-54")
    ax = fig.axes[0]
    lateral = [ln for ln in ax.get_lines() if ln.get_label().startswith("Eq. (18): lateral")]
    assert len(lateral) == 1
    assert np.allclose(lateral[0].get_xdata(), speeds / vehicle.KNOT, rtol=1e-12)
    assert np.allclose(lateral[0].get_ydata() * vehicle.FOOT, s.lateral, rtol=1e-12)
    asymptote = [ln for ln in ax.get_lines() if ln.get_label().startswith("asymptote")]
    assert np.allclose(np.asarray(asymptote[0].get_ydata()) * vehicle.FOOT, s.asymptote, rtol=1e-12)
    assert np.all(s.lateral > s.asymptote)  # Eq. (18) falls towards (M+m)/K_L from above
    return fig


def _pixels(png: bytes):
    import io

    from PIL import Image

    with Image.open(io.BytesIO(png)) as im:
        return np.asarray(im.convert("RGBA")), im.info


@pytest.mark.parametrize("make", [
    lambda: charts.critical_length_plot(critical.critical_length_vs_drag(np.geomspace(0.01, 10, 40), 0.5, [1.0, 0.25])),
    lambda: charts.stability_region_plot(
        sweep.sweep_response(np.linspace(0.05, 3, 21), np.linspace(0.2, 20, 21), 1.0, [0.25, 1.0],
                             fields=REGION_FIELDS["longitudinal"]), "length", "mass_ratio", "longitudinal"),
], ids=["log-axes", "constrained-panels"])
def test_single_draw_png_is_savefig_pixel_for_pixel(make):
    """charts.render draws once where savefig draws twice: the pixels must be the same."""
    import io

    fig = make()
    ours, info = _pixels(charts.render(fig, "png", dpi=150))
    buf = io.BytesIO()
    with charts.style():
        make().savefig(buf, format="png", dpi=150)
    theirs, _ = _pixels(buf.getvalue())
    assert ours.shape == theirs.shape == (round(fig.get_figheight() * 150), round(fig.get_figwidth() * 150), 4)
    assert np.array_equal(ours, theirs)
    assert info["Software"].startswith("slingstab ")
    assert round(info["dpi"][0]) == 150
    assert fig.dpi == 100  # the figure is left as it was


# --------------------------------------------------------------------------
# What a drawn figure says: legend entries, which lines exist, axis units
# --------------------------------------------------------------------------
def _legend(fig):
    return [t.get_text() for t in fig.legends[0].get_texts()]


def _vertices(ax, color):
    """Every vertex of the contour lines drawn in ``color`` on ``ax`` (x, y columns)."""
    from matplotlib.colors import to_rgba

    pts = [np.empty((0, 2))]
    for c in ax.collections:
        edge = c.get_edgecolor()
        if len(edge) and np.allclose(edge[0], to_rgba(color)):
            pts += [p.vertices for p in c.get_paths() if len(p.vertices)]
    return np.vstack(pts)


def _region(m, ell, dw, b, subsystem, **kw):
    res = sweep.sweep_response(m, ell, dw, b, fields=REGION_FIELDS[subsystem])
    fine = refine.refine_panels(res, subsystem, "length", "mass_ratio")
    return charts.stability_region_plot(res, "length", "mass_ratio", subsystem, fine=fine, **kw)


def test_legend_lists_only_the_regions_and_lines_that_appear():
    # Fig. 2b's plane: stable, static and dynamic, no point unstable both ways, nothing marginal
    fig = _region(np.linspace(0.02, 3, 61), np.linspace(0.1, 20, 61), 1.0, 1.0, "longitudinal")
    labels = _legend(fig)
    assert {"stable", "static", "dynamic"} <= set(labels)
    assert "static+dynamic" not in labels and "marginal" not in labels
    # light loads (m̂ < 1 + cos²θe = 1.5) are never dynamically unstable: no dynamic entry at all
    fig = _region(np.linspace(0.02, 1.2, 41), np.linspace(0.1, 20, 41), 1.0, 1.0, "longitudinal")
    labels = _legend(fig)
    assert "dynamic" not in labels and "dynamic boundary (computed)" not in labels
    assert "static boundary (computed)" in labels and "stable" in labels


def test_eq16_line_is_drawn_only_where_it_bounds_a_region():
    """m̂ = 1 (Eq. 16) divides stable from dynamic left of ℓ̂c(m̂ = 1); right of it both sides are static."""
    fig = _region(np.linspace(0.05, 3, 61), np.linspace(0.2, 20, 61), 1.0, 1.0, "lateral")
    lc = float(analytic.critical_length(1.0, 1.0))  # Eq. (13) at m̂ = 1, D/W = 1
    cell = 19.8 / 60
    for color in (charts.ANALYTIC_COLOR, charts.DYNAMIC_COLOR):  # Eq. (16) and the computed c1 = 0
        on_line = _vertices(fig.axes[0], color)
        on_line = on_line[np.abs(on_line[:, 1] - 1.0) < 1e-6]
        assert on_line.size and on_line[:, 0].min() < lc / 2
        assert on_line[:, 0].max() < lc + 2 * cell, (color, on_line[:, 0].max(), lc)


def test_paper_label_only_on_the_papers_b1_forms():
    m, ell = np.linspace(0.05, 3, 31), np.linspace(0.2, 20, 31)
    paper, ours = charts.LINE_STYLES["paper"][3], charts.LINE_STYLES["ours"][3]
    labels = _legend(_region(m, ell, 1.0, 0.25, "longitudinal"))
    assert ours in labels and paper not in labels
    labels = _legend(_region(m, ell, 1.0, 1.0, "longitudinal"))
    assert paper in labels and ours not in labels
    labels = _legend(_region(m, ell, 1.0, 0.25, "combined"))  # lateral Eq. (13): the paper's for every b
    assert "b ≠ 1" in ours and ours in labels and paper in labels


def test_refined_fill_is_the_verdicts_at_the_fine_points():
    """Near Fig. 2b's boundaries the fill is the exact verdicts of a grid 4× finer, not grid-cell steps."""
    m, ell = np.linspace(0.02, 3, 161), np.linspace(0.1, 20, 161)
    res = sweep.sweep_response(m, ell, 1.0, 1.0)
    fine = refine.refine_panels(res, "longitudinal", "length", "mass_ratio")
    assert fine.shape == (641, 641, 1, 1)
    fm, fl = fine.axes["mass_ratio"], fine.axes["length"]
    assert np.array_equal(fm[::4], m) and np.array_equal(fl[::4], ell)
    exact = stability.verdicts(*np.meshgrid(fm, fl, indexing="ij"), np.ones(1), np.ones(1))[0]
    wrong = fine.longitudinal[:, :, 0, 0] != exact
    assert wrong.mean() < 1e-3  # only regions that touch no grid point may be missed
    coarse = np.repeat(np.repeat(res.longitudinal[:-1, :-1, 0, 0], 4, 0), 4, 1)
    assert (coarse != exact[:-1, :-1]).sum() > 20 * wrong.sum()  # what the grid's own cells got wrong


def test_speed_chart_length_unit_and_readable_log_ticks():
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    veh = vehicle.ch54()
    s = sweep.critical_length_vs_speed(veh, np.linspace(20, 200, 40) * vehicle.KNOT)
    for unit, factor in (("ft", 1.0), ("m", vehicle.FOOT)):
        fig = charts.critical_length_speed_plot(s, label="CH-54", length_unit=unit)
        FigureCanvasAgg(fig).draw()
        ax = fig.axes[0]
        assert ax.get_ylabel().endswith(f"[{unit}]")
        lo, hi = ax.get_ylim()
        labels = [t.get_text() for t in ax.get_yticklabels() if t.get_text() and lo <= t.get_position()[1] <= hi]
        values = [float(t.replace(",", "")) for t in labels]
        assert len(values) >= 3  # 1, 2 and 5 of each decade, written out, not just 10^4 and 10^5
        assert any(np.log10(v) % 1 > 0.1 for v in values) and all("^" not in t for t in labels)
        legend = [t.get_text() for t in ax.get_legend().get_texts()]
        assert f"= {8224 * factor:,.0f} {unit}" in legend[-1]  # the asymptote (M+m)/K_L in that unit
        assert f"100 kt: {9806 * factor:,.0f} {unit}" in [t.get_text() for t in ax.texts][0]


def test_speed_chart_legend_has_no_curve_that_is_not_drawn():
    """A load heavier than the helicopter (m̂ = 1.2 > 1, Eq. (16)): no stable tether at any speed, so no
    Eq. (18) curve in the legend, only the × marks of "no stable tether length"."""
    veh = vehicle.Vehicle(helicopter_mass="10000 kg", load_mass="12000 kg", speed="100 kt", load_drag_area="6 m^2")
    s = sweep.critical_length_vs_speed(veh, np.linspace(40, 160, 25) * vehicle.KNOT)
    assert np.all(s.lateral == 0)
    legend = [t.get_text() for t in charts.critical_length_speed_plot(s, label="heavy").axes[0].get_legend().get_texts()]
    assert not any(t.startswith("Eq. (18)") for t in legend) and "no stable tether length" in legend
    legend = [t.get_text() for t in charts.critical_length_speed_plot(
        sweep.critical_length_vs_speed(vehicle.ch54(), np.linspace(40, 160, 25) * vehicle.KNOT)).axes[0]
        .get_legend().get_texts()]
    assert any(t.startswith("Eq. (18): lateral") for t in legend)


def test_region_speed_chart_axes_and_critical_length():
    """CH-54 with 50 ft² of helicopter drag (b = 0.055): the boundary at 100 kt is the 3112 ft of Eq. (18)'s
    longitudinal counterpart, drawn in feet against knots."""
    grid, fine = _ch54_region(n=(57, 81))
    fig = charts.stability_region_speed_plot(grid, fine=fine, label="CH-54", log_tether=True)
    ax = fig.axes[0]
    assert ax.get_xlabel() == "airspeed v [kt]" and ax.get_ylabel().endswith("[ft]")
    title = " ".join(t.get_text() for t in fig.texts)  # the suptitle (Figure.get_suptitle is matplotlib >= 3.8)
    assert "b = 0.0551" in title and "D/W = 1.54 at 100 kt" in title
    labels = _legend(fig)
    assert labels[:2] == ["stable", "static"] and "dynamic" not in labels
    assert charts.LINE_STYLES["ours"][3] in labels
    line = _vertices(ax, charts.STATIC_COLOR)
    order = np.argsort(line[:, 0])
    assert np.interp(100.0, line[order, 0], line[order, 1]) == pytest.approx(3112, rel=0.005)
    # the lateral Eq. (18) length (9806 ft) lies inside the static region: not drawn
    assert charts.LINE_STYLES["eq18"][3] not in labels


def test_layout_sets_size_and_text_size():
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    s = sweep.critical_length_vs_speed(vehicle.ch54(), np.linspace(20, 200, 20) * vehicle.KNOT)
    with charts.layout(width=3.5, points=7):
        fig = charts.critical_length_speed_plot(s)
    assert fig.get_figwidth() == 3.5 and fig.get_figheight() == pytest.approx(3.5 * 4.6 / 6.0)
    png, _ = _pixels(charts.render(fig, "png", dpi=100))
    assert png.shape[:2] == (round(3.5 * 4.6 / 6.0 * 100), 350)
    FigureCanvasAgg(fig).draw()
    ax = fig.axes[0]
    assert ax.xaxis.label.get_fontsize() == pytest.approx(7)
    assert ax.get_xticklabels()[0].get_fontsize() == pytest.approx(7 * 8 / 9)


def test_log_axes_of_the_critical_length_charts_are_written_out():
    """Numbers as an engineer writes them on every log axis: 1, 2, 5 of each decade over a few decades,
    the decades over many (never an axis left without labels)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    for dw, every in ((np.geomspace(0.01, 10, 40), (1, 2, 5)), (np.geomspace(1e-4, 1e4, 40), (1,))):
        fig = charts.critical_length_plot(critical.critical_length_vs_drag(dw, 0.5, 1.0, 0.0))
        FigureCanvasAgg(fig).draw()
        ax = fig.axes[0]
        lo, hi = ax.get_xlim()
        shown = [(t.get_text(), t.get_position()[0]) for t in ax.get_xticklabels()
                 if t.get_text() and lo <= t.get_position()[0] <= hi]
        assert len(shown) >= 3 and all("^" not in text and "$" not in text for text, _ in shown)
        assert all(float(text.replace(",", "")) == pytest.approx(x) for text, x in shown)
        assert {round(x / 10 ** np.floor(np.log10(x) + 1e-9)) for _, x in shown} <= set(every)
        assert [t.get_text() for t in ax.get_yticklabels() if t.get_text()]  # ℓ̂c over many decades: labelled


def _shown_log_labels(axis):
    """(text, value) of the labels drawn inside ``axis``'s view."""
    lo, hi = sorted(axis.get_view_interval())
    coord = 0 if axis.axis_name == "x" else 1
    return [(t.get_text(), t.get_position()[coord]) for t in axis.get_ticklabels()
            if t.get_text() and lo <= t.get_position()[coord] <= hi]


def test_log_axes_below_one_ten_thousandth_and_within_a_decade_are_written_out():
    """τ̂ from 10⁻⁶ and D/W from 10⁻⁵ are labelled 0.000001 and 0.00001 (not 1e-06), and an ℓ̂c axis
    narrower than from one of 1, 2, 5 to the next (τ̂ 0.3..3 here, ℓ̂c ≈ 5.4..19), or than from one integer of
    its decade to the next, has labels enough for a scale, each saying its own value."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    wide_lag = charts.critical_length_lag_plot(critical.critical_length_vs_lag(
        [0.1, 1.0], 1.0, 1.0, np.geomspace(1e-6, 1e4, 41)))
    wide_drag = charts.critical_length_plot(critical.critical_length_vs_drag(np.geomspace(1e-5, 1e5, 41), 0.5))
    narrow = charts.critical_length_lag_plot(critical.critical_length_vs_lag([0.5], 1.0, 1.0, np.geomspace(0.3, 3, 30)))
    # D/W 1..1.2 and ℓ̂c(Eq. 13) = 4.24..3.2: no two of 1, 2, ..., 9 on either axis; ticks in between, each its value
    narrowest = charts.critical_length_plot(critical.critical_length_vs_drag(np.geomspace(1.0, 1.2, 10), 0.5))
    for fig in (wide_lag, wide_drag, narrow, narrowest):
        FigureCanvasAgg(fig).draw()
        for axis in (fig.axes[0].xaxis, fig.axes[0].yaxis):
            shown = _shown_log_labels(axis)
            assert len(shown) >= 2, shown
            assert all(set(text) <= set("0123456789.,") for text, _ in shown), shown
            assert all(float(text.replace(",", "")) == pytest.approx(v) for text, v in shown)
    assert "0.000001" in [text for text, _ in _shown_log_labels(wide_lag.axes[0].xaxis)]


def test_region_chart_log_axes_are_written_out():
    """A stability region over log ℓ̂ and log τ̂ (the thrust-lag example's plane) is labelled 1, 10, 1,000
    and 0.001, not 10⁰ and 10⁻³, like the critical-length charts."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    res = sweep.sweep_response(0.5, np.geomspace(0.3, 3000, 21), 1.0, 1.0, thrust_lag=np.geomspace(1e-3, 1e3, 13),
                               fields=REGION_FIELDS["longitudinal"])
    fig = charts.stability_region_plot(res, "length", "thrust_lag", "longitudinal", xscale="log", yscale="log")
    FigureCanvasAgg(fig).draw()
    ax = next(a for a in fig.axes if a.get_yscale() == "log" and a.get_xscale() == "log")
    for axis in (ax.xaxis, ax.yaxis):
        shown = _shown_log_labels(axis)
        assert len(shown) >= 3 and all(set(text) <= set("0123456789.,") for text, _ in shown), shown
        assert all(float(text.replace(",", "")) == pytest.approx(v) for text, v in shown)
    assert {"1,000", "0.001"} <= {text for text, _ in _shown_log_labels(ax.yaxis)}


@pytest.mark.parametrize("width_mm", [89, 120, 183])
def test_region_legend_fits_across_the_figure(width_mm):
    """Every verdict and line of Fig. 2a's legend inside a journal-column (89 mm), 120 mm and full-page
    (183 mm) figure at 8 pt: as many columns as fit, none cut at the figure's edges."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    res = sweep.sweep_response(np.linspace(0.02, 3, 41), np.linspace(1, 800, 41), 0.1, 1.0,
                               fields=REGION_FIELDS["longitudinal"])
    with charts.layout(width=width_mm / 25.4, points=8):
        fig = charts.stability_region_plot(res, "length", "mass_ratio", "longitudinal",
                                           fine=refine.refine_panels(res, "longitudinal", "length", "mass_ratio"))
        FigureCanvasAgg(fig).draw()
    assert {"stable", "static", "dynamic", "static boundary (computed)", "divergence / oscillation divide"} \
        <= _legend_labels(fig)
    box, page = fig.legends[0].get_window_extent(), fig.bbox
    assert page.x0 <= box.x0 and box.x1 <= page.x1 and page.y0 <= box.y0, (box, page)


def test_a_row_of_panels_flows_into_rows_in_a_narrow_figure():
    """Six ballistic ratios at 89 mm and 8 pt: two columns of three rows, each panel still a plot (at least
    1.2 in wide), every panel inside the figure and one m̂ label beside the rows; at the chart's own width
    the six stay in one row."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    b = [0.25, 0.5, 1.0, 2.0, 4.0, 8.0]
    res = sweep.sweep_response(np.linspace(0.05, 3, 9), np.linspace(0.2, 20, 9), 1.0, b,
                               fields=REGION_FIELDS["longitudinal"])
    with charts.layout(width=89 / 25.4, points=8):
        narrow = charts.stability_region_plot(res, "length", "mass_ratio", "longitudinal")
        FigureCanvasAgg(narrow).draw()
    wide = charts.stability_region_plot(res, "length", "mass_ratio", "longitudinal")
    FigureCanvasAgg(wide).draw()
    for fig, shape in ((narrow, (3, 2)), (wide, (1, 6))):
        panels = [ax for ax in fig.axes if ax.get_title().startswith("b = ")]
        assert [ax.get_title() for ax in panels] == [f"b = {v:g}" for v in b]
        boxes = [ax.get_position() for ax in panels]
        assert (len({round(p.y0, 3) for p in boxes}), len({round(p.x0, 3) for p in boxes})) == shape
        assert all(0 <= p.x0 and p.x1 <= 1 and 0 <= p.y0 and p.y1 <= 1 for p in boxes)
    assert min(p.width for p in (ax.get_position() for ax in narrow.axes)) * narrow.get_figwidth() >= 1.2
    assert [ax.get_ylabel() for ax in narrow.axes if ax.get_ylabel()] == []
    assert charts.LABELS["mass_ratio"] in [t.get_text() for t in narrow.texts]


#: matplotlib 3.7.0 (the floor) measures a wrapped text as one line, so constrained layout places a wrapped
#: title as if it were not (matplotlib#25336, fixed upstream by #25346); the pinned matplotlib does not.
WRAPPED_TEXT_MEASURED = tuple(int(p) for p in matplotlib.__version__.split(".")[:2]) >= (3, 8)


@pytest.mark.skipif(not WRAPPED_TEXT_MEASURED, reason="matplotlib < 3.8 measures wrapped text unwrapped (#25336)")
def test_titles_of_a_journal_column_figure_wrap_inside_it():
    """89 mm at 8 pt (the guide's example): a title longer than the figure is wide wraps onto a second
    line, inside the figure, instead of being cut at both edges; so does a critical-length-lag note."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    with charts.layout(width=89 / 25.4, points=8):
        grid, fine = _ch54_region(n=(9, 9))
        speed = charts.stability_region_speed_plot(grid, fine=fine, label="CH-54", log_tether=True)
        lag = charts.critical_length_lag_plot(critical.critical_length_vs_lag([0.1, 1.0], 1.0, 1.0,
                                                                               np.geomspace(1e-6, 1e4, 21)))
    for fig in (speed, lag):
        canvas = FigureCanvasAgg(fig)
        with charts.style(8):
            canvas.draw()
        inside = fig.bbox.padded(1)
        texts = fig.texts + fig.axes[0].texts
        for t in texts:
            box = t.get_window_extent(canvas.get_renderer())
            assert inside.x0 <= box.x0 and box.x1 <= inside.x1, (t.get_text(), box, fig.bbox)
