"""Figure of a nonlinear time response (matplotlib object API, Agg, no pyplot)."""
from __future__ import annotations

import math
import textwrap


def _fmt_lambda(z, unit):
    if z is None:
        return "—"
    if z.imag:
        return f"{z.real:+.4g} ± {abs(z.imag):.4g}i 1/{unit}"
    return f"{z.real:+.4g} 1/{unit}"


def response_figure(res, title=None):
    """Time histories of speed, γ, heading, θ, λ, load position and tension.

    Parameters
    ----------
    res : slingstab.simulation.SimulationResult
    title : str, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from .history import history_table

    names, values = history_table(res)
    col = {n: values[:, i] for i, n in enumerate(names)}
    dim = res.dimensional
    t = col["time_s" if dim else "time"]
    tunit = "s" if dim else "v/g"
    lunit = "ft" if dim else "v²/g"

    fig = Figure(figsize=_SIZE)
    FigureCanvasAgg(fig)
    axes = fig.subplots(4, 2, sharex=True)
    ax = axes.ravel()

    ax[0].plot(t, 100 * col["u"], color="C0")
    ax[0].set_ylabel("speed change u = Δv/v [%]")
    ax[1].plot(t, col["gamma_deg"], color="C1")
    ax[1].set_ylabel("flight-path angle γ [deg]")
    ax[2].plot(t, col["heading_phi_deg"], color="C2")
    ax[2].set_ylabel("heading φ [deg]")
    if "thrust_gamma_T_deg" in col:  # thrust lag: the thrust axes beside the flight path's
        ax[1].plot(t, col["thrust_gamma_T_deg"], color="C1", ls="--", lw=0.9, label="thrust axes γ_T")
        ax[2].plot(t, col["thrust_psi_T_deg"], color="C2", ls="--", lw=0.9, label="thrust axes ψ_T")
        for a in ax[1:3]:
            a.legend(loc="best", fontsize=8)
    theta_e = math.degrees(res.trim[3])
    ax[3].plot(t, col["theta_deg"], color="C3")
    ax[3].axhline(theta_e, color="0.6", lw=0.8, ls="--", label=f"trim θe = {theta_e:.2f}°")
    ax[3].set_ylabel("tether polar angle θ [deg]")
    ax[3].legend(loc="best", fontsize=8)
    ax[4].plot(t, col["lambda_deg"] - 180.0, color="C4")
    ax[4].set_ylabel("tether azimuth λ − 180° [deg]")
    suffix = "_ft" if dim else ""
    for axis, c in zip("xyz", ("C0", "C1", "C2")):
        key = f"load_{axis}_rel{suffix}"
        ax[5].plot(t, col[key] - col[key][0], color=c, label=f"Δ{axis}")
    ax[5].set_ylabel(f"load position rel. helicopter,\nchange from start [{lunit}]")
    ax[5].legend(loc="best", fontsize=8, title="x fwd, y right, z down", title_fontsize=7)
    ax[6].plot(t, col["tension_per_load_weight"], color="C5")
    ax[6].axhline(res.trim_tension / res.load_weight, color="0.6", lw=0.8, ls="--", label="trim")
    if res.tension_min < 0.25 * res.trim_tension / res.load_weight:
        ax[6].axhline(0.0, color="k", lw=0.8)
    ax[6].set_ylabel("tether tension T / (m g)")
    ax[6].legend(loc="best", fontsize=8)
    if res.slack:
        for a in ax:
            a.axvline(res.slack_time * res.time_scale, color="r", lw=0.8, ls=":")
        ax[6].annotate("slack: model invalid", (res.slack_time * res.time_scale, 0.0), color="r", fontsize=8)
    alt_key = "helicopter_altitude_change_ft" if dim else "helicopter_altitude_change"
    ax[7].plot(t, col[alt_key], color="C6")
    ax[7].set_ylabel(f"helicopter altitude change [{lunit}]")
    for a in axes[-1]:
        a.set_xlabel(f"time [{tunit}]")
    locator = _in_view_locator()
    for a in ax:
        a.grid(True, lw=0.4, alpha=0.6)
        a.xaxis.set_major_locator(locator())
        a.yaxis.set_major_locator(locator())

    ts = res.time_scale
    m, ell, dw, b = res.params
    head = title or "Nonlinear response of helicopter + slung load"
    pert = ", ".join(f"{k}={v:g}" for k, v in res.perturbation.items())
    lines = [head, f"m̂={m:.4g}, ℓ̂={ell:.4g}, D/W={dw:.4g}, b={b:.4g}; perturbation {pert}; {res.method}"]
    for fit in res.fits.values():
        meas = None if fit.measured is None else fit.measured / ts
        if fit.discarded:
            lines.append(f"{fit.subsystem}: no eigenvalue measured (the response left the linear range), predicted "
                         f"({fit.predicted_mode}) λ = {_fmt_lambda(fit.predicted / ts, tunit)}")
            continue
        lines.append(f"{fit.subsystem}: measured λ = {_fmt_lambda(meas, tunit)}, predicted ({fit.predicted_mode}) "
                     f"λ = {_fmt_lambda(fit.predicted / ts, tunit)}"
                     + ("" if math.isnan(fit.relative_error) else f", |Δλ|/|λ| = {fit.relative_error:.2g}"))
    verdict = getattr(res, "verdict", None)
    if verdict is not None and verdict.kind == "nonlinear":
        lines.extend(textwrap.wrap(f"simulation: {verdict.text}", 120))
    fig.suptitle("\n".join(lines), fontsize=10, y=1 - 0.08 / _SIZE[1], va="top")
    _fixed_layout(fig, len(lines))
    return fig


_SIZE = (11.0, 10.0)  # [in]


def _in_view_locator():
    """matplotlib's AutoLocator without the ticks it places beyond the view limits.

    AutoLocator returns about one tick past each end of the axis; matplotlib
    builds a tick object (five artists) for each and then draws only those
    inside the view.  Dropping them before saves a quarter of the 140 tick
    objects of this figure and draws the same picture: the ticks drawn are the
    same, and ScalarFormatter's offset, exponent and decimals depend on the
    in-view ticks only (its decimals are those of the tick step; with fewer than
    two ticks in view the full list is kept, as it also looks at the limits).
    """
    import numpy as np
    from matplotlib.ticker import AutoLocator

    class InViewLocator(AutoLocator):
        def __call__(self):
            locs = np.asarray(super().__call__())
            lo, hi = sorted(self.axis.get_view_interval())
            pad = 1e-6 * (hi - lo)  # wider than matplotlib's own "inside" test: never drops a drawn tick
            inside = locs[(locs >= lo - pad) & (locs <= hi + pad)]
            return inside if inside.size >= 2 else locs

    return InViewLocator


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
