"""The time histories of a simulation as a table: columns in the user's units, and its CSV.

Used by the ``simulate`` command (STEM.csv) and by the figure
(:mod:`slingstab.timeplot`); re-exported by :mod:`slingstab.simulation`.
"""
from __future__ import annotations

import math

import numpy as np


def history_table(res) -> tuple[list[str], np.ndarray]:
    """Column names and values of the time histories in the user's units.

    Nondimensional: time in v/g, speed in trim speeds, lengths in v²/g.
    Dimensional: seconds, m/s, metres and feet.  Angles in degrees.
    Tension in load weights (m g).

    Parameters
    ----------
    res : slingstab.simulation.SimulationResult

    Returns
    -------
    names : list of str
        Column names, the unit in each name's suffix.
    values : ndarray (N, columns)
    """
    from .vehicle import FOOT

    ts, ls = res.time_scale, res.length_scale
    deg = np.degrees
    s = res.states
    cols = {}
    if res.dimensional:
        cols["time_s"] = res.time * ts
        cols["speed_m_s"] = s[0] * ls / ts
    else:
        cols["time"] = res.time
        cols["speed"] = s[0]
    cols["u"] = s[0] / res.trim[0] - 1.0
    cols["gamma_deg"] = deg(s[1])
    cols["heading_phi_deg"] = deg(s[2])
    cols["theta_deg"] = deg(s[3])
    cols["lambda_deg"] = deg(s[4])
    rate_unit = "deg_s" if res.dimensional else "deg_per_unit"
    cols[f"theta_dot_{rate_unit}"] = deg(s[5]) / ts
    cols[f"lambda_dot_{rate_unit}"] = deg(s[6]) / ts
    if s.shape[0] > 7:  # thrust lag: the thrust axes' pitch and heading
        cols["thrust_gamma_T_deg"] = deg(s[7])
        cols["thrust_psi_T_deg"] = deg(s[8])
    for axis, row in zip("xyz", res.load_position):
        if res.dimensional:
            cols[f"load_{axis}_rel_m"] = row * ls
            cols[f"load_{axis}_rel_ft"] = row * ls / FOOT
        else:
            cols[f"load_{axis}_rel"] = row
    climb = -(res.helicopter_position[2])
    if res.dimensional:
        cols["helicopter_altitude_change_m"] = climb * ls
        cols["helicopter_altitude_change_ft"] = climb * ls / FOOT
    else:
        cols["helicopter_altitude_change"] = climb
    cols["tension_per_load_weight"] = res.tension / res.load_weight
    return list(cols), np.column_stack(list(cols.values()))


def history_csv(res) -> str:
    """:func:`history_table` as CSV text (10 significant digits; empty where not finite)."""
    names, values = history_table(res)
    lines = [",".join(names)]
    lines += [",".join(f"{x:.10g}" if math.isfinite(x) else "" for x in row) for row in values]  # no NaN in CSV
    return "\n".join(lines) + "\n"
