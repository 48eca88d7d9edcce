"""
Fig. 3: critical tether length against drag-to-weight ratio
===========================================================

The critical length (every shorter tether stable) against D/W for m̂ = 0.5 as in the paper's
Fig. 3.  Here it is the static boundary of Eq. (13), ℓ̂c = (1 + m̂)/(m̂ sin θe tan θe) with
tan θe = D/W; with b = 1 the longitudinal and lateral boundaries coincide.
"""
import numpy as np

from slingstab import analytic, charts, critical

curves = critical.critical_length_vs_drag(np.geomspace(0.05, 20, 80), mass_ratio=[0.5])
fig = charts.critical_length_plot(curves)

# %%
# The closed form at D/W = 1: (1 + 0.5)/(0.5 · sin 45° · tan 45°) = 3√2 ≈ 4.243.
print(f"ℓ̂c(m̂ = 0.5, D/W = 1) = {analytic.critical_length(0.5, 1.0):.4f}")
