"""The whole-command benchmark runs as benchmarks/README.md shows, and measures slingstab as installed by pip.

Only its behaviour is checked (a short run): the times themselves are the benchmark's report, never
asserted here.
"""
import importlib.util
import json
import subprocess
import sys
from pathlib import Path

from conftest import ROOT

BENCH = ROOT / "benchmarks" / "bench_commands.py"


def test_the_command_benchmark_times_byte_compiled_slingstab_against_its_references():
    r = subprocess.run([sys.executable, str(BENCH), "-n", "1", "--only", "help", "--json"],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    res = json.loads(r.stdout)
    package = Path(importlib.util.find_spec("slingstab").origin).parent
    assert res["slingstab_bytecode"] == f"compiled before timing: {package}"
    # what pip leaves after an install: bytecode of every module, for this interpreter
    for module in ("cli", "charts", "pipeline", "config"):
        assert Path(importlib.util.cache_from_source(str(package / f"{module}.py"))).is_file(), module
    assert set(res["targets"]) == {"help"}
    help_ = res["targets"]["help"]
    assert help_["limit_seconds"] == res["typer_app_seconds"] + 0.05
    assert help_["met"] == (help_["seconds"] <= help_["limit_seconds"])
    for reference in ("bare_seconds", "floor_seconds", "typer_app_seconds"):
        assert 0 < res[reference] < 60


def test_the_command_benchmark_can_time_the_install_as_it_is():
    r = subprocess.run([sys.executable, str(BENCH), "-n", "1", "--only", "help", "--json", "--as-is"],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["slingstab_bytecode"] == "as installed"
