"""Parameter sweeps: verdicts and boundary fields on grids, critical-length curves.

Pure numerics (numpy only).  A sweep is the Cartesian product of one 1-D
array per parameter (a fixed value is an array of length 1), evaluated in
chunks of at most ``chunk_size`` points so that memory stays bounded for
any grid size.  Verdicts come from :func:`slingstab.stability.verdicts`;
the continuous fields that the charts contour come from
:mod:`slingstab.model` and :mod:`slingstab.analytic`.
"""
from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from typing import Callable, Optional

import numpy as np

from . import analytic, model, stability
from .domain import MAX_AXIS_POINTS, PARAMETERS
from .errors import InputError
from .units import OutOfRange, parse_count, parse_number  # noqa: F401  (the one number grammar)

#: Value of each parameter when a sweep does not give it (τ̂ = 0: the paper's thrust law).
DEFAULTS = {"ballistic_ratio": 1.0, "thrust_lag": 0.0}
CHUNK_SIZE = 2_000_000

#: Continuous fields a sweep can return (all zero on a boundary):
#:
#: * ``a0``: constant term of the deflated longitudinal cubic (static boundary);
#: * ``hurwitz``: a₂a₁ − a₀ of that cubic, NaN where it has no complex pair
#:   (dynamic boundary: the pair's real part changes sign with it);
#: * ``c0``, ``c1``: the lateral quadratic s² + c₁s + c₀ (static, dynamic);
#: * with a thrust lag τ̂ > 0 the same four names hold the lag polynomials'
#:   counterparts, scaled to be continuous in τ̂ (they tend to the above as
#:   τ̂ → 0): P(0) τ̂/(1+τ̂) for ``a0``/``c0``, the last Hurwitz determinant
#:   before the constant (quartic H₃, cubic c₂c₁ − c₀) times (τ̂/(1+τ̂))³ or
#:   (τ̂/(1+τ̂))² for ``hurwitz``/``c1``, NaN where every root is real;
#:   ``lon_split``/``lat_split`` are NaN there;
#: * ``lon_split``, ``lat_split``: discriminant of the cubic / quadratic where it
#:   divides a dynamic from a static instability (two real positive roots
#:   meeting as a growing complex pair), NaN elsewhere;
#: * ``eq13``: ℓ̂/ℓ̂c − 1 with ℓ̂c of Eq. (13) (lateral; longitudinal for b = 1);
#: * ``lon_static``: ℓ̂/ℓ̂c,lon − 1, the b ≠ 1 longitudinal static boundary;
#: * ``eq12``: m̂ − (1 + cos²θe), Eq. (12) (longitudinal, b = 1);
#: * ``eq16``: m̂ − 1, Eq. (16) (lateral);
#: * ``growth_rate``, ``growth_rate_longitudinal``, ``growth_rate_lateral``:
#:   largest real part of the non-structural eigenvalues [g/v].
#: * ``eq13_lag``, ``lon_static_lag``: ℓ̂/ℓ̂c(τ̂) − 1 with the static boundaries
#:   lengthened by a thrust lag, ℓ̂c(τ̂) = ℓ̂c(0)(1 + τ̂ tan θe (b+m̂)/(1+m̂))
#:   (:func:`slingstab.analytic.static_length_factor`; = eq13, lon_static at τ̂ = 0).
FIELDS = ("a0", "hurwitz", "c0", "c1", "lon_split", "lat_split", "eq13", "lon_static", "eq12", "eq16", "growth_rate",
          "growth_rate_longitudinal", "growth_rate_lateral", "eq13_lag", "lon_static_lag")
_LAG_ANALYTIC = ("eq13_lag", "lon_static_lag")


def _lag_analytic_fields(names, m, l, t, b, tau):
    """The closed-form static boundaries with a thrust lag (see :data:`FIELDS`)."""
    out = {}
    with np.errstate(divide="ignore", invalid="ignore"):
        f = analytic.static_length_factor(m, t, b, tau)
        if "eq13_lag" in names:
            out["eq13_lag"] = np.where(np.isinf(f), -1.0, l / (analytic.critical_length(m, t) * f) - 1.0)
        if "lon_static_lag" in names:
            out["lon_static_lag"] = np.where(np.isinf(f), -1.0,
                                             l / (analytic.critical_length_longitudinal(m, t, b) * f) - 1.0)
    return out


@dataclass
class SweepResult:
    """Verdicts (and optional fields) on the grid ``axes[0] × … × axes[3]``.

    Attributes
    ----------
    axes : dict[str, ndarray]
        1-D values of m̂, ℓ̂, D/W, b and, when the sweep was given one, τ̂
        (in :data:`PARAMETERS` order).
    longitudinal, lateral, combined : ndarray of uint8, shape (n_m, n_ℓ, n_D/W, n_b[, n_τ])
        Verdict codes (:mod:`slingstab.stability` flags).
    fields : dict[str, ndarray]
        Requested continuous fields, same shape as the verdicts.
    """

    axes: dict
    longitudinal: np.ndarray
    lateral: np.ndarray
    combined: np.ndarray
    fields: dict = field(default_factory=dict)

    @property
    def parameters(self) -> tuple[str, ...]:
        """Names of the array dimensions: :data:`PARAMETERS`, or its first four
        for a sweep without a ``thrust_lag`` axis (τ̂ = 0, the paper)."""
        return PARAMETERS if "thrust_lag" in self.axes else PARAMETERS[:4]

    @property
    def shape(self) -> tuple[int, ...]:
        """Lengths of the axes, in :attr:`parameters` order."""
        return tuple(len(self.axes[p]) for p in self.parameters)

    @property
    def size(self) -> int:
        """Number of grid points."""
        return math.prod(self.shape)  # Python ints: no silent overflow

    def verdict(self, subsystem: str) -> np.ndarray:
        """Verdict array of ``"longitudinal"``, ``"lateral"`` or ``"combined"``."""
        return {"longitudinal": self.longitudinal, "lateral": self.lateral, "combined": self.combined}[subsystem]


def _axis(values, name) -> np.ndarray:
    a = np.atleast_1d(np.asarray(values, dtype=float))
    if a.ndim != 1 or a.size == 0:
        raise ValueError(f"{name}: give a number or a 1-D array")
    return a


def _fields(names, m, l, t, b, lon, lat, tau=None):
    """Continuous fields at flat parameter arrays (``lon``, ``lat``: verdicts there)."""
    if tau is not None and np.any(tau != 0):
        return _fields_lag(names, m, l, t, b, lon, lat, tau)
    out = {}
    need_lon = {"a0", "hurwitz", "lon_split"} & set(names)
    if need_lon:
        a2, a1, a0 = model.longitudinal_coefficients(m, l, t, b)
        if "a0" in names:
            out["a0"] = a0
        disc = stability.cubic_discriminant(a2, a1, a0)
        if "hurwitz" in names:
            out["hurwitz"] = np.where(disc < 0, a2 * a1 - a0, np.nan)
        if "lon_split" in names:
            keep = (lon == stability.DYNAMIC) | ((lon == stability.STATIC) & (a0 > 0))
            out["lon_split"] = np.where(keep, disc, np.nan)
    if {"c0", "c1", "lat_split"} & set(names):
        c1, c0 = model.lateral_coefficients(m, l, t, b)
        out["c0"], out["c1"] = c0, c1
        keep = (lat == stability.DYNAMIC) | ((lat == stability.STATIC) & (c0 > 0))
        out["lat_split"] = np.where(keep, 4.0 * c0 - c1 * c1, np.nan)
    with np.errstate(divide="ignore", invalid="ignore"):
        if "eq13" in names:
            out["eq13"] = l / analytic.critical_length(m, t) - 1.0
        if "lon_static" in names:
            out["lon_static"] = l / analytic.critical_length_longitudinal(m, t, b) - 1.0
    if "eq12" in names:
        out["eq12"] = m - analytic.critical_mass_ratio_longitudinal(t)
    if "eq16" in names:
        out["eq16"] = m - analytic.CRITICAL_MASS_RATIO_LATERAL
    rates = {}
    for sub in ("longitudinal", "lateral"):
        if f"growth_rate_{sub}" in names or "growth_rate" in names:
            rates[sub] = stability.growth_rate(m, l, t, b, subsystem=sub)
    if "growth_rate" in names:
        out["growth_rate"] = np.maximum(rates["longitudinal"], rates["lateral"])
    for sub, r in rates.items():
        if f"growth_rate_{sub}" in names:
            out[f"growth_rate_{sub}"] = r
    return {k: out[k] for k in names}


def _lag_boundary_fields(m, l, t, b, tau):
    """Static and dynamic boundary fields of the lag polynomials, continuous in τ̂ (see :data:`FIELDS`)."""
    (a3, a2, a1, a0), (c2, c1, c0) = model.lag_coefficients(m, l, t, b, tau)
    w = 1.0 / (1.0 + model.lag_rate(tau))  # τ̂/(1+τ̂), 1 at τ̂ = inf
    h3 = (a1 * (a3 * a2 - a1) - a3 * a3 * a0) * w**3
    all_real_lon = stability.real_roots([np.ones_like(a0), a3, a2, a1, a0]) == 4
    all_real_lat = stability.cubic_discriminant(c2, c1, c0) >= 0
    return {"a0": a0 * w, "hurwitz": np.where(all_real_lon, np.nan, h3),
            "c0": c0 * w, "c1": np.where(all_real_lat, np.nan, (c2 * c1 - c0) * w * w)}


def _fields_lag(names, m, l, t, b, lon, lat, tau):
    """:func:`_fields` where some points have τ̂ > 0: those take the lag versions."""
    out = _fields(names, m, l, t, b, lon, lat)
    lagged = tau != 0
    bound = {"a0", "hurwitz", "c0", "c1"} & set(names)
    if bound:
        lag = _lag_boundary_fields(*(x[lagged] for x in (m, l, t, b, tau)))
        for name in bound:
            out[name][lagged] = lag[name]
    for name in {"lon_split", "lat_split"} & set(names):
        out[name][lagged] = np.nan
    for name in {"growth_rate", "growth_rate_longitudinal", "growth_rate_lateral"} & set(names):
        sub = {"growth_rate": "both"}.get(name, name.replace("growth_rate_", ""))
        out[name][lagged] = stability.growth_rate(*(x[lagged] for x in (m, l, t, b)), subsystem=sub,
                                                  thrust_lag=tau[lagged])
    return out


#: Grids at least this large use the compiled kernel when ``engine="auto"``;
#: below it numpy is fast enough and numba's import is not worth paying.
COMPILED_THRESHOLD = 1_000_000
#: Refuse grids whose results would not fit in this share of physical memory.
MEMORY_SHARE = 0.5


def physical_memory() -> int:
    """Bytes of physical memory (a conservative 4 GiB where it cannot be read)."""
    try:
        return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (ValueError, OSError, AttributeError):  # pragma: no cover
        return 4 << 30


def result_bytes(total: int, n_fields: int = 0) -> int:
    """Memory a sweep result takes: three uint8 verdicts plus float64 fields per point."""
    return int(total) * (3 + 8 * n_fields)


def check_size(total: int, n_fields: int = 0, memory_limit: Optional[int] = None) -> None:
    """Refuse up front a grid whose results would not fit in memory.

    Raises
    ------
    InputError
        With the size the grid would need and the limit (default half the physical memory).
    """
    need = result_bytes(total, n_fields)
    limit = int(MEMORY_SHARE * physical_memory()) if memory_limit is None else int(memory_limit)
    if need > limit:
        raise InputError(
            f"a grid of {total:,} points needs {need / 2**30:.1f} GiB for its results, more than the "
            f"{limit / 2**30:.1f} GiB allowed; lower the resolution or split the sweep"
        )


def engine_for(engine: str, total: int, fields=()) -> str:
    """The engine that :func:`sweep_response` runs for ``engine`` on ``total`` points.

    ``"auto"`` is ``"compiled"`` for grids of at least :data:`COMPILED_THRESHOLD` points when
    numba is installed, else ``"hurwitz"``; the compiled kernel gives verdicts only, so with
    ``fields`` the same verdicts come from ``"hurwitz"``.

    Raises
    ------
    InputError
        ``"compiled"`` asked for without numba.
    """
    ran = _resolve_engine(engine, total)
    return "hurwitz" if ran == "compiled" and fields else ran


def _resolve_engine(engine, total):
    if engine == "auto":
        if total < COMPILED_THRESHOLD:  # decided before importing numba (0.5 s) for small grids
            return "hurwitz"
        from . import kernels

        return "compiled" if kernels.available() else "hurwitz"
    if engine == "compiled":
        from . import kernels

        if not kernels.available():
            raise InputError("--engine compiled needs numba, which is not installed: "
                             "pip install 'slingstab[fast]' (or use --engine auto)")
    elif engine not in stability.ENGINES:
        raise ValueError(f"unknown engine {engine!r}")
    return engine


def sweep_response(
    mass_ratio,
    length,
    drag_weight,
    ballistic_ratio=1.0,
    thrust_lag=None,
    *,
    fields: tuple[str, ...] = (),
    engine: str = "auto",
    chunk_size: int = CHUNK_SIZE,
    progress: Optional[Callable[[int, int], None]] = None,
    memory_limit: Optional[int] = None,
) -> SweepResult:
    """Verdicts on the Cartesian product of the five parameter arrays.

    Parameters
    ----------
    mass_ratio, length, drag_weight, ballistic_ratio : float or 1-D array_like
        m̂ > 0, ℓ̂ > 0, D/W ≥ 0, b > 0 [-]; a number is a fixed value.
    thrust_lag : float or 1-D array_like, optional
        τ̂ = τ g/v ≥ 0 [-], inf allowed.  When given, the result has a fifth
        dimension for it; when not, τ̂ = 0 (the paper's thrust law) and the
        result is four-dimensional, exactly as without the lag.
    fields : tuple of str
        Continuous fields to return too, see :data:`FIELDS`.
    engine : {"auto", "compiled", "hurwitz", "eig"}
        ``"compiled"``: the numba grid kernel (:mod:`slingstab.kernels`);
        ``"hurwitz"``, ``"eig"``: :func:`slingstab.stability.verdicts` (``"hurwitz"``
        without fields at τ̂ = 0: :func:`slingstab.stability.grid_verdicts`, one D/W slice
        at a time);
        ``"auto"``: compiled for grids of at least :data:`COMPILED_THRESHOLD`
        points when numba is installed, else hurwitz.  All give the same verdicts.
    chunk_size : int
        Points evaluated at once by the numpy engines (bounds the memory of
        the batched linear algebra, not of the result).
    progress : callable(done, total), optional
        Called after each chunk (each D/W slice on the tensor-grid paths).
    memory_limit : int, optional
        Bytes the result may take; default half the physical memory.

    Raises
    ------
    InputError
        The result would not fit in ``memory_limit``; the message gives the size.

    Returns
    -------
    SweepResult
    """
    unknown = set(fields) - set(FIELDS)
    if unknown:
        raise ValueError(f"unknown sweep fields: {sorted(unknown)}")
    given = (mass_ratio, length, drag_weight, ballistic_ratio) + (() if thrust_lag is None else (thrust_lag,))
    axes = {p: _axis(v, p) for p, v in zip(PARAMETERS, given)}
    shape = tuple(len(a) for a in axes.values())
    total = math.prod(shape)  # Python ints: four 65536-point axes do not wrap to 0
    check_size(total, len(fields), memory_limit)
    engine = _resolve_engine(engine, total)
    if engine == "compiled" and not fields:
        return _tensor_grid(axes, shape, progress, _compiled_slice)
    if engine == "hurwitz" and not fields and not np.any(axes.get("thrust_lag", 0.0)):
        # verdicts only at τ̂ = 0: the closed form with the ℓ̂-independent work hoisted (same verdicts)
        return _tensor_grid(axes, shape, progress, _numpy_slice)
    if engine == "compiled":
        engine = "hurwitz"  # fields need flat chunks anyway: the same verdicts by numpy
    return _flat_chunks(axes, shape, fields, engine, max(1, int(chunk_size)), progress, thrust_lag is not None)


def _flat_chunks(axes, shape, fields, engine, chunk, progress, lagged) -> SweepResult:
    """The sweep in flat chunks of ``chunk`` points (any engine, any fields): verdicts, then fields."""
    total = math.prod(shape)
    lon = np.empty(total, dtype=np.uint8)
    lat = np.empty(total, dtype=np.uint8)
    out_fields = {f: np.empty(total) for f in fields}
    plain = tuple(f for f in fields if f not in _LAG_ANALYTIC)
    for start in range(0, total, chunk):
        stop = min(total, start + chunk)
        idx = np.unravel_index(np.arange(start, stop), shape)
        m, l, t, b = (axes[p][i] for p, i in zip(PARAMETERS[:4], idx))
        tau = axes["thrust_lag"][idx[4]] if lagged else 0.0
        lo, la, _ = stability.verdicts(m, l, t, b, engine=engine, thrust_lag=tau)
        lon[start:stop], lat[start:stop] = lo, la
        values = _fields(plain, m, l, t, b, lo, la, tau if lagged else None)
        values.update(_lag_analytic_fields(fields, m, l, t, b, tau))
        for name, value in values.items():
            out_fields[name][start:stop] = value
        if progress is not None:
            progress(stop, total)
    lon, lat = lon.reshape(shape), lat.reshape(shape)
    return SweepResult(
        axes=axes,
        longitudinal=lon,
        lateral=lat,
        combined=stability.combine(lon, lat),
        fields={k: v.reshape(shape) for k, v in out_fields.items()},
    )


def _compiled_slice(m, l, t, b, out, thrust_lag):
    from . import kernels

    kernels.classify_grid(m, l, t, b, out=out, thrust_lag=thrust_lag)


def _numpy_slice(m, l, t, b, out, thrust_lag):
    stability.grid_verdicts(m, l, t, b, out=out)  # τ̂ = 0 only: sweep_response checks


def _tensor_grid(axes, shape, progress, classify):
    """Verdicts only, by a tensor-grid classifier, one (τ̂, D/W) slice at a time.

    ``classify(m, l, t, b, out, thrust_lag)`` fills ``out`` (three uint8 arrays,
    shape (1, n_b, n_m̂, n_ℓ̂)) as :func:`slingstab.kernels.classify_grid` does.
    """
    n_m, n_l, n_t, n_b = shape[:4]
    tau = axes.get("thrust_lag", np.zeros(1))
    n_k = tau.size
    stored = (n_k, n_t, n_b, n_m, n_l)
    out = tuple(np.empty(stored, np.uint8) for _ in range(3))
    m, l, t, b = (axes[p] for p in PARAMETERS[:4])
    per_slice = n_b * n_m * n_l
    for ik in range(n_k):
        for it in range(n_t):
            classify(m, l, t[it:it + 1], b, tuple(a[ik, it:it + 1] for a in out), float(tau[ik]))
            if progress is not None:
                progress((ik * n_t + it + 1) * per_slice, n_k * n_t * per_slice)
    lon, lat, both = (a.transpose(3, 4, 1, 2, 0) for a in out)
    if "thrust_lag" not in axes:
        lon, lat, both = (a[..., 0] for a in (lon, lat, both))
    return SweepResult(axes=axes, longitudinal=lon, lateral=lat, combined=both, fields={})


# --------------------------------------------------------------------------
# Critical-length curves against airspeed (ℓ̂c against D/W and τ̂: slingstab.critical)
# --------------------------------------------------------------------------
@dataclass
class SpeedCurves:
    """Dimensional critical lengths against airspeed for one vehicle (SI).

    Attributes
    ----------
    speed : ndarray
        v [m/s].
    drag_weight : ndarray
        Load D/W at each speed [-].
    lateral, longitudinal : ndarray
        Each subsystem's critical length [m] (:func:`slingstab.critical.critical_length`: every shorter
        tether stable; 0 where none is); the lateral one is Eq. (18) wherever m̂ < 1, the longitudinal
        one the b ≠ 1 static boundary where nothing is lost before it (b from the helicopter drag
        area, else b = 1).
    asymptote : float
        (M+m)/K_L [m], the high-speed limit of Eq. (18).
    ballistic_ratio : float
        b (independent of speed).
    reference_speed, reference_lateral, reference_longitudinal : float
        The vehicle's own speed [m/s] and its critical lengths there [m].
    """

    speed: np.ndarray
    drag_weight: np.ndarray
    lateral: np.ndarray
    longitudinal: np.ndarray
    asymptote: float
    ballistic_ratio: float
    reference_speed: float
    reference_lateral: float
    reference_longitudinal: float


def critical_length_vs_speed(veh, speeds) -> SpeedCurves:
    """ℓc(v) for a :class:`~slingstab.vehicle.Vehicle`, K_L held fixed (Eq. 18 for the lateral static boundary).

    With a helicopter drag area, b = (K_H/M)/(K_L/m) is fixed too.  Each
    subsystem's value is its critical length, ℓ̂c(m̂, D/W(v), b) v²/g
    (:func:`slingstab.critical.critical_length`).
    """
    from . import critical

    v = _axis(speeds, "speed")
    M, m, g, kl = veh.helicopter_mass, veh.load_mass, veh.gravity, veh.load_drag_constant
    kh = veh.helicopter_drag_constant
    b = 1.0 if kh is None else (kh / M) / (kl / m)

    def curves(speed):
        dw = kl * speed**2 / (m * g)
        res = [critical.critical_length(m / M, float(d), b) for d in dw]
        unit = speed**2 / g
        lat = np.array([r.lateral.critical_length for r in res]) * unit
        lon = np.array([r.longitudinal.critical_length for r in res]) * unit
        return dw, lat, lon

    dw, lat, lon = curves(v)
    _, rlat, rlon = curves(np.array([veh.speed]))
    return SpeedCurves(
        speed=v, drag_weight=dw, lateral=lat, longitudinal=lon,
        asymptote=float(analytic.critical_length_asymptote(M, m, kl)), ballistic_ratio=float(b),
        reference_speed=float(veh.speed), reference_lateral=float(rlat[0]), reference_longitudinal=float(rlon[0]),
    )


# --------------------------------------------------------------------------
# CSV export (streamed in chunks; the caller supplies an open text file)
# --------------------------------------------------------------------------
GRID_COLUMNS = PARAMETERS + ("longitudinal", "lateral", "combined")


def _csv_numbers(values, parameter=False) -> np.ndarray:
    """Numbers as CSV text; a NaN or ±inf result (an undefined field, e.g. hurwitz without a complex pair)
    is an empty cell.  A ``parameter`` column keeps ``inf``: τ̂ = ∞ is a value of the thrust lag
    (constant thrust axes), not an undefined result."""
    def text(x):
        return f"{x + 0.0:.10g}" if math.isfinite(x) or (parameter and x == math.inf) else ""  # -0 is 0

    return np.array([text(x) for x in np.asarray(values, dtype=float).tolist()], dtype=object)


def write_grid_csv(fh, result: SweepResult, fields: tuple[str, ...] = (), chunk_rows: int = 200_000) -> int:
    """One row per grid point: the parameters, three verdicts, then ``fields``.

    The ``thrust_lag`` column is written when the sweep has a thrust-lag axis,
    so the paper's sweeps keep their exact columns.

    Returns
    -------
    rows : int
    """
    params = result.parameters
    fh.write(",".join(params + GRID_COLUMNS[len(PARAMETERS):] + tuple(fields)) + "\n")
    axis_text = [_csv_numbers(result.axes[p], parameter=True) for p in params]
    flat = [result.longitudinal.ravel(), result.lateral.ravel(), result.combined.ravel()]
    extra = [result.fields[f].ravel() for f in fields]
    total = result.size
    for start in range(0, total, chunk_rows):
        stop = min(total, start + chunk_rows)
        idx = np.unravel_index(np.arange(start, stop), result.shape)
        cols = [text[i] for text, i in zip(axis_text, idx)]
        cols += [stability.verdict_name(v[start:stop]) for v in flat]
        cols += [_csv_numbers(e[start:stop]) for e in extra]
        fh.write("\n".join(map(",".join, zip(*cols))) + "\n")
    return total


def write_rows_csv(fh, columns: dict, parameters=("thrust_lag",)) -> int:
    """Columns of equal length (numbers or strings) as CSV; returns the row count.

    The ``parameters`` columns keep ``inf`` (τ̂ = ∞ is a value); elsewhere a non-finite number is an empty cell.
    """
    names = list(columns)
    cols = [c if np.asarray(c).dtype.kind in "OUS" else _csv_numbers(c, parameter=name in parameters)
            for name, c in columns.items()]
    fh.write(",".join(names) + "\n")
    n = 0
    for row in zip(*cols):
        fh.write(",".join(str(x) for x in row) + "\n")
        n += 1
    return n


def parse_range_spec(text: str, name: str):
    """``"start:stop:num[:log]"`` or a number → (start, stop, num, spacing), nothing allocated.

    Raises
    ------
    ValueError
        With a one-line explanation.
    """
    parts = str(text).strip().split(":")
    try:
        if len(parts) not in (1, 3, 4):
            raise ValueError
        start = stop = parse_number(parts[0])
        num, spacing = 1, "value"
        if len(parts) > 1:
            stop = parse_number(parts[1])
            num, spacing = parse_count(parts[2]), (parts[3] if len(parts) == 4 else "linear")
    except OutOfRange as exc:
        raise ValueError(f"--{name}: {exc}") from None
    except ValueError:
        raise ValueError(f"--{name}: cannot read {text!r}; give a number or start:stop:num[:log] "
                         f"in digits 0-9, e.g. 0.05:3:60") from None
    if spacing not in ("linear", "log", "value"):
        raise ValueError(f"--{name}: spacing must be 'linear' or 'log' (got {spacing!r})")
    if not (math.isfinite(start) and math.isfinite(stop)):
        raise ValueError(f"--{name}: {'start and stop' if num > 1 or spacing != 'value' else 'the value'} "
                         f"must be finite")
    if spacing != "value" and not 2 <= num <= MAX_AXIS_POINTS:  # as a config's range (a fixed value: one number)
        raise ValueError(f"--{name}: num must be from 2 to {MAX_AXIS_POINTS:,} (got {num:,}); "
                         f"for one value give just the number")
    if spacing != "value" and start == stop:
        raise ValueError(f"--{name}: start and stop must differ (got {parts[0]}:{parts[1]}); "
                         f"for one value give just the number")
    if spacing == "log" and (start <= 0 or stop <= 0):
        raise ValueError(f"--{name}: log spacing needs start > 0 and stop > 0")
    return start, stop, num, spacing


def range_values(spec):
    """The values of a :func:`parse_range_spec` result: float or 1-D array."""
    start, stop, num, spacing = spec
    if spacing == "value":
        return start
    if spacing == "log":
        return np.geomspace(start, stop, num)
    with np.errstate(over="ignore", invalid="ignore"):
        values = np.linspace(start, stop, num)  # 1e308:-1e308 overflows stop - start
    if not np.isfinite(values).all():
        raise ValueError("the range's span overflows; give start and stop of smaller magnitude")
    return values


def parse_range(text: str, name: str):
    """``"start:stop:num"`` (linear), ``"start:stop:num:log"`` or a single number.

    Returns
    -------
    values : float or ndarray

    Raises
    ------
    ValueError
        With a one-line explanation.
    """
    try:
        return range_values(parse_range_spec(text, name))
    except ValueError as exc:
        msg = str(exc)
        raise ValueError(msg if msg.startswith("--") else f"--{name}: {msg}") from None
