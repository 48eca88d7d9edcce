"""Whole-command benchmark: what a user waits for, against the libraries' own start-up.

    python benchmarks/bench_commands.py            # a table
    python benchmarks/bench_commands.py --json     # one JSON object
    python benchmarks/bench_commands.py -n 7       # best of 7 (default 5)

Every entry is the best of N wall-clock times of a fresh subprocess (the
installed ``slingstab`` console script, outputs into a temporary directory).
Three references are measured in the same run: bare ``python -c pass``; the
*floor*, the import of what a plotting command legitimately uses (numpy,
scipy.linalg, scipy.integrate, matplotlib with Agg and pyplot), the reference
of ``chart`` and ``simulate``; and ``typer_app_seconds``, a typer app with one
float option, the command-line framework's own cost that every slingstab
command pays, the reference of the point commands and ``--help``.
slingstab's own modules are byte-compiled first, as ``pip install`` does
(``--as-is`` skips it): an editable install run with PYTHONDONTWRITEBYTECODE
set, as on this project's machines, would otherwise compile some 10 000
lines of source on every run while the libraries of the floor load their
bytecode.  Ratios measured in one run are the claim; absolute times move with the
machine and its load.  CPU seconds (the process and its children) are
reported beside the wall-clock times: on a busy machine they are the steadier
figure.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
FLOOR = ("import numpy, scipy.linalg, scipy.integrate, matplotlib; matplotlib.use('Agg'); "
         "import matplotlib.pyplot")
MODES_DIMENSIONAL = ["modes", "--helicopter-mass", "620slug", "--load-mass", "46.6slug", "--speed", "100kt",
                     "--tether", "200ft", "--load-drag-area", "64ft^2", "--json"]
# the smallest typer command with an option, as typer >= 0.29 coerces options through pydantic
TYPER_APP = ("import typer\n"
             "def main(x: float = typer.Option(0.0)):\n    pass\n"
             "typer.run(main)\n")
SIMULATE = ["simulate", "--ch54", "--tether", "200ft", "--perturb", "delta=0.01,epsilon=0.01"]
# key -> target as (reference key, factor, offset [s]): the command within factor x reference + offset
TARGETS = {
    "help_seconds": ("typer_app", 1.0, 0.05),
    "ch54_seconds": ("typer_app", 1.0, 0.10),
    "modes_dimensional_seconds": ("typer_app", 1.0, 0.35),
    "chart_paper_seconds": ("floor", 1.8, 0.0),
    "simulate_example_seconds": ("floor", 1.6, 0.0),
}


def slingstab_exe() -> str:
    exe = Path(sys.executable).with_name("slingstab")
    return str(exe) if exe.exists() else (shutil.which("slingstab") or "slingstab")


def out_option(exe, command) -> str:
    """The output-directory option a command accepts (``-o`` where it exists, else ``--out``)."""
    text = subprocess.run([exe, command, "--help"], capture_output=True, text=True).stdout
    return "-o" if any(tok.startswith("-o") for tok in text.replace(",", " ").split()) else "--out"


def run_once(argv) -> tuple[float, float]:
    """(wall-clock seconds, CPU seconds of the process and its children) of one run."""
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    proc = subprocess.run(argv, capture_output=True, text=True)
    dt = time.perf_counter() - t0
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    if proc.returncode != 0:
        raise SystemExit(f"failed ({proc.returncode}): {' '.join(argv)}\n{proc.stderr}")
    return dt, (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)


def commands(exe, tmp):
    """key -> argv of every measured command."""
    py = sys.executable
    return {
        "bare_seconds": [py, "-c", "pass"],
        "floor_seconds": [py, "-c", FLOOR],
        "typer_app_seconds": [py, "-c", TYPER_APP, "--x", "1"],
        "help_seconds": [exe, "--help"],
        "ch54_seconds": [exe, "critical-length", "--ch54"],
        "modes_dimensional_seconds": [exe, *MODES_DIMENSIONAL],
        "chart_paper_seconds": [exe, "chart", str(ROOT / "configs" / "paper.yaml"), out_option(exe, "chart"),
                                str(Path(tmp) / "chart")],
        "simulate_example_seconds": [exe, *SIMULATE, out_option(exe, "simulate"), str(Path(tmp) / "sim")],
    }


def compile_package() -> str:
    """Byte-compile the installed slingstab's modules (what ``pip install`` does); returns its directory."""
    import compileall
    import importlib.util

    where = Path(importlib.util.find_spec("slingstab").origin).parent
    if not compileall.compile_dir(str(where), quiet=1):
        raise SystemExit(f"could not byte-compile {where}")
    return str(where)


def measure(n: int, only=None, as_is: bool = False) -> dict:
    """Best of ``n`` of every command (or of the references and ``only``), interleaved.

    The rounds are interleaved (every command once, then again) so that a
    change of the machine's load during the run hits all entries alike.
    Unless ``as_is``, slingstab is byte-compiled first (:func:`compile_package`).
    """
    bytecode = "as installed" if as_is else f"compiled before timing: {compile_package()}"
    with tempfile.TemporaryDirectory() as tmp:
        argvs = commands(slingstab_exe(), tmp)
        if only:
            argvs = {k: v for k, v in argvs.items() if k in ("bare_seconds", "floor_seconds", "typer_app_seconds") or
                     k.replace("_seconds", "") in only}
        res = {k: float("inf") for k in argvs}
        cpu = dict(res)
        for _ in range(n):
            for key, argv in argvs.items():
                wall, used = run_once(argv)
                res[key], cpu[key] = min(res[key], wall), min(cpu[key], used)
    ratios, met = {}, {}
    for key, (ref, factor, offset) in TARGETS.items():
        if key not in res:
            continue
        base = res[f"{ref}_seconds"]
        ratios[key.replace("_seconds", "_over_" + ref)] = res[key] / base
        limit = factor * base + offset
        met[key.replace("_seconds", "")] = {"seconds": res[key], "limit_seconds": limit, "met": res[key] <= limit}
    res["ratios"] = ratios
    res["targets"] = met
    # CPU time is far less sensitive than wall-clock time to other work on the machine; a parallel
    # command's CPU time is the sum over its processes (so this view does not credit parallelism)
    res["cpu_seconds"] = cpu
    res["cpu_ratios"] = {key.replace("_seconds", "_over_" + ref): cpu[key] / cpu[f"{ref}_seconds"]
                         for key, (ref, _, _) in TARGETS.items() if key in cpu}
    res["cpu_over_reference_seconds"] = {key.replace("_seconds", ""): cpu[key] - cpu[f"{ref}_seconds"]
                                         for key, (ref, factor, _) in TARGETS.items() if key in cpu and factor == 1}
    res["repeat"] = n
    res["slingstab_bytecode"] = bytecode
    try:
        load = os.getloadavg()
    except OSError:  # pragma: no cover
        load = None
    res["machine"] = {"platform": platform.platform(), "machine": platform.machine(), "cpus": os.cpu_count(),
                      "python": platform.python_version(), "loadavg": load}
    return res


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    ap.add_argument("-n", "--repeat", type=int, default=5, help="best of N runs (default 5)")
    ap.add_argument("--only", default="", help="comma-separated entries (e.g. simulate_example), with the references")
    ap.add_argument("--as-is", action="store_true",
                    help="do not byte-compile slingstab first (time the install as it is)")
    args = ap.parse_args(argv)
    res = measure(args.repeat, [x for x in args.only.split(",") if x], as_is=args.as_is)
    if args.json:
        print(json.dumps(res, indent=2))
        return
    print(f"best of {args.repeat}; bare python {res['bare_seconds']:.3f} s, floor {res['floor_seconds']:.3f} s; "
          f"load {res['machine']['loadavg']}")
    for key, (ref, factor, offset) in TARGETS.items():
        if key not in res:
            continue
        t = res["targets"][key.replace("_seconds", "")]
        base = res[ref + "_seconds"]
        rel = f"{res[key] / base:.2f} x {ref}" if factor != 1 else f"{ref} + {res[key] - base:.3f} s"
        goal = f"<= {factor:g} x {ref}" if factor != 1 else f"<= {ref} + {offset:.2f} s"
        print(f"{key:28s} {res[key]:7.3f} s  = {rel:22s} target {goal:22s} {'ok' if t['met'] else 'MISSED':6s}"
              f"  cpu {res['cpu_seconds'][key]:.3f} s")
    print(f"typer app with one option: bare + {res['typer_app_seconds'] - res['bare_seconds']:.3f} s")
    print(f"cpu: bare {res['cpu_seconds']['bare_seconds']:.3f} s, floor {res['cpu_seconds']['floor_seconds']:.3f} s")


if __name__ == "__main__":
    main()
