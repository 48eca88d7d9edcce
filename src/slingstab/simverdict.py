"""What a nonlinear run showed, in words and for JSON (no integration, no drawing).

A fitted exponent is a measurement of an eigenvalue only while the response
stays in the linear range.  A large perturbation at a linearly stable point
can carry the nonlinear model away for a reason the linear model does not
have: with the thrust fixed in flight-path axes a flight-path angle γ ≠ 0
drifts (γ̇ ∝ 1 − cos γ), the speed runs down, the load swings wide.  Then the
fit finds some "growth rate" that is no eigenvalue.  :func:`judge` withdraws
such fits and says what happened instead; a run that ended early (slack, a
pole of the tether angles) is judged by what it showed before.  The drift
itself, which follows even a small perturbation, is reported beside the modes
(:func:`flight_path_drift`), never as their growth rate.
"""
from __future__ import annotations

import math
from typing import get_args

import numpy as np

from .report import per
from .schemas import Departure, Drift, SimulationKind, SimulationVerdict

#: Deviation [rad, or fraction of speed] beyond which the response has left the
#: linear range for good.
DEPARTURE_LIMIT = 0.1
#: A fit within this relative error |Δλ|/|λ| of the linear prediction is kept
#: whatever the amplitude (it still measures the mode).
AGREEMENT = 0.1

DECAYS, GROWS, NONLINEAR, NO_MOTION = get_args(SimulationKind)


def _verdict(kind: str, text: str, departure: Departure | None, linear_model_stable: bool) -> SimulationVerdict:
    """The verdict of a run, with whether it counts as unstable (what ``--fail-if-unstable`` exits 1 on).

    Unstable: the measured motion grows (``kind`` "grows"), or it grew beyond what a fit measures
    ("nonlinear") where the linear model grows (``linear_model_stable`` False).
    """
    unstable = kind == GROWS or (kind == NONLINEAR and not linear_model_stable)
    return SimulationVerdict(kind=kind, text=text, departure=departure, linear_model_stable=linear_model_stable,
                             unstable=unstable)


def deviations(res) -> dict:
    """Deviation from trim of each non-rigid coordinate over the run [rad or fraction], name → (N,) array."""
    s, trim = res.states, res.trim
    return {
        "gamma": s[1] - trim[1],
        "u": s[0] / trim[0] - 1.0,
        "delta": s[3] - trim[3],
        "swing": (s[4] - trim[4]) - (s[2] - trim[2]),
    }


def departure(res) -> Departure | None:
    """The coordinate that went furthest beyond :data:`DEPARTURE_LIMIT` (relative to where it started), or None."""
    best, score = None, 1.0
    for name, dev in deviations(res).items():
        mag = np.abs(dev)
        if not mag.size or not np.all(np.isfinite(mag)) or mag.max() <= DEPARTURE_LIMIT:
            continue
        k = int(np.argmax(mag))
        growth = mag[k] / max(DEPARTURE_LIMIT, mag[0])
        if growth > score:
            best = Departure(state=name, value=float(dev[k]), time=float(res.time[k] * res.time_scale))
            score = growth
    return best


def _what(dep: Departure, unit: str) -> str:
    deg = math.degrees(dep.value)
    at = f"at t = {dep.time:.3g} {unit}"
    if dep.state == "gamma":
        return (f"the flight-path angle drifts beyond the linear range (γ reaches {deg:+.0f}° {at}): "
                f"a nonlinear {'climb' if dep.value > 0 else 'dive'}")
    if dep.state == "u":
        return (f"the speed drifts beyond the linear range (Δv/v reaches {100 * dep.value:+.0f} % {at}): "
                "a nonlinear speed change")
    if dep.state == "delta":
        return f"the load swings fore and aft beyond the linear range (θ − θe reaches {deg:+.0f}° {at})"
    return f"the load swings sideways beyond the linear range (λ − π − φ reaches {deg:+.0f}° {at})"


def _in_window(res) -> int:
    """Samples of the run up to the end of the longest fitted window."""
    end = max((f.window for f in res.fits.values()), default=0.0)
    return int(np.searchsorted(res.time, end, side="right"))


def _left_linear_range(res) -> bool:
    """A coordinate went beyond :data:`DEPARTURE_LIMIT` inside the fitted window."""
    n = _in_window(res)
    return any(np.max(np.abs(dev[:n])) > DEPARTURE_LIMIT for dev in deviations(res).values() if n)


def fmt_rate(z, unit) -> str:
    """An eigenvalue as ``+0.233 1/(v/g)`` or ``-0.5 ± 0.557i 1/(v/g)``; "—" for None."""
    if z is None:
        return "—"
    pair = f" ± {abs(z.imag):.4g}i" if z.imag else ""
    return f"{z.real:+.4g}{pair} {per(unit)}"


def judge(res) -> SimulationVerdict:
    """Withdraw the fits that are not eigenvalue measurements and say what the run showed.

    A subsystem's fit is withdrawn (:meth:`slingstab.rates.ModeFit.discard`) when the response
    left the linear range inside the fitted window and the fit disagrees with the linear
    prediction by more than :data:`AGREEMENT`.  A run that ended early (slack, a pole of the
    tether angles) is judged by what was measured before.

    Parameters
    ----------
    res : slingstab.simulation.SimulationResult
        Its fits are changed in place.
    """
    dep = departure(res)
    unit = res.time_unit
    stable_model = all(f.predicted.real < 0 for f in res.fits.values())
    if _left_linear_range(res):
        why = _what(dep, unit) if dep else "the response starts beyond the linear range"
        for f in res.fits.values():
            if f.measured is not None and not (f.relative_error <= AGREEMENT):
                f.discard(f"{why}; the fitted rate is not an eigenvalue")
    until = "" if res.stop is None else f" until {res.stop_reason}"
    then = "" if res.stop is None else f"; then {res.stop_reason}"
    growing = [f for f in res.fits.values() if f.measured is not None and f.measured.real > 0]
    if growing:
        z = max((f.measured for f in growing), key=lambda z: z.real) / res.time_scale
        return _verdict(GROWS, f"grows (unstable): measured {fmt_rate(z, unit)}{until}", dep, stable_model)
    head = res.fits[res.dominant]
    withdrawn = [f for f in res.fits.values() if f.discarded is not None]
    if withdrawn:  # the headline's own, else the other subsystem's
        f = head if head.discarded is not None else withdrawn[0]
        return _verdict(NONLINEAR, _nonlinear_text(res, f, stable_model) + then, dep, stable_model)
    if head.measured is not None:
        z = head.measured / res.time_scale
        text = f"decays (stable): measured {fmt_rate(z, unit)}"
        if not stable_model:  # the growing linear mode is not in this response (see the excitation warning)
            lam = complex(head.predicted.real) / res.time_scale
            text = (f"decays: measured {fmt_rate(z, unit)}; the linear model's {head.predicted_mode} grows here "
                    f"({fmt_rate(lam, unit)}) but this perturbation hardly excites it")
        return _verdict(DECAYS, text + then, dep, stable_model)
    if res.stop is not None and head.window == 0.0:
        text = f"no eigenvalue measured: {res.stop_reason}, before the measurement window"
        return _verdict(NONLINEAR, text, dep, stable_model)
    return _verdict(NO_MOTION, "no measurable motion", dep, stable_model)


def _nonlinear_text(res, head, stable_model) -> str:
    why = head.discarded.rsplit("; the fitted rate", 1)[0]
    if stable_model:
        return f"{why}, not an instability of the linear model (which is stable here)"
    grow = max(res.fits.values(), key=lambda f: f.predicted.real)
    lam = grow.predicted / res.time_scale
    return (f"{why}; the linear model's {grow.predicted_mode} grows here (Re λ = {fmt_rate(complex(lam.real), res.time_unit)}), "
            "but the fitted rate is not an eigenvalue: a smaller perturbation measures it")


def drift_text(drift: Drift, unit: str) -> str:
    """One line for the report of the flight-path drift (``unit`` the time unit, "v/g" or "s")."""
    return (f"flight-path drift (the neutral rigid motion, not a mode): γ − γe = "
            f"{math.degrees(drift.after_window):+.3g}° after the window, {math.degrees(drift.end):+.3g}° at "
            f"t = {drift.time:.4g} {unit} (dγ/dt = {drift.rate:+.3g} {per(unit, 'rad')})")


def flight_path_drift(res) -> Drift | None:
    """The flight-path drift of a run that excites the longitudinal set with the thrust along the path.

    None when the longitudinal set is not excited, when γ stays within :data:`DRIFT_FLOOR` of
    trim, when its linear model is unstable (its growing
    mode, not the drift, carries γ away) or when the thrust is fixed in inertial axes (τ̂ = ∞,
    where a leftover γ decays instead).
    """
    fit = res.fits.get("longitudinal")
    if fit is None or fit.predicted.real >= 0 or math.isinf(res.thrust_lag) or res.time.size < 2:
        return None
    gamma = res.states[1] - res.trim[1]
    k = max(0, int(np.searchsorted(res.time, fit.window, side="right")) - 1)
    if max(abs(gamma[k]), abs(gamma[-1])) < DRIFT_FLOOR:
        return None
    ts = res.time_scale
    rate = float(np.gradient(gamma[-3:], res.time[-3:])[-1]) / ts if res.time.size >= 3 else math.nan
    return Drift(state="gamma", after_window=float(gamma[k]), end=float(gamma[-1]), rate=rate,
                 time=float(res.time[-1] * ts))


#: A flight-path angle below this is round-off, no drift [rad] (a perturbation of 1e-4 leaves ~1e-4).
DRIFT_FLOOR = 1e-9
