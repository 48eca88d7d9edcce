"""Verdicts on a grid for Python callers: :func:`sweep_response` and its :meth:`SweepResponse.plot`.

In python-control's style, :func:`sweep_response` returns data and ``.plot()``
draws it.  Each parameter is a number (fixed, and dropped from the grid's
shape) or a 1-D array (an axis); the verdicts come from
:func:`slingstab.sweep.sweep_response` (the engines of
:mod:`slingstab.stability`, the compiled kernel for large grids).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import domain, stability, sweep

#: The engines a sweep may be asked for.
ENGINES = ("auto", "compiled", "hurwitz", "eig")
SUBSYSTEMS = ("combined", "longitudinal", "lateral")


@dataclass(frozen=True, eq=False)  # arrays inside: compare their fields, not the results
class SweepResponse:
    """Verdict codes on the grid of the array arguments of :func:`sweep_response`.

    Attributes
    ----------
    axes : dict of str to ndarray
        The 1-D array arguments, in parameter order (``mass_ratio``, ``length``, ``drag_weight``,
        ``ballistic_ratio``, ``thrust_lag``) [-]: the grid's dimensions.
    fixed : dict of str to float
        The scalar arguments [-].
    verdicts, longitudinal, lateral : ndarray of uint8, shape ``tuple(len(a) for a in axes.values())``
        Codes of the vehicle and of each subsystem (:func:`slingstab.stability.verdict_name`).
    """

    axes: dict
    fixed: dict
    verdicts: np.ndarray
    longitudinal: np.ndarray
    lateral: np.ndarray

    @property
    def shape(self) -> tuple[int, ...]:
        """The grid's shape: the array arguments' lengths."""
        return self.verdicts.shape

    @property
    def stable(self) -> np.ndarray:
        """True where the vehicle is stable (neither subsystem grows nor is marginal)."""
        return self.verdicts == stability.STABLE

    def names(self, subsystem: str = "combined") -> np.ndarray:
        """The verdicts as words (``'stable'``, ``'static'``, …), same shape."""
        return stability.verdict_name(self._codes(subsystem))

    def _codes(self, subsystem):
        domain.check_choice("subsystem", subsystem, SUBSYSTEMS)
        return self.verdicts if subsystem == "combined" else getattr(self, subsystem)

    def plot(self, ax=None, subsystem: str = "combined"):
        """Draw the verdicts: a region map for two array axes, a strip for one.

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Where to draw; default a new figure (no pyplot: nothing global changes).
        subsystem : {"combined", "longitudinal", "lateral"}

        Returns
        -------
        matplotlib.figure.Figure
            The figure drawn on.

        Raises
        ------
        ValueError
            No array axis, or more than two (fix the others to numbers), or an axis with inf.
        """
        from . import charts

        codes = self._codes(subsystem)
        if not 1 <= len(self.axes) <= 2:
            raise ValueError(f"plot draws one or two array axes (this sweep has {len(self.axes)}): "
                             "give the other parameters as numbers")
        for name, values in self.axes.items():
            if not np.isfinite(values).all():
                raise ValueError(f"plot: {name} has a value that is not finite (inf); a chart axis needs finite "
                                 "values: sweep the limit apart")
        return charts.verdict_map(self.axes, codes, self.fixed, subsystem, ax=ax)


def sweep_response(mass_ratio, length, drag_weight, ballistic_ratio=1.0, thrust_lag=0.0, *,
                   engine: str = "auto") -> SweepResponse:
    """Verdicts on the grid of the array arguments (numbers are fixed values).

    Parameters
    ----------
    mass_ratio, length, drag_weight, ballistic_ratio, thrust_lag : float or 1-D array_like
        m̂ = m/M, ℓ̂ = ℓ g/v², D/W = tan θe, b = (K_H/M)/(K_L/m), τ̂ = τ g/v [-].
    engine : {"auto", "compiled", "hurwitz", "eig"}
        As ``slingstab sweep --engine``; every engine gives the same verdicts.

    Returns
    -------
    SweepResponse
        ``.verdicts`` has the array arguments' lengths as its shape, in argument order.

    Raises
    ------
    TypeError
        An argument that is not real numbers, or an array of more than one dimension.
    ValueError
        A value without meaning (NaN, negative, …), an unknown engine, or a grid too large
        for memory, in the command line's words.

    Examples
    --------
    >>> import numpy as np
    >>> res = sweep_response(0.5, np.linspace(1, 20, 5), [0.5, 1.0, 2.0])
    >>> res.verdicts.shape
    (5, 3)
    >>> res.axes["length"]
    array([ 1.  ,  5.75, 10.5 , 15.25, 20.  ])
    >>> res.names()[:, 1]                       # D/W = 1: ℓ̂c = 4.24 by Eq. (13)
    array(['stable', 'static', 'static', 'static', 'static'], dtype=object)
    """
    domain.check_choice("engine", engine, ENGINES)
    given = dict(zip(sweep.PARAMETERS, (mass_ratio, length, drag_weight, ballistic_ratio, thrust_lag)))
    axes, fixed = {}, {}
    for name, value in given.items():
        domain.check_argument(name, value)
        a = np.asarray(value, dtype=float)
        if a.ndim > 1:
            raise TypeError(f"{name} must be a number or a 1-D array (got {a.ndim} dimensions)")
        if a.ndim == 1 and a.size == 0:
            raise ValueError(f"{name}: an empty array has no grid")
        (axes if a.ndim == 1 else fixed)[name] = a if a.ndim == 1 else float(a)
    lag = None if "thrust_lag" not in axes and fixed.get("thrust_lag") == 0 else given["thrust_lag"]
    res = sweep.sweep_response(*(given[p] for p in sweep.PARAMETERS[:4]), lag, engine=engine)
    drop = tuple(i for i, p in enumerate(res.parameters) if p not in axes)
    lon, lat, both = (np.squeeze(a, axis=drop) for a in (res.longitudinal, res.lateral, res.combined))
    return SweepResponse(axes=axes, fixed=fixed, verdicts=both, longitudinal=lon, lateral=lat)
