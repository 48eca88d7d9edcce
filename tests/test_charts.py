"""Figure regression against committed baselines (pytest-mpl, run by plain `python -m pytest`).

Regenerate on purpose with:
    python -m pytest --mpl-generate-path=tests/baseline tests/test_charts.py
"""
import numpy as np
import pytest

from slingstab import charts, critical, sweep, vehicle
from slingstab.pipeline import REGION_FIELDS

# the baselines fix their own resolution, so they stay comparable whatever the default dpi
COMPARE = dict(baseline_dir="baseline", style=str(charts.STYLE), tolerance=2,
               savefig_kwargs={"metadata": {"Software": None}, "dpi": 120})


@pytest.mark.mpl_image_compare(filename="region_lateral.png", **COMPARE)
def test_stability_region_lateral():
    res = sweep.sweep_response(np.linspace(0.05, 3, 41), np.linspace(0.2, 20, 41), 1.0, 1.0,
                               fields=REGION_FIELDS["lateral"])
    return charts.stability_region_plot(res, "length", "mass_ratio", "lateral", title="lateral, D/W = 1")


@pytest.mark.mpl_image_compare(filename="region_longitudinal_b.png", **COMPARE)
def test_stability_region_longitudinal_panels():
    res = sweep.sweep_response(np.linspace(0.05, 3, 31), np.linspace(0.2, 20, 31), 1.0, [0.25, 1.0],
                               fields=REGION_FIELDS["longitudinal"])
    return charts.stability_region_plot(res, "length", "mass_ratio", "longitudinal")


@pytest.mark.mpl_image_compare(filename="growth_rate.png", **COMPARE)
def test_growth_rate():
    res = sweep.sweep_response(np.linspace(0.05, 3, 31), np.linspace(0.2, 20, 31), 1.0, 0.7,
                               fields=("growth_rate",))
    return charts.growth_rate_plot(res, "length", "mass_ratio", "combined")


@pytest.mark.mpl_image_compare(filename="critical_length.png", **COMPARE)
def test_critical_length():
    c = critical.critical_length_vs_drag(np.geomspace(0.01, 10, 60), 0.5, [1.0, 0.25], [0.0, 0.3])
    return charts.critical_length_plot(c)


@pytest.mark.mpl_image_compare(filename="critical_length_heavy.png", **COMPARE)
def test_critical_length_heavy_loads():
    # m̂ = 1.2 > 1: no stable tether length with the paper's law (Eq. 16), × marks; a small lag
    # stabilizes short tethers, lost dynamically (dots), the closed-form static boundary dotted
    c = critical.critical_length_vs_drag(np.geomspace(0.05, 5, 40), [0.5, 1.2], 1.0, [0.0, 0.01])
    return charts.critical_length_plot(c)


@pytest.mark.mpl_image_compare(filename="critical_length_speed.png", **COMPARE)
def test_critical_length_speed():
    veh = vehicle.ch54(helicopter_drag_area=50 * vehicle.FOOT**2)
    s = sweep.critical_length_vs_speed(veh, np.linspace(20, 200, 60) * vehicle.KNOT)
    return charts.critical_length_speed_plot(s, label="CH-54")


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
