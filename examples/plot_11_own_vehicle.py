"""
Your own vehicle, in your units
===============================

A medium helicopter of 9 000 kg carrying a 1 800 kg container (drag area 6 m²) at 120 kt, with a
helicopter drag area of 2.5 m².  A :class:`slingstab.Vehicle` takes quantities with units, as the
command line does; its modes on a 30 m tether, and its critical length against airspeed.
"""
import numpy as np

import slingstab
from slingstab import analytic, charts, vehicle
from slingstab.sweep import critical_length_vs_speed

own = slingstab.Vehicle(helicopter_mass="9000 kg", load_mass="1800 kg", speed="120 kt",
                        load_drag_area="6 m^2", helicopter_drag_area="2.5 m^2")
p = own.point("30 m")
print(f"m̂ = {p.mass_ratio:.4f}, ℓ̂ = {p.length:.4f}, D/W = {p.drag_weight:.4f}, b = {p.ballistic_ratio:.4f}")
result = slingstab.modes(vehicle=own, tether="30 m")
print(f"verdict at 30 m: {result.verdict} (times in {result.time_unit})")
ell_c = analytic.critical_length_longitudinal(p.mass_ratio, p.drag_weight, p.ballistic_ratio)
print(f"longitudinal critical length: {ell_c * p.unit_length:.0f} m")

fig = charts.critical_length_speed_plot(
    critical_length_vs_speed(own, np.linspace(40, 160, 60) * vehicle.KNOT), label="9 t + 1.8 t")
