"""Figure of a nonlinear time response (matplotlib object API, Agg canvas, no pyplot).

Drawn from a :class:`slingstab.simulation.SimulationResult` and its table
(:func:`slingstab.history.history_table`); matplotlib is imported only when a
figure is made.
"""
from __future__ import annotations

import math
import textwrap

from . import raster

_SIZE = raster.FIGURE_INCHES["simulate"]  # [in]
#: Smallest span of a panel's y axis, in the panel's own unit (%, deg, v²/g or ft, m g): an
#: unexcited coordinate moves by round-off only (~1e-12) and must not be blown up to fill its panel.
MIN_SPAN = 1e-3


def response_figure(res, title=None):
    """Time histories of speed, γ, heading, θ, λ, load position, tension and altitude.

    Parameters
    ----------
    res : slingstab.simulation.SimulationResult
    title : str, optional
        First line of the title (default "Nonlinear response of helicopter + slung load"); the
        lines below carry every parameter that sets the picture and the measured modes.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from .history import history_table

    names, values = history_table(res)
    col = {n: values[:, i] for i, n in enumerate(names)}
    fig = Figure(figsize=_SIZE)
    FigureCanvasAgg(fig)
    ax = fig.subplots(4, 2, sharex=True).ravel()
    t = col["time_s" if res.dimensional else "time"]
    _flight_path_panels(ax[:3], t, col)
    _tether_panels(ax[3:7], t, col, res)
    unit = "ft" if res.dimensional else "v²/g"
    ax[7].plot(t, col["helicopter_altitude_change_ft" if res.dimensional else "helicopter_altitude_change"],
               color="C6")
    ax[7].set_ylabel(f"helicopter altitude change [{unit}]")
    if res.slack:
        for a in ax:
            a.axvline(res.slack_time * res.time_scale, color="r", lw=0.8, ls=":")
        ax[6].annotate("slack: model invalid", (res.slack_time * res.time_scale, 0.0), color="r", fontsize=8)
    for a in ax[-2:]:
        a.set_xlabel(f"time [{res.time_unit}]")
    for a in ax:
        a.grid(True, lw=0.4, alpha=0.6)
        _minimum_span(a)
    lines = title_lines(res, title)
    fig.suptitle("\n".join(lines), fontsize=10, y=1 - 0.08 / _SIZE[1], va="top")
    _fixed_layout(fig, len(lines))
    return fig


def _flight_path_panels(ax, t, col):
    """Speed change, flight-path angle and heading (with the thrust axes beside them under a lag)."""
    ax[0].plot(t, 100 * col["u"], color="C0")
    ax[0].set_ylabel("speed change u = Δv/v [%]")
    ax[1].plot(t, col["gamma_deg"], color="C1")
    ax[1].set_ylabel("flight-path angle γ [deg]")
    ax[2].plot(t, col["heading_phi_deg"], color="C2")
    ax[2].set_ylabel("heading φ [deg]")
    if "thrust_gamma_T_deg" in col:
        ax[1].plot(t, col["thrust_gamma_T_deg"], color="C1", ls="--", lw=0.9, label="thrust axes γ_T")
        ax[2].plot(t, col["thrust_psi_T_deg"], color="C2", ls="--", lw=0.9, label="thrust axes ψ_T")
        for a in ax[1:3]:
            a.legend(loc="best", fontsize=8)


def _tether_panels(ax, t, col, res):
    """Tether angles, the load's position relative to the helicopter and the tension."""
    theta_e = math.degrees(res.trim[3])
    ax[0].plot(t, col["theta_deg"], color="C3")
    ax[0].axhline(theta_e, color="0.6", lw=0.8, ls="--", label=f"trim θe = {theta_e:.2f}°")
    ax[0].set_ylabel("tether polar angle θ [deg]")
    ax[0].legend(loc="best", fontsize=8)
    ax[1].plot(t, col["lambda_deg"] - 180.0, color="C4")
    ax[1].set_ylabel("tether azimuth λ − 180° [deg]")
    suffix = "_ft" if res.dimensional else ""
    for axis, c in zip("xyz", ("C0", "C1", "C2")):
        key = f"load_{axis}_rel{suffix}"
        ax[2].plot(t, col[key] - col[key][0], color=c, label=f"Δ{axis}")
    ax[2].set_ylabel(f"load position rel. helicopter,\nchange from start [{'ft' if res.dimensional else 'v²/g'}]")
    ax[2].legend(loc="best", fontsize=8, title="x fwd, y right, z down", title_fontsize=7)
    trim = res.trim_tension / res.load_weight
    ax[3].plot(t, col["tension_per_load_weight"], color="C5")
    ax[3].axhline(trim, color="0.6", lw=0.8, ls="--", label="trim")
    if res.tension_min < 0.25 * trim:
        ax[3].axhline(0.0, color="k", lw=0.8)
    ax[3].set_ylabel("tether tension T / (m g)")
    ax[3].legend(loc="best", fontsize=8)


def _minimum_span(ax):
    """Widen the y axis to :data:`MIN_SPAN` about its middle when the data span less."""
    lo, hi = ax.dataLim.intervaly
    if math.isfinite(lo) and math.isfinite(hi) and hi - lo < MIN_SPAN:
        mid = 0.5 * (lo + hi)
        ax.set_ylim(mid - 0.5 * MIN_SPAN, mid + 0.5 * MIN_SPAN)


def title_lines(res, title=None) -> list:
    """The figure's title: what was simulated (every parameter that sets the picture) and what was measured."""
    from .simverdict import fmt_rate

    ts, unit = res.time_scale, res.time_unit
    m, ell, dw, b = res.params
    tau = "∞" if math.isinf(res.thrust_lag) else f"{res.thrust_lag:.4g}"
    pert = ", ".join(f"{k}={v:g}" for k, v in res.perturbation.items())
    lines = [title or "Nonlinear response of helicopter + slung load",
             f"m̂={m:.4g}, ℓ̂={ell:.4g}, D/W={dw:.4g}, b={b:.4g}, τ̂={tau}; perturbation {pert}; {res.method}, "
             f"rtol={res.rtol:g}"]
    for fit in res.fits.values():
        predicted = fmt_rate(fit.predicted / ts, unit)
        if fit.discarded or fit.measured is None:
            why = "the response left the linear range" if fit.discarded else "no motion"
            lines.append(f"{fit.subsystem}: no eigenvalue measured ({why}), predicted ({fit.predicted_mode}) "
                         f"λ = {predicted}")
            continue
        lines.append(f"{fit.subsystem}: measured λ = {fmt_rate(fit.measured / ts, unit)} (t ≤ {fit.window * ts:.3g} "
                     f"{unit}), predicted ({fit.predicted_mode}) λ = {predicted}, |Δλ|/|λ| = {fit.relative_error:.2g}")
    lines.extend(textwrap.wrap(f"simulation: {res.verdict.text}", 120))
    return lines


def _fixed_layout(fig, title_lines):
    """Margins in inches for this one fixed arrangement of panels.

    A layout engine ("constrained") measures every tick label and redraws
    the figure twice to place the panels; here the panels, labels and fonts
    are always the same (tick labels are kept short by the axis offset text),
    so fixed margins give the same picture in half the drawing time.
    """
    w, h = _SIZE
    top = 0.08 + 0.19 * title_lines + 0.12  # suptitle lines of 10 pt, then a gap
    fig.subplots_adjust(left=0.95 / w, right=1 - 0.12 / w, bottom=0.5 / h, top=1 - top / h,
                        wspace=1.25 / (w / 2 - 0.55), hspace=0.28 / (h / 4 - 0.5))
