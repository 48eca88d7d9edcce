"""
Fig. 2: longitudinal stability chart, b = 1
===========================================

The paper's Fig. 2: which (m̂, ℓ̂) are stable for the longitudinal motion x = [u, γ, q, δ] at
D/W = 0.1 and 1.0.  The solid lines are zero contours of the characteristic polynomial's
coefficients (static: a₀; dynamic: the Hurwitz determinant a₂a₁ − a₀), the red dashed lines the
paper's closed forms, Eq. (12) m̂ = 1 + cos²θe and Eq. (13) ℓ̂ = ℓ̂c.
"""
import numpy as np

from slingstab import charts
from slingstab.sweep import sweep_response

result = sweep_response(np.linspace(0.05, 3.0, 60), np.geomspace(0.3, 300, 60), [0.1, 1.0], 1.0,
                        fields=("a0", "hurwitz", "lon_split", "eq13", "eq12", "lon_static"))
fig = charts.stability_region_plot(result, x="mass_ratio", y="length", subsystem="longitudinal",
                                   yscale="log")
