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


# --------------------------------------------------------------------------
# Command-line conventions
# --------------------------------------------------------------------------
def test_version_help_and_python_m():
    v = sh("--version", check_code=0).stdout.strip()
    assert v == f"slingstab {slingstab.__version__}"
    h = sh("-h", check_code=0).stdout
    assert h == sh("--help", check_code=0).stdout
    r = subprocess.run([sys.executable, "-m", "slingstab", "--version"], capture_output=True, text=True)
    assert r.returncode == 0 and r.stdout.strip() == v
    assert "--show-completion" in h and "--install-completion" in h  # shell completion


def test_no_arguments_prints_the_usual_help_and_command_list():
    r = sh(check_code=0)
    assert r.stdout.startswith("Usage: slingstab [OPTIONS]") and "COMMAND" in r.stdout.splitlines()[0]
    assert r.stderr == ""
    commands = r.stdout.split("Commands:")[1].split("\n\n")[0].strip().splitlines()
    names = [line.split()[0] for line in commands]
    assert names == ["modes", "critical-length", "validate", "chart", "sweep", "simulate", "schema", "example",
                     "explore"]
    assert all(not line.rstrip().endswith(("...", "Eqs.")) for line in commands)  # one full line each
    assert "Exit codes: 0" in r.stdout


@pytest.mark.parametrize("command, fragments", [
    ("sweep", ["--engine", "auto|compiled|hurwitz|eig", "--mass-ratio START:STOP:NUM", "--output FILE",
               "-q, --quiet"]),
    ("simulate", ["--method", "DOP853|RK45|RK23|Radau|BDF|LSODA", "--perturb NAME=VALUE", "--tether QUANTITY",
                  "-o, --out-dir DIR", "--format FMT[,FMT]", "--dpi DPI", "--fail-if-unstable", "-q, --quiet"]),
    ("chart", ["-o, --out-dir DIR", "--format FMT[,FMT]", "--dpi DPI", "-q, --quiet"]),
    ("critical-length", ["--helicopter-drag-area QUANTITY", "--tether QUANTITY", "--fail-if-unstable"]),
    ("modes", ["--speed QUANTITY", "--matrices", "--fail-if-unstable", "--mass-ratio NUMBER"]),
    ("schema", ["NAME is one of: config, modes, critical-length, simulate"]),
    ("example", ["NAME is one of: paper (Figs. 2, 3, 5), ch54 (ℓc vs airspeed), general-b (b ≠ 1)", "-o, --out-dir DIR"]),
])
def test_help_shows_choices_and_metavars(command, fragments):
    # choices are shown as <a|b> by typer >= 0.2x and [a|b] by older ones: the list is the contract
    h = sh(command, "-h", check_code=0).stdout
    flat = " ".join(h.split())
    for f in fragments:
        assert f in flat, (f, h)
    assert "<str>" not in h.split("Options:")[1] and "list[str]" not in h


def test_point_options_are_declared_once_and_shared():
    from slingstab import cli

    for command in ("modes", "critical-length", "simulate"):
        h = " ".join(sh(command, "-h", check_code=0).stdout.split())
        for name in cli.POINT_OPTIONS:
            assert f"--{name.replace('_', '-')}" in h, (command, name)


def test_writing_commands_print_their_paths_on_stdout_and_status_on_stderr(tmp_path):
    small = tmp_path / "small.yaml"
    small.write_text((ROOT / "configs" / "paper.yaml").read_text().split("\n  - name: fig2b")[0] + "\n")
    r = sh("chart", small, "-o", tmp_path / "c", "--format", "svg,png", "--dpi", "150", check_code=0)
    paths = r.stdout.splitlines()
    assert [Path(p).name for p in paths] == ["fig2a.svg", "fig2a.png", "fig2a.csv", "fig2a.yaml"]
    assert all(Path(p).is_file() for p in paths) and "chart(s)" in r.stderr
    q = sh("chart", small, "-o", tmp_path / "c", "-q", check_code=0)
    assert q.stderr == "" and [Path(p).name for p in q.stdout.splitlines()] == ["fig2a.png", "fig2a.csv",
                                                                               "fig2a.yaml"]
    r = sh("sweep", "--mass-ratio", "0.1:1:3", "--length", "1", "--drag-weight", "1", "--output",
           tmp_path / "g.csv", check_code=0)
    assert r.stdout == f"{tmp_path / 'g.csv'}\n" and "3 rows" in r.stderr and "engine hurwitz" in r.stderr
    r = sh("sweep", "--mass-ratio", "0.1:1:3", "--length", "1", "--drag-weight", "1", "--output", "-", "-q",
           check_code=0)
    assert r.stdout.splitlines()[0].startswith("mass_ratio,") and len(r.stdout.splitlines()) == 4 and not r.stderr
    r = sh("simulate", "--mass-ratio", "0.5", "--length", "2", "--drag-weight", "1", "-o", tmp_path / "s",
           "--format", "pdf", check_code=0)
    assert [Path(p).name for p in r.stdout.splitlines()] == ["simulate.pdf", "simulate.csv"]
    assert "measured" in r.stderr and "predicted" in r.stderr
    r = sh("example", "ch54", "-o", tmp_path / "e", "-q", check_code=0)
    assert r.stdout == f"{tmp_path / 'e' / 'ch54.yaml'}\n" and r.stderr == ""


def test_figures_carry_version_and_resolution(tmp_path):
    from PIL import Image

    small = tmp_path / "small.yaml"
    small.write_text((ROOT / "configs" / "ch54.yaml").read_text().split("\n  - name: ch54-speed-f50")[0] + "\n")
    creator = f"slingstab {slingstab.__version__}"
    sh("chart", small, "-o", tmp_path / "d", "-q", "--format", "png,svg,pdf", check_code=0)
    with Image.open(tmp_path / "d" / "ch54-speed.png") as im:
        assert im.info["Software"] == creator
        assert im.info["dpi"][0] == pytest.approx(200, abs=0.5)  # the default: fit for a paper
        width = im.size[0]
    assert creator.encode() in (tmp_path / "d" / "ch54-speed.svg").read_bytes()
    assert creator.encode() in (tmp_path / "d" / "ch54-speed.pdf").read_bytes()
    sh("chart", small, "-o", tmp_path / "e", "-q", "--dpi", "100", check_code=0)
    with Image.open(tmp_path / "e" / "ch54-speed.png") as im:
        assert im.size[0] == pytest.approx(width / 2, abs=1) and im.info["dpi"][0] == pytest.approx(100, abs=0.5)
    r = sh("chart", small, "-o", tmp_path / "f", "--format", "png,gif", check_code=2)
    assert r.stderr == "slingstab: error: --format: 'gif': choose from png, svg, pdf\n"
    assert not (tmp_path / "f").exists()


def test_validate_lists_every_error_one_line_each(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("version: 1\ncharts:\n  - name: a\n    kind: stability-region\n    grid:\n"
                   "      mass_ratio: {start: 0.1, stop: 3, num: 11}\n      length: {start: -1, stop: 20, num: 11}\n"
                   "      drag_weight: -1\n      ballistic_ratio: 0\n"
                   "  - name: b\n    kind: critical-lenght\n")
    r = sh("validate", bad, check_code=2)
    lines = r.stderr.splitlines()
    assert len(lines) == 4 and all(line.startswith("slingstab: error: bad.yaml:") for line in lines), r.stderr
    assert "bad.yaml:7: charts[0].grid.length: must be > 0" in lines[0] and "charts[0].grid.drag_weight" in lines[1]
    assert "charts[0].grid.ballistic_ratio" in lines[2] and "did you mean 'critical-length'" in lines[3]
    assert "more)" not in r.stderr and r.stdout == ""
    r = sh("chart", bad, "-o", tmp_path / "out", check_code=2)
    assert r.stderr.splitlines() == lines and not (tmp_path / "out").exists()


def test_shell_completion_completes_commands_and_choices():
    env = {**os.environ, "_SLINGSTAB_COMPLETE": "complete_bash", "COMP_WORDS": "slingstab cri", "COMP_CWORD": "1"}
    r = subprocess.run([SLINGSTAB], capture_output=True, text=True, env=env)
    assert r.returncode == 0 and r.stdout.split() == ["critical-length"]
    env.update(COMP_WORDS="slingstab sweep --engine ", COMP_CWORD="3")
    r = subprocess.run([SLINGSTAB], capture_output=True, text=True, env=env)
    assert r.stdout.split() == ["auto", "compiled", "hurwitz", "eig"]


# --------------------------------------------------------------------------
# Packaging: shipped examples, optional numba
# --------------------------------------------------------------------------
@pytest.mark.parametrize("name", ["paper", "ch54", "general-b"])
def test_packaged_examples_are_the_repository_configs(name, tmp_path):
    from slingstab import examples

    assert examples.text(name) == (ROOT / "configs" / f"{name}.yaml").read_text(encoding="utf-8")
    r = sh("example", name, "--out-dir", tmp_path, check_code=0)
    path = Path(r.stdout.strip())
    assert path == tmp_path / f"{name}.yaml" and path.read_text() == examples.text(name)
    r = sh("example", name, "--out-dir", tmp_path, check_code=2)  # never silently over a user's edits
    assert r.stderr.startswith("slingstab: error: ") and "--force" in r.stderr
    sh("example", name, "--out-dir", tmp_path, "--force", "-q", check_code=0)
    sh("validate", path, check_code=0)


def test_engines_with_and_without_numba(tmp_path):
    from slingstab import kernels, sweep

    args = ("sweep", "--mass-ratio", "0.1:1:3", "--length", "1", "--drag-weight", "1", "--output", tmp_path / "g.csv")
    if kernels.available():
        assert sweep.engine_for("auto", sweep.COMPILED_THRESHOLD) == "compiled"
        assert "engine compiled" in sh(*args, "--engine", "compiled", check_code=0).stderr
    else:
        assert sweep.engine_for("auto", sweep.COMPILED_THRESHOLD) == "hurwitz"  # falls back to numpy
        r = sh(*args, "--engine", "compiled", check_code=2)
        assert r.stderr.count("\n") == 1 and "slingstab[fast]" in r.stderr and not (tmp_path / "g.csv").exists()
    assert sweep.engine_for("auto", 10) == "hurwitz" and sweep.engine_for("auto", 10**7, ("growth_rate",)) == "hurwitz"
    assert "engine hurwitz" in sh(*args, check_code=0).stderr
