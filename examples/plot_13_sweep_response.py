"""
A stability map in three lines
==============================

:func:`slingstab.sweep_response` evaluates the verdicts on the product of its axes and ``.plot()``
draws the map — here the combined verdict over tether length and drag-to-weight ratio for
m̂ = 0.5, b = 1, the static boundary being Eq. (13), ℓ̂c = (1 + m̂)/(m̂ sin θe tan θe).
"""
import numpy as np

import slingstab

grid = slingstab.sweep_response(0.5, np.linspace(0.5, 20, 60), np.linspace(0.1, 3, 50))
fig = grid.plot()
print(grid.names()[0, 0], grid.names()[-1, -1])
