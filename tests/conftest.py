import numpy as np
import pytest


@pytest.fixture
def rng():
    return np.random.default_rng(20261213)


def random_parameters(rng, n, *, b_one=False):
    """Log-uniform parameter points over the ranges a chart would cover."""
    m = np.exp(rng.uniform(np.log(0.02), np.log(5.0), n))
    l = np.exp(rng.uniform(np.log(0.05), np.log(100.0), n))
    t = np.exp(rng.uniform(np.log(0.01), np.log(5.0), n))
    b = np.ones(n) if b_one else np.exp(rng.uniform(np.log(0.05), np.log(20.0), n))
    return m, l, t, b
