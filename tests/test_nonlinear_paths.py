"""nonlinear.rhs/forces: the float fast path (math) and the numpy-scalar path (complex step) agree."""
import math

import numpy as np
import pytest

from slingstab import nonlinear


@pytest.mark.parametrize("thrust_lag", [0.0, 0.7, math.inf])
def test_float_and_complex_paths_give_the_same_numbers(rng, thrust_lag):
    for _ in range(20):
        m, ell, dw, b = np.exp(rng.uniform(np.log([0.05, 0.2, 0.01, 0.1]), np.log([3.0, 30.0, 3.0, 10.0])))
        sys_ = nonlinear.SlungLoad.from_parameters(m, ell, dw, b, thrust_lag)
        y = sys_.trim_state() + rng.normal(0.0, 0.05, 9 if sys_.lagged else 7)
        fast = nonlinear.rhs(0.0, y, sys_, position=True)
        generic = nonlinear.rhs(0.0, y.astype(complex), sys_, position=True)
        assert fast.dtype == float and generic.dtype == complex
        np.testing.assert_allclose(generic.real, fast, rtol=1e-14, atol=1e-15)
        assert not generic.imag.any()
        a_h, a_l, tension, frames = nonlinear.forces(sys_, y)
        assert tension == nonlinear.tension(sys_, y)
        assert nonlinear.forces(sys_, y.astype(complex))[2].real == pytest.approx(tension, rel=1e-14)
        assert len(frames) == 6 and all(f.shape == (3,) for f in frames) and a_h.shape == a_l.shape == (3,)
        np.testing.assert_allclose(fast[-3:], y[0] * frames[0], rtol=1e-15)  # the helicopter velocity v e_t


def test_outside_the_model_range_gives_inf_not_an_exception():
    sys_ = nonlinear.SlungLoad.from_parameters(0.5, 2.0, 1.0, 0.7)
    y = sys_.trim_state()
    y[0] = 0.0  # v = 0: the flight-path angles are undefined
    with np.errstate(divide="ignore", invalid="ignore"):
        dy = nonlinear.rhs(0.0, y, sys_)
        assert np.isinf(dy[1]) and np.isfinite(dy[0])
        y = sys_.trim_state()
        y[6] = math.inf
        assert math.isnan(nonlinear.tension(sys_, y))
