"""Dimensional configurations and the CH-54 example.

Units enter only at the edges: a :class:`Vehicle` takes SI floats, strings with
units (``"620 slug"``, read by :mod:`slingstab.units`) or pint Quantities, and
holds SI floats; this module turns them into the four nondimensional
parameters (:mod:`slingstab.scaling`; no numpy on this path, and no pint for
floats or the usual units).
"""
from __future__ import annotations

import math
import numbers
from dataclasses import dataclass, fields, replace

from . import scaling
from .errors import InputError
from .units import TABLE, to_si

# pint's own factors (units.TABLE): a CH-54 typed with units is the same floats as the preset
SLUG = TABLE["slug"][0]  # [kg]
FOOT = TABLE["ft"][0]  # [m]
SQUARE_FOOT = TABLE["ft^2"][0]  # [m²]
KNOT = TABLE["kt"][0]  # [m/s]

#: Vehicle field -> kind of quantity (:data:`slingstab.units.KINDS`); fields that may be left out are NaN.
QUANTITIES = {"helicopter_mass": "mass", "load_mass": "mass", "speed": "speed", "tether_length": "length",
              "load_drag_area": "area", "helicopter_drag_area": "area", "air_density": "density",
              "gravity": "acceleration"}


@dataclass(frozen=True)
class Vehicle:
    """A helicopter and its slung load, held in SI units.

    Every quantity may be given as a float in SI units, a string with a unit
    (``"620 slug"``, ``"100kt"``, ``"64ft^2"``) or a pint Quantity; the
    attributes hold SI floats.  ``None`` for an optional quantity is the same as
    leaving it out.

    Attributes
    ----------
    helicopter_mass, load_mass : float
        M, m [kg].
    speed : float
        Airspeed v [m/s].
    tether_length : float
        ℓ [m]; NaN when not given.
    load_drag_area : float
        C_D S of the load [m²]; NaN when the drag-to-weight ratio is given.
    helicopter_drag_area : float
        Equivalent flat-plate area f of the helicopter [m²]; NaN for b = 1.
    drag_weight : float
        Load D/W [-] when quoted directly (overrides ``load_drag_area``).
    air_density : float
        ρ [kg/m³].
    gravity : float
        g [m/s²].
    """

    helicopter_mass: float
    load_mass: float
    speed: float
    tether_length: float = math.nan
    load_drag_area: float = math.nan
    helicopter_drag_area: float = math.nan
    drag_weight: float = math.nan
    air_density: float = scaling.SEA_LEVEL_DENSITY
    gravity: float = scaling.STANDARD_GRAVITY

    def __post_init__(self):
        for f in fields(self):
            value = getattr(self, f.name)
            if value is None and f.default is not None and isinstance(f.default, float) and math.isnan(f.default):
                value = math.nan
            if f.name in QUANTITIES:
                value = to_si(value, QUANTITIES[f.name], f.name)
            elif isinstance(value, bool) or not isinstance(value, numbers.Real):
                raise TypeError(f"{f.name} must be a number (got {type(value).__name__})")
            object.__setattr__(self, f.name, float(value))
        if not (math.isfinite(self.speed) and self.speed > 0):
            raise InputError(f"speed must be a finite number > 0 (got {self.speed:g}): hover is outside the model, "
                             "which is linearized about forward flight with v as its unit of speed")
        for name in ("helicopter_mass", "load_mass", "air_density", "gravity"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise InputError(f"{name.replace('_', '-')} must be a finite number > 0 (got {value:g})")
        for name in ("tether_length", "load_drag_area", "helicopter_drag_area"):
            value = getattr(self, name)
            if not math.isnan(value) and not (math.isfinite(value) and value > 0):
                raise InputError(f"{name.replace('_', '-')} must be a finite number > 0 (got {value:g})")
        if not math.isnan(self.drag_weight) and not (math.isfinite(self.drag_weight) and self.drag_weight >= 0):
            raise InputError(f"drag-weight must be a finite number >= 0 (got {self.drag_weight:g})")
        if math.isnan(self.drag_weight) and math.isnan(self.load_drag_area):
            raise InputError("give the load's drag area or its drag-to-weight ratio (--load-drag-area or --drag-weight)")

    @property
    def load_weight(self) -> float:
        """W = m g [N]."""
        return self.load_mass * self.gravity

    @property
    def drag_weight_from_area(self) -> float:
        """D/W = ½ ρ v² C_D S / (m g) from the load's drag area [-]."""
        return scaling.drag_constant(self.load_drag_area, self.air_density) * self.speed**2 / self.load_weight

    @property
    def drag_weight_used(self) -> float:
        """The quoted D/W when given, else the one from the drag area [-]."""
        return self.drag_weight if not math.isnan(self.drag_weight) else self.drag_weight_from_area

    @property
    def load_drag_constant(self) -> float:
        """K_L [kg/m], consistent with :attr:`drag_weight_used`."""
        return self.drag_weight_used * self.load_weight / self.speed**2

    @property
    def helicopter_drag_constant(self) -> float | None:
        """K_H = ½ ρ f [kg/m], or None when no helicopter drag area was given."""
        if math.isnan(self.helicopter_drag_area):
            return None
        return scaling.drag_constant(self.helicopter_drag_area, self.air_density)

    def nondimensional(self) -> scaling.Nondimensional:
        """(m̂, ℓ̂, D/W, b) with the paper's scaling; b = 1 without a helicopter drag area.

        Raises
        ------
        InputError
            The airspeed is so extreme that v² or the drag over-/underflows
            floating point (the drag of a real load cannot vanish).
        """
        if self.drag_weight == 0 and self.helicopter_drag_constant is not None:
            raise InputError("D/W = 0 with a helicopter drag area is outside the paper's scaling: b = (K_H/M)/(K_L/m) "
                             "is infinite; leave out --helicopter-drag-area (b = 1) or give a small D/W")
        try:
            dw = self.drag_weight_used
            if dw == 0 and math.isnan(self.drag_weight) and self.load_drag_area > 0:
                raise ZeroDivisionError  # ½ρv²C_DS underflowed: not Case II (a quoted D/W = 0 is)
            return scaling.nondimensionalize(
                self.helicopter_mass,
                self.load_mass,
                self.speed,
                tether_length=self.tether_length,
                helicopter_drag_constant=self.helicopter_drag_constant,
                drag_weight=dw,
                gravity=self.gravity,
            )
        except (ZeroDivisionError, OverflowError):
            raise InputError(_extreme_speed(self.speed)) from None

    @classmethod
    def ch54(cls, tether_length=math.nan, helicopter_drag_area=math.nan) -> Vehicle:
        """The paper's CH-54 with an empty conex box at 100 kt (see :func:`ch54`).

        Examples
        --------
        >>> veh = Vehicle.ch54()
        >>> round(veh.helicopter_mass, 3), veh.drag_weight
        (9048.22, 1.54)
        """
        return ch54(tether_length, helicopter_drag_area)

    def point(self, tether=None) -> scaling.Nondimensional:
        """The nondimensional point (m̂, ℓ̂, D/W, b) of this vehicle on a tether.

        Parameters
        ----------
        tether : float, str or pint.Quantity, optional
            Tether length ℓ [m as a float]; default this vehicle's ``tether_length``.

        Returns
        -------
        slingstab.scaling.Nondimensional
            With ``unit_length`` v²/g [m] and ``unit_time`` v/g [s] to undo the scaling.

        Examples
        --------
        >>> p = Vehicle.ch54().point("200 ft")
        >>> round(p.mass_ratio, 4), round(p.length, 4), p.drag_weight, p.ballistic_ratio
        (0.0752, 0.2259, 1.54, 1.0)
        """
        return (self if tether is None else replace(self, tether_length=tether)).nondimensional()

    @property
    def unit_time(self) -> float:
        """v/g [s], the paper's unit of time at this speed."""
        return self.speed / self.gravity

    @property
    def unit_length(self) -> float:
        """v²/g [m], the paper's unit of length at this speed."""
        return self.speed**2 / self.gravity

    def to_length(self, length, unit: str = "m") -> float:
        """A nondimensional length ℓ̂ (e.g. a critical length) in metres, feet or another length unit.

        Parameters
        ----------
        length : float
            ℓ̂ [v²/g].
        unit : str
            A length unit of :data:`slingstab.units.TABLE`: ``"m"``, ``"ft"``, ``"km"``, ``"nmi"``, …

        Examples
        --------
        >>> round(Vehicle.ch54().to_length(11.1, "ft"))      # the paper's ℓ̂c ≈ 11.1: about 9800 ft
        9828
        """
        factor, kind = TABLE.get(unit, (None, None))
        if kind != "length":
            raise ValueError(f"unit: {unit!r} is not one of "
                             f"{', '.join(repr(k) for k, (_, kd) in TABLE.items() if kd == 'length')}")
        return length * self.unit_length / factor

    def to_time(self, time) -> float:
        """A nondimensional time [v/g] (or a rate's reciprocal) in seconds."""
        return time * self.unit_time

    def at_speed(self, speed: float) -> Vehicle:
        """Same vehicle at another airspeed; a quoted D/W is rescaled by v²."""
        dw = self.drag_weight
        if not math.isnan(dw):
            try:
                dw = dw * (speed / self.speed) ** 2
            except OverflowError:
                dw = math.inf
            if (dw == 0 and self.drag_weight > 0) or not math.isfinite(dw):
                raise InputError(_extreme_speed(speed))
        return replace(self, speed=speed, drag_weight=dw)


def _extreme_speed(speed: float) -> str:
    return (f"an airspeed of {speed / KNOT:.3g} kt ({speed:.3g} m/s) is outside the model's range: the drag "
            f"(∝ v²) or ℓ̂ = ℓg/v² over- or underflows; give a speed such that D/W and ℓ̂ lie in 1e-6 … 1e6")


def ch54(tether_length=math.nan, helicopter_drag_area=math.nan) -> Vehicle:
    """The paper's example: CH-54 (620 slug) with an empty 8×8×20 ft conex box.

    46.6 slug, C_D = 1 on the 8×8 ft end, 100 kt.  The paper quotes
    D/W = 1.54; the box's drag area at sea-level ISA density gives about
    1.45.  The preset uses the paper's value so as to reproduce its
    ℓ̂c ≈ 11.1; :attr:`Vehicle.drag_weight_from_area` reports the other.
    """
    return Vehicle(
        helicopter_mass=620.0 * SLUG,
        load_mass=46.6 * SLUG,
        speed=100.0 * KNOT,
        tether_length=tether_length,
        load_drag_area=1.0 * 8.0 * 8.0 * SQUARE_FOOT,
        helicopter_drag_area=helicopter_drag_area,
        drag_weight=1.54,
    )
