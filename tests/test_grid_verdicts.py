"""stability.grid_verdicts (numpy, ℓ̂-independent work hoisted) against the flat closed form and the kernel.

Not timed: the benchmark measures speed.  These tests run with or without numba.
"""
import numpy as np
import pytest

from slingstab import analytic, kernels, stability, sweep


def _reference(ax):
    """The kernel's verdicts, stored (n_D/W, n_b, n_m̂, n_ℓ̂): compiled, or its body as plain Python."""
    m, l, t, b = (np.asarray(a, dtype=float) for a in ax)
    out = tuple(np.empty((t.size, b.size, m.size, l.size), np.uint8) for _ in range(3))
    if kernels.available():
        kernels.classify_grid(m, l, t, b, out=out)
    else:  # without numba the body's helpers are plain functions
        kernels._grid_body(m, l, t, b, *out)
    return tuple(a.transpose(2, 3, 0, 1) for a in out)


def _edge_axes():
    """D/W = 0 and tiny, b ≠ 1, m̂ at and around 1 and 1 + cos²θe, ℓ̂ at and around the critical lengths."""
    t = np.array([0.0, 1e-8, 0.05, 0.4, 1.0, 3.0])
    b = np.array([0.05, 1.0, 3.0])
    mc = np.asarray(analytic.critical_mass_ratio_longitudinal(t[1:]))  # 1 + cos²θe
    near = lambda x: np.concatenate([x, np.nextafter(x, 0), np.nextafter(x, np.inf), x * (1 - 1e-12),  # noqa: E731
                                     x * (1 + 1e-12), x * (1 - 1e-9), x * (1 + 1e-9)])
    m = np.unique(np.concatenate([[0.3, 2.5], near(np.array([1.0])), near(mc)]))
    mm, tt, bb = (x.ravel() for x in np.meshgrid(m[::4], t[2:], b, indexing="ij"))
    lc = np.concatenate([analytic.critical_length(mm, tt), analytic.critical_length_longitudinal(mm, tt, bb)])
    l = np.unique(np.concatenate([np.geomspace(0.05, 100, 9), near(lc[::7])]))
    return [m, l, t, b]


def test_edge_grid_equals_the_flat_closed_form_and_the_kernel():
    ax = _edge_axes()
    lon, lat, both = stability.grid_verdicts(*ax)
    h_lon, h_lat = stability.hurwitz_verdicts(*np.meshgrid(*ax, indexing="ij"))
    np.testing.assert_array_equal(lon, h_lon)
    np.testing.assert_array_equal(lat, h_lat)
    np.testing.assert_array_equal(both, stability.combine(h_lon, h_lat))
    for got, ref in zip((lon, lat, both), _reference(ax)):
        np.testing.assert_array_equal(got, ref)
    # the grid does reach the boundaries: every verdict kind shows up
    assert {stability.STABLE, stability.STATIC, stability.DYNAMIC, stability.MARGINAL} <= set(np.unique(both))
    assert stability.MARGINAL in lon[:, :, 0] and stability.MARGINAL in lat[:, :, 0]  # D/W = 0: Case II


def test_blocks_threads_and_out_do_not_change_the_verdicts():
    ax = _edge_axes()
    ref = stability.grid_verdicts(*ax)
    shape = (ax[2].size, ax[3].size, ax[0].size, ax[1].size)
    for block, threads in ((1, 1), (1, 2), (7 * ax[1].size, 2), (10**9, 1)):
        out = tuple(np.full(shape, 255, np.uint8) for _ in range(3))
        got = stability.grid_verdicts(*ax, out=out, block=block, threads=threads)
        for g, r in zip(got, ref):
            np.testing.assert_array_equal(g, r)
        assert all(np.shares_memory(g, o) for g, o in zip(got, out))


def test_out_must_be_contiguous():
    ax = [np.array([0.5, 2.0]), np.geomspace(0.1, 10, 4), np.array([0.3]), np.array([1.0, 2.0])]
    out = tuple(np.empty((1, 2, 2, 4), np.uint8).transpose(0, 2, 1, 3) for _ in range(3))  # b, m̂ swapped
    with pytest.raises(ValueError):
        stability.grid_verdicts(*ax, out=out)


def test_sweep_hurwitz_verdicts_only_goes_through_the_grid_path():
    ax = [np.geomspace(0.02, 5, 9), np.geomspace(0.05, 100, 11), np.array([0.0, 0.1, 1.0]), np.array([0.5, 1.0])]
    done = []
    r = sweep.sweep_response(*ax, engine="hurwitz", progress=lambda d, t: done.append((d, t)))
    assert done == [(k * 9 * 11 * 2, 3 * 9 * 11 * 2) for k in (1, 2, 3)]  # one D/W slice at a time
    flat = sweep.sweep_response(*ax, engine="hurwitz", fields=("eq16",))  # fields: the flat chunks
    lon, lat, both = stability.verdicts(*np.meshgrid(*ax, indexing="ij"))
    for name, ref in zip(("longitudinal", "lateral", "combined"), (lon, lat, both)):
        np.testing.assert_array_equal(getattr(r, name), getattr(flat, name))
        np.testing.assert_array_equal(getattr(r, name), ref)
    assert r.shape == flat.shape == (9, 11, 3, 2)


def test_sweep_thrust_lag_axis():
    ax = [np.geomspace(0.02, 5, 5), np.geomspace(0.05, 100, 6), np.array([0.2, 1.0]), 1.0]
    zero = sweep.sweep_response(*ax, thrust_lag=[0.0, 0.0], engine="hurwitz")
    assert zero.shape == (5, 6, 2, 1, 2)
    lagged = sweep.sweep_response(*ax, thrust_lag=[0.0, 1.0], engine="hurwitz")  # τ̂ > 0: the flat path
    for name in ("longitudinal", "lateral", "combined"):
        np.testing.assert_array_equal(getattr(zero, name)[..., 1], getattr(lagged, name)[..., 0])
    lon, lat, both = stability.verdicts(*np.meshgrid(*(np.atleast_1d(a) for a in ax), indexing="ij"),
                                        thrust_lag=1.0)
    np.testing.assert_array_equal(lagged.combined[..., 1], both)


#: The auto engine's sweep of 10⁶ points in an interpreter that cannot import numba (as on an
#: install without the ``fast`` extra), compared with the flat closed form there.
WITHOUT_NUMBA = """
import sys
sys.modules["numba"] = None  # import numba raises ImportError, as when it is not installed
import numpy as np
from slingstab import stability, sweep
ax = [np.geomspace(0.02, 5, 100), np.geomspace(0.05, 100, 100), np.geomspace(0.01, 5, 50), np.array([1.0, 2.0])]
assert sweep.engine_for("auto", 10**6) == "hurwitz"
r = sweep.sweep_response(*ax, engine="auto")
assert r.size >= sweep.COMPILED_THRESHOLD
lon, lat, both = stability.verdicts(*np.meshgrid(*ax, indexing="ij"))
for name, ref in zip(("longitudinal", "lateral", "combined"), (lon, lat, both)):
    np.testing.assert_array_equal(getattr(r, name), ref)
assert "numba" not in {m.split(".")[0] for m in sys.modules if sys.modules[m] is not None}
print("ok")
"""


def test_auto_without_numba_uses_the_numpy_engine():
    import subprocess
    import sys

    r = subprocess.run([sys.executable, "-c", WITHOUT_NUMBA], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0 and r.stdout == "ok\n", r.stderr


def test_grid_codes_are_verdicts_on_every_numpy():
    """Whatever bytes a numpy build stores for True in boolean comparisons (numpy 1.24.0 stores 254 on
    some CPUs, 1 or 254 on others), the grid's uint8 codes are verdicts 0-4 equal to the scalar test's."""
    ax = _edge_axes()
    lon, lat, both = stability.grid_verdicts(*ax)
    for codes in (lon, lat, both):
        assert set(np.unique(codes).tolist()) <= {0, 1, 2, 3, 4}
    ref_lon, ref_lat, ref_both = stability.verdicts(*np.meshgrid(*ax, indexing="ij"))
    np.testing.assert_array_equal(lon, ref_lon)
    np.testing.assert_array_equal(lat, ref_lat)
    np.testing.assert_array_equal(both, ref_both)
