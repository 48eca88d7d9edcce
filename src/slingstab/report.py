"""Text and JSON renderings of modes and critical lengths (no numerics here).

The JSON side builds the dataclasses of :mod:`slingstab.schemas`.
"""
from __future__ import annotations

import math

from . import schemas

STATE_LABELS = {"u": "u", "gamma": "γ", "q": "q", "delta": "δ", "phi": "φ", "r": "r", "epsilon": "ε",
                "gamma_T": "γ_T", "psi_T": "ψ_T"}


_num = schemas.num  # JSON has no inf or NaN


def _cell(x, width=10, prec=4):
    """A number right-aligned in a damp-table column of ``width``: ``prec`` significant digits, — for none, ∞."""
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "—".rjust(width)
    if math.isinf(x):
        return "∞".rjust(width)
    return f"{x:{width}.{prec}g}"


def per(time_unit: str, quantity: str = "1") -> str:
    """``quantity`` per ``time_unit``, bracketed when the unit is a ratio: ``1/(v/g)``, ``rad/(v/g)``, ``1/s``."""
    return f"{quantity}/({time_unit})" if "/" in time_unit else f"{quantity}/{time_unit}"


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
    """A damp()-style table of one subsystem from :meth:`slingstab.stability.SubsystemModes.to_dict`."""
    hdr = (
        f"{'eigenvalue [' + per(time_unit) + ']':>24}  {'damping':>8}  {'ωn [' + per(time_unit, 'rad') + ']':>14}  "
        f"{'period':>9}  {'t×2':>9}  {'t½':>9}  mode / shape"
    )
    lines = [f"{title} ({', '.join(STATE_LABELS[s] for s in d['states'])})", hdr, "─" * len(hdr)]
    for e in d["eigenvalues"]:
        re, im = e["real"], e["imag"]
        eig = f"{re:+.5g}" if im == 0 else f"{re:+.5g} {'+' if im > 0 else '-'} {abs(im):.5g}i"
        shape = [complex(v["real"], v["imag"]) for v in e["shape"].values()]
        lines.append(
            f"{eig:>24}  {_cell(e['damping_ratio'], 8, 3)}  {_cell(e['natural_frequency'], 14)}  "
            f"{_cell(e['period'], 9)}  {_cell(e['time_to_double'], 9)}  {_cell(e['time_to_half'], 9)}  "
            f"{e['mode']}{' (structural zero, not an instability)' if e['structural'] else ''}"
        )
        lines.append(f"{'':>24}  {'':>8}  {'':>14}  {'':>9}  {'':>9}  {'':>9}    {_shape_text(d['states'], shape)}")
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
    """The nondimensional point ``p`` (:class:`slingstab.scaling.Nondimensional`) on one line, θe in degrees."""
    theta = math.degrees(math.atan(p.drag_weight))
    return (
        f"m̂ = {p.mass_ratio:.6g}   ℓ̂ = {p.length:.6g}   D/W = {p.drag_weight:.6g} (θe = {theta:.2f}°)   "
        f"b = {p.ballistic_ratio:.6g}"
    )


def parameters_dict(p) -> schemas.Parameters:
    """The nondimensional point ``p`` as the documents' ``parameters`` record (ℓ̂ null when not given)."""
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


# -- critical-length --------------------------------------------------------
def _within(res, length):
    """Is ``length`` shorter than the governing critical length? None when the search did not reach it."""
    crit = res.critical_length
    if math.isinf(crit):
        return True if length <= res.length_limit else None
    return bool(length < crit)


def _ballistic_assumption(res, veh, p) -> str:
    """Where b comes from and why; with a quoted D/W and both drag areas, the other b and its critical length too."""
    from . import assumptions

    text = assumptions.B_SOURCES[res.ballistic_source]
    other = None if veh is None or res.ballistic_source != "helicopter drag area" or math.isnan(veh.drag_weight) \
        else veh.ballistic_ratio_from_areas
    if other is None:
        return text
    from . import critical
    from .vehicle import FOOT

    alt = critical.critical_length(res.mass_ratio, res.drag_weight, other, res.thrust_lag,
                                   length_limit=None if res.thrust_lag == 0 else res.length_limit)
    ell = alt.critical_length * p.unit_length / FOOT
    return (f"{text}: b = {res.ballistic_ratio:.4g} from the quoted D/W = {res.drag_weight:.4g} (used, as the paper "
            f"quotes D/W); from the two drag areas b = {other:.4g}, governing ℓc = {ell:.5g} ft")


def critical_length_document(res, *, veh=None, p=None, length=math.nan,
                             ) -> schemas.CriticalLengthDocument:
    """``critical-length --json`` of a :class:`slingstab.critical.CriticalLength`.

    ``veh``/``p`` (a :class:`~slingstab.vehicle.Vehicle` and its nondimensional point) add the
    dimensional inputs and lengths; ``length`` (ℓ̂ [-]) adds the verdict at that tether.  Where b
    comes from is the result's ``ballistic_source``.
    """
    from . import assumptions
    from .vehicle import FOOT

    unit = p.unit_length if veh is not None else None
    gov = res.governing
    lon, lat = (sub.to_record(res.search_equation, unit) for sub in (res.longitudinal, res.lateral))
    govb = lon if gov is res.longitudinal else lat
    asymptote = (1 + res.mass_ratio) / (res.mass_ratio * res.drag_weight) if res.thrust_lag == 0 else None
    verdict = stable = instability = None
    has_length = not math.isnan(length)
    if has_length:
        from . import stability

        code = int(stability.verdicts(res.mass_ratio, length, res.drag_weight, res.ballistic_ratio,
                                      thrust_lag=res.thrust_lag)[2])
        verdict, stable, instability = stability.verdict_name(code), code == stability.STABLE, \
            stability.instability_kinds(code)
    return schemas.CriticalLengthDocument(
        mass_ratio=res.mass_ratio, drag_weight=res.drag_weight,
        theta_e_deg=math.degrees(math.atan(res.drag_weight)), ballistic_ratio=res.ballistic_ratio,
        critical_length=govb.critical_length, critical_length_ft=govb.critical_length_ft,
        critical_length_m=govb.critical_length_m, answer=res.answer, answer_text=res.words(),
        governing=gov.subsystem, loss=res.loss or None,
        stable_intervals=[[a, _num(b)] for a, b in res.stable_intervals],
        thrust_lag="inf" if math.isinf(res.thrust_lag) else res.thrust_lag,
        length_min=res.length_min, length_limit=_num(res.length_limit),
        longitudinal=lon, lateral=lat, asymptote=asymptote,
        asymptote_ft=None if unit is None or asymptote is None else asymptote * unit / FOOT,
        asymptote_m=None if unit is None or asymptote is None else asymptote * unit,
        drag_weight_source=None if veh is None else ("quoted" if not math.isnan(veh.drag_weight) else "drag area"),
        ballistic_ratio_source=res.ballistic_source, inputs=inputs_dict(veh, p),
        length=length if has_length else None, within_critical_length=_within(res, length) if has_length else None,
        stable=stable, instability=instability, verdict=verdict,
        assumptions=assumptions.model_assumptions(res.thrust_lag) + [_ballistic_assumption(res, veh, p)],
        warnings=assumptions.length_caveats(govb.critical_length_m, None if veh is None else veh.tether_length),
    )


def _length_text(value, ft, m, none="none"):
    if value is None:
        return none
    text = f"ℓ̂ = {value:.4g}"
    return text + (f" = {ft:.5g} ft = {m:.5g} m" if ft is not None else "")


def _subsystem_lines(br, limit):
    """The lines of one subsystem: its critical length, how it is lost, its intervals and static boundary."""
    if br.critical_length is None:
        crit = f"stable for every ℓ̂ up to the searched limit {limit:g}"
    elif br.critical_length == 0:
        crit = f"ℓ̂c = 0: unstable ({br.shortest}) already on the shortest tether"
    else:
        crit = "ℓ̂c = " + _length_text(br.critical_length, br.critical_length_ft, br.critical_length_m)[5:]
        crit += f" (lost {br.losses[0].kind})" if br.losses else ""
    ivs = ", ".join(f"[{a:.4g}, {'∞' if b is None else f'{b:.4g}'}]" for a, b in br.stable_intervals) or "none"
    extra = [f"stable ℓ̂ intervals: {ivs}"]
    extra += [f"stability lost at ℓ̂ = {x.length:.6g} ({x.kind})" for x in br.losses[1:]]
    extra += [f"stability regained at ℓ̂ = {x.length:.6g} ({x.kind} below)" for x in br.gains]
    if br.static_boundary is None:
        extra.append(f"static boundary: none ({br.static_equation})")
    else:
        extra.append("static boundary (closed form, a real eigenvalue through 0): "
                     + _length_text(br.static_boundary, br.static_boundary_ft, br.static_boundary_m)
                     + f"; {br.static_equation}")
    return crit, extra


def critical_length_text(doc: schemas.CriticalLengthDocument) -> str:
    """Text form of ``critical-length``: the governing answer first, then each subsystem, then the assumptions."""
    from . import assumptions
    from .vehicle import FOOT

    inputs = doc.inputs
    out = [f"mass ratio m̂ = {doc.mass_ratio:.5g}"]
    if inputs is not None and inputs.drag_weight_from_area is not None and inputs.drag_weight_quoted is not None:
        out.append(f"load D/W = {doc.drag_weight:.4g} (quoted, used); from the drag area at "
                   f"ρ = {inputs.air_density_kg_m3:.4g} kg/m³: {inputs.drag_weight_from_area:.4g}")
    else:
        out.append(f"load D/W = {doc.drag_weight:.4g}")
    out.append(f"trail angle θe = {doc.theta_e_deg:.2f}°")
    src = {"given": "", "assumed b = 1": " (assumed)"}.get(doc.ballistic_ratio_source, f" ({doc.ballistic_ratio_source})")
    out.append(f"ballistic ratio b = {doc.ballistic_ratio:.4g}{src}")
    if inputs is not None:
        out.append(f"speed v = {inputs.speed_kt:.4g} kt ({inputs.speed_m_s:.4g} m/s); "
                   f"unit length v²/g = {inputs.v2_over_g_m / FOOT:.5g} ft")
    tau = math.inf if doc.thrust_lag == "inf" else doc.thrust_lag
    if tau != 0:
        out.append(thrust_lag_text(tau, inputs.v_over_g_s if inputs is not None else None))
    lag = tau != 0
    tags = {"lateral": "lateral" + ("" if lag else ", Eqs. (13)/(17)"),
            "longitudinal": "longitudinal" + ("" if lag else (", Eq. (13)" if doc.ballistic_ratio == 1 else ", b ≠ 1"))}
    other = "lateral" if doc.governing == "longitudinal" else "longitudinal"
    limit = math.inf if doc.length_limit is None else doc.length_limit
    for i, name in enumerate((doc.governing, other)):
        crit, extra = _subsystem_lines(getattr(doc, name), limit)
        head = f"CRITICAL LENGTH (governing: {tags[name]})" if i == 0 else f"  other subsystem ({tags[name]})"
        out.append(f"{head}: {crit}")
        if i == 0:
            out.append(f"  {doc.answer_text}")
        out += [f"  {name}: {x}" for x in extra]
    if doc.asymptote_ft is not None:
        out.append(f"high-speed asymptote (M+m)/K_L, Eq. (18): {doc.asymptote_ft:.5g} ft = {doc.asymptote_m:.5g} m")
    elif doc.asymptote is not None:
        out.append(f"high-speed asymptote (M+m)/K_L, Eq. (18): ℓ̂ = {doc.asymptote:.4g} in units of v²/g at this speed")
    if doc.length is not None:
        out.append(_at_length_text(doc, limit))
    out.append("assumptions:")
    out += [f"  - {a}" for a in doc.assumptions]
    out += [f"warning: {w}" for w in doc.warnings]
    return "\n".join(out)


def _at_length_text(doc, limit) -> str:
    """The verdict at a given tether, and where it lies against the critical length (never contradicting it)."""
    kinds = " and ".join(doc.instability)
    verdict = f"verdict {'UNSTABLE (' + kinds + ')' if kinds else doc.verdict}"
    if doc.within_critical_length is None:
        where = f"beyond the searched limit ℓ̂ = {limit:g}, with no loss up to it"
    elif doc.critical_length == 0:
        where = "no safe tether length (ℓ̂c = 0)"
    else:
        where = "within the critical length" if doc.within_critical_length else "BEYOND the critical length"
    return f"at ℓ̂ = {doc.length:.4g}: {where}; {verdict}"
