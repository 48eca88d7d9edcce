"""slingstab: stability of a helicopter carrying a slung load.

Built on Cliff & Bailey, "Dynamic stability of a translating vehicle with a
simple sling load", J. Aircraft 12(10), 1975.  The core is unitless and
vectorized::

    >>> import slingstab
    >>> A = slingstab.longitudinal_matrix(0.5, 5.0, 1.0, 1.0)   # x = [u, γ, q, δ]
    >>> lon, lat, both = slingstab.verdicts(0.5, 5.0, 1.0, 1.0)
"""
from .model import (
    equilibrium,
    lateral_coefficients,
    lateral_matrix,
    longitudinal_coefficients,
    longitudinal_matrix,
    nondimensionalize,
)
from .stability import DYNAMIC, MARGINAL, STABLE, STATIC, verdict_name, verdicts

__version__ = "0.1.0"

__all__ = [
    "DYNAMIC", "MARGINAL", "STABLE", "STATIC", "equilibrium", "lateral_coefficients", "lateral_matrix",
    "longitudinal_coefficients", "longitudinal_matrix", "nondimensionalize", "verdict_name", "verdicts",
]
