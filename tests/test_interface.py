"""The command-line contract, run as the installed console script: the safe number first,
versioned JSON validated against its schemas, exit codes and CLI conventions."""
import csv
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

import slingstab
from conftest import ROOT

BIN = Path(sys.executable).parent
SLINGSTAB = shutil.which("slingstab", path=str(BIN)) or shutil.which("slingstab")
F50 = ("--ch54", "--helicopter-drag-area", "50ft^2")


def sh(*args, cwd=None, check_code=None):
    """Run ``slingstab ARGS``; return the CompletedProcess (text)."""
    r = subprocess.run([SLINGSTAB, *map(str, args)], capture_output=True, text=True, cwd=cwd)
    if check_code is not None:
        assert r.returncode == check_code, (r.returncode, r.stdout, r.stderr)
    return r


def sh_json(*args):
    r = sh(*args, "--json", check_code=0)
    return json.loads(r.stdout)


# --------------------------------------------------------------------------
# The safe number first
# --------------------------------------------------------------------------
def test_critical_length_flat_keys_are_the_governing_longitudinal_length():
    d = sh_json("critical-length", *F50)
    # b = 0.055 < 1: the longitudinal boundary is the shorter, ≈ 3112 ft, and it is "the" critical length
    assert d["governing"] == "longitudinal"
    assert d["critical_length_ft"] == pytest.approx(3112, abs=1)
    assert d["critical_length_m"] == pytest.approx(3112 * 0.3048, abs=0.5)
    assert d["critical_length"] == d["longitudinal"]["critical_length"]
    assert d["critical_length_ft"] == d["longitudinal"]["critical_length_ft"]
    assert d["lateral"]["critical_length_ft"] == pytest.approx(9806, abs=1)  # the unsafe one, only under lateral
    assert "b ≠ 1" in d["longitudinal"]["equation"] and "Eq. (13)" in d["lateral"]["equation"]
    assert d["critical_length"] * d["inputs"]["v2_over_g_m"] == pytest.approx(d["critical_length_m"])


def test_critical_length_b1_is_the_lateral_eq13_length():
    d = sh_json("critical-length", "--ch54", "-b", "1")
    assert d["governing"] == "lateral" and d["ballistic_ratio"] == 1
    assert d["critical_length_ft"] == pytest.approx(9806, abs=1)
    assert d["longitudinal"]["critical_length"] == pytest.approx(d["lateral"]["critical_length"], rel=1e-12)


def test_critical_length_text_prints_the_governing_line_first():
    out = sh("critical-length", *F50, check_code=0).stdout
    lines = [ln for ln in out.splitlines() if "ℓ̂c =" in ln]
    assert "governing: longitudinal" in lines[0] and "3111.7 ft" in lines[0]
    assert "lateral" in lines[1] and "9806.1 ft" in lines[1]


def test_critical_length_with_a_tether_and_fail_if_unstable():
    ok = sh("critical-length", *F50, "--tether", "3000ft", "--fail-if-unstable", "--json", check_code=0)
    d = json.loads(ok.stdout)
    assert d["within_critical_length"] is True and d["stable"] is True and d["verdict"] == "stable"
    # 4000 ft is shorter than the lateral 9806 ft but beyond the governing 3112 ft
    bad = sh("critical-length", *F50, "--tether", "4000ft", "--fail-if-unstable", "--json", check_code=1)
    d = json.loads(bad.stdout)
    assert d["within_critical_length"] is False and d["instability"] == ["static"]
    assert sh("critical-length", *F50, "--tether", "4000ft").returncode == 0  # only when asked
    r = sh("critical-length", *F50, "--fail-if-unstable", check_code=2)
    assert r.stderr.startswith("slingstab: error: --fail-if-unstable needs a tether length")


def test_speed_chart_csv_names_the_governing_length(tmp_path):
    sh("chart", ROOT / "configs" / "ch54.yaml", "-o", tmp_path, "-q", check_code=0)
    with open(tmp_path / "ch54-speed-f50.csv", newline="") as fh:
        rows = {round(float(r["speed_kt"])): r for r in csv.DictReader(fh)}
    r = rows[100]
    assert r["governing"] == "longitudinal" and float(r["critical_length_ft"]) == pytest.approx(3112, abs=1)
    assert float(r["critical_length_lateral_ft"]) == pytest.approx(9806, abs=1)
    with open(tmp_path / "ch54-speed.csv", newline="") as fh:
        r = {round(float(r["speed_kt"])): r for r in csv.DictReader(fh)}[100]
    assert r["governing"] == "lateral" and float(r["critical_length_ft"]) == pytest.approx(9806, abs=1)
