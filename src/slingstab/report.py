"""Text and JSON renderings of modes and critical lengths (no numerics here).

The JSON side builds the dataclasses of :mod:`slingstab.schemas`.
"""
from __future__ import annotations

import math
from typing import TYPE_CHECKING

from . import schemas

if TYPE_CHECKING:  # stability (numpy) is imported by modes_dict only: critical-length renders without it
    from .stability import SubsystemModes

STATE_LABELS = {"u": "u", "gamma": "γ", "q": "q", "delta": "δ", "phi": "φ", "r": "r", "epsilon": "ε",
                "gamma_T": "γ_T", "psi_T": "ψ_T"}


_num = schemas.num  # JSON has no inf or NaN


def _fmt(x, width=10, prec=4):
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "—".rjust(width)
    if math.isinf(x):
        return "∞".rjust(width)
    return f"{x:{width}.{prec}g}"


def modes_dict(sub: SubsystemModes, matrix: bool = False) -> schemas.SubsystemModes:
    """One subsystem as :class:`slingstab.schemas.SubsystemModes`, in the subsystem's own time unit.

    Eigenvalues, frequencies and the rate components of the mode shapes (q, r) are per v/g as
    :func:`slingstab.stability.modes` gives them, per second after
    :meth:`slingstab.stability.SubsystemModes.in_time_unit` (v/g [s]).  With ``matrix`` the state
    matrix in the same units is included.
    """
    from .stability import verdict_name

    out = []
    for mode in sub.modes:
        lam = mode.eigenvalue
        re, im = float(lam.real), float(lam.imag)
        w = abs(lam)
        out.append(schemas.Eigenvalue(
            real=re, imag=im, mode=mode.name, structural=mode.structural,
            damping_ratio=_num(-re / w) if w > 0 else None,
            natural_frequency=w,
            period=_num(2 * math.pi / abs(im)) if im != 0 else None,
            time_to_double=_num(math.log(2) / re) if re > 0 and not mode.structural else None,
            time_to_half=_num(-math.log(2) / re) if re < 0 else None,
            shape={s: schemas.Complex.of(c) for s, c in zip(sub.states, mode.shape)},
        ))
    return schemas.SubsystemModes(
        states=list(sub.states), eigenvalues=out, stable=sub.stable, instability=sub.instability,
        verdict=verdict_name(sub.verdict),
        matrix=[[float(a) for a in row] for row in sub.matrix] if matrix else None,
    )


def _shape_text(states, shape):
    parts = []
    for s, c in zip(states, shape):
        mag, ph = abs(c), math.degrees(math.atan2(c.imag, c.real))
        if mag < 5e-4:
            parts.append(f"{STATE_LABELS[s]} 0")
        elif abs(c.imag) < 1e-9 * max(1.0, mag):
            parts.append(f"{STATE_LABELS[s]} {c.real:+.3f}")
        else:
            parts.append(f"{STATE_LABELS[s]} {mag:.3f}∠{ph:+.0f}°")
    return "  ".join(parts)


def modes_table(title: str, d: dict, time_unit: str) -> str:
    """A damp()-style table of one subsystem from :func:`modes_dict`."""
    hdr = (
        f"{'eigenvalue [1/' + time_unit + ']':>24}  {'damping':>8}  {'ωn [rad/' + time_unit + ']':>12}  "
        f"{'period':>9}  {'t×2':>9}  {'t½':>9}  mode / shape"
    )
    lines = [f"{title} ({', '.join(STATE_LABELS[s] for s in d['states'])})", hdr, "─" * len(hdr)]
    for e in d["eigenvalues"]:
        re, im = e["real"], e["imag"]
        eig = f"{re:+.5g}" if im == 0 else f"{re:+.5g} {'+' if im > 0 else '-'} {abs(im):.5g}i"
        shape = [complex(v["real"], v["imag"]) for v in e["shape"].values()]
        lines.append(
            f"{eig:>24}  {_fmt(e['damping_ratio'], 8, 3)}  {_fmt(e['natural_frequency'], 12)}  "
            f"{_fmt(e['period'], 9)}  {_fmt(e['time_to_double'], 9)}  {_fmt(e['time_to_half'], 9)}  "
            f"{e['mode']}{' (structural zero, not an instability)' if e['structural'] else ''}"
        )
        lines.append(f"{'':>24}  {'':>8}  {'':>12}  {'':>9}  {'':>9}  {'':>9}    {_shape_text(d['states'], shape)}")
    v = d["verdict"]
    explain = {
        "stable": "stable",
        "marginal": "neutrally stable (an undamped mode on the imaginary axis)",
        "static": "UNSTABLE: static (divergence)",
        "dynamic": "UNSTABLE: dynamic (growing oscillation)",
        "static+dynamic": "UNSTABLE: static and dynamic",
    }[v]
    lines.append(f"verdict: {explain}")
    return "\n".join(lines)


def point_header(p, dimensional: bool) -> list[str]:
    """The lines that open a point's text: the four numbers, and the units with dimensional inputs."""
    lines = [parameters_text(p)]
    if dimensional:
        lines.append(f"time unit: s (v/g = {p.unit_time:.4g} s), length unit v²/g = {p.unit_length:.4g} m")
    return lines


def thrust_lag_text(tau: float, unit_time: float | None = None) -> str:
    """The line that states a thrust lag τ̂ [-]; in seconds too when ``unit_time`` (v/g [s]) is given."""
    return (f"thrust lag τ̂ = {tau:.4g}" + (" (thrust fixed in inertial axes)" if math.isinf(tau) else "")
            + (f" = {tau * unit_time:.4g} s" if unit_time is not None and math.isfinite(tau) else ""))


def parameters_text(p) -> str:
    theta = math.degrees(math.atan(p.drag_weight))
    return (
        f"m̂ = {p.mass_ratio:.6g}   ℓ̂ = {p.length:.6g}   D/W = {p.drag_weight:.6g} (θe = {theta:.2f}°)   "
        f"b = {p.ballistic_ratio:.6g}"
    )


def parameters_dict(p) -> schemas.Parameters:
    return schemas.Parameters(
        mass_ratio=p.mass_ratio, length=_num(p.length), drag_weight=p.drag_weight,
        ballistic_ratio=p.ballistic_ratio, theta_e_deg=math.degrees(math.atan(p.drag_weight)),
    )


def inputs_dict(veh, p) -> schemas.Inputs | None:
    """The dimensional inputs of ``veh`` (a :class:`slingstab.vehicle.Vehicle`, or None) in SI."""
    if veh is None:
        return None
    from .vehicle import FOOT, KNOT

    return schemas.Inputs(
        helicopter_mass_kg=veh.helicopter_mass, load_mass_kg=veh.load_mass,
        speed_m_s=veh.speed, speed_kt=veh.speed / KNOT,
        tether_length_m=_num(veh.tether_length), tether_length_ft=_num(veh.tether_length / FOOT),
        load_drag_area_m2=_num(veh.load_drag_area), helicopter_drag_area_m2=_num(veh.helicopter_drag_area),
        drag_weight_quoted=_num(veh.drag_weight),
        drag_weight_from_area=None if math.isnan(veh.load_drag_area) else _num(veh.drag_weight_from_area),
        air_density_kg_m3=veh.air_density, gravity_m_s2=veh.gravity,
        v_over_g_s=p.unit_time, v2_over_g_m=p.unit_length,
    )
