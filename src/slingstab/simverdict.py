"""What a nonlinear run showed, in words and for JSON (no integration, no drawing).

A fitted exponent is a measurement of an eigenvalue only while the response
stays in the linear range.  A large perturbation at a linearly stable point
can carry the nonlinear model away for a reason the linear model does not
have: with the thrust fixed in flight-path axes a flight-path angle γ ≠ 0
drifts (γ̇ ∝ 1 − cos γ), the speed runs down, the load swings wide.  Then the
fit finds some "growth rate" that is no eigenvalue.  :func:`judge` withdraws
such fits and says what happened instead.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

#: Deviation [rad, or fraction of speed] beyond which the response has left the
#: linear range for good: five times the largest measurement window (0.02).
DEPARTURE_LIMIT = 0.1
#: A fit within this relative error |Δλ|/|λ| of the linear prediction is kept
#: whatever the amplitude (it still measures the mode).
AGREEMENT = 0.1

DECAYS, GROWS, NONLINEAR, NO_MOTION = "decays", "grows", "nonlinear", "no-motion"


@dataclass
class Departure:
    """The deviation from trim that left the linear range furthest.

    Attributes
    ----------
    state : str
        ``"gamma"``, ``"u"``, ``"delta"`` (θ − θe) or ``"swing"`` (λ − π − φ, the
        load's sideways swing relative to the heading; a heading change itself
        is a rigid motion).
    value : float
        Its largest deviation [rad, or fraction of speed for u] (signed).
    time : float
        When it was reached [user's time unit].
    """

    state: str
    value: float
    time: float


@dataclass
class Verdict:
    """What the run showed.

    Attributes
    ----------
    kind : str
        ``"decays"``, ``"grows"`` (a measured eigenvalue), ``"nonlinear"`` (the
        response left the linear range for another reason than a growing mode,
        or as the predicted growing mode but beyond what a fit can measure) or
        ``"no-motion"``.
    text : str
        One line for the user.
    departure : Departure or None
    linear_model_stable : bool
        Every excited subsystem's linear model is stable (nothing grows).
    """

    kind: str
    text: str
    departure: Departure | None
    linear_model_stable: bool

    @property
    def stable(self):
        """True (decays), False (grows) or None (no eigenvalue measured)."""
        return {DECAYS: True, GROWS: False}.get(self.kind)

    def as_dict(self) -> dict:
        d = None if self.departure is None else {"state": self.departure.state, "value": self.departure.value,
                                                   "time": self.departure.time}
        return {"kind": self.kind, "text": self.text, "departure": d,
                "linear_model_stable": self.linear_model_stable}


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
            best, score = Departure(name, float(dev[k]), float(res.time[k] * res.time_scale)), growth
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


def judge(res) -> Verdict:
    """Withdraw the fits that are not eigenvalue measurements and say what the run showed.

    A subsystem's fit is withdrawn (:meth:`slingstab.rates.ModeFit.discard`)
    when the response left the linear range (:func:`departure`) and the fit
    disagrees with the linear prediction by more than :data:`AGREEMENT`.

    Parameters
    ----------
    res : slingstab.simulation.SimulationResult
        Its fits are changed in place.
    """
    dep = departure(res)
    unit = res.time_unit
    stable_model = all(f.predicted.real < 0 for f in res.fits.values())
    if dep is not None:
        why = _what(dep, unit)
        for f in res.fits.values():
            err = f.relative_error
            if f.measured is not None and not (err <= AGREEMENT):
                f.discard(f"{why}; the fitted rate is not an eigenvalue")
    head = res.fits[res.dominant]
    if head.discarded is not None:
        if stable_model:
            text = f"{why}, not an instability of the linear model (which is stable here)"
        else:
            grow = max((f for f in res.fits.values()), key=lambda f: f.predicted.real)
            lam = grow.predicted / res.time_scale
            text = (f"{why}; the linear model's {grow.predicted_mode} grows here (Re λ = {lam.real:+.4g} 1/{unit}), "
                    "but the fitted rate is not an eigenvalue: a smaller perturbation measures it")
        if res.slack:
            text += f"; the tether then went slack (t = {res.slack_time * res.time_scale:.3g} {unit}), where the " \
                    "rigid-link model ends"
        return Verdict(NONLINEAR, text, dep, stable_model)
    if head.measured is None:
        return Verdict(NO_MOTION, "no measurable motion", dep, stable_model)
    if head.measured.real < 0:
        return Verdict(DECAYS, "decays (stable)", dep, stable_model)
    return Verdict(GROWS, "grows (unstable)", dep, stable_model)


def stable_in_simulation(res):
    """True if the measured dominant exponent decays, False if it grows, None without a measurement.

    Parameters
    ----------
    res : slingstab.simulation.SimulationResult
    """
    return res.verdict.stable if getattr(res, "verdict", None) is not None else (
        None if res.fit.measured is None else bool(res.fit.measured.real < 0))


def verdict_text(res) -> str:
    """One line saying what the run showed."""
    if getattr(res, "verdict", None) is not None:
        return res.verdict.text
    stable = stable_in_simulation(res)
    if stable is None:
        return "no measurable motion"
    return "decays (stable)" if stable else "grows (unstable)"
