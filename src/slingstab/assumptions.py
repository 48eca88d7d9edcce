"""The modelling assumptions every number rests on, each declared once.

The point commands print them beside their numbers and put them in their JSON
(``assumptions``); :func:`model_assumptions` gives the list for a thrust lag, and
:func:`length_caveats` the warnings a dimensional tether length calls for.
No numerics here, and nothing beyond the standard library.
"""
from __future__ import annotations

import math

from .vehicle import FOOT

#: The paper's thrust law (τ̂ = 0).
THRUST_LAW_PAPER = ("thrust law: the thrust components are fixed in flight-path axes and turn with the flight path "
                    "at once (the paper's law, like an ideal autopilot)")
#: A thrust lag (0 < τ̂ < ∞); ``{tau}`` is τ̂.
THRUST_LAW_LAG = ("thrust law: the thrust axes follow the flight path with a first-order lag, "
                  "dγ_T/dt = (γ - γ_T)/τ, dψ_T/dt = (ψ - ψ_T)/τ, τ̂ = τ g/v = {tau:.4g}")
#: Thrust fixed in inertial axes (τ̂ = ∞).
THRUST_LAW_INERTIAL = "thrust law: the thrust axes are fixed in inertial axes (τ̂ = ∞)"
CONSTANT_THRUST = ("constant thrust magnitude: only the thrust's direction responds to the motion, "
                   "so level flight is one member of a family of steady climbs and descents")
POINT_MASSES = "helicopter and load are point masses: no rotor, attitude or load-rotation dynamics"
NO_DOWNWASH = "no rotor downwash on the load"
DRAG_ONLY = ("aerodynamic forces are drag only, along the airspeed, ∝ v² (no lift or side force on the load; "
             "the helicopter's drag through b)")
TETHER = "a weightless, dragless, rigid tether (inextensible, always taut)"

#: Tethers at least this long [m] call for the tether caveat (the paper doubts a weightless one at ≈ 9 800 ft).
LONG_TETHER_M = 5000 * FOOT
LONG_TETHER_CAVEAT = ("a {ft:.0f} ft ({m:.0f} m) tether is far from weightless and dragless: the model neglects "
                      "both (the paper itself doubts a weightless tether at ≈ 9 800 ft); treat the length as a "
                      "property of the idealized model")

#: Where b comes from, by ``ballistic_ratio_source``.
B_SOURCES = {
    "given": "b as given",
    "assumed b = 1": "b = 1 assumed (no helicopter drag area given: the paper's Case I)",
    "helicopter drag area": ("b = (K_H/M)/(K_L/m), K_H from the helicopter drag area and K_L from the D/W used, "
                             "so that the load's drag is the same in b and in D/W"),
}


def ballistic_source(ballistic_ratio=None, vehicle=None) -> str:
    """Where b comes from, a key of :data:`B_SOURCES`: given, a vehicle's helicopter drag area, else assumed 1.

    Parameters
    ----------
    ballistic_ratio : float, optional
        b [-] as the user gave it (None: not given).
    vehicle : slingstab.vehicle.Vehicle, optional
        The dimensional inputs, whose helicopter drag area (if any) sets b.
    """
    if ballistic_ratio is not None:
        return "given"
    if vehicle is not None and vehicle.helicopter_drag_constant is not None:
        return "helicopter drag area"
    return "assumed b = 1"


def thrust_law(thrust_lag: float) -> str:
    """The thrust law for τ̂ = ``thrust_lag`` [-] (0: the paper's; inf: inertial axes)."""
    if thrust_lag == 0:
        return THRUST_LAW_PAPER
    return THRUST_LAW_INERTIAL if math.isinf(thrust_lag) else THRUST_LAW_LAG.format(tau=thrust_lag)


def model_assumptions(thrust_lag: float = 0.0) -> list[str]:
    """Every modelling assumption behind the linear (and nonlinear) model, for τ̂ = ``thrust_lag``.

    Parameters
    ----------
    thrust_lag : float
        τ̂ = τ g/v ≥ 0 [-], inf allowed.

    Returns
    -------
    list of str
        One sentence each, the thrust law first.
    """
    return [thrust_law(thrust_lag), CONSTANT_THRUST, POINT_MASSES, NO_DOWNWASH, DRAG_ONLY, TETHER]


def length_caveats(*lengths_m) -> list[str]:
    """The tether caveat for the longest of ``lengths_m`` [m] when it reaches :data:`LONG_TETHER_M` (else none)."""
    finite = [x for x in lengths_m if x is not None and math.isfinite(x)]
    if not finite or max(finite) < LONG_TETHER_M:
        return []
    longest = max(finite)
    return [LONG_TETHER_CAVEAT.format(ft=longest / FOOT, m=longest)]
