"""DOP853 initial-value solver with events and sampled output, without ``scipy.integrate``.

Why this module exists
----------------------
``slingstab simulate`` integrates the nonlinear model with the explicit
Runge-Kutta method DOP853.  Importing :mod:`scipy.integrate` for it costs
about half a second before the first step (it imports scipy.special,
scipy.optimize, scipy.sparse and the f2py wrappers of its other solvers),
more than the integration itself.  This module is a faithful port of what
``scipy.integrate.solve_ivp(fun, t_span, y0, method="DOP853", t_eval=...,
events=..., rtol=..., atol=..., max_step=...)`` does, so that the default
method needs numpy only; the other methods still go to scipy
(:func:`slingstab.simulation._integrate`).

It reproduces SciPy's algorithm operation by operation: the Butcher tableau,
the 5th/3rd-order combined error estimator and the 7th-order dense output of
:mod:`slingstab.dop853_coefficients`, the initial step of Hairer, Nørsett &
Wanner (II.4), the step-size control (safety factor 0.9, factor limits 0.2 and
10, exponent -1/8, no increase right after a rejected step), event detection
by a sign change over a step and location by Brent's method on the dense
output (tolerances 4 ε, like SciPy), terminal events, and ``t_eval`` sampled
from the dense output.  The step sequence, ``nfev`` and event times are
therefore those of SciPy (the test suite compares them).

Only what slingstab uses is supported: real states, a forward or backward
``t_span``, ``t_eval`` (or the step points), events with the attributes
``terminal`` and ``direction``, scalar or per-component ``atol``.

References
----------
.. [1] E. Hairer, S. P. Nørsett, G. Wanner, *Solving Ordinary Differential
   Equations I: Nonstiff Problems*, 2nd ed., Springer 1993, Sec. II.4
   (initial step), II.5 (DOP853, dense output), II.6 (event location).
.. [2] SciPy, ``scipy.integrate.solve_ivp`` and ``scipy.integrate.DOP853``
   (``scipy/integrate/_ivp/ivp.py``, ``rk.py``, ``common.py``, ``base.py``),
   BSD 3-Clause licence; see :mod:`slingstab.dop853_coefficients`.
.. [3] R. P. Brent, *Algorithms for Minimization Without Derivatives*,
   Prentice-Hall 1973, Ch. 4 (the root finder :func:`brentq`).
"""
from __future__ import annotations

import warnings
from dataclasses import dataclass, field

import numpy as np

from . import dop853_coefficients as _dop

EPS = float(np.finfo(float).eps)
SAFETY = 0.9  # multiplies the asymptotically optimal step
MIN_FACTOR = 0.2  # smallest step decrease in one go
MAX_FACTOR = 10.0  # largest step increase in one go
ERROR_EXPONENT = -1.0 / 8.0  # -1 / (error estimator order 7 + 1)

MESSAGES = {0: "The solver successfully reached the end of the integration interval.",
            1: "A termination event occurred."}
TOO_SMALL_STEP = "Required step size is less than spacing between numbers."

_N = _dop.N_STAGES
_A = _dop.A[:_N, :_N]
_B = _dop.B
_C = _dop.C[:_N]
_E3 = _dop.E3
_E5 = _dop.E5
_D = _dop.D
_A_EXTRA = _dop.A[_N + 1:]
_C_EXTRA = _dop.C[_N + 1:]


@dataclass
class OdeResult:
    """What :func:`solve_ivp` returns (the fields of SciPy's result that slingstab reads).

    Attributes
    ----------
    t : ndarray (N,)
        Output times [time unit of ``fun``].
    y : ndarray (n, N)
        States at ``t``.
    t_events, y_events : list of ndarray or None
        Times and states of each event function's zeros.
    nfev : int
        Right-hand-side evaluations (including the dense output's extra stages).
    status : int
        -1 the step size fell below the spacing of floats, 0 reached the end,
        1 a terminal event occurred.
    message : str
    """

    t: np.ndarray
    y: np.ndarray
    t_events: list | None
    y_events: list | None
    nfev: int
    status: int
    message: str
    njev: int = 0
    nlu: int = 0
    sol: object = None
    success: bool = field(init=False)

    def __post_init__(self):
        self.success = self.status >= 0


def _rms(x):
    """Root-mean-square norm (SciPy's ``common.norm``)."""
    return np.linalg.norm(x) / x.size ** 0.5


def brentq(f, a, b, xtol=4 * EPS, rtol=4 * EPS, maxiter=100):
    """Zero of ``f`` in the bracket [a, b] by Brent's method.

    The same iteration as SciPy's C ``brentq`` (inverse quadratic or linear
    interpolation, falling back to bisection), so that it returns the same
    float; accepted when half the bracket is below ``(xtol + rtol |x|) / 2``.

    Raises
    ------
    ValueError
        ``f(a)`` and ``f(b)`` have the same sign.
    RuntimeError
        Not converged in ``maxiter`` iterations.
    """
    xpre, xcur = float(a), float(b)
    fpre, fcur = float(f(xpre)), float(f(xcur))
    if fpre * fcur > 0:
        raise ValueError("f(a) and f(b) must have different signs")
    if fpre == 0:
        return xpre
    if fcur == 0:
        return xcur
    xblk = fblk = spre = scur = 0.0
    for _ in range(maxiter):
        if fpre * fcur < 0:  # the bracket is [xpre, xcur]
            xblk, fblk = xpre, fpre
            spre = scur = xcur - xpre
        if abs(fblk) < abs(fcur):  # make xcur the best estimate
            xpre, xcur, xblk = xcur, xblk, xcur
            fpre, fcur, fblk = fcur, fblk, fcur
        delta = (xtol + rtol * abs(xcur)) / 2
        sbis = (xblk - xcur) / 2
        if fcur == 0 or abs(sbis) < delta:
            return xcur
        if abs(spre) > delta and abs(fcur) < abs(fpre):
            if xpre == xblk:  # secant
                stry = -fcur * (xcur - xpre) / (fcur - fpre)
            else:  # inverse quadratic
                dpre = (fpre - fcur) / (xpre - xcur)
                dblk = (fblk - fcur) / (xblk - xcur)
                stry = -fcur * (fblk * dblk - fpre * dpre) / (dblk * dpre * (fblk - fpre))
            if 2 * abs(stry) < min(abs(spre), 3 * abs(sbis) - delta):
                spre, scur = scur, stry  # interpolation accepted
            else:
                spre = scur = sbis
        else:
            spre = scur = sbis
        xpre, fpre = xcur, fcur
        xcur += scur if abs(scur) > delta else (delta if sbis > 0 else -delta)
        fcur = float(f(xcur))
    raise RuntimeError(f"brentq did not converge in {maxiter} iterations")


class _DenseOutput:
    """7th-order continuous extension of one DOP853 step from ``t_old`` to ``t``."""

    def __init__(self, t_old, t, y_old, F):
        self.t_old, self.t, self.h = t_old, t, t - t_old
        self.y_old, self.F = y_old, F

    def __call__(self, t):
        t = np.asarray(t)
        x = (t - self.t_old) / self.h
        if t.ndim == 0:
            y = np.zeros_like(self.y_old)
        else:
            x = x[:, None]
            y = np.zeros((len(x), len(self.y_old)), dtype=self.y_old.dtype)
        for i, f in enumerate(reversed(self.F)):  # Horner scheme in x and 1 - x alternately
            y += f
            if i % 2 == 0:
                y *= x
            else:
                y *= 1 - x
        y += self.y_old
        return y.T


class _ConstantOutput:
    """Dense output of a step of zero length."""

    def __init__(self, value):
        self.value = value

    def __call__(self, t):
        t = np.asarray(t)
        if t.ndim == 0:
            return self.value
        return np.repeat(self.value[:, None], t.shape[0], axis=1).astype(float)


class DOP853:
    """Explicit Runge-Kutta method of order 8 with error estimator of orders 5 and 3.

    The stepping core of :func:`solve_ivp`; attributes as SciPy's ``OdeSolver``:
    ``t``, ``y``, ``t_old``, ``status`` ('running', 'finished', 'failed'),
    ``nfev``.

    Parameters
    ----------
    fun : callable
        ``fun(t, y)`` -> dy/dt, array_like of shape (n,).
    t0, t_bound : float
        Start and end of the interval [time unit of ``fun``].
    y0 : array_like (n,)
        Initial state (real).
    max_step : float
        Largest step [time unit]; inf: no limit.
    rtol, atol : float, array_like
        Local error per step below ``atol + rtol |y|`` in the RMS norm.
    """

    def __init__(self, fun, t0, y0, t_bound, max_step=np.inf, rtol=1e-3, atol=1e-6):
        y0 = np.asarray(y0)
        if np.issubdtype(y0.dtype, np.complexfloating):
            raise ValueError("slingstab.ode integrates real states only")
        y0 = y0.astype(float, copy=False)
        if y0.ndim != 1:
            raise ValueError("`y0` must be 1-dimensional.")
        if not np.isfinite(y0).all():
            raise ValueError("All components of the initial state `y0` must be finite.")
        if max_step <= 0:
            raise ValueError("`max_step` must be positive.")
        if np.any(rtol < 100 * EPS):
            warnings.warn(f"At least one element of `rtol` is too small. Setting `rtol = np.maximum(rtol, "
                          f"{100 * EPS})`.", stacklevel=3)
            rtol = np.maximum(rtol, 100 * EPS)
        atol = np.asarray(atol)
        if atol.ndim > 0 and atol.shape != (y0.size,):
            raise ValueError("`atol` has wrong shape.")
        if np.any(atol < 0):
            raise ValueError("`atol` must be positive.")

        self._user_fun = fun
        self.t_old = None
        self.t, self.y, self.t_bound = t0, y0, t_bound
        self.direction = np.sign(t_bound - t0) if t_bound != t0 else 1
        self.n = y0.size
        self.status = "running"
        self.nfev = 0
        self.max_step, self.rtol, self.atol = max_step, rtol, atol
        self.f = self.fun(self.t, self.y)
        self.h_abs = self._initial_step()
        self.K_extended = np.empty((_dop.N_STAGES_EXTENDED, self.n))
        self.K = self.K_extended[:_N + 1]
        self.h_previous = None
        self.y_old = None

    def fun(self, t, y):
        self.nfev += 1
        return np.asarray(self._user_fun(t, y), dtype=float)

    def _initial_step(self):
        """First step size: Hairer, Nørsett & Wanner II.4, as SciPy's ``select_initial_step``."""
        t0, y0, f0, direction = self.t, self.y, self.f, self.direction
        if y0.size == 0:
            return np.inf
        interval_length = abs(self.t_bound - t0)
        if interval_length == 0.0:
            return 0.0
        scale = self.atol + np.abs(y0) * self.rtol
        d0 = _rms(y0 / scale)
        d1 = _rms(f0 / scale)
        h0 = 1e-6 if d0 < 1e-5 or d1 < 1e-5 else 0.01 * d0 / d1
        h0 = min(h0, interval_length)
        y1 = y0 + h0 * direction * f0
        f1 = self.fun(t0 + h0 * direction, y1)
        d2 = _rms((f1 - f0) / scale) / h0
        if d1 <= 1e-15 and d2 <= 1e-15:
            h1 = max(1e-6, h0 * 1e-3)
        else:
            h1 = (0.01 / max(d1, d2)) ** (1 / 8)  # 1 / (error estimator order + 1)
        return min(100 * h0, h1, interval_length, self.max_step)

    def step(self):
        """Advance one accepted step; returns None or the failure message."""
        if self.status != "running":
            raise RuntimeError("Attempt to step on a failed or finished solver.")
        if self.n == 0 or self.t == self.t_bound:
            self.t_old, self.t = self.t, self.t_bound
            self.status = "finished"
            return None
        t = self.t
        success, message = self._step_impl()
        if not success:
            self.status = "failed"
        else:
            self.t_old = t
            if self.direction * (self.t - self.t_bound) >= 0:
                self.status = "finished"
        return message

    def _rk_step(self, t, y, f, h):
        """The 12 stages and the 8th-order solution; K holds the stages and f(t + h, y_new)."""
        K = self.K
        K[0] = f
        for s in range(1, _N):
            dy = np.dot(K[:s].T, _A[s, :s]) * h
            K[s] = self.fun(t + _C[s] * h, y + dy)
        y_new = y + h * np.dot(K[:-1].T, _B)
        f_new = self.fun(t + h, y_new)
        K[-1] = f_new
        return y_new, f_new

    def _error_norm(self, h, scale):
        K = self.K
        err5 = np.dot(K.T, _E5) / scale
        err3 = np.dot(K.T, _E3) / scale
        err5_norm_2 = np.linalg.norm(err5) ** 2
        err3_norm_2 = np.linalg.norm(err3) ** 2
        if err5_norm_2 == 0 and err3_norm_2 == 0:
            return 0.0
        denom = err5_norm_2 + 0.01 * err3_norm_2
        return np.abs(h) * err5_norm_2 / np.sqrt(denom * len(scale))

    def _step_impl(self):
        t, y = self.t, self.y
        max_step, rtol, atol = self.max_step, self.rtol, self.atol
        min_step = 10 * np.abs(np.nextafter(t, self.direction * np.inf) - t)
        if self.h_abs > max_step:
            h_abs = max_step
        elif self.h_abs < min_step:
            h_abs = min_step
        else:
            h_abs = self.h_abs

        step_accepted = step_rejected = False
        while not step_accepted:
            if h_abs < min_step:
                return False, TOO_SMALL_STEP
            h = h_abs * self.direction
            t_new = t + h
            if self.direction * (t_new - self.t_bound) > 0:
                t_new = self.t_bound
            h = t_new - t
            h_abs = np.abs(h)
            y_new, f_new = self._rk_step(t, y, self.f, h)
            scale = atol + np.maximum(np.abs(y), np.abs(y_new)) * rtol
            error_norm = self._error_norm(h, scale)
            if error_norm < 1:
                factor = MAX_FACTOR if error_norm == 0 else min(MAX_FACTOR, SAFETY * error_norm ** ERROR_EXPONENT)
                if step_rejected:
                    factor = min(1, factor)
                h_abs *= factor
                step_accepted = True
            else:
                h_abs *= max(MIN_FACTOR, SAFETY * error_norm ** ERROR_EXPONENT)
                step_rejected = True

        self.h_previous = h
        self.y_old = y
        self.t, self.y, self.h_abs, self.f = t_new, y_new, h_abs, f_new
        return True, None

    def dense_output(self):
        """Interpolant of the last step (3 more evaluations of ``fun``)."""
        if self.t_old is None:
            raise RuntimeError("Dense output is available after a successful step was made.")
        if self.n == 0 or self.t == self.t_old:
            return _ConstantOutput(self.y)
        K = self.K_extended
        h = self.h_previous
        for s, (a, c) in enumerate(zip(_A_EXTRA, _C_EXTRA), start=_N + 1):
            dy = np.dot(K[:s].T, a[:s]) * h
            K[s] = self.fun(self.t_old + c * h, self.y_old + dy)
        F = np.empty((_dop.INTERPOLATOR_POWER, self.n))
        f_old = K[0]
        delta_y = self.y - self.y_old
        F[0] = delta_y
        F[1] = h * f_old - delta_y
        F[2] = 2 * delta_y - h * (self.f + f_old)
        F[3:] = h * np.dot(_D, K)
        return _DenseOutput(self.t_old, self.t, self.y_old, F)


def _prepare_events(events):
    if callable(events):
        events = (events,)
    max_events = np.empty(len(events))
    direction = np.empty(len(events))
    for i, event in enumerate(events):
        terminal = getattr(event, "terminal", None)
        direction[i] = getattr(event, "direction", 0)
        if terminal is None or terminal == 0:
            max_events[i] = np.inf
        elif int(terminal) == terminal and terminal > 0:
            max_events[i] = terminal
        else:
            raise ValueError("The `terminal` attribute of each event must be a boolean or positive integer.")
    return events, max_events, direction


def _active_events(g, g_new, direction):
    """Indices of the events whose function changed sign (in their direction) over the step."""
    g, g_new = np.asarray(g), np.asarray(g_new)
    up = (g <= 0) & (g_new >= 0)
    down = (g >= 0) & (g_new <= 0)
    either = up | down
    mask = up & (direction > 0) | down & (direction < 0) | either & (direction == 0)
    return np.nonzero(mask)[0]


def _handle_events(sol, events, active, event_count, max_events, t_old, t):
    """Roots of the active events in [t_old, t], cut after the first terminal one."""
    roots = np.asarray([brentq(lambda s, ev=events[i]: ev(s, sol(s)), t_old, t) for i in active])
    terminate = False
    if np.any(event_count[active] >= max_events[active]):
        order = np.argsort(roots) if t > t_old else np.argsort(-roots)
        active, roots = active[order], roots[order]
        last = np.nonzero(event_count[active] >= max_events[active])[0][0]
        active, roots = active[:last + 1], roots[:last + 1]
        terminate = True
    return active, roots, terminate


def solve_ivp(fun, t_span, y0, *, t_eval=None, events=None, rtol=1e-3, atol=1e-6, max_step=np.inf):
    """Integrate ``dy/dt = fun(t, y)`` over ``t_span`` with DOP853.

    The interface and results of ``scipy.integrate.solve_ivp(..., method="DOP853")``
    for the arguments listed.

    Parameters
    ----------
    fun : callable
        ``fun(t, y)`` -> dy/dt (n,).
    t_span : (float, float)
        (t0, tf) [time unit of ``fun``].
    y0 : array_like (n,)
    t_eval : array_like, optional
        Sorted output times within ``t_span``; default: every step.
    events : callable or sequence of callables, optional
        ``event(t, y)`` -> float, zero at the event; attributes ``terminal``
        (bool or count) and ``direction`` (sign of the crossing, 0 any).
    rtol, atol, max_step :
        As in :class:`DOP853`.

    Returns
    -------
    OdeResult
    """
    t0, tf = map(float, t_span)
    if t_eval is not None:
        t_eval = np.asarray(t_eval)
        if t_eval.ndim != 1:
            raise ValueError("`t_eval` must be 1-dimensional.")
        if np.any(t_eval < min(t0, tf)) or np.any(t_eval > max(t0, tf)):
            raise ValueError("Values in `t_eval` are not within `t_span`.")
        d = np.diff(t_eval)
        if tf > t0 and np.any(d <= 0) or tf < t0 and np.any(d >= 0):
            raise ValueError("Values in `t_eval` are not properly sorted.")
        if tf > t0:
            t_eval_i = 0
        else:  # decreasing order for searchsorted
            t_eval = t_eval[::-1]
            t_eval_i = t_eval.shape[0]

    solver = DOP853(fun, t0, y0, tf, max_step=max_step, rtol=rtol, atol=atol)
    if t_eval is None:
        ts, ys = [t0], [solver.y]
    else:
        ts, ys = [], []

    if events is not None:
        events, max_events, event_dir = _prepare_events(events)
        event_count = np.zeros(len(events))
        g = [event(t0, solver.y) for event in events]
        t_events = [[] for _ in events]
        y_events = [[] for _ in events]
    else:
        t_events = y_events = None

    status = None
    message = None
    while status is None:
        message = solver.step()
        if solver.status == "finished":
            status = 0
        elif solver.status == "failed":
            status = -1
            break
        t_old, t, y = solver.t_old, solver.t, solver.y
        sol = None
        if events is not None:
            g_new = [event(t, y) for event in events]
            active = _active_events(g, g_new, event_dir)
            if active.size > 0:
                sol = solver.dense_output()
                event_count[active] += 1
                indices, roots, terminate = _handle_events(sol, events, active, event_count, max_events, t_old, t)
                for e, te in zip(indices, roots):
                    t_events[e].append(te)
                    y_events[e].append(sol(te))
                if terminate:
                    status = 1
                    t = roots[-1]
                    y = sol(t)
            g = g_new
        if t_eval is None:
            ts.append(t)
            ys.append(y)
        else:  # the t_eval points in this step, t included
            if solver.direction > 0:
                t_eval_i_new = np.searchsorted(t_eval, t, side="right")
                t_eval_step = t_eval[t_eval_i:t_eval_i_new]
            else:
                t_eval_i_new = np.searchsorted(t_eval, t, side="left")
                t_eval_step = t_eval[t_eval_i_new:t_eval_i][::-1]
            if t_eval_step.size > 0:
                if sol is None:
                    sol = solver.dense_output()
                ts.append(t_eval_step)
                ys.append(sol(t_eval_step))
                t_eval_i = t_eval_i_new

    message = MESSAGES.get(status, message)
    if t_events is not None:
        t_events = [np.asarray(te) for te in t_events]
        y_events = [np.asarray(ye) for ye in y_events]
    n = solver.n
    if t_eval is None:
        ts, ys = np.array(ts), np.vstack(ys).T
    elif ts:
        ts, ys = np.hstack(ts), np.hstack(ys)
    else:  # stopped before the first t_eval point
        ts, ys = np.empty(0), np.empty((n, 0))
    return OdeResult(t=ts, y=ys, t_events=t_events, y_events=y_events, nfev=solver.nfev,
                     status=status, message=message)
