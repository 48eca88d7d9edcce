"""Verdicts on a finer grid near the boundaries of a 2-D verdict map (for the region fills).

A chart's grid samples the verdicts; a region thinner than one cell (the static
sliver between the divergence/oscillation divide and the static boundary, say)
shows there as isolated pixels.  Every cell whose four corners do not share one
verdict is divided (:func:`factor_for`) along each axis and the verdicts are
computed again at the new points; cells whose corners agree keep that verdict
(a region that touches no grid point stays unseen).
Pure numerics (numpy), no drawing.
"""
from __future__ import annotations

from typing import Callable

import numpy as np

from . import stability

#: Points along each axis of a refined map: about a panel's width in pixels at the default 200 dpi
#: (a finer mesh takes seconds to draw and shows nothing more).
POINTS = 640


def factor_for(n: int) -> int:
    """Subdivisions of each interval that bring an axis of ``n`` points to about :data:`POINTS` (1 beyond)."""
    return max(1, -(-(POINTS - 1) // max(n - 1, 1)))


def fine_axis(values, factor: int) -> np.ndarray:
    """``values`` with ``factor - 1`` points inserted in each interval; the given points kept exactly.

    The inserted points are geometric where ``values`` is a geometric sequence (a log axis), else
    linear.
    """
    a = np.asarray(values, dtype=float)
    if a.size < 2:
        return a.copy()
    t = np.linspace(0.0, 1.0, factor + 1)[:-1]
    ratios = a[1:] / a[:-1] if np.all(a > 0) else None
    geometric = ratios is not None and a.size > 2 and np.allclose(ratios, ratios[0], rtol=1e-9) \
        and not np.allclose(np.diff(a), a[1] - a[0], rtol=1e-9)
    if geometric:
        la = np.log(a)
        fine = np.exp(la[:-1, None] + np.diff(la)[:, None] * t)
    else:
        fine = a[:-1, None] + np.diff(a)[:, None] * t
    out = np.append(fine.ravel(), a[-1])
    out[::factor] = a
    return out


def refine_codes(codes, xs, ys, verdicts_at: Callable):
    """A verdict map ``codes[y, x]`` on a finer grid (:func:`factor_for` each axis), recomputed in mixed cells only.

    Parameters
    ----------
    codes : 2-D array of uint8, shape (len(ys), len(xs))
    xs, ys : 1-D arrays
        The axes of ``codes``.
    verdicts_at : callable(x, y) -> 1-D array of uint8
        The verdicts at flat arrays of points.

    Returns
    -------
    xf, ys_fine, fine : the fine axes and the verdicts on them, shape (len(yf), len(xf))
    """
    c = np.asarray(codes)
    if c.shape[0] < 2 or c.shape[1] < 2:
        return np.asarray(xs, float), np.asarray(ys, float), c.copy()
    fy, fx = factor_for(c.shape[0]), factor_for(c.shape[1])
    corner = c[:-1, :-1]
    mixed = (corner != c[1:, :-1]) | (corner != c[:-1, 1:]) | (corner != c[1:, 1:])
    xf, yf = fine_axis(xs, fx), fine_axis(ys, fy)

    def per_point(cells):
        fine = np.repeat(np.repeat(cells, fy, axis=0), fx, axis=1)
        return np.pad(fine, ((0, 1), (0, 1)), mode="edge")

    todo = per_point(mixed)
    todo[::fy, ::fx] = False  # the grid's own points are known
    fine = per_point(corner)
    fine[::fy, ::fx] = c
    jy, jx = np.nonzero(todo)
    if jy.size:
        fine[jy, jx] = verdicts_at(xf[jx], yf[jy])
    return xf, yf, fine


def refine_panels(result, subsystem: str, x: str, y: str):
    """A :class:`~slingstab.sweep.SweepResult` with the x and y axes refined (:func:`refine_codes`).

    Only the ``subsystem`` verdict array is filled (the other two are the same
    array); no fields.  Every combination of the other parameters (the panels)
    is refined separately.
    """
    from .sweep import SweepResult

    params = result.parameters
    ix, iy = params.index(x), params.index(y)
    codes = result.verdict(subsystem)
    axes = dict(result.axes)
    for p in (x, y):
        axes[p] = fine_axis(result.axes[p], factor_for(len(result.axes[p])))
    out = np.empty(tuple(len(axes[p]) for p in params), dtype=np.uint8)
    others = [p for p in params if p not in (x, y)]
    for combo in np.ndindex(*(len(result.axes[p]) for p in others)):
        fixed = dict(zip(others, (result.axes[p][i] for p, i in zip(others, combo))))
        where = dict(zip(others, combo))
        idx = tuple(where.get(p, slice(None)) for p in params)
        grid = codes[idx] if iy < ix else codes[idx].T

        def at(xv, yv, fixed=fixed):
            point = {**fixed, x: xv, y: yv}
            args = [np.broadcast_to(point[p], xv.shape) for p in params[:4]]
            verdict = stability.verdicts(*args, engine="hurwitz", thrust_lag=point.get("thrust_lag", 0.0))
            return {"longitudinal": verdict[0], "lateral": verdict[1], "combined": verdict[2]}[subsystem]

        _, _, fine = refine_codes(grid, result.axes[x], result.axes[y], at)
        out[idx] = fine if iy < ix else fine.T
    return SweepResult(axes=axes, longitudinal=out, lateral=out, combined=out)
