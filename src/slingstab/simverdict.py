"""What a nonlinear run showed, in words and for JSON (no numerics, no drawing)."""
from __future__ import annotations


def stable_in_simulation(res):
    """True if the measured dominant exponent decays, False if it grows, None without one.

    Parameters
    ----------
    res : slingstab.simulation.SimulationResult
    """
    m = res.fit.measured
    return None if m is None else bool(m.real < 0)


def verdict_text(stable) -> str:
    """One phrase for :func:`stable_in_simulation`'s answer."""
    if stable is None:
        return "no measurable motion"
    return "decays (stable)" if stable else "grows (unstable)"
