"""The compiled grid classifier against the eigenvalue engine (not timed)."""
import numpy as np
import pytest

from slingstab import analytic, kernels, stability

pytestmark = pytest.mark.skipif(not kernels.available(), reason="numba is not installed")


def _grid(ax):
    return np.meshgrid(*ax, indexing="ij")


def test_grid_kernel_agrees_with_eigenvalues_on_random_grids(rng):
    for _ in range(3):
        ax = [np.sort(np.exp(rng.uniform(np.log(lo), np.log(hi), n))) for lo, hi, n in
              ((0.02, 5, 17), (0.05, 100, 23), (0.01, 5, 11), (0.05, 20, 7))]
        lon, lat, both = kernels.classify_grid(*ax)
        e_lon, e_lat = stability.eig_verdicts(*_grid(ax))
        np.testing.assert_array_equal(lon, e_lon)
        np.testing.assert_array_equal(lat, e_lat)
        np.testing.assert_array_equal(both, stability.combine(e_lon, e_lat))
        assert len(np.unique(lon)) >= 3


def test_grid_kernel_agrees_near_static_boundaries(rng):
    m = np.sort(rng.uniform(0.05, 3, 9))
    t = np.sort(rng.uniform(0.05, 3, 5))
    for b in (0.3, 1.0, 3.0):
        for mi in m:
            for ti in t:
                lc = float(analytic.critical_length_longitudinal(mi, ti, b))
                lcl = float(analytic.critical_length(mi, ti))
                lengths = np.sort(np.concatenate([lc * (1 + np.array([-1e-9, -1e-12, 1e-12, 1e-9])),
                                                  lcl * (1 + np.array([-1e-9, 1e-9]))]))
                ax = [np.array([mi]), lengths, np.array([ti]), np.array([b])]
                lon, lat, both = kernels.classify_grid(*ax)
                e_lon, e_lat = stability.eig_verdicts(*_grid(ax))
                far = np.abs(lengths / lc - 1) > 1e-10
                np.testing.assert_array_equal(lon.ravel()[far], e_lon.ravel()[far])
                np.testing.assert_array_equal(lat.ravel()[np.abs(lengths / lcl - 1) > 1e-10],
                                              e_lat.ravel()[np.abs(lengths / lcl - 1) > 1e-10])


def test_grid_kernel_agrees_near_dynamic_boundaries():
    # b = 1: Eq. (12) m̂ = 1 + cos²θe; lateral Eq. (16) m̂ = 1; just inside the static boundary
    for t in (0.2, 0.7, 1.5):
        mc = float(analytic.critical_mass_ratio_longitudinal(t))
        m = np.sort(np.concatenate([mc * (1 + np.array([-1e-9, 1e-9])), 1 + np.array([-1e-9, 1e-9])]))
        lengths = 0.5 * analytic.critical_length(m.max(), t) * np.array([0.1, 0.5, 0.9])
        ax = [m, lengths, np.array([t]), np.array([1.0])]
        lon, lat, both = kernels.classify_grid(*ax)
        e_lon, e_lat = stability.eig_verdicts(*_grid(ax))
        np.testing.assert_array_equal(lon, e_lon)
        np.testing.assert_array_equal(lat, e_lat)
        assert stability.DYNAMIC in lat and stability.DYNAMIC in lon


def test_kernels_reproduce_the_numpy_closed_form_bit_for_bit(rng):
    ax = [np.geomspace(0.02, 5, 31), np.geomspace(0.05, 100, 37), np.geomspace(0.01, 5, 13),
          np.geomspace(0.05, 20, 5)]
    lon, lat, both = kernels.classify_grid(*ax)
    h_lon, h_lat = stability.hurwitz_verdicts(*_grid(ax))
    np.testing.assert_array_equal(lon, h_lon)
    np.testing.assert_array_equal(lat, h_lat)


def test_exact_special_points():
    # Case II (D/W = 0) is marginal in both; m̂ = 1 exactly is the lateral dynamic boundary
    lon, lat, both = kernels.classify_grid([0.5, 1.0], [2.0], [0.0, 0.5], [1.0])
    assert lon[0, 0, 0, 0] == stability.MARGINAL and lat[0, 0, 0, 0] == stability.MARGINAL
    assert lat[1, 0, 1, 0] == stability.MARGINAL
