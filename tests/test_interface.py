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


# --------------------------------------------------------------------------
# Versioned JSON, validated against the schemas the CLI prints
# --------------------------------------------------------------------------
@pytest.fixture(scope="module")
def schemas():
    return {name: json.loads(sh("schema", name, check_code=0).stdout)
            for name in ("config", "modes", "critical-length", "simulate")}


def validate(doc, schema):
    import jsonschema

    jsonschema.Draft202012Validator.check_schema(schema)
    jsonschema.Draft202012Validator(schema).validate(doc)


def check_document(doc, schema):
    assert doc["schema_version"] == 1 and doc["slingstab_version"] == slingstab.__version__
    validate(doc, schema)


def test_modes_json_is_versioned_and_follows_its_schema(schemas):
    nd = sh_json("modes", "--mass-ratio", "0.5", "--length", "2", "--drag-weight", "1", "-b", "0.7", "--matrices")
    check_document(nd, schemas["modes"])
    assert nd["time_unit"] == "v/g" and nd["v_over_g_s"] is None and nd["inputs"] is None
    dim = sh_json("modes", "--helicopter-mass", "620slug", "--load-mass", "46.6slug", "--speed", "100kt",
                  "--tether", "200ft", "--load-drag-area", "64ft^2", "--matrices")
    check_document(dim, schemas["modes"])
    assert dim["time_unit"] == "s"
    assert dim["v_over_g_s"] == pytest.approx(100 * 1852 / 3600 / 9.80665)  # v/g [s]
    assert dim["inputs"]["helicopter_mass_kg"] == pytest.approx(620 * 14.593903, rel=1e-6)
    assert dim["inputs"]["tether_length_ft"] == pytest.approx(200)
    assert dim["inputs"]["load_drag_area_m2"] == pytest.approx(64 * 0.3048**2)
    import numpy as np

    for doc in (nd, dim):  # the matrices have the eigenvalues reported, in the same time unit
        for sub in ("longitudinal", "lateral"):
            A = np.array(doc[sub]["matrix"])
            got = np.sort_complex(np.linalg.eigvals(A))
            want = np.sort_complex([complex(e["real"], e["imag"]) for e in doc[sub]["eigenvalues"]])
            np.testing.assert_allclose(got, want, atol=1e-9 * (1 + np.abs(want).max()))
    assert "matrix" not in json.dumps(sh_json("modes", "--ch54", "--tether", "200ft")).replace('"matrix": null', "")


def test_critical_length_json_follows_its_schema(schemas):
    check_document(sh_json("critical-length", *F50), schemas["critical-length"])
    check_document(sh_json("critical-length", *F50, "--tether", "4000ft"), schemas["critical-length"])
    check_document(sh_json("critical-length", "--mass-ratio", "0.5", "--drag-weight", "1"), schemas["critical-length"])


def test_simulate_json_follows_its_schema_with_real_imag_everywhere(schemas, tmp_path):
    d = sh_json("simulate", "--ch54", "--tether", "200ft", "--perturb", "epsilon=0.01", "-o", tmp_path)
    check_document(d, schemas["simulate"])
    for z in [d["measured"], d["predicted"]] + [f[k] for f in d["subsystems"].values() for k in ("measured",
                                                                                              "predicted")]:
        assert set(z) == {"real", "imag"}
    assert d["measured"]["real"] == pytest.approx(d["predicted"]["real"], rel=1e-3)
    assert d["inputs"]["tether_length_ft"] == pytest.approx(200) and d["v_over_g_s"] > 5


def test_shipped_configs_follow_the_config_schema(schemas):
    import yaml

    for path in sorted((ROOT / "configs").glob("*.yaml")):
        validate(yaml.safe_load(path.read_text()), schemas["config"])
    import jsonschema

    bad = {"version": 1, "charts": [{"name": "x", "kind": "no-such-kind"}]}
    with pytest.raises(jsonschema.ValidationError):
        validate(bad, schemas["config"])


def test_fail_if_unstable_exit_codes(tmp_path):
    stable = ("--mass-ratio", "0.5", "--length", "2", "--drag-weight", "1")
    unstable = ("--ch54", "--tether", "15000ft")  # beyond the 9806 ft critical length: static divergence
    sh("modes", *stable, "--fail-if-unstable", check_code=0)
    r = sh("modes", *unstable, "--fail-if-unstable", "--json", check_code=1)
    assert json.loads(r.stdout)["instability"] == ["static"] and r.stderr == ""
    sh("modes", *unstable, check_code=0)
    r = sh("simulate", *unstable, "--perturb", "epsilon=0.001", "-o", tmp_path, "--fail-if-unstable", "--json",
           check_code=1)
    assert json.loads(r.stdout)["stable_in_simulation"] is False
    sh("simulate", "--ch54", "--tether", "200ft", "-o", tmp_path, "--fail-if-unstable", "-q", check_code=0)
