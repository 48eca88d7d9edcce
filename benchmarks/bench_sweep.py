"""Sweep-engine benchmark: points per second per engine, 4-D sweep, CLI start-up.

    python benchmarks/bench_sweep.py           # a table
    python benchmarks/bench_sweep.py --json    # one JSON object
    python benchmarks/bench_sweep.py --no-numba   # as if numba were not installed (numpy engine)

All engines classify the same grid of points (both subsystems, with the kind
of instability).  The compiled reference is a plain C loop
(benchmarks/reference.c) built here with the machine's C compiler.  Ratios,
not absolute times, are the claim: they are what carries over to another
machine.
"""
from __future__ import annotations

import argparse
import ctypes
import json
import os
import platform
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(ROOT / "src"))


def hide_numba() -> str:
    """Make ``import numba`` fail here and in child processes (the numpy-only figures); returns the shim dir."""
    shim = Path(tempfile.mkdtemp()) / "numba"
    shim.mkdir()
    (shim / "__init__.py").write_text('raise ImportError("numba hidden by bench_sweep.py --no-numba")\n')
    sys.path.insert(0, str(shim.parent))
    os.environ["PYTHONPATH"] = os.pathsep.join(filter(None, [str(shim.parent), os.environ.get("PYTHONPATH")]))
    return str(shim.parent)


if "--no-numba" in sys.argv:
    hide_numba()

from slingstab import kernels, stability  # noqa: E402


def child_env():
    """Environment of the child processes: this checkout's sources first, an inherited PYTHONPATH kept."""
    return {**os.environ, "PYTHONPATH": os.pathsep.join(filter(None, [os.environ.get("PYTHONPATH"),
                                                                       str(ROOT / "src")]))}


def best_of(fn, repeat):
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def grid_axes(n_m, n_l, n_t, n_b):
    return [np.geomspace(0.02, 5, n_m), np.geomspace(0.05, 100, n_l), np.geomspace(0.01, 5, n_t),
            np.geomspace(0.05, 20, n_b)]


def build_reference():
    cc = shutil.which(os.environ.get("CC", "gcc")) or shutil.which("cc")
    if cc is None:
        return None
    out = Path(tempfile.mkdtemp()) / "reference.so"
    subprocess.run([cc, "-O2", "-shared", "-fPIC", "-o", str(out), str(HERE / "reference.c"), "-lm"], check=True)
    lib = ctypes.CDLL(str(out))
    lib.classify_grid.restype = None
    return lib


def reference_classify(lib, axes, lon, lat, both):
    ptr = lambda a: a.ctypes.data_as(ctypes.c_void_p)  # noqa: E731
    args = []
    for a in axes:
        args += [ptr(a), ctypes.c_long(a.size)]
    lib.classify_grid(*args, ptr(lon), ptr(lat), ptr(both))


def cli_seconds(args, repeat=5):
    exe = shutil.which("slingstab")
    cmd = [exe] if exe else [sys.executable, "-m", "slingstab.cli"]
    env = child_env()
    return best_of(lambda: subprocess.run(cmd + args, check=True, capture_output=True, env=env), repeat)


SWEEP_4D = """
import resource, sys, time
from slingstab.sweep import sweep_response
import numpy as np
ax = [np.geomspace(0.02, 5, {n}), np.geomspace(0.05, 100, {n}), np.geomspace(0.01, 5, {n}), np.geomspace(0.05, 20, {n})]
t0 = time.perf_counter()
r = sweep_response(*ax, engine="compiled", progress=(lambda done, total: None))
dt = time.perf_counter() - t0
assert r.size == {n} ** 4
print(dt, resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0)
"""


def sweep_4d(n=100, engine="compiled"):
    env = child_env()
    code = SWEEP_4D.format(n=n).replace('engine="compiled"', f'engine="{engine}"')
    subprocess.run([sys.executable, "-c", code.replace(f"{n}", "5")], check=True, env=env,
                   capture_output=True)  # warm the JIT cache
    best = None
    for _ in range(2):
        out = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, text=True, env=env)
        seconds, peak = map(float, out.stdout.split())
        best = (seconds, peak) if best is None or seconds < best[0] else best
    return best


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    ap.add_argument("--quick", action="store_true", help="smaller grids, fewer repeats")
    ap.add_argument("--no-numba", action="store_true",
                    help="as if numba were not installed: the numpy engine stands in for the compiled kernel")
    args = ap.parse_args()
    fast = kernels.classify_grid if kernels.available() else None
    rep = 2 if args.quick else 5

    axes = grid_axes(60, 50, 20, 4) if not args.quick else grid_axes(30, 25, 10, 4)
    n = int(np.prod([a.size for a in axes]))
    mesh = np.meshgrid(*axes, indexing="ij")
    lon = np.empty((axes[2].size, axes[3].size, axes[0].size, axes[1].size), np.uint8)
    lat, both = np.empty_like(lon), np.empty_like(lon)

    t_eig = best_of(lambda: stability.eig_verdicts(*mesh), max(1, rep // 2))
    t_np = best_of(lambda: stability.hurwitz_verdicts(*mesh), rep)
    # the closed form on the tensor grid, ℓ̂-independent work hoisted (the sweep's numpy engine)
    grid = [np.empty_like(lon) for _ in range(3)]
    t_grid = best_of(lambda: stability.grid_verdicts(*axes, out=grid), rep * 4)
    if fast is not None:
        fast(*axes, out=(lon, lat, both))  # compile or load from cache
        t_fast = best_of(lambda: fast(*axes, out=(lon, lat, both)), rep * 4)
        assert all(np.array_equal(g, a) for g, a in zip(grid, (lon, lat, both)))
    else:  # without numba the sweep's fastest engine is the numpy tensor-grid closed form
        t_fast = t_grid
        lon, lat, both = grid
        flat = (np.ascontiguousarray(np.moveaxis(v, (2, 3), (0, 1))) for v in stability.verdicts(*mesh))
        assert all(np.array_equal(f, a) for f, a in zip(flat, grid))  # same verdicts as the flat closed form
    lib = build_reference()
    ref = [np.empty_like(lon) for _ in range(3)]
    t_c = best_of(lambda: reference_classify(lib, axes, *ref), rep * 4) if lib else float("nan")
    if lib:  # same test, same answers
        assert all(np.array_equal(r, a) for r, a in zip(ref, (lon, lat, both)))

    # thrust lag τ̂ > 0 (issue 12): quartic/cubic tests, same grid; target within 3x of τ̂ = 0
    t_np_paper = best_of(lambda: stability.verdicts(*mesh), rep)  # same entry point as the lag runs
    t_np_lag = best_of(lambda: stability.verdicts(*mesh, thrust_lag=1.0), rep)
    t_np_inf = best_of(lambda: stability.verdicts(*mesh, thrust_lag=np.inf), rep)
    if fast is not None:
        fast(*axes, out=(lon, lat, both), thrust_lag=1.0)
        t_fast_lag = best_of(lambda: fast(*axes, out=(lon, lat, both), thrust_lag=1.0), rep * 4)
        t_fast_inf = best_of(lambda: fast(*axes, out=(lon, lat, both), thrust_lag=np.inf), rep * 4)
    else:  # τ̂ > 0 stays on the flat numpy closed form: its ratio is to that engine's τ̂ = 0
        t_fast_lag, t_fast_inf = t_np_lag, t_np_inf
    t_lag_base = t_fast if fast is not None else t_np_paper

    s4, peak = sweep_4d(30 if args.quick else 100, "compiled" if fast is not None else "auto")
    res = {
        "machine": f"{platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}, "
                   f"numpy {np.__version__}",
        "numba": fast is not None,
        "points": n,
        "eig_points_per_s": n / t_eig,
        "numpy_closed_form_points_per_s": n / t_np,
        "numpy_grid_points_per_s": n / t_grid,
        "numpy_grid_ns_per_point": 1e9 * t_grid / n,
        "fast_points_per_s": n / t_fast,
        "compiled_points_per_s": n / t_c,
        "fast_over_eig": t_eig / t_fast,
        "fast_time_over_compiled_time": t_fast / t_c,
        "fast_ns_per_point": 1e9 * t_fast / n,
        "compiled_ns_per_point": 1e9 * t_c / n,
        "lag_numpy_time_over_paper": t_np_lag / t_np_paper,
        "lag_inf_numpy_time_over_paper": t_np_inf / t_np_paper,
        "lag_fast_time_over_paper": t_fast_lag / t_lag_base,
        "lag_inf_fast_time_over_paper": t_fast_inf / t_lag_base,
        "sweep_4d_points": (30 if args.quick else 100) ** 4,
        "sweep_4d_seconds": s4,
        "sweep_4d_peak_mib": peak,
        "help_seconds": cli_seconds(["--help"], rep),
        "ch54_seconds": cli_seconds(["critical-length", "--ch54"], rep),
    }
    if (ROOT / "configs" / "paper.yaml").exists():
        with tempfile.TemporaryDirectory() as tmp:
            res["chart_paper_seconds"] = cli_seconds(["chart", str(ROOT / "configs" / "paper.yaml"), "-o", tmp],
                                                     max(1, rep // 2))
    if args.json:
        print(json.dumps(res, indent=2))
        return
    print(f"machine: {res['machine']}; numba {'used' if res['numba'] else 'not available: numpy engine'}")
    print(f"grid of {n} points, both subsystems with the kind of instability")
    rows = [
        ("numpy.linalg.eigvals (batched, deflated)", res["eig_points_per_s"]),
        ("numpy closed form (Routh-Hurwitz)", res["numpy_closed_form_points_per_s"]),
        ("numpy closed form, tensor grid (hoisted)", res["numpy_grid_points_per_s"]),
    ] + ([("slingstab compiled grid kernel", res["fast_points_per_s"])] if res["numba"] else []) + [
        ("C scalar loop, gcc -O2 (reference)", res["compiled_points_per_s"]),
    ]
    for name, pps in rows:
        print(f"  {name:<44} {pps:12.3e} points/s  {1e9 / pps:9.2f} ns/point")
    print(f"fast / eig: {res['fast_over_eig']:.0f}x faster   "
          f"fast time / compiled time: {res['fast_time_over_compiled_time']:.2f} (target <= 5)")
    print(f"thrust lag τ̂ = 1 / inf, time over τ̂ = 0 (target <= 3): numpy closed form "
          f"{res['lag_numpy_time_over_paper']:.2f} / {res['lag_inf_numpy_time_over_paper']:.2f}, "
          f"{'compiled kernel' if res['numba'] else 'fastest lag engine (numpy closed form, flat)'} "
          f"{res['lag_fast_time_over_paper']:.2f} / {res['lag_inf_fast_time_over_paper']:.2f}")
    print(f"4-D sweep of {res['sweep_4d_points']:.0e} points: {s4:.2f} s, peak {peak:.0f} MiB")
    print(f"slingstab --help: {res['help_seconds']:.3f} s   critical-length --ch54: {res['ch54_seconds']:.3f} s")
    if "chart_paper_seconds" in res:
        print(f"slingstab chart configs/paper.yaml: {res['chart_paper_seconds']:.2f} s")


if __name__ == "__main__":
    main()
