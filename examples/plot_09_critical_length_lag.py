"""
Critical length against the thrust lag
======================================

The governing critical length ℓ̂c as τ̂ grows, for D/W = 1 and b = 1, found by root-finding on
the Routh-Hurwitz conditions of the lagged polynomials; along ℓ̂ stability can be lost and
regained, and the curve marks which kind of loss (static or dynamic) comes first.
"""
import numpy as np

from slingstab import analytic, charts
from slingstab.critical import critical_length_vs_lag

curves = critical_length_vs_lag([0.25, 0.5, 0.9], 1.0, 1.0, np.geomspace(1e-2, 1e2, 25))
fig = charts.critical_length_lag_plot(curves)

# %%
# The static boundary's closed form, for comparison at τ̂ = 0.3 and m̂ = 0.5:
factor = analytic.static_length_factor(0.5, 1.0, 1.0, 0.3)
print(f"ℓ̂c(0) = {analytic.critical_length(0.5, 1.0):.4f}, "
      f"ℓ̂c(0.3) = {analytic.critical_length(0.5, 1.0) * factor:.4f}")
