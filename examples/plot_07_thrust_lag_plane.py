"""
Thrust lag: the (ℓ̂, τ̂) stability plane
=======================================

The paper fixes the thrust in flight-path axes.  A thrust that follows the flight path with a
first-order lag τ (τ̂ = τ g/v) adds one state to each subsystem; τ̂ = 0 is the paper, τ̂ = ∞ a
thrust fixed in inertial axes, which is stable at every tether length.  The strip above the
panel is τ̂ = ∞.
"""
import numpy as np

from slingstab import charts
from slingstab.sweep import sweep_response

lengths = np.geomspace(0.3, 3000, 60)
lags = np.geomspace(1e-3, 1e3, 40)
result = sweep_response(0.5, lengths, 1.0, 1.0, lags, fields=("a0", "hurwitz", "lon_split", "c0", "c1",
                                                             "lat_split", "eq13_lag", "lon_static_lag"))
limit = (r"$\hat{\tau}=\infty$", sweep_response(0.5, lengths, 1.0, 1.0, [np.inf]))
fig = charts.stability_region_plot(result, x="length", y="thrust_lag", xscale="log", yscale="log",
                                   limit=limit)
