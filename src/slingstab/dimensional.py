"""One vehicle's verdicts over airspeed × tether length, in the user's units.

A :class:`~slingstab.vehicle.Vehicle` fixes M, m, K_L (the load's drag constant, so
D/W ∝ v²) and K_H (so b is fixed); each (v, ℓ) is the nondimensional point of the
paper's scaling, m̂ = m/M, ℓ̂ = ℓ g/v², D/W = K_L v²/(m g)
(:func:`slingstab.scaling.nondimensionalize`), where the verdicts and boundary fields
of :func:`slingstab.sweep.sweep_response` are computed.  Pure numerics (numpy).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from . import scaling, stability
from .errors import InputError


@dataclass
class VehicleGrid:
    """Verdicts (and fields) of one vehicle on the grid speed × tether.

    Attributes
    ----------
    speed : ndarray, shape (n_v,)
        Airspeed v [m/s].
    tether : ndarray, shape (n_l,)
        Tether length ℓ [m].
    mass_ratio, ballistic_ratio : float
        m̂ = m/M and b [-] (independent of speed).
    drag_weight : ndarray, shape (n_v,)
        D/W at each speed [-].
    length : ndarray, shape (n_v, n_l)
        ℓ̂ = ℓ g/v² [-].
    longitudinal, lateral, combined : ndarray of uint8, shape (n_v, n_l)
        Verdict codes (:mod:`slingstab.stability` flags).
    fields : dict[str, ndarray]
        Requested continuous fields (:data:`slingstab.sweep.FIELDS`), shape (n_v, n_l).
    reference_speed : float
        The vehicle's own airspeed [m/s] (where a quoted D/W holds).
    """

    speed: np.ndarray
    tether: np.ndarray
    mass_ratio: float
    ballistic_ratio: float
    drag_weight: np.ndarray
    length: np.ndarray
    longitudinal: np.ndarray
    lateral: np.ndarray
    combined: np.ndarray
    fields: dict = field(default_factory=dict)
    reference_speed: float = math.nan

    def verdict(self, subsystem: str) -> np.ndarray:
        """Verdict array of ``"longitudinal"``, ``"lateral"`` or ``"combined"``."""
        return {"longitudinal": self.longitudinal, "lateral": self.lateral, "combined": self.combined}[subsystem]


def speed_points(veh, speeds):
    """(m̂, D/W, b, unit length v²/g [m]) of ``veh`` at each airspeed [m/s], K_L and K_H fixed (1-D arrays)."""
    rows = []
    for v in np.atleast_1d(np.asarray(speeds, dtype=float)).tolist():
        try:
            p = scaling.nondimensionalize(veh.helicopter_mass, veh.load_mass, v,
                                          load_drag_constant=veh.load_drag_constant,
                                          helicopter_drag_constant=veh.helicopter_drag_constant, gravity=veh.gravity)
        except (ZeroDivisionError, OverflowError):
            raise InputError(f"an airspeed of {v:.3g} m/s is outside the model's range (D/W or ℓ̂ over- or "
                             f"underflows)") from None
        rows.append((p.mass_ratio, p.drag_weight, p.ballistic_ratio, p.unit_length))
    return tuple(np.array(c, dtype=float) for c in zip(*rows))


def vehicle_sweep(veh, speeds, tethers, fields: tuple[str, ...] = ()) -> VehicleGrid:
    """Verdicts of ``veh`` at every airspeed [m/s] × tether length [m].

    Raises
    ------
    InputError
        A point outside the documented domain of m̂, ℓ̂, D/W or b (one line naming it).
    """
    from . import domain
    from .sweep import sweep_response

    v = np.atleast_1d(np.asarray(speeds, dtype=float))
    ell = np.atleast_1d(np.asarray(tethers, dtype=float))
    mm, dw, bb, unit = speed_points(veh, v)
    m, b = float(mm[0]), float(bb[0])
    length = ell[None, :] / unit[:, None]
    for name, values in (("mass_ratio", m), ("ballistic_ratio", bb), ("drag_weight", dw), ("length", length)):
        for extreme in (np.min(values), np.max(values)):  # each domain is an interval
            domain.check(name, extreme, f"the {name.replace('_', ' ')} {domain.SYMBOLS[name]} from the vehicle's "
                                        f"speeds and tethers")
    shape = (v.size, ell.size)
    verdicts = {k: np.empty(shape, dtype=np.uint8) for k in ("longitudinal", "lateral", "combined")}
    out_fields = {f: np.empty(shape) for f in fields}
    for i in range(v.size):  # one D/W per speed: a 1-D sweep along ℓ̂ each
        row = sweep_response(mm[i], length[i], dw[i], bb[i], fields=fields)
        for k, arr in verdicts.items():
            arr[i] = row.verdict(k).ravel()
        for f, arr in out_fields.items():
            arr[i] = row.fields[f].ravel()
    return VehicleGrid(speed=v, tether=ell, mass_ratio=m, ballistic_ratio=b, drag_weight=np.array(dw),
                       length=np.array(length), fields=out_fields, reference_speed=float(veh.speed), **verdicts)


def verdicts_at(veh, subsystem: str):
    """``f(speed, tether) -> verdicts`` of ``subsystem`` at flat arrays of points [m/s], [m]."""
    index = ("longitudinal", "lateral", "combined").index(subsystem)

    def at(speed, tether):
        m, dw, b, unit = speed_points(veh, speed)
        return stability.verdicts(m, np.asarray(tether, dtype=float) / unit, dw, b, engine="hurwitz")[index]

    return at


#: A range of each kind as people type it, for the messages.
RANGE_EXAMPLES = {"speed": "20kt:120kt:51", "length": "50ft:5000ft:60:log"}


def quantity_range(text: str, kind: str, option: str) -> np.ndarray:
    """``"20kt:120kt:50[:log]"`` or one quantity ``"100kt"`` → values in SI (1-D array).

    Raises
    ------
    InputError
        One line naming ``option``.
    """
    from . import units
    from .domain import MAX_AXIS_POINTS

    parts = str(text).strip().split(":")
    if len(parts) not in (1, 3, 4):
        raise InputError(f"{option}: cannot read {text!r}; give a quantity or START:STOP:NUM[:log] with units, "
                         f"e.g. {RANGE_EXAMPLES.get(kind, units.EXAMPLES[kind])}")
    start = units.parse(parts[0], kind, option)
    if len(parts) == 1:
        values = np.array([start])
    else:
        stop = units.parse(parts[1], kind, option)
        spacing = parts[3] if len(parts) == 4 else "linear"
        try:
            num = units.parse_count(parts[2], 2, MAX_AXIS_POINTS)
        except ValueError:
            raise InputError(f"{option}: NUM must be a whole number from 2 to {MAX_AXIS_POINTS:,} "
                             f"(got {parts[2]!r})") from None
        if spacing not in ("linear", "log"):
            raise InputError(f"{option}: spacing must be 'linear' or 'log' (got {spacing!r})")
        if start == stop:
            raise InputError(f"{option}: start and stop must differ; for one value give just the quantity")
        values = (np.geomspace if spacing == "log" else np.linspace)(start, stop, num)
    if not (np.all(np.isfinite(values)) and np.all(values > 0)):
        raise InputError(f"{option}: every value must be a finite quantity > 0 (got {text!r})")
    return values


def write_csv(fh, grid: VehicleGrid, fields: tuple[str, ...] = ()) -> int:
    """One row per (speed, tether): both in the usual units and SI, the nondimensional point, three
    verdicts, then ``fields``.  Returns the row count."""
    from .sweep import write_rows_csv
    from .vehicle import FOOT, KNOT

    n_v, n_l = grid.length.shape
    v, ell = np.repeat(grid.speed, n_l), np.tile(grid.tether, n_v)
    columns = {
        "speed_kt": v / KNOT, "speed_m_s": v, "tether_ft": ell / FOOT, "tether_m": ell,
        "mass_ratio": np.full(v.size, grid.mass_ratio), "length": grid.length.ravel(),
        "drag_weight": np.repeat(grid.drag_weight, n_l), "ballistic_ratio": np.full(v.size, grid.ballistic_ratio),
    }
    columns.update({k: stability.verdict_name(grid.verdict(k).ravel())
                    for k in ("longitudinal", "lateral", "combined")})
    columns.update({f: grid.fields[f].ravel() for f in fields})
    return write_rows_csv(fh, columns)
