"""slingstab: stability of a helicopter carrying a slung load.

Built on Cliff & Bailey, "Dynamic stability of a translating vehicle with a
simple sling load", J. Aircraft 12(10), 1975.  The core is unitless and
vectorized::

    >>> import slingstab
    >>> A = slingstab.longitudinal_matrix(0.5, 5.0, 1.0, 1.0)   # x = [u, γ, q, δ]
    >>> lon, lat, both = slingstab.verdicts(0.5, 5.0, 1.0, 1.0)
    >>> slingstab.critical_length(0.5, 1.0).critical_length      # Eq. (13): every shorter tether is stable
    4.242640687119286
"""
__version__ = "1.0.0"

# Exports resolve on first use (PEP 562) so that the command line starts
# without importing numpy.
_EXPORTS = {
    "model_assumptions": "assumptions",
    "critical_length": "critical",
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
    "verdict_name": "stability",
    "verdicts": "stability",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name):
    if name in _EXPORTS:
        import importlib

        return getattr(importlib.import_module(f".{_EXPORTS[name]}", __name__), name)
    raise AttributeError(f"module 'slingstab' has no attribute {name!r}")


def __dir__():
    return sorted(list(globals()) + __all__)
