"""The closed forms of slingstab.analytic give, for plain numbers, the very floats their array form gives."""
import math

import numpy as np
import pytest

from slingstab import analytic

FORMS = [
    (analytic.critical_length, 2),
    (analytic.critical_length_longitudinal, 3),
    (analytic.critical_mass_ratio_longitudinal, 1),
    (analytic.speed_mode_eigenvalue, 1),
    (analytic.case2_frequency, 2),
    (analytic.static_length_factor, 4),
    (lambda m, l, t: analytic.case1_quadratic(m, l, t)[1], 3),
    (lambda t: analytic.trig(t)[0], 1),
]


@pytest.mark.parametrize("form,n", FORMS)
def test_floats_in_floats_out_bit_for_bit_the_array_values(rng, form, n):
    args = [np.exp(rng.uniform(np.log(0.01), np.log(20.0), 200)) for _ in range(n)]
    vectorized = np.asarray(form(*args))
    for k in range(200):
        scalar = form(*(float(a[k]) for a in args))
        assert type(scalar) is float
        assert scalar == vectorized[k]  # the same IEEE operations in the same order: not approximately


def test_numpy_scalars_and_0d_arrays_give_the_same_value():
    ref = analytic.critical_length(0.0751613, 1.54)
    assert analytic.critical_length(np.float64(0.0751613), np.float64(1.54)) == ref
    assert float(analytic.critical_length(np.array(0.0751613), np.array(1.54))) == ref
    assert isinstance(analytic.critical_length(np.array([0.0751613]), 1.54), np.ndarray)


def test_division_by_zero_is_infinite_for_floats_as_for_arrays():
    assert analytic.critical_length(0.5, 0.0) == math.inf == analytic.critical_length(np.array([0.5]), 0.0)[0]
    assert analytic.critical_length_longitudinal(0.5, 0.0, 2.0) == math.inf
    assert analytic.case2_frequency(0.5, 0.0) == math.inf
    assert math.isnan(analytic._divide(0.0, 0.0)) and analytic._divide(-1.0, 0.0) == -math.inf
    with np.errstate(divide="ignore"):
        assert analytic._divide(1.0, -0.0) == -math.inf == float(np.divide(1.0, np.array(-0.0)))
