"""
An operational chart: the CH-54's critical length against airspeed
==================================================================

Eq. (18) in feet and knots: ℓc = [(M+m)/K_L] √(1 + (K_L v²/mg)²) / (K_L v²/mg) falls with speed
towards the asymptote (M+m)/K_L.  With a helicopter drag area of 50 ft² (b ≈ 0.055) the
longitudinal boundary governs and is about a third as long at 100 kt.
"""
import numpy as np

from slingstab import charts, vehicle
from slingstab.sweep import critical_length_vs_speed

speeds = np.linspace(30, 160, 60) * vehicle.KNOT
paper = charts.critical_length_speed_plot(critical_length_vs_speed(vehicle.ch54(), speeds), label="CH-54")

draggy = vehicle.ch54(helicopter_drag_area=50 * vehicle.FOOT**2)
fig = charts.critical_length_speed_plot(critical_length_vs_speed(draggy, speeds), label="CH-54, f = 50 ft²")
