"""
Beyond the paper: a helicopter and load of different ballistic coefficients (b ≠ 1)
===================================================================================

With b = (K_H/M)/(K_L/m) ≠ 1 the longitudinal static boundary moves away from Eq. (13):
ℓ̂c,lon = (1+m̂)(b+m̂) / (m̂ sin θe tan θe (m̂ + cos²θe + b sin²θe)), shorter than the lateral
ℓ̂c when b < 1 (a clean helicopter with a draggy load), longer when b > 1.
"""
import numpy as np

from slingstab import analytic, charts
from slingstab.critical import critical_length_vs_drag
from slingstab.sweep import sweep_response

result = sweep_response(np.linspace(0.05, 3.0, 50), np.geomspace(0.3, 300, 50), 1.0, [0.3, 3.0],
                        fields=("a0", "hurwitz", "lon_split", "eq13", "eq12", "lon_static"))
fig = charts.stability_region_plot(result, x="mass_ratio", y="length", subsystem="longitudinal",
                                   yscale="log")

# %%
# The two static boundaries against D/W, for m̂ = 0.5 and b = 0.3: the longitudinal one
# (dashed) now governs.
curves = critical_length_vs_drag(np.geomspace(0.05, 20, 60), mass_ratio=[0.5], ballistic_ratio=[0.3])
fig_lengths = charts.critical_length_plot(curves)
for b in (0.3, 1.0, 3.0):
    print(f"b = {b}: longitudinal ℓ̂c = {analytic.critical_length_longitudinal(0.5, 1.0, b):.3f}, "
          f"lateral ℓ̂c = {analytic.critical_length(0.5, 1.0):.3f}")
