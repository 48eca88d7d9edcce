"""Explorer benchmark: server time of a slider move on a 400 × 400 map, and memory over many moves.

    python benchmarks/bench_explore.py            # a table
    python benchmarks/bench_explore.py --json     # one JSON object (update_ms, ...)
    python benchmarks/bench_explore.py --updates 200

A page session (:class:`slingstab.explore_app.Explorer` on a Bokeh document, in this process) is
built from the issue's link (τ̂ = 0.3, the lagged engine) and its D/W slider is moved back and
forth.  ``update_ms`` is the median server time (wall clock) of one move: the widgets read, the
map recomputed (verdicts on 400 × 400 points, boundary fields on 80 × 80, zero contours) and the
models updated, which is what Bokeh then sends; ``update_cpu_ms`` is its CPU time, the figure to
read on a busy machine (``load_average`` says how busy it was: the wall clock is that much longer
when other processes share the cores).  The critical-length curve, solved after the map
(``curve_ms``), does not delay it.  ``rss_growth_mb`` is the resident memory after the last move
minus after the first tenth of them (flat: a few MB at most).  Needs the explore extra.
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # as the CLI sets it
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

ISSUE_QUERY = {"x": "length", "y": "mass_ratio", "length": "0.3:20", "mass_ratio": "0.05:3", "drag_weight": "1",
               "ballistic_ratio": "1", "thrust_lag": "0.3", "subsystem": "longitudinal"}
TARGET_MS = 100.0


def rss_mb() -> float:
    """Resident memory of this process [MB] (Linux /proc; NaN elsewhere)."""
    try:
        pages = int(Path("/proc/self/statm").read_text().split()[1])
    except OSError:
        return float("nan")
    return pages * os.sysconf("SC_PAGE_SIZE") / 2**20


def run(updates: int) -> dict:
    from bokeh.document import Document

    from slingstab.explore_app import Explorer

    deferred = []
    page = Explorer(Document(), dict(ISSUE_QUERY), schedule=deferred.append)
    slider = page.sliders["drag_weight"]
    positions = [slider.start + (slider.end - slider.start) * (0.2 + 0.6 * (i % 50) / 49) for i in range(updates)]
    times, cpu, curve_times, early = [], [], [], None
    for i, pos in enumerate(positions):
        deferred.clear()
        slider.value = pos  # as the browser sets it: the on_change callback asks for a redraw
        t0, c0 = time.perf_counter(), time.process_time()
        for job in list(deferred):  # the redraw (it asks for the curve, run next)
            if job.__self__ is page.redraw_later:
                job()
        times.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
        if i % 50 == 0:
            t1 = time.perf_counter()
            page.draw_curve()
            curve_times.append(time.perf_counter() - t1)
        if i + 1 == max(1, updates // 10):
            early = rss_mb()
    if page.message.text:
        raise SystemExit(f"the page reported: {page.message.text}")
    return {
        "grid": [page.view.x.num, page.view.y.num],
        "updates": updates,
        "update_ms": round(1e3 * statistics.median(times[1:] or times), 2),
        "update_ms_p90": round(1e3 * sorted(times)[int(0.9 * (len(times) - 1))], 2),
        "update_cpu_ms": round(1e3 * statistics.median(cpu[1:] or cpu), 2),
        "load_average": round(os.getloadavg()[0], 2),
        "cpu_count": os.cpu_count(),
        "curve_ms": round(1e3 * statistics.median(curve_times), 1),
        "rss_mb": round(rss_mb(), 1),
        "rss_growth_mb": round(rss_mb() - early, 1),
        "target_ms": TARGET_MS,
        "numba": page_engine(),
    }


def page_engine() -> bool:
    from slingstab import kernels

    return kernels.available()


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    ap.add_argument("--updates", type=int, default=1000, help="slider moves (default 1000)")
    args = ap.parse_args(argv)
    res = run(max(2, args.updates))
    if args.json:
        print(json.dumps(res, indent=2))
        return
    for key, value in res.items():
        print(f"{key:>15}  {value}")


if __name__ == "__main__":
    main()
