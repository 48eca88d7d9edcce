"""
Growth rate over the (m̂, ℓ̂) plane
==================================

How fast the worst mode grows or decays: the largest real part of the non-structural
eigenvalues, in units of g/v, for D/W = 1 and b = 0.7.  Zero is the stability boundary.
"""
import numpy as np

from slingstab import charts
from slingstab.sweep import sweep_response

result = sweep_response(np.linspace(0.05, 3.0, 50), np.linspace(0.5, 30, 50), 1.0, 0.7,
                        fields=("growth_rate",))
fig = charts.growth_rate_plot(result, x="mass_ratio", y="length")
