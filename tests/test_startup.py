"""The one-line point commands start without the heavy libraries they do not need.

Each command runs in a fresh interpreter (``python -c``), through :func:`slingstab.cli.main`, and the
modules it imported are read from ``sys.modules`` afterwards.  No timings: only what is imported.
What typer itself imports for a one-option app (typer 0.29 imports pydantic for every option) is not
slingstab's doing and is left out of each check.
"""
import functools
import json
import subprocess
import sys

import pytest

HEAVY = "{'numpy', 'pydantic', 'pint', 'scipy', 'matplotlib'}"
RUN = """
import json, sys
from slingstab import cli
try:
    cli.main(sys.argv[1:])
except SystemExit as exc:
    code = exc.code
heavy = sorted({name.split('.')[0] for name in sys.modules} & %s)
print(json.dumps({'code': code, 'heavy': heavy}), file=sys.stderr)
""" % HEAVY
TYPER_APP = """
import json, sys
import typer
app = typer.Typer()
@app.command()
def main(x: float = 1.0):
    pass
app(["--x", "2"], standalone_mode=False)
print(json.dumps(sorted({name.split('.')[0] for name in sys.modules} & %s)), file=sys.stderr)
""" % HEAVY

DIMENSIONAL = ["--helicopter-mass", "620slug", "--load-mass", "46.6slug", "--speed", "100kt", "--tether", "200ft",
               "--load-drag-area", "64ft^2"]


@functools.cache
def typer_brings() -> frozenset:
    """The heavy libraries a one-option typer app imports by itself."""
    r = subprocess.run([sys.executable, "-c", TYPER_APP], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    return frozenset(json.loads(r.stderr.strip().splitlines()[-1]))


def imported(*args):
    """The heavy libraries the command imported beyond what a one-option typer app imports."""
    r = subprocess.run([sys.executable, "-c", RUN, *args], capture_output=True, text=True, timeout=60)
    report = json.loads(r.stderr.strip().splitlines()[-1])
    assert report["code"] == 0, r.stderr
    return set(report["heavy"]) - typer_brings()


def test_a_one_option_typer_app_brings_no_numerics():
    assert not typer_brings() & {"numpy", "scipy", "matplotlib", "pint"}


@pytest.mark.parametrize("extra", [[], ["--json"], ["-b", "0.5"], ["--helicopter-drag-area", "50ft^2", "--json"]])
def test_critical_length_ch54_imports_neither_numpy_nor_pydantic_nor_pint(extra):
    assert imported("critical-length", "--ch54", *extra) == set()


def test_dimensional_critical_length_needs_no_numpy():
    no_tether = [a for a in DIMENSIONAL if a not in ("--tether", "200ft")]
    assert imported("critical-length", *no_tether, "--json") == set()


def test_a_verdict_at_a_tether_length_brings_numpy_only():
    assert imported("critical-length", "--ch54", "--tether", "200ft", "--json") == {"numpy"}


@pytest.mark.parametrize("extra", [[], ["--json"], ["--matrices"]])
def test_dimensional_modes_imports_neither_pydantic_nor_pint(extra):
    assert imported("modes", *DIMENSIONAL, *extra) == {"numpy"}


def test_schema_command_still_uses_pydantic():
    assert "pydantic" in imported("schema", "modes") | typer_brings()


def test_an_unknown_unit_still_goes_to_pint():
    r = subprocess.run([sys.executable, "-c", RUN, "modes", *DIMENSIONAL[:-1], "64sq_yd"], capture_output=True,
                       text=True, timeout=60)
    assert "pint" in json.loads(r.stderr.strip().splitlines()[-1])["heavy"]


def test_help_and_the_package_namespace_import_nothing_heavy():
    assert imported("--help") == set()
    r = subprocess.run([sys.executable, "-c", "import sys, slingstab; names = dir(slingstab); "
                        "assert 'modes' in names and 'sweep_response' in names and 'Vehicle' in names; "
                        "print(sorted({m.split('.')[0] for m in sys.modules} & {'numpy', 'matplotlib', 'pint'}))"],
                       capture_output=True, text=True, check=True)
    assert r.stdout.strip() == "[]"
