"""
Eigenvalues along the tether length
===================================

The longitudinal eigenvalues of the paper's state matrix as ℓ̂ grows (m̂ = 0.5, D/W = 1, b = 1):
the pendulum pair slows down, meets the real axis and one real root crosses zero at
ℓ̂c = 3√2 ≈ 4.24 — the static instability of Eq. (13).  The structural zero (a rigid speed and
descent change) and the speed mode s = −2 tan θe do not move.
"""
import numpy as np
from matplotlib.figure import Figure

import slingstab
from slingstab import analytic

lengths = np.geomspace(0.5, 40, 120)
roots = np.array([np.linalg.eigvals(slingstab.longitudinal_matrix(0.5, ell, 1.0, 1.0)) for ell in lengths])

fig = Figure(figsize=(6, 4.2), layout="constrained")
ax = fig.add_subplot()
points = ax.scatter(roots.real.ravel(), roots.imag.ravel(), c=np.repeat(lengths, 4), s=6, cmap="viridis",
                    norm="log")
fig.colorbar(points, label=r"$\hat{\ell} = \ell g/v^2$")
ax.axvline(0, color="k", lw=0.8)
ax.set(xlabel="Re s [g/v]", ylabel="Im s [g/v]", title=r"longitudinal eigenvalues, $\hat{m}$ = 0.5, D/W = 1")
print(f"Eq. (13): ℓ̂c = {analytic.critical_length(0.5, 1.0):.4f}")
