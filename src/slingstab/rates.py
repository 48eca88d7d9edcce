"""Growth rates and frequencies measured from a nonlinear time history.

The measurement behind :func:`slingstab.simulation.simulate_response`.

Each subsystem has one structural zero eigenvalue: a rigid motion that is
itself an equilibrium (a steady speed/descent change, a heading change).
Its contribution to any state is a constant, so it is removed exactly by
working with the *time derivatives* of the subsystem's states, evaluated
from the equations of motion at every sample: for the longitudinal set the
derivatives of [v, γ, θ, θ̇], for the lateral set those of [φ, λ, λ̇].

A second run from trim *minus* the perturbation is made, and half the
difference of the two runs is used: it cancels every even-order nonlinear
term exactly (in particular the quadratic forcing of the longitudinal rigid
family, which is an equilibrium only to first order), leaving the linear
response plus third-order terms.  Only the part of the window where the
response stays below 0.02 (rad, or fraction of speed) is used.

What is left is a sum of exponentials, one per non-structural mode.  Their
exponents are identified jointly from all the signals, sampled uniformly,
by the matrix-pencil method (Hua & Sarkar 1990), with a few more exponents
than the subsystem has modes to absorb the nonlinear remainder; amplitudes
then follow by linear least squares with an added constant and linear
trend.  The measured dominant eigenvalue is the identified exponent with
the largest real part among those that still contribute at least 10 % of
the response at the end of the window (and 1 % somewhere in it): the mode
that dominates the late response, which is what "dominant" means.  The
relative RMS residual of the fit is reported as a quality figure.  The
linear model is used only to choose a default window, to name the
predicted mode and to warn when the perturbation hardly excites it.

Everything here is in the paper's units (time unit v/g).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from . import nonlinear

# states whose derivatives carry the non-structural modes of each subsystem
_SIGNALS = {"longitudinal": (0, 1, 3, 5), "lateral": (2, 4, 6)}
_ORDER = {"longitudinal": 3, "lateral": 2}  # non-structural modes per subsystem
# With a thrust lag the thrust axes γ_T (row 7), ψ_T (row 8) are states of the
# linear subsystems too, and each subsystem gains one non-structural mode.
_LAG_SIGNAL = {"longitudinal": 7, "lateral": 8}
# Extra exponents allowed in the fit for nonlinear content (harmonics and
# the slow drift along the longitudinal family of rigid motions, which is an
# equilibrium only to first order).
_EXTRA_ORDER = 3
_DOMINANT_SHARE = 0.1
_LINEAR_LIMIT = 0.02  # rad or fraction of speed
_LINEAR_SHARE = 0.05  # of |λ| (paper's units): see linear_range
_WINDOW_LIMIT = 0.01  # largest deviation a measurement window reaches
_SIGNAL_NAMES = {"longitudinal": ("v̇", "γ̇", "θ̇", "θ̈"), "lateral": ("φ̇", "λ̇", "λ̈")}



@dataclass
class ModeFit:
    """Measured and predicted dominant mode of one subsystem (paper's time unit).

    Attributes
    ----------
    subsystem : str
        ``"longitudinal"`` or ``"lateral"``.
    measured : complex or None
        Dominant identified eigenvalue (Im ≥ 0); None when the response has
        no non-structural content (a purely rigid perturbation).
    predicted : complex
        Dominant non-structural eigenvalue of the linear subsystem (Im ≥ 0).
    predicted_mode : str
        Its name, e.g. ``"pendulum oscillation"``.
    identified : list of complex
        All identified exponents (Im ≥ 0 of each pair), largest real part first.
    predicted_all : list of complex
        All non-structural linear eigenvalues (Im ≥ 0 of each pair).
    residual : float
        Relative RMS residual of the exponential fit [-].
    participation : float
        Share of the linear initial condition in the dominant mode,
        |c_dom| / Σ|c_k| over the non-structural modes [-]; small when the
        perturbation hardly excites the dominant mode.
    signal_rms : float
        RMS of the (normalised) derivative signals; 0 for a rigid motion.
    fitted : complex or None
        The dominant exponent the fit found, kept when ``measured`` is
        withdrawn (see ``discarded``).
    discarded : str or None
        Why the fit is not a measurement of an eigenvalue (the response left
        the linear range for another reason than a growing linear mode);
        ``measured`` is None then.
    """

    subsystem: str
    measured: complex | None
    predicted: complex
    predicted_mode: str
    identified: list = field(default_factory=list)
    predicted_all: list = field(default_factory=list)
    residual: float = math.nan
    participation: float = math.nan
    signal_rms: float = 0.0
    fitted: complex | None = None
    discarded: str | None = None

    def discard(self, reason: str) -> None:
        """Withdraw the measurement: the fitted exponent is not an eigenvalue (``reason`` says why)."""
        self.fitted, self.measured, self.discarded = self.measured, None, reason
        self.identified = []  # nor are the other fitted exponents

    @property
    def relative_error(self) -> float:
        """|λ_measured - λ_predicted| / |λ_predicted| [-]; NaN without a measurement."""
        if self.measured is None:
            return math.nan
        return abs(self.measured - self.predicted) / abs(self.predicted)

    @property
    def rate_error(self) -> float:
        """(σ_measured - σ_predicted) / |λ_predicted| [-]."""
        if self.measured is None:
            return math.nan
        return (self.measured.real - self.predicted.real) / abs(self.predicted)

    @property
    def frequency_error(self) -> float:
        """(ω_measured - ω_predicted) / |λ_predicted| [-]."""
        if self.measured is None:
            return math.nan
        return (abs(self.measured.imag) - abs(self.predicted.imag)) / abs(self.predicted)


def _dominant(eigs):
    """Largest real part; of a complex pair the member with Im > 0."""
    best = max(eigs, key=lambda z: (round(z.real, 12), abs(z.imag)))
    return complex(best.real, abs(best.imag))


def upper_members(eigs):
    """One member (Im ≥ 0) of each pair, largest real part first."""
    eigs = np.asarray(eigs, dtype=complex)
    out = [complex(z.real, abs(z.imag)) for z in eigs if z.imag >= -1e-12 * max(abs(z), 1e-300)]
    return sorted(out, key=lambda z: -z.real)


def matrix_pencil(signals, dt, order, rank_tol=1e-7):
    """Exponents of a sum of exponentials common to several uniformly sampled signals.

    Parameters
    ----------
    signals : ndarray (k, N)
        Real signals s_j(t_n) = Σ_i c_ji exp(λ_i t_n), t_n = n dt.
    dt : float
    order : int
        Largest number of exponents sought.
    rank_tol : float
        Singular values below ``rank_tol`` times the largest are noise; the
        order is capped at the number above.

    Returns
    -------
    eigs : ndarray (≤ order,) complex
        Identified exponents λ_i (continuous time).
    """
    s = np.atleast_2d(np.asarray(signals, dtype=float))
    k, n = s.shape
    L = max(order, n // 3)
    # stacked Hankel matrices: rows (j, i) hold s_j[i : i + L + 1]
    idx = np.arange(n - L)[:, None] + np.arange(L + 1)[None, :]
    Y = np.concatenate([sj[idx] for sj in s], axis=0)
    _, sv, vh = np.linalg.svd(Y, full_matrices=False)
    if sv[0] == 0:
        return np.array([], dtype=complex)
    rank = int(np.sum(sv > rank_tol * sv[0]))
    M = max(1, min(order, rank))
    V = vh[:M].conj().T  # (L+1, M)
    V1, V2 = V[:-1], V[1:]
    z = np.linalg.eigvals(np.linalg.pinv(V1) @ V2)
    z = z[np.abs(z) > 0]
    return np.log(z.astype(complex)) / dt


def linear_range(eigenvalue) -> float:
    """Largest deviation for which the response is still linear to ~1 % of |λ|.

    A quadratic term C x² beside the linear λ x shifts the measured exponent
    by about C x; with C of order one in the paper's units, x must stay well
    below |λ|.  Near a static boundary |λ| is small and so is this range.
    """
    return min(_LINEAR_LIMIT, _LINEAR_SHARE * abs(eigenvalue))


def measurement_window(limit, perturbation_size):
    """Deviation up to which a run is measured (and a growing run lasts): the linear range,
    but with room for about 2.3 e-folds above the perturbation (a perturbation beyond the
    range is warned about), and never beyond 0.01."""
    return min(_WINDOW_LIMIT, max(limit, 10.0 * perturbation_size))


def state_derivatives(states, sys):
    """ẏ = :func:`slingstab.nonlinear.rhs` at every sample of ``states`` (7 or 9, N) → (7 or 9, N)."""
    return np.array([nonlinear.rhs(0.0, states[:, i], sys) for i in range(states.shape[1])]).T


def measure(time, states, sys, subsystem, mirror=None, linear_limit=None, derivatives=None):
    """Identify the non-structural exponents of one subsystem from the history.

    ``mirror``: the states of the run started from trim minus the
    perturbation, on the same time grid.  Half the difference of the two
    runs' derivatives cancels every even-order nonlinear term exactly
    (in particular the quadratic forcing of the rigid family), leaving the
    linear response plus third-order terms.  ``derivatives``: optional
    ``(ẏ, ẏ_mirror)`` already evaluated at every sample (see
    :func:`state_derivatives`), shared between the subsystems.
    """
    rows = list(_SIGNALS[subsystem])
    order = _ORDER[subsystem]
    if states.shape[0] > 7:
        # the lag state's derivative (γ − γ_T)/τ is a linear combination of the
        # subsystem's modes like any other: one more signal, one more mode
        # (at τ̂ = inf it is identically 0 and is dropped below with the
        # signals that carry nothing)
        rows.append(_LAG_SIGNAL[subsystem])
        order += 1
    # measure only while the response is small: stop where any angle or the
    # fractional speed of the (odd part of the) response exceeds _LINEAR_LIMIT
    trim = states[:, 0] if mirror is None else 0.5 * (states[:, 0] + mirror[:, 0])
    dev = states - (trim[:, None] if mirror is None else mirror)
    dev = dev if mirror is None else 0.5 * dev
    limit = _LINEAR_LIMIT if linear_limit is None else linear_limit
    big = np.nonzero(np.max(np.abs(dev[:5]), axis=0) > limit)[0]
    if big.size and big[0] >= 40:
        n = int(big[0])
        time, states = time[:n], states[:, :n]
        mirror = None if mirror is None else mirror[:, :n]
    n = states.shape[1]
    if derivatives is None:
        derivatives = (state_derivatives(states, sys), None if mirror is None else state_derivatives(mirror, sys))
    deriv = derivatives[0][rows, :n]
    if mirror is not None:
        sig = 0.5 * (deriv - derivatives[1][rows, :n])
    else:
        sig = deriv
    # normalise each signal so that none dominates the fit by its unit
    rms = np.sqrt(np.mean(sig**2, axis=1))
    scale = rms.max()
    if not np.isfinite(scale) or scale < 1e-11:
        return None, [], math.nan, 0.0
    keep = rms > 1e-6 * scale
    sig = sig[keep] / rms[keep, None]
    dt = time[1] - time[0]
    t = time - time[0]
    eigs = matrix_pencil(sig, dt, order + _EXTRA_ORDER)
    # An exponent that changes its term by less than e^0.5 over the whole
    # window cannot be told from the drift: it is not a mode.
    eigs = eigs[np.abs(eigs) * t[-1] >= 0.5]
    if eigs.size == 0:
        return None, [], math.nan, float(scale)
    eigs = eigs[eigs.real * t[-1] < 700.0]  # no overflow from a wild exponent
    if eigs.size == 0:
        return None, [], math.nan, float(scale)
    # amplitudes by least squares, with the drift as a constant and a trend;
    # growing terms referred to the end of the window so the basis is ≤ 1
    t_ref = np.where(eigs.real > 0, t[-1], 0.0)
    basis = np.column_stack([np.exp(np.outer(t, eigs) - eigs * t_ref), np.ones_like(t), t / t[-1]])
    coef = np.linalg.lstsq(basis, sig.T.astype(complex), rcond=None)[0]
    fit = (basis @ coef).real.T
    residual = float(np.linalg.norm(fit - sig) / np.linalg.norm(sig))
    amps = coef[: eigs.size].T  # (signals, exponents)
    # The dominant mode is the one that dominates the end of the window.
    # Exponents contributing there less than _DOMINANT_SHARE of the largest
    # are faster-decaying modes and nonlinear harmonics; among the rest the
    # largest real part is the measurement.
    # (and contributing at least 1 % somewhere in the window, so that a
    # small remainder growing out of a decayed response is not taken)
    growth = np.abs(np.exp(np.outer(t, eigs) - eigs * t_ref))
    contrib = np.max(np.abs(amps), axis=0) * growth
    end, peak = contrib[-1], contrib.max(axis=0)
    seen = peak >= 0.01 * peak.max()
    visible = seen & (end >= _DOMINANT_SHARE * end[seen].max())
    measured = _dominant(eigs[visible])
    return measured, upper_members(eigs), residual, float(scale)


def default_duration(eigenvalue, amplitude, target=0.01):
    """A window long enough to measure the dominant mode, short enough to stay linear.

    Parameters
    ----------
    eigenvalue : complex
        Dominant linear eigenvalue (paper's time unit).
    amplitude : float
        Initial amplitude of that mode in the linear response (rad or
        fraction of speed).
    target : float
        Amplitude at which a growing run stops.

    Growing: until the dominant mode has grown to ``target``, between 1 and
    8 e-foldings.  Decaying: 5 time constants or 3 periods, whichever is
    longer, but at most 8 time constants (later the mode is buried in the
    integration error and the nonlinear remainder).  Neutral: 5 periods.
    """
    sigma, omega = eigenvalue.real, abs(eigenvalue.imag)
    period = 2 * math.pi / omega if omega > 0 else math.inf
    if sigma > 1e-9 * abs(eigenvalue):
        efolds = math.log(target / amplitude) if amplitude > 0 else 8.0
        return min(max(efolds, 1.0), 8.0) / sigma
    if sigma < -1e-9 * abs(eigenvalue):
        return min(max(5.0, 3 * period * -sigma if omega > 0 else 0.0), 8.0) / -sigma
    return 5 * period if omega > 0 else 20.0
