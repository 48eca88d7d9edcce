"""
Fig. 2b with a thrust lag
=========================

The longitudinal chart of Fig. 2b (D/W = 1, b = 1) at τ̂ = 0 (the paper), 0.3 and 3: the
static boundary lengthens linearly with the lag, ℓ̂c(τ̂) = ℓ̂c(0) [1 + τ̂ tan θe (b+m̂)/(1+m̂)],
and a small lag damps the dynamic instability on short tethers.
"""
import numpy as np

from slingstab import charts
from slingstab.sweep import sweep_response

result = sweep_response(np.linspace(0.02, 3.0, 50), np.linspace(0.1, 20, 50), 1.0, 1.0, [0.0, 0.3, 3.0],
                        fields=("a0", "hurwitz", "lon_split", "eq13_lag", "lon_static_lag"))
fig = charts.stability_region_plot(result, x="length", y="mass_ratio", subsystem="longitudinal")
