"""Nonlinear time simulation that checks the linear stability predictions.

The first-principles model :func:`slingstab.nonlinear.rhs` (two point masses,
rigid tether, square-law drag, no linearization) is integrated with
:func:`slingstab.ode.solve_ivp` (DOP853; other methods by
:func:`scipy.integrate.solve_ivp`) from the trim state plus a small
perturbation.  The growth/decay rate and the frequency of the response are
then *measured* from the time history and set beside the dominant
eigenvalue of the linear subsystem the perturbation excites.

The measurement (matrix pencil on the odd part of a ± pair of runs) is in
:mod:`slingstab.rates`.

Units: everything is computed in the paper's units (helicopter mass M,
gravity g and trim speed v all 1; time unit v/g, length unit v²/g).  With
``dimensional=True`` durations, q and r are taken and rates, times and
lengths are reported in seconds, rad/s and metres via the scales of
:class:`slingstab.model.Nondimensional`.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from . import nonlinear, simverdict, stability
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
                x = float(value)
            except ValueError:
                raise InputError(f"--perturb {name}: {value.strip()!r} is not a number") from None
            if not math.isfinite(x):
                raise InputError(f"--perturb {name}: value must be finite (got {value.strip()})")
            if name in out:
                raise InputError(f"--perturb {name} given twice")
            out[name] = x
    return out



@dataclass
class SimulationResult:
    """Time histories (paper's units) and the measured-vs-predicted comparison.

    Arrays are sampled uniformly in time.  Angles in radians.  Use
    :attr:`time_scale` and :attr:`length_scale` (1 unless ``dimensional``) to
    convert: t [s] = ``time * time_scale``, lengths [m] = ``x * length_scale``,
    rates [1/s] = ``rate / time_scale``.

    Attributes
    ----------
    time : ndarray (N,)
        t in units of v/g.
    states : ndarray (7, N) or (9, N)
        ``[v, γ, φ, θ, λ, θ̇, λ̇]`` (v in units of the trim speed), then
        the thrust axes ``[γ_T, ψ_T]`` with a thrust lag.
    helicopter_position : ndarray (3, N)
        Helicopter position (x forward, y right, z down) in units of v²/g.
    load_position : ndarray (3, N)
        Load relative to the helicopter, same axes and units.
    tension : ndarray (N,)
        Tether tension in units of the helicopter weight M g.
    fits : dict[str, ModeFit]
        One entry per excited subsystem.
    dominant : str
        The subsystem whose fit is headlined (largest predicted real part
        among the excited ones).
    slack : bool
        The tension reached zero; the integration stopped there.
    stop_reason : str or None
        Why the integration ended before ``duration`` (slack or a limit of the
        model's coordinates), else None.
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
    slack: bool = False
    slack_time: float | None = None
    stop_reason: str | None = None
    dimensional: bool = False
    time_scale: float = 1.0
    length_scale: float = 1.0
    nfev: int = 0
    warnings: list = field(default_factory=list)
    verdict: object = None  # simverdict.Verdict: what the run showed
    thrust_lag: float = 0.0  # τ̂ [-]; > 0: states has the rows [γ_T, ψ_T] too

    # headline numbers, in the user's units ------------------------------
    @property
    def fit(self) -> ModeFit:
        return self.fits[self.dominant]

    @property
    def time_unit(self) -> str:
        return "s" if self.dimensional else "v/g"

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
        """Dominant linear eigenvalue of the excited subsystem [1/time unit]."""
        return self.fit.predicted / self.time_scale

    @property
    def tension_min(self) -> float:
        """Smallest tension over the run, in units of the load weight m g."""
        return float(self.tension.min() / self.load_weight)

    @property
    def tension_max(self) -> float:
        return float(self.tension.max() / self.load_weight)


def _predicted(params, subsystem, thrust_lag=0.0):
    lon, lat = stability.modes(*params, thrust_lag=thrust_lag)
    sub = lon if subsystem == "longitudinal" else lat
    modes = [m for m in sub.modes if not m.structural]
    return sub, modes


def _modal_coordinates(sub, x0):
    """Coefficients c of x0 = Σ c_k v_k over all modes (structural first)."""
    V = np.column_stack([m.shape for m in sub.modes])
    try:
        return np.linalg.solve(V, x0.astype(complex))
    except np.linalg.LinAlgError:
        return np.linalg.lstsq(V, x0.astype(complex), rcond=None)[0]


def _dominant_excitation(sub, x0):
    """Index (in the non-structural list), share and amplitude of the dominant mode in x0.

    The share is Σ|c| over the dominant mode (both members of a pair) over
    Σ|c| of all non-structural modes; the amplitude is the largest |angle|
    or |u| the dominant mode alone puts into the linear response at t = 0.
    """
    modes = [m for m in sub.modes if not m.structural]
    lam = np.array([m.eigenvalue for m in modes])
    k = max(range(len(lam)), key=lambda i: (lam[i].real, lam[i].imag))
    c = np.abs(_modal_coordinates(sub, x0)[1:])
    pair = [i for i in range(len(lam)) if np.isclose(lam[i], np.conj(lam[k])) or i == k]
    total = c.sum()
    share = float(c[pair].sum() / total) if total > 0 else 0.0
    angles = [i for i, s in enumerate(sub.states) if s not in ("q", "r")]
    amp = float(sum(c[i] * np.max(np.abs(modes[i].shape[angles])) for i in pair))
    return k, share, amp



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
            raise InputError(f"--{name} must be between {lo:g} and {hi:g} (got {tol:g})")
    if duration is not None:
        unit = "v/g" if time_scale == 1.0 else "s"
        lo, hi = MIN_DURATION * time_scale, MAX_DURATION * time_scale
        if not (math.isfinite(duration) and lo <= duration <= hi):
            raise InputError(f"--duration must be between {lo:.4g} and {hi:.4g} {unit} "
                             f"({MIN_DURATION:g} to {MAX_DURATION:g} times v/g) (got {duration:g})")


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


def _integrate(sys, y0, T, samples, *, method, rtol, atol, max_step, time_unit, unit_name):
    """solve_ivp of the extended state [minimal coordinates, helicopter position].

    DOP853 (the default) is :func:`slingstab.ode.solve_ivp`, a port of SciPy's
    that spares the import of :mod:`scipy.integrate`; the other methods are
    :func:`scipy.integrate.solve_ivp`'s.  Stops at tether slack (tension = 0),
    at the poles of the tether angles and at a near-zero speed.  Returns
    (t, Y, nfev, stop_reason, slack_time).
    """
    if method == "DOP853":
        from .ode import solve_ivp
    else:
        from scipy.integrate import solve_ivp

    calls = [0]
    n = y0.size  # 7 minimal coordinates, + [γ_T, ψ_T] with a thrust lag

    def f(t, y):
        calls[0] += 1
        if calls[0] > MAX_EVALUATIONS:
            raise InputError(f"the integration needed more than {MAX_EVALUATIONS:,} evaluations of the equations "
                             f"of motion; shorten --duration, loosen --rtol/--atol or use a smaller --perturb")
        return nonlinear.rhs(t, y[:n], sys, position=True)  # ... and the helicopter's velocity v e_t

    def slack(t, y):
        return nonlinear.tension(sys, y[:n])

    def pole(t, y):  # the tether angles' chart is singular with the load straight below/above
        return min(y[3] - _THETA_MARGIN, math.pi - _THETA_MARGIN - y[3])

    def stall(t, y):
        return y[0] - _MIN_SPEED

    for ev in (slack, pole, stall):
        ev.terminal, ev.direction = True, -1

    Y0 = np.concatenate([y0, np.zeros(3)])
    if slack(0.0, Y0) <= 0:
        return np.array([0.0]), Y0[:, None], 0, "tether slack at t = 0", 0.0
    t_eval = np.linspace(0.0, T, samples)
    kw = {"max_step": max_step} if max_step else {}
    if method != "DOP853":
        kw["method"] = method
    sol = solve_ivp(f, (0.0, T), Y0, t_eval=t_eval, rtol=rtol, atol=atol, events=(slack, pole, stall), **kw)
    stop, slack_time = None, None
    sol.t = np.asarray(sol.t, dtype=float)  # scipy returns a plain list when it fails before the first t_eval
    sol.y = np.asarray(sol.y, dtype=float).reshape(Y0.size, sol.t.size)
    if sol.status < 0:  # typically λ̇ blowing up with the load swinging over a pole of the tether angles
        stop = f"the integrator failed at t = {sol.t[-1] * time_unit:.4g} {unit_name} ({sol.message})" \
            if sol.t.size else f"the integrator failed ({sol.message})"
        if not sol.t.size:
            return np.array([0.0]), Y0[:, None], sol.nfev, stop, None
    elif sol.status == 1:
        if sol.t_events[0].size:
            slack_time = float(sol.t_events[0][0])
            stop = f"tether slack at t = {slack_time * time_unit:.4g} {unit_name}"
        elif sol.t_events[1].size:
            stop = "tether angle reached the pole of its coordinates (load straight below/above)"
        else:
            stop = "speed fell below 5 % of trim"
    return sol.t, sol.y, sol.nfev, stop, slack_time


def simulate_response(
    params,
    perturbation: dict,
    duration: float | None = None,
    method: str = "DOP853",
    rtol: float = 1e-10,
    atol: float = 1e-12,
    *,
    dimensional: bool = False,
    samples: int | None = None,
    max_step: float | None = None,
    measure_odd: bool = True,
    thrust_lag: float = 0.0,
) -> SimulationResult:
    """Integrate the nonlinear model from trim plus ``perturbation``.

    Parameters
    ----------
    params : model.Nondimensional or tuple
        (m̂, ℓ̂, D/W, b) and, for a ``Nondimensional``, the scales v/g [s]
        and v²/g [m].
    perturbation : dict
        Initial deviations from trim by name (see :data:`PERTURBATIONS`):
        u (fraction), gamma, phi, delta, epsilon (rad), q, r (rad per time
        unit: v/g, or seconds when ``dimensional``).  Empty: delta = 0.001.
    duration : float, optional
        Length of the run (time unit as above); default
        :func:`default_duration`.
    method, rtol, atol :
        Integration method and tolerances of ``solve_ivp``: DOP853 by
        :func:`slingstab.ode.solve_ivp`, the others by
        :func:`scipy.integrate.solve_ivp`.
    dimensional : bool
        Interpret ``duration``, q and r in seconds and report in SI.
    measure_odd : bool
        Also integrate from trim minus the perturbation and measure from
        half the difference of the two runs (cancels even-order nonlinear
        terms; the time histories returned are those of the + run).
    thrust_lag : float
        τ̂ = τ g / v [-] (paper's time unit v/g): the thrust axes lag the
        flight path, adding the states [γ_T, ψ_T] (issue 12; 0 = the
        paper, inf = thrust fixed in inertial axes).  They start aligned.
    samples : int, optional
        Number of uniform output samples (default: ``|λ| dt`` ≈ 0.2 for the
        fastest linear mode, 400 to 4000).

    Returns
    -------
    SimulationResult
    """
    m, ell, dw, b = _check_params(params[:4] if isinstance(params, tuple) else params.params)
    time_scale = float(getattr(params, "unit_time", 1.0)) if dimensional else 1.0
    length_scale = float(getattr(params, "unit_length", 1.0)) if dimensional else 1.0
    check_options(duration=duration, method=method, rtol=rtol, atol=atol, time_scale=time_scale)
    default_perturbation = not perturbation
    perturbation = dict(perturbation or {"delta": 1e-3})
    for name, x in perturbation.items():
        if name not in PERTURBATIONS:
            raise InputError(f"unknown perturbation {name!r}; use one of {', '.join(PERTURBATIONS)}")
        if not math.isfinite(float(x)):
            raise InputError(f"perturbation {name} must be finite (got {x})")

    tau = float(thrust_lag)
    if math.isnan(tau) or tau < 0:
        raise InputError(f"thrust lag must be >= 0 or inf (got {tau:g})")
    sys = nonlinear.SlungLoad.from_parameters(m, ell, dw, b, tau)
    trim = sys.trim_state()
    y0 = trim.copy()
    for name, x in perturbation.items():
        x = float(x)
        if name == "u":
            y0[0] = trim[0] * (1.0 + x)
        elif name in ("q", "r"):
            y0[_INDEX[name]] += x * time_scale  # rad/s -> rad per v/g
        else:
            y0[_INDEX[name]] += x
    if not (y0[0] > _MIN_SPEED and abs(y0[1]) < math.pi / 2 - 1e-3 and _THETA_MARGIN < y0[3] < math.pi - _THETA_MARGIN):
        raise InputError("the perturbed state is outside the model's range (need v > 0, |γ| < 90°, 0 < θ < 180°)")

    excited = sorted({PERTURBATIONS[n][1] for n, x in perturbation.items() if x != 0.0}) or ["longitudinal"]
    predicted = {}
    for sub_name in excited:
        sub, modes = _predicted((m, ell, dw, b), sub_name, tau)
        lin = np.array([perturbation.get(s, 0.0) * (time_scale if s in ("q", "r") else 1.0) for s in sub.states])
        k, share, amp = _dominant_excitation(sub, lin)
        predicted[sub_name] = ([md.eigenvalue for md in modes], modes[k], share, amp)

    all_lam = [z for lam, *_ in predicted.values() for z in lam]
    # the excited subsystem whose dominant mode grows fastest sets the window
    sub_mode = max(predicted.values(), key=lambda e: e[1].eigenvalue.real)
    limit = linear_range(sub_mode[1].eigenvalue)
    warnings = []
    if default_perturbation and 1e-3 > 0.1 * limit:
        # near a boundary: start well inside the (small) linear range
        scale = 0.1 * limit / 1e-3
        perturbation = {"delta": 0.1 * limit}
        y0 = trim.copy()
        y0[_INDEX["delta"]] += perturbation["delta"]
        predicted = {k: (lam, mode, share, amp * scale) for k, (lam, mode, share, amp) in predicted.items()}
        sub_mode = max(predicted.values(), key=lambda e: e[1].eigenvalue.real)
    size = max(abs(float(x)) for x in perturbation.values())
    if not default_perturbation and size > limit:
        warnings.append(f"the perturbation exceeds the linear range here (about {limit:.2g}, 5 % of the dominant "
                        f"|λ|); the measured rate may show nonlinear effects: try a perturbation below {0.1 * limit:.2g}")
    if duration is None:
        T = default_duration(sub_mode[1].eigenvalue, sub_mode[3], target=measurement_window(limit, size))
        if T > MAX_DURATION:  # the same bound as --duration: capped, and said so
            warnings.append(f"the default duration ({T * time_scale:.4g} {'s' if dimensional else 'v/g'}) "
                            f"exceeds the limit of {MAX_DURATION:g} v/g; capped at it")
            T = MAX_DURATION
    else:
        if not (math.isfinite(duration) and duration > 0):
            raise InputError(f"--duration must be a finite number > 0 (got {duration:g})")
        T = float(duration) / time_scale
    fastest = max(abs(z) for z in all_lam)
    if samples is None:
        samples = int(np.clip(math.ceil(5 * fastest * T), 400, 4000))  # |λ| dt ≈ 0.2

    kw = dict(method=method, rtol=rtol, atol=atol, max_step=max_step, time_unit=time_scale,
              unit_name="s" if dimensional else "v/g")
    t_eval, Y, nfev, stop, slack_time = _integrate(sys, y0, T, samples, **kw)
    nstate = y0.size
    is_slack = slack_time is not None
    if is_slack:
        warnings.append(f"tension reached zero ({stop}): the rigid-link model is not valid beyond this point; "
                        "integration stopped")
    elif stop:
        warnings.append(f"integration stopped early: {stop}")
    # the mirrored run (trim minus the perturbation) for the measurement
    mirror = None
    if measure_odd and t_eval.size >= 20:
        t_m, Y_m, nfev_m, _, _ = _integrate(sys, 2 * trim - y0, T, samples, **kw)
        nfev += nfev_m
        n = min(t_m.size, t_eval.size)
        if n >= 20:
            mirror = Y_m[:nstate, :n]
        else:
            warnings.append("the mirrored run stopped early; the measurement includes even-order nonlinear terms")

    states = Y[:nstate]
    heli = Y[nstate:]
    # load relative to the helicopter: ℓ e_r
    th, la = states[3], states[4]
    rel = ell * np.array([np.sin(th) * np.cos(la), np.sin(th) * np.sin(la), np.cos(th)])
    tension = np.array([nonlinear.tension(sys, states[:, i]) for i in range(states.shape[1])])

    fits = {}
    n = t_eval.size if mirror is None else mirror.shape[1]
    derivs = None
    if t_eval.size >= 20:  # ẏ at every sample, once for all subsystems
        derivs = (state_derivatives(states[:, :n], sys), None if mirror is None else state_derivatives(mirror, sys))
    for sub_name, (lam, mode, part, _) in predicted.items():
        if t_eval.size >= 20:
            measured, ident, resid, rms = measure(t_eval[:n], states[:, :n], sys, sub_name, mirror,
                                                  linear_limit=measurement_window(linear_range(mode.eigenvalue), size),
                                                  derivatives=derivs)
        else:
            measured, ident, resid, rms = None, [], math.nan, 0.0
        fits[sub_name] = ModeFit(
            subsystem=sub_name,
            measured=measured,
            predicted=complex(mode.eigenvalue.real, abs(mode.eigenvalue.imag)),
            predicted_mode=mode.name,
            identified=ident,
            predicted_all=upper_members(np.array(lam)),
            residual=resid,
            participation=part,
            signal_rms=rms,
        )
        if measured is None and t_eval.size >= 20:
            warnings.append(f"{sub_name}: no non-structural motion in the response (a rigid motion); "
                            "nothing to measure")
        elif part < 0.02:
            warnings.append(f"{sub_name}: the perturbation hardly excites the dominant mode ({mode.name}, "
                            f"share {part:.2g}); the measurement is of another mode")
        elif t_eval.size < 20:
            warnings.append(f"{sub_name}: too few samples before the run stopped to measure the response")
    dominant = max(fits, key=lambda k: fits[k].predicted.real)

    res = SimulationResult(
        params=(m, ell, dw, b), perturbation=perturbation, thrust_lag=tau, time=t_eval, states=states,
        helicopter_position=heli, load_position=rel, tension=tension, trim=trim,
        trim_tension=nonlinear.tension(sys, trim), load_weight=m * sys.gravity,
        fits=fits, dominant=dominant, duration=T, method=method, rtol=rtol, atol=atol,
        slack=is_slack, slack_time=slack_time, stop_reason=stop, dimensional=dimensional,
        time_scale=time_scale, length_scale=length_scale, nfev=nfev, warnings=warnings,
    )
    res.verdict = simverdict.judge(res)  # withdraws fits that are no eigenvalue measurements
    return res
