"""slingstab: stability of a helicopter carrying a slung load.

Built on Cliff & Bailey, "Dynamic stability of a translating vehicle with a
simple sling load", J. Aircraft 12(10), 1975.  The functions below are what the
command line prints; each returns data (``*_response``, ``modes``) that a
``.plot()`` or ``str()`` shows::

    >>> import slingstab
    >>> res = slingstab.modes(0.5, 2.0, 1.0)                     # m̂, ℓ̂, D/W (b = 1, τ̂ = 0)
    >>> res.verdict
    'stable'
    >>> veh = slingstab.Vehicle.ch54()                           # dimensional: times in seconds
    >>> slingstab.modes(vehicle=veh, tether="200 ft").time_unit
    's'
    >>> slingstab.sweep_response(0.5, [1.0, 20.0], 1.0).names()
    array(['stable', 'static'], dtype=object)
    >>> slingstab.critical_length(0.5, 1.0).critical_length      # Eq. (13): every shorter tether is stable
    4.242640687119286
"""
__version__ = "1.0.0"

# Exports resolve on first use (PEP 562) so that the command line starts
# without importing numpy.
_EXPORTS = {
    "model_assumptions": "assumptions",
    "critical_length": "critical",
    "CriticalLength": "critical",
    "critical_length_vs_drag": "critical",
    "critical_length_vs_lag": "critical",
    "equilibrium": "model",
    "lateral_coefficients": "model",
    "lateral_matrix": "model",
    "longitudinal_coefficients": "model",
    "longitudinal_matrix": "model",
    "nondimensionalize": "model",
    "DYNAMIC": "stability",
    "MARGINAL": "stability",
    "STABLE": "stability",
    "STATIC": "stability",
    "growth_rate": "stability",
    "verdict_name": "stability",
    "verdicts": "stability",
    "modes": "modal",
    "ModesResult": "modal",
    "sweep_response": "grid",
    "SweepResponse": "grid",
    "simulate_response": "simulation",
    "SimulationResult": "simulation",
    # figures of the results above (matplotlib is imported on first use, its backend left alone)
    "stability_region_plot": "charts",
    "growth_rate_plot": "charts",
    "critical_length_plot": "charts",
    "critical_length_lag_plot": "charts",
    "critical_length_speed_plot": "charts",
    "stability_region_speed_plot": "charts",
    "verdict_map": "charts",
    "response_figure": "timeplot",
    "Vehicle": "vehicle",
    "ch54": "vehicle",
    "Nondimensional": "scaling",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name):
    if name in _EXPORTS:
        import importlib

        return getattr(importlib.import_module(f".{_EXPORTS[name]}", __name__), name)
    raise AttributeError(f"module 'slingstab' has no attribute {name!r}")


def __dir__():
    return sorted(list(globals()) + __all__)
