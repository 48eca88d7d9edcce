"""The time-history figure: dropping the ticks beyond the view limits leaves every pixel as it was."""
import io

import numpy as np
import pytest
from matplotlib.ticker import AutoLocator

from slingstab import charts, simulation, timeplot, vehicle


def pixels(fig):
    buf = io.BytesIO()
    with charts.style():
        fig.savefig(buf, format="raw", dpi=charts.DPI)
    return np.frombuffer(buf.getvalue(), np.uint8)


def ch54_example():
    p = vehicle.ch54(tether_length=200 * vehicle.FOOT).nondimensional()
    return simulation.simulate_response(p, {"delta": 0.01, "epsilon": 0.01}, dimensional=True)


@pytest.mark.parametrize("run", [
    ch54_example,  # the README example: dimensional, both subsystems
    lambda: simulation.simulate_response((0.5, 2.0, 0.3, 1.0), {"delta": 1.5}, duration=10.0),  # slack line
    lambda: simulation.simulate_response((0.5, 2.0, 1.0, 0.7), {"delta": 1e-3, "phi": 0.01}, thrust_lag=0.5),
], ids=["ch54", "slack", "thrust-lag"])
def test_in_view_ticks_draw_the_same_picture(run, monkeypatch):
    res = run()
    fig = timeplot.response_figure(res)
    trimmed = pixels(fig)
    drawn = sum(len(a.xaxis.majorTicks) + len(a.yaxis.majorTicks) for a in fig.axes)
    monkeypatch.setattr(timeplot, "_in_view_locator", lambda: AutoLocator)
    fig = timeplot.response_figure(res)
    full = pixels(fig)
    assert sum(len(a.xaxis.majorTicks) + len(a.yaxis.majorTicks) for a in fig.axes) > drawn  # fewer tick objects
    assert trimmed.shape == full.shape and np.array_equal(trimmed, full)
