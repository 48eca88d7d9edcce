"""Figure regression against committed baselines (pytest-mpl, run by plain `python -m pytest`).

Regenerate on purpose with:
    python -m pytest --mpl-generate-path=tests/baseline tests/test_charts.py
"""
import numpy as np
import pytest

from matplotlib.collections import QuadMesh

from slingstab import analytic, charts, stability, sweep, vehicle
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
    fig = charts.stability_region_plot(res, "length", "mass_ratio", "lateral", title="lateral, D/W = 1")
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
    fig = charts.stability_region_plot(res, "length", "mass_ratio", "longitudinal")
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
    c = sweep.critical_length_curves(dw, 0.5, [1.0, 0.25])
    fig = charts.critical_length_plot(c)
    lines = {ln.get_label(): ln.get_ydata() for ln in fig.axes[0].get_lines()}
    b1 = [y for k, y in lines.items() if "b = 1" in k and "lateral = longitudinal" in k]
    lon = [y for k, y in lines.items() if "b = 0.25" in k and "longitudinal" in k]
    lat = [y for k, y in lines.items() if "b = 0.25" in k and "lateral" in k]
    assert len(b1) == len(lon) == len(lat) == 1
    assert np.allclose(b1[0], analytic.critical_length(0.5, dw), rtol=1e-12)  # Eq. (13)
    assert np.allclose(lat[0], analytic.critical_length(0.5, dw), rtol=1e-12)  # Eq. (17): b-independent
    assert np.allclose(lon[0], analytic.critical_length_longitudinal(0.5, dw, 0.25), rtol=1e-12)
    assert np.all(lon[0] < lat[0])  # b < 1: the longitudinal divergence comes first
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
    lambda: charts.critical_length_plot(sweep.critical_length_curves(np.geomspace(0.01, 10, 40), 0.5, [1.0, 0.25])),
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
