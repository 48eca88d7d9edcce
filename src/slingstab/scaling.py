"""The paper's scaling: a dimensional configuration (plain SI floats) as four nondimensional numbers.

Cliff & Bailey (1975) scale with the helicopter mass ``M``, the airspeed ``v``
and gravity ``g`` (unit length v²/g, unit time v/g, unit force M g); see
:mod:`slingstab.model`, which re-exports everything here.  Plain arithmetic on
floats: no numpy, so that the point commands can start without it.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from .errors import InputError

STANDARD_GRAVITY = 9.80665  # [m/s^2]
SEA_LEVEL_DENSITY = 1.225  # [kg/m^3], ISA


@dataclass(frozen=True)
class Nondimensional:
    """The four parameters of the linear problem plus the scales to undo them.

    Attributes
    ----------
    mass_ratio, length, drag_weight, ballistic_ratio : float
        m̂, ℓ̂, D/W, b [-].
    unit_length : float
        v²/g [m].
    unit_time : float
        v/g [s].
    """

    mass_ratio: float
    length: float
    drag_weight: float
    ballistic_ratio: float
    unit_length: float = 1.0
    unit_time: float = 1.0

    @property
    def params(self) -> tuple[float, float, float, float]:
        """(m̂, ℓ̂, D/W, b) [-], in the order the stability functions take them."""
        return (self.mass_ratio, self.length, self.drag_weight, self.ballistic_ratio)


def drag_constant(drag_area, air_density=SEA_LEVEL_DENSITY):
    """Square-law drag constant K = ½ ρ (C_D S) so that drag = K v².

    Parameters
    ----------
    drag_area : float
        Drag area C_D S [m^2].
    air_density : float
        ρ [kg/m^3].

    Returns
    -------
    K : float
        [kg/m].
    """
    return 0.5 * air_density * drag_area


def _check_positive_si(**values) -> None:
    """Each value a finite number > 0 in SI units, else TypeError/InputError in the CLI's words."""
    for name, value in values.items():
        if not (isinstance(value, (int, float)) and not isinstance(value, bool)):
            raise TypeError(f"{name} must be a number in SI units (got {type(value).__name__})")
        if not (math.isfinite(value) and value > 0):
            raise InputError(f"{name} must be a finite number > 0 (got {value:g})")


def _drag_constant_of(name, area, constant, air_density):
    """K [kg/m] from a drag area [m^2] or as given (None when neither is); both is refused."""
    if area is not None and constant is not None:
        raise InputError(f"give the {name} drag as an area or as a constant, not both")
    return drag_constant(area, air_density) if area is not None else constant


def nondimensionalize(helicopter_mass, load_mass, speed, tether_length=math.nan, load_drag_constant=None,
                      helicopter_drag_constant=None, drag_weight=None, gravity=STANDARD_GRAVITY, *,
                      load_drag_area=None, helicopter_drag_area=None, air_density=SEA_LEVEL_DENSITY) -> Nondimensional:
    """Turn a dimensional configuration into (m̂, ℓ̂, D/W, b), paper's scaling.

    Parameters
    ----------
    helicopter_mass, load_mass : float
        M, m [kg].
    speed : float
        Equilibrium airspeed v [m/s].
    tether_length : float, optional
        ℓ [m]; NaN when only critical lengths are wanted.
    load_drag_constant : float, optional
        K_L [kg/m]; derived from ``drag_weight`` when not given.
    helicopter_drag_constant : float, optional
        K_H [kg/m]; when not given b = 1 (the paper's Case I).
    drag_weight : float, optional
        D/W of the load [-]; overrides the value implied by K_L.
    gravity : float
        g [m/s^2].
    load_drag_area, helicopter_drag_area : float, optional
        C_D S of the load, f of the helicopter [m^2], instead of K_L, K_H (K = ½ ρ C_D S).
    air_density : float
        ρ [kg/m^3] for the drag areas; default sea-level ISA.

    Raises
    ------
    InputError
        A mass, the speed or gravity that is not a finite number > 0, a drag given both as a
        constant and as an area, or no load drag
        (an :class:`~slingstab.errors.InputError` is a :class:`ValueError`).

    See Also
    --------
    slingstab.Vehicle : the same from drag areas and quantities with units (``Vehicle(...).point(tether)``).

    Examples
    --------
    The paper's CH-54 (620 slug, 46.6 slug load, D/W = 1.54) at 100 kt on a 60.96 m (200 ft) tether:

    >>> p = nondimensionalize(9048.22, 680.076, 51.444, tether_length=60.96, drag_weight=1.54)
    >>> round(p.mass_ratio, 4), round(p.length, 4), p.ballistic_ratio, round(p.unit_time, 3)
    (0.0752, 0.2259, 1.0, 5.246)

    From the box's drag area (C_D = 1 on 8 × 8 ft) instead of the quoted D/W, and a
    helicopter of 50 ft² equivalent flat-plate area:

    >>> p = nondimensionalize(9048.22, 680.076, 51.444, load_drag_area=5.946, helicopter_drag_area=4.645)
    >>> round(p.drag_weight, 3), round(p.ballistic_ratio, 4)
    (1.445, 0.0587)
    """
    _check_positive_si(helicopter_mass=helicopter_mass, load_mass=load_mass, speed=speed, gravity=gravity)
    load_drag_constant = _drag_constant_of("load", load_drag_area, load_drag_constant, air_density)
    helicopter_drag_constant = _drag_constant_of("helicopter", helicopter_drag_area, helicopter_drag_constant,
                                                 air_density)
    if drag_weight is None:
        if load_drag_constant is None:
            raise InputError("give the load drag (drag area) or its drag-to-weight ratio")
        drag_weight = load_drag_constant * speed**2 / (load_mass * gravity)
    k_load = drag_weight * load_mass * gravity / speed**2  # consistent with the D/W used
    if helicopter_drag_constant is None:
        b = 1.0
    else:
        b = (helicopter_drag_constant / helicopter_mass) / (k_load / load_mass)
    unit_length = speed**2 / gravity
    return Nondimensional(
        mass_ratio=load_mass / helicopter_mass,
        length=tether_length / unit_length,
        drag_weight=float(drag_weight),
        ballistic_ratio=float(b),
        unit_length=unit_length,
        unit_time=speed / gravity,
    )
