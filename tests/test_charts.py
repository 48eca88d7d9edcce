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


@pytest.mark.mpl_image_compare(filename="region_lateral.png", **COMPARE)
def test_stability_region_lateral():
    m, l = np.linspace(0.05, 3, 41), np.linspace(0.2, 20, 41)
    res = sweep.sweep_response(m, l, 1.0, 1.0, fields=REGION_FIELDS["lateral"])
    fig = charts.stability_region_plot(res, "length", "mass_ratio", "lateral", title="lateral, D/W = 1")
    # the fill is the eigenvalue engine's verdict at every point (rows m̂, columns ℓ̂)
    _, lateral, _ = stability.verdicts(m[:, None], l[None, :], 1.0, 1.0, engine="eig")
    assert np.array_equal(_mesh(fig.axes[0]), charts.region_codes(lateral))
    # stable below Eq. (13)'s critical length for m̂ < 1 (Eq. (16)), unstable beyond it
    lc = analytic.critical_length(m, 1.0)
    assert np.all(lateral[(m[:, None] < 1) & (l[None, :] < 0.9 * lc[:, None])] == stability.STABLE)
    assert np.all(lateral[l[None, :] > 1.1 * lc[:, None]] & 1)
    assert {"stable", "static", "dynamic", "paper (analytic)"} <= _legend_labels(fig)
    return fig


@pytest.mark.mpl_image_compare(filename="region_longitudinal_b.png", **COMPARE)
def test_stability_region_longitudinal_panels():
    m, l, b = np.linspace(0.05, 3, 31), np.linspace(0.2, 20, 31), [0.25, 1.0]
    res = sweep.sweep_response(m, l, 1.0, b, fields=REGION_FIELDS["longitudinal"])
    fig = charts.stability_region_plot(res, "length", "mass_ratio", "longitudinal")
    panels = [ax for ax in fig.axes if ax.collections]
    assert len(panels) == 2  # one per ballistic ratio
    for ax, bk in zip(panels, b):
        longitudinal, _, _ = stability.verdicts(m[:, None], l[None, :], 1.0, bk, engine="eig")
        assert np.array_equal(_mesh(ax), charts.region_codes(longitudinal))
        assert f"b = {bk:g}" in ax.get_title()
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
