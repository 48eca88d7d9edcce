"""A simulation's report: the ``simulate --json`` document and the text ``simulate`` prints.

Both are built from a :class:`slingstab.simulation.SimulationResult` alone (no integration, no
drawing); eigenvalues and times are in the result's time unit (1/(v/g), or 1/s with a vehicle).
"""
from __future__ import annotations

import math

from . import report, schemas, scaling, simverdict


def point(res) -> scaling.Nondimensional:
    """The simulated point with its scales (v²/g [m], v/g [s]; 1 without a vehicle)."""
    return scaling.Nondimensional(*res.params, res.length_scale, res.time_scale)


def document(res, files=()) -> schemas.SimulateDocument:
    """The ``slingstab simulate --json`` document of ``res`` (``files``: the paths written)."""
    ts = res.time_scale
    fits = {sub: f.to_record(ts) for sub, f in res.fits.items()}
    head = fits[res.dominant]
    p = point(res)
    return schemas.SimulateDocument(
        parameters=report.parameters_dict(p), time_unit=res.time_unit,
        v_over_g_s=ts if res.dimensional else None, inputs=report.inputs_dict(res.vehicle, p),
        thrust_lag="inf" if math.isinf(res.thrust_lag) else res.thrust_lag, subsystem=res.dominant,
        measured=head.measured, predicted=head.predicted, predicted_mode=head.predicted_mode,
        relative_error=head.relative_error, stable_in_simulation=res.verdict.stable,
        verdict=res.verdict, subsystems=fits, perturbation=res.perturbation,
        duration=float(res.time[-1]) * ts, duration_requested=res.duration * ts,
        method=res.method, rtol=res.rtol, atol=res.atol,
        tension_min=res.tension_min, tension_max=res.tension_max,
        tension_trim=res.trim_tension / res.load_weight, tension_unit="load weight m g", drift=res.drift,
        slack=res.slack, slack_time=None if res.slack_time is None else res.slack_time * ts,
        stop=res.stop, stop_time=None if res.stop_time is None else res.stop_time * ts,
        stop_reason=res.stop_reason, warnings=list(res.warnings), files=[str(f) for f in files],
    )


def _subsystem_lines(sub, f, unit) -> list:
    """The comparison of one subsystem (``unit`` the plain time unit, "v/g" or "s")."""
    rate, freq = report.per(unit), report.per(unit, "rad")
    pr = f.predicted
    lines = [f"{sub}:", f"  predicted  ({f.predicted_mode}): rate {pr.real:+.6g} {rate}, "
                        f"frequency {pr.imag:.6g} {freq}"]
    if f.fit_discarded:
        return lines + [f"  measured   : none ({f.fit_discarded})"]
    if f.measured is None:
        return lines + ["  measured   : none (no non-structural motion)"]
    me = f.measured
    roots = ", ".join(f"{simverdict.fmt_rate(complex(r.real, r.imag), unit)} ({100 * r.share:.3g} %, "
                      f"{r.matched_mode or 'no linear mode'})" for r in f.identified)
    return lines + [
        f"  measured   (nonlinear sim., t ≤ {f.window:.4g} {unit}): rate {me.real:+.6g} {rate}, "
        f"frequency {me.imag:.6g} {freq}",
        f"  relative error |Δλ|/|λ| = {f.relative_error:.2g} (rate {f.rate_error:+.2g}, "
        f"frequency {f.frequency_error:+.2g}); fit residual {f.fit_residual:.2g}",
        f"  identified (share of the signal, linear mode): {roots}",
    ]


def text(res) -> str:
    """The measured-vs-predicted comparison ``slingstab simulate`` prints on stderr."""
    doc = document(res)
    unit = doc.time_unit
    lines = report.point_header(point(res), res.dimensional)
    if res.thrust_lag != 0:
        lines.append(report.thrust_lag_text(res.thrust_lag, res.time_scale if res.dimensional else None))
    lines.append(f"perturbation: {', '.join(f'{k}={v:g}' for k, v in doc.perturbation.items())}; "
                 f"{doc.method}, rtol={doc.rtol:g}, atol={doc.atol:g}; ran {doc.duration:.4g} {unit}")
    for sub, f in doc.subsystems.items():
        lines += _subsystem_lines(sub, f, unit)
    lines.append(f"tension T/(m g): min {doc.tension_min:.4g}, max {doc.tension_max:.4g}, trim {doc.tension_trim:.4g}"
                 + ("  SLACK: the rigid-link model is invalid from there" if doc.slack else ""))
    if res.drift is not None:
        lines.append(simverdict.drift_text(res.drift, unit))
    lines.append(f"simulation: {res.verdict.text}")
    return "\n".join(lines)
