"""
Fig. 5: lateral stability chart
===============================

The lateral motion x = [φ, r, ε] is statically stable below the same ℓ̂c as the longitudinal one
(Eq. 17 = Eq. 13) and dynamically stable only for m̂ < 1 (Eq. 16), at any D/W.
"""
import numpy as np

from slingstab import charts
from slingstab.sweep import sweep_response

result = sweep_response(np.linspace(0.05, 3.0, 60), np.geomspace(0.3, 300, 60), [0.1, 1.0], 1.0,
                        fields=("c0", "c1", "lat_split", "eq13", "eq16"))
fig = charts.stability_region_plot(result, x="mass_ratio", y="length", subsystem="lateral",
                                   yscale="log")
