"""Nonlinear time simulation that checks the linear stability predictions.

The first-principles model :func:`slingstab.nonlinear.rhs` (two point masses,
rigid tether, square-law drag, no linearization) is integrated with
:func:`scipy.integrate.solve_ivp` from the trim state plus a small
perturbation.  The modes of each excited subsystem are *measured* from the
time history over a window chosen from its linear modes (:mod:`slingstab.rates`)
and set beside the linear eigenvalues; :mod:`slingstab.simverdict` says what
the run showed, :mod:`slingstab.simreport` prints it, :mod:`slingstab.timeplot`
draws it.

Units: everything is computed in the paper's units (helicopter mass M,
gravity g and trim speed v all 1; time unit v/g, length unit v²/g).  With a
``vehicle`` durations, q and r are taken and rates, times and lengths are
reported in seconds, rad/s and metres.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from . import nonlinear, simverdict, stability, units
from .errors import InputError
from .history import history_csv, history_table  # noqa: F401  (public names re-exported)
from .rates import (  # noqa: F401  (public names re-exported)
    ModeFit, default_duration, linear_range, matrix_pencil, measure, measurement_window, state_derivatives,
    upper_members,
)

#: Perturbation names, what they mean and which subsystem they excite.
PERTURBATIONS = {
    "u": ("fractional speed change Δv/v", "longitudinal"),
    "gamma": ("flight-path angle γ [rad]", "longitudinal"),
    "delta": ("tether polar angle θ - θe [rad]", "longitudinal"),
    "q": ("tether polar rate θ̇ [rad per time unit]", "longitudinal"),
    "phi": ("heading φ [rad]", "lateral"),
    "epsilon": ("tether azimuth λ - π [rad]", "lateral"),
    "r": ("tether azimuth rate λ̇ [rad per time unit]", "lateral"),
}
METHODS = ("DOP853", "RK45", "RK23", "Radau", "BDF", "LSODA")

# state index in nonlinear.STATE of each perturbation
_INDEX = {"u": 0, "gamma": 1, "phi": 2, "delta": 3, "epsilon": 4, "q": 5, "r": 6}

# validity limits of the minimal coordinates
_THETA_MARGIN = 1e-3  # rad from the poles of the tether sphere
_MIN_SPEED = 0.05  # fraction of the trim speed


def parse_perturbations(items) -> dict[str, float]:
    """``["delta=0.01", "u=0.005,phi=0.02"]`` -> ``{"delta": 0.01, "u": 0.005, "phi": 0.02}``.

    Raises
    ------
    InputError
        Unknown name, missing ``=``, a value that is not a finite number, or
        a name given twice.
    """
    out: dict[str, float] = {}
    for item in items or ():
        for part in str(item).split(","):
            part = part.strip()
            if not part:
                continue
            name, sep, value = part.partition("=")
            name = name.strip().lower()
            if not sep:
                raise InputError(f"--perturb expects NAME=VALUE (got {part!r}); names: {', '.join(PERTURBATIONS)}")
            if name not in PERTURBATIONS:
                raise InputError(f"unknown perturbation {name!r}; use one of {', '.join(PERTURBATIONS)}")
            try:
                x = units.parse_number(value)
            except ValueError as exc:
                raise InputError(f"--perturb {name}: {exc}") from None
            if name in out:
                raise InputError(f"--perturb {name} given twice")
            out[name] = x
    return out



@dataclass
class SimulationResult:
    """Time histories (paper's units) and the measured-vs-predicted comparison.

    Use :attr:`time_scale` and :attr:`length_scale` (1 without a ``vehicle``)
    to convert: t [s] = ``time * time_scale``, lengths [m] = ``x * length_scale``,
    rates [1/s] = ``rate / time_scale``.  :meth:`to_dict` is the document of
    ``slingstab simulate --json``, :meth:`text` its report, :meth:`plot` its figure.

    Attributes
    ----------
    params : tuple
        (m̂, ℓ̂, D/W, b).
    perturbation : dict
        The initial deviations used (q, r per time unit).
    time : ndarray (N,)
        t [v/g]: uniform over the measurement window, coarser after it.
    states : ndarray (7, N) or (9, N)
        ``[v, γ, φ, θ, λ, θ̇, λ̇]`` (v in trim speeds, angles [rad], rates per v/g), then the
        thrust axes ``[γ_T, ψ_T]`` with a thrust lag.
    helicopter_position : ndarray (3, N)
        Helicopter position (x forward, y right, z down) [v²/g].
    load_position : ndarray (3, N)
        Load relative to the helicopter, same axes [v²/g].
    tension : ndarray (N,)
        Tether tension [M g].
    fits : dict[str, ModeFit]
        One entry per excited subsystem.
    dominant : str
        The subsystem headlined (largest predicted real part among the excited ones).
    duration : float
        Requested length of the run [v/g].
    stop, stop_time :
        Why the run ended early (``"slack"``, ``"pole"``, ``"stall"``, ``"failed"``, ``"work"``) and when
        [v/g]; None when it ran its full length.
    drift : slingstab.schemas.Drift or None
        The flight-path drift along the neutral rigid motion (:func:`slingstab.simverdict.flight_path_drift`).
    verdict : slingstab.schemas.SimulationVerdict
        What the run showed (:func:`slingstab.simverdict.judge`): ``.kind``, ``.text``, ``.stable``,
        ``.unstable``, ``.departure``.
    """

    params: tuple
    perturbation: dict
    time: np.ndarray
    states: np.ndarray
    helicopter_position: np.ndarray
    load_position: np.ndarray
    tension: np.ndarray
    trim: np.ndarray
    trim_tension: float
    load_weight: float
    fits: dict
    dominant: str
    duration: float
    method: str
    rtol: float
    atol: float
    stop: str | None = None
    stop_time: float | None = None
    vehicle: object = None  # slingstab.vehicle.Vehicle of dimensional inputs
    scales: object = None  # its slingstab.scaling.Nondimensional (v/g [s], v²/g [m])
    nfev: int = 0
    warnings: list = field(default_factory=list)
    thrust_lag: float = 0.0  # τ̂ [-]; > 0: states has the rows [γ_T, ψ_T] too
    drift: object = None
    verdict: object = None

    @property
    def dimensional(self) -> bool:
        """Times in seconds and lengths in metres (dimensional inputs)."""
        return self.vehicle is not None

    @property
    def time_scale(self) -> float:
        """Seconds per v/g with dimensional inputs, else 1 [s]."""
        return self.scales.unit_time if self.scales is not None else 1.0

    @property
    def length_scale(self) -> float:
        """Metres per v²/g with dimensional inputs, else 1 [m]."""
        return self.scales.unit_length if self.scales is not None else 1.0

    @property
    def time_unit(self) -> str:
        """The unit of every time and rate reported: ``"s"`` or ``"v/g"``."""
        return "s" if self.dimensional else "v/g"

    @property
    def slack(self) -> bool:
        """The tension reached zero; the run stopped there."""
        return self.stop == "slack"

    @property
    def slack_time(self) -> float | None:
        """When the tether went slack [v/g], or None."""
        return self.stop_time if self.slack else None

    @property
    def stop_reason(self) -> str | None:
        """Why the run ended before ``duration``, in words (user's time unit), or None."""
        return None if self.stop is None else stop_text(self.stop, self.stop_time * self.time_scale, self.time_unit)

    @property
    def fit(self) -> ModeFit:
        """The headlined subsystem's fit."""
        return self.fits[self.dominant]

    @property
    def measured_rate(self) -> float:
        """Measured growth (> 0) or decay (< 0) rate [1/time unit]; NaN if none."""
        m = self.fit.measured
        return math.nan if m is None else m.real / self.time_scale

    @property
    def measured_frequency(self) -> float:
        """Measured oscillation frequency [rad/time unit]; 0 for a real mode, NaN if none."""
        m = self.fit.measured
        return math.nan if m is None else abs(m.imag) / self.time_scale

    @property
    def predicted_eigenvalue(self) -> complex:
        """Dominant linear eigenvalue of the headlined subsystem [1/time unit]."""
        return self.fit.predicted / self.time_scale

    @property
    def tension_min(self) -> float:
        """Smallest tension over the run [m g]."""
        return float(self.tension.min() / self.load_weight)

    @property
    def tension_max(self) -> float:
        """Largest tension over the run [m g]."""
        return float(self.tension.max() / self.load_weight)

    def to_dict(self, files=()) -> dict:
        """The document of ``slingstab simulate --json`` (``files``: the paths it wrote)."""
        import json

        return json.loads(self.document(files).dump())

    def document(self, files=()):
        """:meth:`to_dict` as its :class:`slingstab.schemas.SimulateDocument`."""
        from . import simreport

        return simreport.document(self, files)

    def text(self) -> str:
        """The report ``slingstab simulate`` prints on stderr."""
        from . import simreport

        return simreport.text(self)

    def plot(self, title=None):
        """The time histories as a :class:`matplotlib.figure.Figure` (see :func:`slingstab.timeplot.response_figure`)."""
        from . import timeplot

        return timeplot.response_figure(self, title)


@dataclass
class Prediction:
    """What the linear model expects of one excited subsystem (paper's time unit v/g).

    Attributes
    ----------
    modes : list of stability.Mode
        The non-structural modes.
    dominant : stability.Mode
        The one with the largest real part.
    share : float
        Share of the linear initial condition in the dominant mode (both members of a pair),
        Σ|c| over it / Σ|c| over the non-structural modes [-].
    amplitude : float
        Largest ``|angle|`` [rad] or ``|u|`` the dominant mode alone puts into the response at t = 0.
    """

    modes: list
    dominant: object
    share: float
    amplitude: float

    @property
    def eigenvalues(self) -> list:
        """Every non-structural eigenvalue [1/(v/g)]."""
        return [m.eigenvalue for m in self.modes]

    @property
    def named(self) -> list:
        """(eigenvalue, name) of every non-structural mode, for matching identified exponents."""
        return [(m.eigenvalue, m.name) for m in self.modes]


def predict(params, subsystem, perturbation, thrust_lag=0.0, time_scale=1.0) -> Prediction:
    """The linear modes of ``subsystem`` and how much of the dominant one ``perturbation`` excites.

    Parameters
    ----------
    params : tuple
        (m̂, ℓ̂, D/W, b).
    subsystem : str
        ``"longitudinal"`` or ``"lateral"``.
    perturbation : dict
        Initial deviations by name (:data:`PERTURBATIONS`; q, r per time unit).
    thrust_lag : float
        τ̂ [-].
    time_scale : float
        Seconds per v/g when q and r are per second, else 1 [s].
    """
    lon, lat = stability.modes(*params, thrust_lag=thrust_lag)
    sub = lon if subsystem == "longitudinal" else lat
    modes = [m for m in sub.modes if not m.structural]
    x0 = np.array([perturbation.get(s, 0.0) * (time_scale if s in ("q", "r") else 1.0) for s in sub.states])
    V = np.column_stack([m.shape for m in sub.modes])  # structural mode first
    c = np.abs(np.linalg.lstsq(V, x0.astype(complex), rcond=None)[0][1:])
    lam = np.array([m.eigenvalue for m in modes])
    k = max(range(len(lam)), key=lambda i: (lam[i].real, lam[i].imag))
    pair = [i for i in range(len(lam)) if i == k or np.isclose(lam[i], np.conj(lam[k]))]
    share = float(c[pair].sum() / c.sum()) if c.sum() > 0 else 0.0
    angles = [i for i, s in enumerate(sub.states) if s not in ("q", "r")]
    amplitude = float(sum(c[i] * np.max(np.abs(modes[i].shape[angles])) for i in pair))
    return Prediction(modes, modes[k], share, amplitude)

#: Accepted integrator tolerances (scipy raises rtol below 100 ulps itself; tighter atol only stalls).
RTOL_RANGE = (1e-13, 1e-2)
ATOL_RANGE = (1e-20, 1e-2)
#: Longest run, in the paper's time unit v/g (at 100 kt, v/g ≈ 5.2 s: about 14 hours).
MAX_DURATION = 1e4
#: Shortest run [v/g]: the matrix pencil needs some motion to measure.
MIN_DURATION = 1e-3
#: Right-hand-side evaluations after which a run is refused: bounds stiff or ill-posed runs to
#: seconds (~0.2 ms each on a loaded machine); runs in the paper's range need about 1 000.
MAX_EVALUATIONS = 100_000


def check_options(*, duration=None, method="DOP853", rtol=1e-10, atol=1e-12, time_scale=1.0):
    """Refuse integration options outside their stated bounds, before anything runs.

    Parameters
    ----------
    duration : float or None
        Run length [v/g, or s when ``time_scale`` is v/g in s].
    time_scale : float
        Seconds per paper time unit v/g [s] (1 for nondimensional input).
    """
    if method not in METHODS:
        raise InputError(f"unknown integration method {method!r}; use one of {', '.join(METHODS)}")
    for name, tol, (lo, hi) in (("rtol", rtol, RTOL_RANGE), ("atol", atol, ATOL_RANGE)):
        if not (math.isfinite(tol) and lo <= tol <= hi):
            raise InputError(f"--{name} must be between {lo:g} and {hi:g} (got {units.shown(tol)})")
    if duration is not None:
        unit = "v/g" if time_scale == 1.0 else "s"
        lo, hi = MIN_DURATION * time_scale, MAX_DURATION * time_scale
        if not (math.isfinite(duration) and lo <= duration <= hi):
            raise InputError(f"--duration must be between {lo:.4g} and {hi:.4g} {unit} "
                             f"({MIN_DURATION:g} to {MAX_DURATION:g} times v/g) (got {units.shown(duration)})")


def _check_params(params):
    m, ell, dw, b = (float(x) for x in params)
    for name, x in (("mass ratio", m), ("length", ell), ("ballistic ratio", b)):
        if not (math.isfinite(x) and x > 0):
            raise InputError(f"{name} must be a finite number > 0 (got {x:g})")
    if not math.isfinite(dw) or dw < 0:
        raise InputError(f"D/W must be a finite number >= 0 (got {dw:g})")
    if dw == 0:
        raise InputError(
            "D/W = 0 puts the trimmed load straight below the helicopter, where the simulation's spherical "
            "tether angles are singular; use a small D/W such as 0.01 (Case II is neutrally stable)"
        )
    return m, ell, dw, b


@dataclass
class Run:
    """One integration: samples, work and why it ended (paper's units).

    Attributes
    ----------
    time : ndarray (N,)
        [v/g].
    y : ndarray (n + 3, N)
        Minimal coordinates (+ lag states), then the helicopter position [v²/g].
    nfev : int
        Evaluations of the equations of motion.
    stop : str or None
        ``"slack"``, ``"pole"``, ``"stall"``, ``"failed"`` (the integrator gave up) or ``"work"``
        (:data:`MAX_EVALUATIONS` used up after the measurement window) when the run ended early.
    stop_time : float or None
        When [v/g].
    message : str
        The integrator's message when it failed.
    """

    time: np.ndarray
    y: np.ndarray
    nfev: int
    stop: str | None = None
    stop_time: float | None = None
    message: str = ""


def _events(sys):
    """The terminal events of a run: tether slack (tension 0), a pole of the tether angles, a stall."""

    def slack(t, y):
        return nonlinear.tension(sys, y[:-3])

    def pole(t, y):  # the tether angles' chart is singular with the load straight below/above
        return min(y[3] - _THETA_MARGIN, math.pi - _THETA_MARGIN - y[3])

    def stall(t, y):
        return y[0] - _MIN_SPEED

    for ev in (slack, pole, stall):
        ev.terminal, ev.direction = True, -1
    return slack, pole, stall


class _OutOfWork(Exception):
    """The integration used up :data:`MAX_EVALUATIONS`."""


def integrate(sys, y0, t_eval, *, needed=None, method="DOP853", rtol=1e-10, atol=1e-12, max_step=None) -> Run:
    """:func:`scipy.integrate.solve_ivp` of [minimal coordinates, helicopter position] from ``y0``.

    Parameters
    ----------
    sys : slingstab.nonlinear.SlungLoad
    y0 : ndarray (7 or 9,)
        Initial minimal coordinates (+ lag states); the helicopter starts at the origin.
    t_eval : ndarray
        Output times [v/g], increasing from 0; the run ends at the last.
    needed : int, optional
        The first ``needed`` samples (the measurement window; default all) must be reached
        within :data:`MAX_EVALUATIONS`, else the run is refused; after them a run that uses up
        the evaluations ends there (stop ``"work"``).

    Stops at tether slack, at the poles of the tether angles and at a near-zero speed
    (terminal events of :func:`_events`).
    """
    calls = [0]
    n = y0.size

    def f(t, y):
        calls[0] += 1
        if calls[0] > MAX_EVALUATIONS:
            raise _OutOfWork
        return nonlinear.rhs(t, y[:n], sys, position=True)  # ... and the helicopter's velocity v e_t

    Y0 = np.concatenate([y0, np.zeros(3)])
    if _events(sys)[0](0.0, Y0) <= 0:
        return Run(np.array([0.0]), Y0[:, None], 0, "slack", 0.0)
    needed = t_eval.size if needed is None else needed
    kw = dict(method=method, rtol=rtol, atol=atol, events=_events(sys), **({"max_step": max_step} if max_step else {}))
    try:
        run = _solve(f, t_eval[:needed], Y0, kw)
    except _OutOfWork:
        raise InputError(f"the integration needed more than {MAX_EVALUATIONS:,} evaluations of the equations "
                         f"of motion; shorten --duration, loosen --rtol/--atol or use a smaller --perturb") from None
    if needed < t_eval.size and run.stop is None:
        run = _run_on(f, t_eval[needed - 1:], run, kw)
    run.nfev = min(calls[0], MAX_EVALUATIONS)
    return run


def _run_on(f, t_eval, run, kw) -> Run:
    """``run`` continued through ``t_eval`` (its first time is the run's last) in tenths, until it
    stops or the evaluations run out (stop ``"work"`` where the last tenth completed)."""
    for piece in np.array_split(t_eval, 10):
        if piece.size < 2:
            continue
        try:
            more = _solve(f, np.concatenate([run.time[-1:], piece]) if piece[0] > run.time[-1] else piece,
                          run.y[:, -1], kw)
        except _OutOfWork:
            return Run(run.time, run.y, 0, "work", float(run.time[-1]))
        run = Run(np.concatenate([run.time, more.time[1:]]), np.hstack([run.y, more.y[:, 1:]]), 0,
                  more.stop, more.stop_time, more.message)
        if run.stop is not None:
            break
    return run


def _solve(f, t_eval, Y0, kw) -> Run:
    """One solve_ivp call from ``Y0`` at ``t_eval[0]`` through ``t_eval``."""
    from scipy.integrate import solve_ivp

    sol = solve_ivp(f, (float(t_eval[0]), float(t_eval[-1])), Y0, t_eval=t_eval, **kw)
    t = np.asarray(sol.t, dtype=float)  # a plain list when it fails before the first t_eval
    y = np.asarray(sol.y, dtype=float).reshape(Y0.size, t.size)
    if not t.size:
        t, y = np.array([t_eval[0]]), Y0[:, None]
    if sol.status < 0:  # typically λ̇ blowing up with the load swinging over a pole of the tether angles
        return Run(t, y, sol.nfev, "failed", float(t[-1]), sol.message)
    if sol.status == 1:
        kind = next(k for k, te in zip(STOPS, sol.t_events) if te.size)
        return Run(t, y, sol.nfev, kind, float(sol.t_events[STOPS.index(kind)][0]))
    return Run(t, y, sol.nfev)


#: The reasons a run ends early, in the order of :func:`_events` ("failed": the integrator gave up).
STOPS = ("slack", "pole", "stall")


def stop_text(kind, time, unit) -> str:
    """Why a run ended early, as the end of "... until ..." (``time`` in ``unit``)."""
    at = f"at t = {time:.4g} {unit}"
    return {
        "slack": f"the tether went slack {at}",
        "pole": f"the tether reached the pole of its angles (load straight below or above) {at}",
        "stall": f"the speed fell below {100 * _MIN_SPEED:g} % of trim {at}",
        "work": f"the integration used up its {MAX_EVALUATIONS:,} evaluations {at}",
    }.get(kind, f"the integrator failed {at}")


def initial_state(sys, perturbation, time_scale=1.0):
    """Trim plus ``perturbation`` (u a fraction of speed, angles [rad], q, r [rad per time unit]).

    Raises
    ------
    InputError
        The perturbed state is outside the model's range.
    """
    trim = sys.trim_state()
    y0 = trim.copy()
    for name, x in perturbation.items():
        if name == "u":
            y0[0] = trim[0] * (1.0 + x)
        else:
            y0[_INDEX[name]] += x * (time_scale if name in ("q", "r") else 1.0)  # rad/s -> rad per v/g
    if not (y0[0] > _MIN_SPEED and abs(y0[1]) < math.pi / 2 - 1e-3 and _THETA_MARGIN < y0[3] < math.pi - _THETA_MARGIN):
        raise InputError("the perturbed state is outside the model's range (need v > 0, |γ| < 90°, 0 < θ < 180°)")
    return y0


def excited(perturbation) -> list:
    """The subsystems the perturbation excites (longitudinal when nothing is perturbed)."""
    return sorted({PERTURBATIONS[n][1] for n, x in perturbation.items() if x != 0.0}) or ["longitudinal"]


def _start(params, tau, perturb, time_scale):
    """(system, perturbation, initial state, predictions, warnings); the default perturbation is kept
    inside the linear range, which is small near a static boundary."""
    sys = nonlinear.SlungLoad.from_parameters(*params, tau)
    perturbation = dict(perturb or {"delta": DEFAULT_PERTURBATION})
    for name, x in perturbation.items():
        if name not in PERTURBATIONS:
            raise InputError(f"unknown perturbation {name!r}; use one of {', '.join(PERTURBATIONS)}")
        if not math.isfinite(float(x)):
            raise InputError(f"perturbation {name} must be finite (got {x})")
    perturbation = {k: float(x) for k, x in perturbation.items()}
    y0 = initial_state(sys, perturbation, time_scale)

    def predictions():
        return {sub: predict(params, sub, perturbation, tau, time_scale) for sub in excited(perturbation)}

    predicted = predictions()
    limit = linear_range(_headline(predicted).dominant.eigenvalue)
    warnings = []
    if not perturb and DEFAULT_PERTURBATION > 0.1 * limit:
        perturbation = {"delta": 0.1 * limit}
        y0, predicted = initial_state(sys, perturbation), predictions()
    size = max(abs(x) for x in perturbation.values())
    if perturb and size > limit:
        warnings.append(f"the perturbation exceeds the linear range here (about {limit:.2g}, 5 % of the dominant "
                        f"|λ|); the measured rate may show nonlinear effects: try a perturbation below {0.1 * limit:.2g}")
    return sys, perturbation, y0, predicted, warnings


#: Perturbation when none is given: delta [rad] (less near a static boundary, see :func:`simulate_response`).
DEFAULT_PERTURBATION = 1e-3


def _headline(predicted):
    """The excited subsystem's prediction whose dominant mode grows fastest."""
    return max(predicted.values(), key=lambda p: p.dominant.eigenvalue.real)


def _windows(predicted, perturbation, duration, time_scale, warnings):
    """Measurement window of each excited subsystem and the run's length [v/g].

    Each window follows that subsystem's dominant linear mode (:func:`default_duration`); a
    ``duration`` [time unit] longer than the windows runs on after them, a shorter one cuts them.
    """
    size = max(abs(x) for x in perturbation.values())
    windows = {}
    for sub, p in predicted.items():
        lam = p.dominant.eigenvalue
        windows[sub] = default_duration(lam, p.amplitude, target=measurement_window(linear_range(lam), size))
    T = max(windows.values())
    if duration is None and T > MAX_DURATION:  # the same bound as --duration: capped, and said so
        unit = "v/g" if time_scale == 1.0 else "s"
        warnings.append(f"the default duration ({T * time_scale:.4g} {unit}) exceeds the limit of "
                        f"{MAX_DURATION:g} v/g; capped at it")
    T = min(T, MAX_DURATION) if duration is None else float(duration) / time_scale
    return {sub: min(w, T) for sub, w in windows.items()}, T


def time_grid(duration, window, fastest, samples=None):
    """Output times [v/g]: uniform over the measurement ``window``, growing apart after it.

    ``samples`` in the window (default ``|λ| dt`` ≈ 0.2 for the ``fastest`` linear mode, 400 to 4000);
    after it up to as many again (at most 4000), spaced geometrically so that what follows the
    window is seen as finely as the window and a long run's end more coarsely.
    Returns (times, samples in the window).
    """
    n = samples or int(np.clip(math.ceil(5 * fastest * window), 400, 4000))
    t = np.linspace(0.0, window, n)
    rest = duration - window
    if rest > 1e-12 * duration:
        m = int(np.clip(math.ceil(5 * fastest * rest), 2, 4000))
        t = np.concatenate([t, np.geomspace(window, duration, m + 1)[1:]])
    return t, n


def simulate_response(
    mass_ratio, length, drag_weight, ballistic_ratio=1.0, thrust_lag=0.0, *, perturb=None, duration=None,
    method="DOP853", rtol=1e-10, atol=1e-12, vehicle=None, samples=None, max_step=None, measure_odd=True,
) -> SimulationResult:
    """Integrate the nonlinear model from trim plus a perturbation; measure its modes against the linear ones.

    Parameters
    ----------
    mass_ratio, length, drag_weight, ballistic_ratio : float
        m̂, ℓ̂ [v²/g], D/W, b [-].
    thrust_lag : float
        τ̂ = τ g/v [-]: 0 the paper's thrust law, inf thrust fixed in inertial axes; the thrust
        axes [γ_T, ψ_T] start aligned with the flight path.
    perturb : dict, optional
        Initial deviations from trim by name (:data:`PERTURBATIONS`): u [fraction of speed], gamma,
        phi, delta, epsilon [rad], q, r [rad per time unit].  Default delta = 0.001 (less near a
        static boundary, where the linear range is small).
    duration : float, optional
        Length of the run [time unit]; default: the measurement windows, chosen from the linear
        modes (:func:`default_duration`).  A longer run is measured over the same windows.
    method, rtol, atol :
        :func:`scipy.integrate.solve_ivp`'s method and tolerances.
    vehicle : slingstab.vehicle.Vehicle, optional
        Dimensional inputs: times, q and r in seconds, lengths in metres (its v/g and v²/g).
    samples : int, optional
        Output samples over the measurement window (default: see :func:`time_grid`).
    max_step : float, optional
        Largest integration step [v/g].
    measure_odd : bool
        Also integrate from trim minus the perturbation over the window and measure half the
        difference (cancels even-order nonlinear terms); the history is that of the + run.

    Returns
    -------
    SimulationResult
        Its ``verdict`` says what the run showed, its ``drift`` the flight-path drift.

    Examples
    --------
    >>> res = simulate_response(0.5, 2.0, 1.0, perturb={"delta": 0.01})
    >>> res.verdict.kind, round(res.fit.measured.real, 2)
    ('decays', -0.5)
    """
    params = _check_params((mass_ratio, length, drag_weight, ballistic_ratio))
    scales = vehicle.nondimensional() if vehicle is not None else None
    time_scale, length_scale = (scales.unit_time, scales.unit_length) if scales else (1.0, 1.0)
    check_options(duration=duration, method=method, rtol=rtol, atol=atol, time_scale=time_scale)
    tau = float(thrust_lag)
    if math.isnan(tau) or tau < 0:
        raise InputError(f"thrust lag must be >= 0 or inf (got {tau:g})")
    sys, perturbation, y0, predicted, warnings = _start(params, tau, perturb, time_scale)
    windows, T = _windows(predicted, perturbation, duration, time_scale, warnings)
    fastest = max(abs(z) for p in predicted.values() for z in p.eigenvalues)
    t_eval, n_fit = time_grid(T, max(windows.values()), fastest, samples)
    kw = dict(method=method, rtol=rtol, atol=atol, max_step=max_step)
    run = integrate(sys, y0, t_eval, needed=n_fit, **kw)
    mirror = integrate(sys, 2 * sys.trim_state() - y0, t_eval[:n_fit], **kw) if measure_odd else None
    fits = _fits(sys, run, mirror, predicted, windows, perturbation, warnings)
    states = run.y[:y0.size]
    th, la = states[3], states[4]
    res = SimulationResult(
        params=params, perturbation=perturbation, thrust_lag=tau, time=run.time, states=states,
        helicopter_position=run.y[y0.size:], tension=np.array([nonlinear.tension(sys, y) for y in states.T]),
        load_position=params[1] * np.array([np.sin(th) * np.cos(la), np.sin(th) * np.sin(la), np.cos(th)]),
        trim=sys.trim_state(), trim_tension=nonlinear.tension(sys, sys.trim_state()), load_weight=params[0],
        fits=fits, dominant=max(fits, key=lambda k: fits[k].predicted.real), duration=T, method=method,
        rtol=rtol, atol=atol, stop=run.stop, stop_time=run.stop_time, vehicle=vehicle, scales=scales,
        nfev=run.nfev + (mirror.nfev if mirror else 0), warnings=warnings,
    )
    if run.stop:
        warnings.append(_stop_warning(res, run))
    res.drift = simverdict.flight_path_drift(res)
    res.verdict = simverdict.judge(res)  # withdraws fits that are no eigenvalue measurements
    return res


def _stop_warning(res, run):
    where = stop_text(run.stop, run.stop_time * res.time_scale, res.time_unit)
    if run.stop == "slack":
        return f"{where}: the rigid-link model is not valid beyond this point; integration stopped"
    return f"integration stopped early: {where}" + (f" ({run.message})" if run.message else "")


def _fits(sys, run, mirror, predicted, windows, perturbation, warnings):
    """A :class:`ModeFit` per excited subsystem, each measured over its own window (and before any stop)."""
    n = int(np.searchsorted(run.time, max(windows.values()) * (1 + 1e-12), side="right"))
    if mirror is not None and mirror.time.size >= 20:
        n = min(n, mirror.time.size)
    states = run.y[: run.y.shape[0] - 3, :n]
    mirrored = None if mirror is None or mirror.time.size < 20 else mirror.y[: states.shape[0], :n]
    derivs = (state_derivatives(states, sys), None if mirrored is None else state_derivatives(mirrored, sys))
    size = max(abs(x) for x in perturbation.values())
    fits = {}
    for sub, p in predicted.items():
        lam = p.dominant.eigenvalue
        k = min(n, int(np.searchsorted(run.time, windows[sub] * (1 + 1e-12), side="right")))
        measured, roots, resid, rms, used = (None, [], math.nan, 0.0, 0)
        if k >= 20:
            measured, roots, resid, rms, used = measure(
                run.time[:k], states[:, :k], sys, sub, None if mirrored is None else mirrored[:, :k],
                linear_limit=measurement_window(linear_range(lam), size),
                derivatives=(derivs[0][:, :k], None if mirrored is None else derivs[1][:, :k]), modes=p.named,
                min_time=1.0 / abs(lam.real) if lam.real else 0.0)
        fits[sub] = ModeFit(
            subsystem=sub, measured=measured, predicted=complex(lam.real, abs(lam.imag)),
            predicted_mode=p.dominant.name, identified=roots, predicted_all=upper_members(np.array(p.eigenvalues)),
            residual=resid, participation=p.share, signal_rms=rms, window=float(run.time[used - 1]) if used else 0.0,
        )
        if k < 20:
            warnings.append(f"{sub}: too few samples before the run stopped to measure the response")
        elif measured is None:
            warnings.append(f"{sub}: no non-structural motion in the response (a rigid motion); nothing to measure")
        elif p.share < 0.02:
            warnings.append(f"{sub}: the perturbation hardly excites the dominant mode ({p.dominant.name}, "
                            f"share {p.share:.2g}); the measurement is of another mode")
    if mirror is not None and mirrored is None:
        warnings.append("the mirrored run stopped early; the measurement includes even-order nonlinear terms")
    return fits
