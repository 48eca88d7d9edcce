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
response stays within :func:`measurement_window` is used, but at least one
e-fold of the dominant linear mode.

What is left is a sum of exponentials, one per non-structural mode.  Their
exponents are identified jointly from all the signals, sampled uniformly,
by the matrix-pencil method (Hua & Sarkar 1990), with a few more exponents
than the subsystem has modes to absorb the nonlinear remainder; amplitudes
then follow by linear least squares with an added constant and linear
trend.  Each identified exponent carries its share of the fitted signal and the
linear mode it matches (if any); the measured dominant eigenvalue is the
largest real part among those carrying at least 5 % of the signal (1 % for
one that matches a linear mode), so that slow nonlinear content (the
flight-path drift, a thousandth of the signal) is listed but never taken for
a mode.  The relative RMS residual of the fit is reported as a quality
figure.  The linear model chooses the window (see
:func:`default_duration`), names the matched modes and warns when the
perturbation hardly excites the dominant one.

Everything here is in the paper's units (time unit v/g).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from . import nonlinear, schemas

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
_LINEAR_LIMIT = 0.02  # rad or fraction of speed
_LINEAR_SHARE = 0.05  # of |λ| (paper's units): see linear_range
#: Largest deviation a measurement window reaches [rad, or fraction of speed], unless the
#: perturbation itself is larger (then twice the perturbation).
WINDOW_LIMIT = 0.01



@dataclass
class ModeFit:
    """Measured and predicted dominant mode of one subsystem (paper's time unit).

    Its JSON form, in the run's time unit, is :class:`slingstab.schemas.SubsystemFit` (:meth:`to_record`).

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
    identified : list of Root
        Every identified exponent (Im ≥ 0 of each pair) with its share of the
        signal and the linear mode it matches, largest share first.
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
    window : float
        End of the fitted part of the run [v/g] (0 when nothing was fitted).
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
    window: float = 0.0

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

    def to_record(self, time_scale: float = 1.0) -> schemas.SubsystemFit:
        """The fit as its JSON record, rates per ``time_scale`` [s] (v/g for seconds; 1 keeps v/g)."""
        num = schemas.num

        def lam(z):  # of a pair the member with Im > 0, as in :func:`upper_members`
            return None if z is None else schemas.Complex(real=z.real / time_scale, imag=abs(z.imag) / time_scale)

        return schemas.SubsystemFit(
            measured=lam(self.measured), predicted=lam(self.predicted), predicted_mode=self.predicted_mode,
            relative_error=num(self.relative_error), rate_error=num(self.rate_error),
            frequency_error=num(self.frequency_error), identified=[r.to_record(time_scale) for r in self.identified],
            predicted_all=[lam(z) for z in self.predicted_all], fit_residual=num(self.residual),
            excitation_share=num(self.participation), fit_discarded=self.discarded, window=self.window * time_scale,
        )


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
    """Deviation up to which a run is measured [rad, or fraction of speed].

    The linear range ``limit``, but with room for about 2.3 e-folds above the perturbation
    (a perturbation beyond the range is warned about), and not beyond :data:`WINDOW_LIMIT`
    unless the perturbation is larger: then up to twice its size.

    Examples
    --------
    >>> measurement_window(0.02, 1e-3), measurement_window(0.02, 0.05)
    (0.01, 0.1)
    """
    return max(min(WINDOW_LIMIT, max(limit, 10.0 * perturbation_size)), 2.0 * perturbation_size)


def state_derivatives(states, sys):
    """ẏ = :func:`slingstab.nonlinear.rhs` at every sample of ``states`` (7 or 9, N) → (7 or 9, N)."""
    return np.array([nonlinear.rhs(0.0, states[:, i], sys) for i in range(states.shape[1])]).T


@dataclass
class Root:
    """One exponent identified from the time history (paper's time unit).

    Its JSON form is :class:`slingstab.schemas.IdentifiedRoot` (:meth:`to_record`).

    Attributes
    ----------
    eigenvalue : complex
        The exponent; of a complex pair the member with Im > 0 [1/(v/g)].
    share : float
        Its share of the fitted signal over the window, Σ over the signals of
        the RMS of its term, over the same sum for every exponent [-].
    mode : str or None
        The linear mode it matches (within :data:`MATCH` of that eigenvalue,
        relative to its modulus), or None: nonlinear content such as the
        flight-path drift.
    """

    eigenvalue: complex
    share: float
    mode: str | None = None

    def to_record(self, time_scale: float = 1.0) -> schemas.IdentifiedRoot:
        """The exponent as its JSON record, per ``time_scale`` [s] (v/g for seconds; 1 keeps v/g)."""
        return schemas.IdentifiedRoot(real=self.eigenvalue.real / time_scale, imag=self.eigenvalue.imag / time_scale,
                                      share=self.share, matched_mode=self.mode)


#: An identified exponent matches a linear eigenvalue λ within this |Δλ|/|λ| [-].
MATCH = 0.1
#: Smallest share of the signal an exponent needs to be taken as the measured dominant mode [-];
#: an exponent that matches a linear mode needs only :data:`MIN_MATCHED_SHARE` (a weakly excited
#: slow mode is still the one that dominates the late response).
MIN_SHARE = 0.05
MIN_MATCHED_SHARE = 0.01


def measure(time, states, sys, subsystem, mirror=None, linear_limit=None, derivatives=None, modes=(), min_time=0.0):
    """Identify the non-structural exponents of one subsystem from the history.

    Parameters
    ----------
    time : ndarray (N,)
        Uniform samples [v/g].
    states : ndarray (7 or 9, N)
        The run from trim plus the perturbation.
    sys : slingstab.nonlinear.SlungLoad
    subsystem : str
        ``"longitudinal"`` or ``"lateral"``.
    mirror : ndarray (7 or 9, N), optional
        The run from trim minus the perturbation, on the same samples: half
        the difference of the two runs' derivatives cancels every even-order
        nonlinear term exactly (the quadratic forcing of the rigid family in
        particular), leaving the linear response plus third-order terms.
    linear_limit : float, optional
        The fit stops where a deviation first exceeds it [rad or fraction], but not before
        ``min_time`` [v/g] (one e-fold of the dominant linear mode: a shorter window cannot
        tell it from the constant and trend that absorb the drift).
    derivatives : tuple, optional
        ``(ẏ, ẏ_mirror)`` already evaluated at every sample
        (:func:`state_derivatives`), shared between the subsystems.
    modes : sequence of (complex, str)
        The linear modes (eigenvalue [1/(v/g)], name) that identified
        exponents are matched against.

    Returns
    -------
    measured : complex or None
        The largest real part among the exponents carrying at least
        :data:`MIN_SHARE` of the signal (:data:`MIN_MATCHED_SHARE` if they match a
        linear mode); None without motion.
    roots : list of Root
        Every identified exponent, largest share first.
    residual : float
        Relative RMS residual of the fit [-].
    rms : float
        RMS of the largest derivative signal [1/(v/g)]; 0 for a rigid motion.
    used : int
        Samples fitted (from the start of ``time``).
    """
    first = int(np.searchsorted(time, min_time))
    sig, used = _signals(time, states, sys, subsystem, mirror, linear_limit, derivatives, first)
    none = None, [], math.nan
    rms = np.sqrt(np.mean(sig**2, axis=1))
    scale = rms.max()
    if not np.isfinite(scale) or scale < 1e-11:
        return (*none, 0.0, used)
    keep = rms > 1e-6 * scale
    sig = sig[keep] / rms[keep, None]
    t = time[:used] - time[0]
    order = _ORDER[subsystem] + (states.shape[0] > 7)
    eigs = matrix_pencil(sig, t[1] - t[0], order + _EXTRA_ORDER)
    # an exponent that changes its term by less than e^0.5 over the whole window cannot be told
    # from the slow drift (the constant and trend of the fit); every window spans at least one
    # e-fold of the dominant linear mode (default_duration, min_time); none may overflow
    eigs = eigs[(np.abs(eigs) * t[-1] >= 0.5) & (eigs.real * t[-1] < 700.0)]
    if eigs.size == 0:
        return (*none, float(scale), used)
    shares, residual = _shares(t, sig, eigs)
    roots = _roots(eigs, shares, modes)
    strong = [r.eigenvalue for r in roots if r.share >= (MIN_SHARE if r.mode is None else MIN_MATCHED_SHARE)]
    measured = _dominant(strong) if strong else None
    return measured, roots, residual, float(scale), used


def _signals(time, states, sys, subsystem, mirror, linear_limit, derivatives, first=0):
    """The (odd part of the) derivative signals of ``subsystem`` while the response stays linear.

    Returns (signals (k, n), n): n samples from the start, ending where a deviation first
    exceeds ``linear_limit``, but not before sample ``first`` nor the 40th.
    """
    rows = list(_SIGNALS[subsystem])
    if states.shape[0] > 7:
        # the lag state's derivative (γ − γ_T)/τ is a linear combination of the subsystem's
        # modes like any other (identically 0 at τ̂ = inf: dropped as a signal carrying nothing)
        rows.append(_LAG_SIGNAL[subsystem])
    ref = states[:, :1] if mirror is None else mirror
    dev = (states - ref) if mirror is None else 0.5 * (states - ref)
    dev = np.array([dev[0], dev[1], dev[3], dev[4] - dev[2]])  # u, γ, δ and the swing λ − φ (φ is rigid)
    limit = _LINEAR_LIMIT if linear_limit is None else linear_limit
    big = np.nonzero(np.max(np.abs(dev), axis=0) > limit)[0]
    n = states.shape[1] if not big.size else min(states.shape[1], max(int(big[0]), first, 40))
    if derivatives is None:
        derivatives = (state_derivatives(states[:, :n], sys),
                       None if mirror is None else state_derivatives(mirror[:, :n], sys))
    sig = derivatives[0][rows, :n]
    if mirror is not None:
        sig = 0.5 * (sig - derivatives[1][rows, :n])
    return sig, n


def _shares(t, sig, eigs):
    """Least-squares amplitudes of ``eigs`` (with a constant and a trend for the drift).

    Returns (share of each exponent, relative RMS residual).  Growing terms are
    referred to the end of the window so that the basis stays ≤ 1.
    """
    t_ref = np.where(eigs.real > 0, t[-1], 0.0)
    terms = np.exp(np.outer(t, eigs) - eigs * t_ref)
    basis = np.column_stack([terms, np.ones_like(t), t / t[-1]])
    coef = np.linalg.lstsq(basis, sig.T.astype(complex), rcond=None)[0]
    residual = float(np.linalg.norm((basis @ coef).real.T - sig) / np.linalg.norm(sig))
    size = np.sqrt(np.mean(np.abs(terms) ** 2, axis=0)) * np.abs(coef[: eigs.size]).sum(axis=1)
    return size / size.sum(), residual


def _roots(eigs, shares, modes):
    """One :class:`Root` per exponent (a pair's shares summed), matched to ``modes``, largest share first."""
    roots = []
    for z, share in zip(eigs, shares):
        z = complex(z.real, abs(z.imag))
        for r in roots:
            if abs(r.eigenvalue - z) <= 1e-9 * max(abs(z), 1e-300):
                r.share += float(share)
                break
        else:
            roots.append(Root(z, float(share)))
    for r in roots:
        near = [(abs(r.eigenvalue - complex(lam.real, abs(lam.imag))) / abs(lam), name)
                for lam, name in modes if lam != 0]
        err, name = min(near, default=(math.inf, None))
        r.mode = name if err <= MATCH else None
    return sorted(roots, key=lambda r: -r.share)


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

    Returns
    -------
    float
        [v/g].  Growing: until the dominant mode has grown to ``target``, between
        1 and 8 e-foldings.  Decaying: 5 time constants (e^-5 ≈ 0.7 % left; later
        the mode sinks into the nonlinear remainder and the flight-path drift).
        Neutral: 5 periods.

    Examples
    --------
    >>> default_duration(complex(-0.5, 0.557), 0.01)
    10.0
    """
    sigma, omega = eigenvalue.real, abs(eigenvalue.imag)
    period = 2 * math.pi / omega if omega > 0 else math.inf
    if sigma > 1e-9 * abs(eigenvalue):
        efolds = math.log(target / amplitude) if amplitude > 0 else 8.0
        return min(max(efolds, 1.0), 8.0) / sigma
    if sigma < -1e-9 * abs(eigenvalue):
        return 5.0 / -sigma
    return 5 * period if omega > 0 else 20.0
