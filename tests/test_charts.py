"""Figure regression against committed baselines (pytest-mpl, run by plain `python -m pytest`).

Regenerate on purpose with:
    python -m pytest --mpl-generate-path=tests/baseline tests/test_charts.py
"""
import numpy as np
import pytest

from slingstab import charts, sweep, vehicle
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
    c = sweep.critical_length_curves(np.geomspace(0.01, 10, 60), 0.5, [1.0, 0.25])
    return charts.critical_length_plot(c)


@pytest.mark.mpl_image_compare(filename="critical_length_speed.png", **COMPARE)
def test_critical_length_speed():
    veh = vehicle.ch54(helicopter_drag_area=50 * vehicle.FOOT**2)
    s = sweep.critical_length_vs_speed(veh, np.linspace(20, 200, 60) * vehicle.KNOT)
    return charts.critical_length_speed_plot(s, label="CH-54")
