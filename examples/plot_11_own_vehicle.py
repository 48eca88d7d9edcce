"""
Your own vehicle, in your units
===============================

A medium helicopter of 9 000 kg carrying a 1 800 kg container (drag area 6 m²) at 120 kt, with a
helicopter drag area of 2.5 m².  Quantities are parsed with units, as on the command line; the
result is nondimensionalized with the paper's scaling and the stability read off at a 30 m tether
and as a chart over airspeed.
"""
import numpy as np

from slingstab import analytic, charts, stability, units, vehicle
from slingstab.sweep import critical_length_vs_speed

own = vehicle.Vehicle(
    helicopter_mass=units.parse("9000 kg", "mass", "helicopter-mass"),
    load_mass=units.parse("1800 kg", "mass", "load-mass"),
    speed=units.parse("120 kt", "speed", "speed"),
    tether_length=units.parse("30 m", "length", "tether"),
    load_drag_area=units.parse("6 m^2", "area", "load-drag-area"),
    helicopter_drag_area=units.parse("2.5 m^2", "area", "helicopter-drag-area"),
)
p = own.nondimensional()
print(f"m̂ = {p.mass_ratio:.4f}, ℓ̂ = {p.length:.4f}, D/W = {p.drag_weight:.4f}, b = {p.ballistic_ratio:.4f}")
lon, lat, both = stability.verdicts(p.mass_ratio, p.length, p.drag_weight, p.ballistic_ratio)
print("verdict at 30 m:", stability.verdict_name(both))
ell_c = analytic.critical_length_longitudinal(p.mass_ratio, p.drag_weight, p.ballistic_ratio)
print(f"longitudinal critical length: {ell_c * p.unit_length:.0f} m")

fig = charts.critical_length_speed_plot(
    critical_length_vs_speed(own, np.linspace(40, 160, 60) * vehicle.KNOT), label="9 t + 1.8 t")
