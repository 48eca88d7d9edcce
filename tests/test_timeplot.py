"""The time-history figure: what its title says and how unexcited panels are scaled."""
import math

import pytest
from matplotlib.figure import Figure

from slingstab import simulation, stability, timeplot


@pytest.fixture(scope="module")
def lagged():
    # longitudinal only, with a thrust lag: the heading and the tether azimuth stay at trim
    return simulation.simulate_response(0.5, 2.0, 1.0, 0.7, 0.5, perturb={"delta": 1e-3})


def test_plot_returns_the_figure_and_its_title_carries_every_parameter(lagged):
    fig = lagged.plot()
    assert isinstance(fig, Figure)
    title = "\n".join(t.get_text() for t in fig.texts)
    assert title == "\n".join(timeplot.title_lines(lagged))
    assert "m̂=0.5, ℓ̂=2, D/W=1, b=0.7, τ̂=0.5; perturbation delta=0.001; DOP853, rtol=1e-10" in title
    lon, _ = stability.modes(0.5, 2.0, 1.0, 0.7, thrust_lag=0.5)
    lam = max((m.eigenvalue for m in lon.modes if not m.structural), key=lambda z: z.real)
    assert f"predicted (pendulum oscillation) λ = {lam.real:+.4g} ± {abs(lam.imag):.4g}i 1/(v/g)" in title
    assert "simulation: decays (stable)" in title
    inertial = simulation.simulate_response(0.5, 10.0, 1.0, thrust_lag=math.inf, perturb={"delta": 1e-3})
    assert "τ̂=∞" in timeplot.title_lines(inertial)[1]


def test_unexcited_panels_keep_a_minimum_span(lagged):
    fig = lagged.plot()
    panels = {a.get_ylabel(): a for a in fig.axes}
    heading = panels["heading φ [deg]"]
    assert abs(heading.dataLim.intervaly[1] - heading.dataLim.intervaly[0]) < 1e-9  # round-off only
    lo, hi = heading.get_ylim()
    assert hi - lo == pytest.approx(timeplot.MIN_SPAN)
    theta = panels["tether polar angle θ [deg]"]  # the excited coordinate keeps its autoscale
    assert theta.get_ylim()[1] - theta.get_ylim()[0] > 0.05
