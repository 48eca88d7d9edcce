"""The modes of one point as a result object: what ``slingstab modes`` prints, for Python.

:func:`modes` takes the four nondimensional numbers (times in v/g), or a
:class:`~slingstab.vehicle.Vehicle` and a tether length (times in seconds),
and returns a :class:`ModesResult`: the eigenvalues, names, shapes, damping
ratios and natural frequencies of both subsystems (the linearized Eqs. (4)-(10)
of Cliff & Bailey), their verdicts, ``to_dict()`` (the ``--json`` document),
``str()`` (the damp-style text) and an HTML table for notebooks.
"""
from __future__ import annotations

import html
import math
from dataclasses import dataclass, replace

from . import domain, report, schemas, scaling, stability
from .assumptions import model_assumptions
from .units import to_si
from .vehicle import Vehicle

#: Subsystem attribute -> its title in the tables.
TITLES = {"longitudinal": "Longitudinal", "lateral": "Lateral"}


@dataclass(frozen=True, eq=False)  # arrays inside: compare their fields, not the results
class ModesResult:
    """Modes and verdicts of both subsystems at one point.

    Attributes
    ----------
    point : slingstab.scaling.Nondimensional
        (m̂, ℓ̂, D/W, b) and the scales v²/g [m], v/g [s].
    vehicle : Vehicle or None
        The dimensional inputs, when given; then every time is in seconds.
    thrust_lag : float
        τ̂ = τ g/v [-] (0: the paper's thrust law; inf: thrust fixed in inertial axes).
    longitudinal, lateral : slingstab.stability.SubsystemModes
        In the result's time unit: ``.eigenvalues`` (complex array, structural zero first),
        ``.modes`` (each with ``name``, ``shape``, ``damping_ratio``, ``natural_frequency``,
        ``period``, ``time_to_double``, ``time_to_half``), ``.states``, ``.verdict``, ``.matrix``.
    """

    point: scaling.Nondimensional
    vehicle: Vehicle | None
    thrust_lag: float
    longitudinal: stability.SubsystemModes
    lateral: stability.SubsystemModes

    @property
    def time_unit(self) -> str:
        """``"s"`` with a vehicle, else ``"v/g"``."""
        return "s" if self.vehicle is not None else "v/g"

    @property
    def verdict(self) -> str:
        """The vehicle's verdict: ``stable``, ``static``, ``dynamic``, ``static+dynamic`` or ``marginal``."""
        return stability.verdict_name(self._code)

    @property
    def stable(self) -> bool:
        """True when neither subsystem grows nor is marginal."""
        return self._code == stability.STABLE

    @property
    def instability(self) -> list[str]:
        """The kinds of growth, ``["static"]``, ``["dynamic"]``, both or ``[]``."""
        return stability.instability_kinds(self._code)

    @property
    def _code(self) -> int:
        return int(stability.combine(self.longitudinal.verdict, self.lateral.verdict))

    def document(self, matrices: bool = False) -> schemas.ModesDocument:
        """The ``slingstab modes --json`` document (``--matrices``: with the state matrices)."""
        p, veh = self.point, self.vehicle
        return schemas.ModesDocument(
            parameters=report.parameters_dict(p),
            time_unit=self.time_unit,
            v_over_g_s=p.unit_time if veh is not None else None,
            inputs=report.inputs_dict(veh, p),
            thrust_lag="inf" if math.isinf(self.thrust_lag) else self.thrust_lag,
            longitudinal=self.longitudinal.to_record(matrices),
            lateral=self.lateral.to_record(matrices),
            stable=self.stable,
            instability=self.instability,
            verdict=self.verdict,
            assumptions=model_assumptions(self.thrust_lag),
        )

    def to_dict(self, matrices: bool = False) -> dict:
        """The ``slingstab modes --json`` document as a dict (``json.loads`` of the CLI's output)."""
        return schemas.to_dict(self.document(matrices))

    def to_text(self, matrices: bool = False) -> str:
        """The text ``slingstab modes`` prints: the point, a damp-style table per subsystem, the verdict."""
        p, veh, tau, unit = self.point, self.vehicle, self.thrust_lag, self.time_unit
        doc = self.document(matrices)
        lines = report.point_header(p, veh is not None)
        if tau != 0:
            lines.append(report.thrust_lag_text(tau, p.unit_time if veh is not None else None))
        for name, sub in (("longitudinal", doc.longitudinal), ("lateral", doc.lateral)):
            lines += ["", report.modes_table(TITLES[name], schemas.to_dict(sub), unit)]
            if matrices:
                lines.append(f"state matrix A [{report.per(unit)}], x' = A x, x = [{', '.join(sub.states)}]:")
                lines += ["  " + "  ".join(f"{a:+12.6g}" for a in row) for row in sub.matrix]
        kinds = " and ".join(self.instability)
        lines += ["", f"vehicle: {'UNSTABLE (' + kinds + ')' if kinds else self.verdict.upper()}", "assumptions:"]
        lines += [f"  - {a}" for a in doc.assumptions]
        return "\n".join(lines)

    def __str__(self) -> str:
        return self.to_text()

    def _repr_html_(self) -> str:
        """Notebook display: one table of both subsystems' modes and the verdict."""
        unit = html.escape(self.time_unit)
        head = "".join(f"<th>{h}</th>" for h in ("subsystem", f"eigenvalue [{report.per(unit)}]", "ζ",
                                                 f"ωn [{report.per(unit, 'rad')}]",
                                                 f"period [{unit}]", "mode"))
        rows = []
        for name in TITLES:
            sub = getattr(self, name)
            for m in sub.modes:
                lam = m.eigenvalue
                cells = (name, f"{lam.real:+.5g}{'' if lam.imag == 0 else f' {lam.imag:+.5g}i'}",
                         _cell(m.damping_ratio, 3), _cell(m.natural_frequency), _cell(m.period),
                         m.name + (" (structural zero)" if m.structural else ""))
                rows.append("<tr>" + "".join(f"<td>{html.escape(c)}</td>" for c in cells) + "</tr>")
        caption = html.escape(f"{report.parameters_text(self.point)}: {self.verdict}")
        return (f"<table><caption>{caption}</caption><thead><tr>{head}</tr></thead>"
                f"<tbody>{''.join(rows)}</tbody></table>")


def _cell(x, prec=4) -> str:
    return "—" if math.isnan(x) else ("∞" if math.isinf(x) else f"{x:.{prec}g}")


def modes(mass_ratio=None, length=None, drag_weight=None, ballistic_ratio=None, thrust_lag=0.0, *,
          vehicle: Vehicle | None = None, tether=None) -> ModesResult:
    """Eigenvalues, damping, frequencies, mode names and shapes, and verdicts at one point.

    Either the four nondimensional numbers (times in the paper's unit v/g), or a
    ``vehicle`` and a ``tether`` length (times in seconds), as ``slingstab modes``
    takes either.

    Parameters
    ----------
    mass_ratio, length, drag_weight : float
        m̂ = m/M, ℓ̂ = ℓ g/v², D/W = tan θe [-]; with a vehicle, D/W may replace the vehicle's.
    ballistic_ratio : float, optional
        b = (K_H/M)/(K_L/m) [-]; default 1 (the paper), or with a vehicle its helicopter drag area's.
    thrust_lag : float, str or pint.Quantity
        τ̂ = τ g/v [-], 0 (the paper) to inf; with a vehicle a time τ [s as a float, or with a unit].
    vehicle : Vehicle, optional
        Dimensional inputs (:class:`~slingstab.vehicle.Vehicle`, e.g. ``Vehicle.ch54()``).
    tether : float, str or pint.Quantity, optional
        Tether length ℓ with a vehicle [m as a float]; default the vehicle's ``tether_length``.

    Returns
    -------
    ModesResult

    Raises
    ------
    TypeError
        An argument that is not a number (or, for quantities, not a string or Quantity either).
    ValueError
        A value without meaning (NaN, negative, an infinite m̂, …; :func:`slingstab.domain.check_argument`),
        or both kinds of input, in the command line's words.

    Examples
    --------
    >>> res = modes(0.5, 2.0, 1.0, ballistic_ratio=0.7)
    >>> res.verdict, res.stable
    ('stable', True)
    >>> lam = res.lateral.eigenvalues                  # complex, the structural zero first
    >>> lam.dtype, complex(lam[0]), complex(lam[1].round(4))
    (dtype('complex128'), 0j, (-0.25+0.7058j))
    >>> [m.name for m in res.lateral.modes]
    ['heading (rigid rotation)', 'lateral pendulum oscillation', 'lateral pendulum oscillation']
    >>> round(res.lateral.modes[1].damping_ratio, 4), round(res.lateral.modes[1].natural_frequency, 4)
    (0.3339, 0.7488)
    >>> res.to_dict()["verdict"]
    'stable'

    With dimensional inputs the times are in seconds: the CH-54's load on 200 ft swings
    sideways like a 61 m pendulum under g/cos θe,

    >>> res = modes(vehicle=Vehicle.ch54(), tether="200 ft")
    >>> res.time_unit, round(res.lateral.modes[1].period, 2)
    ('s', 11.61)
    """
    if vehicle is not None:
        vehicle, p, tau = _dimensional_point(mass_ratio, length, drag_weight, ballistic_ratio, thrust_lag, vehicle,
                                             tether)
    else:
        if tether is not None:
            raise ValueError("tether: give it with a vehicle (nondimensional inputs take length)")
        missing = [n for n, v in (("mass_ratio", mass_ratio), ("length", length), ("drag_weight", drag_weight))
                   if v is None]
        if missing:
            raise TypeError(f"modes() missing {', '.join(missing)} (or give vehicle=)")
        p = scaling.Nondimensional(domain.check_scalar("mass_ratio", mass_ratio),
                                   domain.check_scalar("length", length),
                                   domain.check_scalar("drag_weight", drag_weight),
                                   1.0 if ballistic_ratio is None else domain.check_scalar("ballistic_ratio",
                                                                                          ballistic_ratio))
        tau = domain.check_scalar("thrust_lag", thrust_lag)
    return point_modes(p, vehicle, tau)


def point_modes(p: scaling.Nondimensional, vehicle: Vehicle | None, thrust_lag: float) -> ModesResult:
    """:func:`modes` of a point already checked (the command line's path); seconds with a vehicle."""
    lon, lat = stability.modes(*p.params, thrust_lag=thrust_lag)
    if vehicle is not None:
        lon, lat = lon.in_time_unit(p.unit_time), lat.in_time_unit(p.unit_time)
    return ModesResult(p, vehicle, thrust_lag, lon, lat)


def _dimensional_point(mass_ratio, length, drag_weight, ballistic_ratio, thrust_lag, vehicle, tether):
    """(Vehicle on its tether, Nondimensional, τ̂), b and D/W overridden as ``slingstab modes`` allows."""
    if not isinstance(vehicle, Vehicle):
        raise TypeError(f"vehicle must be a slingstab.Vehicle (got {type(vehicle).__name__})")
    if mass_ratio is not None or length is not None:
        raise ValueError("give either nondimensional (mass_ratio, length) or dimensional inputs, not both")
    if ballistic_ratio is not None and not math.isnan(vehicle.helicopter_drag_area):
        raise ValueError("give either ballistic_ratio or the vehicle's helicopter_drag_area, not both")
    if drag_weight is not None:
        vehicle = replace(vehicle, drag_weight=domain.check_scalar("drag_weight", drag_weight))
    if tether is not None:
        vehicle = replace(vehicle, tether_length=tether)
    p = vehicle.point()
    if ballistic_ratio is not None:
        p = scaling.Nondimensional(p.mass_ratio, p.length, p.drag_weight,
                                   domain.check_scalar("ballistic_ratio", ballistic_ratio), p.unit_length, p.unit_time)
    if math.isnan(p.length):
        raise ValueError("tether is needed (the tether length)")
    domain.check_point(p.params, dimensional=True)
    tau = to_si(thrust_lag, "time", "thrust_lag") / p.unit_time
    domain.check("thrust_lag", tau, f"thrust_lag {thrust_lag} (τ̂ = τ g/v)")
    return vehicle, p, float(tau) + 0.0
