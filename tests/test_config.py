"""Config errors are one located line, and nothing is written."""
import textwrap

import pytest

from conftest import ROOT
from slingstab import config

GOOD = textwrap.dedent("""\
    version: 1
    charts:
      - name: lon
        kind: stability-region
        subsystem: longitudinal
        grid:
          mass_ratio: {start: 0.05, stop: 3, num: 11}
          length: {start: 0.5, stop: 20, num: 11}
          drag_weight: 1.0
      - name: lat
        kind: stability-region
        subsystem: lateral
        grid:
          mass_ratio: {start: 0.05, stop: 3, num: 11}
          length: {start: 0.5, stop: 20, num: 11}
          drag_weight: 1.0
    """)


def replace_nth(text, old, new, n):
    """Replace the n-th (0-based) occurrence of ``old``."""
    parts = text.split(old)
    assert len(parts) > n + 1, (old, n)
    return old.join(parts[: n + 1]) + new + old.join(parts[n + 1:])


@pytest.mark.parametrize(
    "n, old, new, expected",
    [
        # typo in a key of the second chart: line 16, closest valid key suggested
        (1, "drag_weight: 1.0", "drag_wieght: 1.0",
         "bad.yaml:16: charts[1].grid.drag_wieght: unknown key, did you mean 'drag_weight'?"),
        (0, "num: 11}", "num: eleven}", "bad.yaml:7: charts[0].grid.mass_ratio.num: input should be a valid integer"),
        (1, "length: {start: 0.5", "length: {start: -1", "bad.yaml:15: charts[1].grid.length.start: must be > 0 (got -1)"),
        (0, "version: 1", "version: 2", "bad.yaml:1: version: 2 is newer than this slingstab supports"),
        (1, "kind: stability-region", "kind: stabilty-region",
         "bad.yaml:11: charts[1].kind: unknown chart kind 'stabilty-region', did you mean 'stability-region'?"),
        (0, "subsystem: lateral", "subsystem: sideways",
         "bad.yaml:12: charts[1].subsystem: must be 'longitudinal', 'lateral' or 'combined' (got 'sideways')"),
        (0, "name: lat", "name: lon", "bad.yaml:10: charts[1].name: duplicate chart name 'lon'"),
        (0, "drag_weight: 1.0", "drag_weight: {start: 0, stop: 1}",
         "bad.yaml:6: charts[0].grid: exactly two parameters must be ranges"),
        (0, "      drag_weight: 1.0", "      drag_weight: 1.0\n      ballistic_ratio: 0",
         "bad.yaml:10: charts[0].grid.ballistic_ratio: must be > 0 (got 0)"),
    ],
)
def test_config_errors_are_located_and_write_nothing(tmp_path, run_cli, n, old, new, expected):
    path = tmp_path / "bad.yaml"
    path.write_text(replace_nth(GOOD, old, new, n))
    out = tmp_path / "out"
    for command in (("validate", path), ("chart", path, "--out-dir", out)):
        code, stdout, err = run_cli(*command)
        assert code == 2
        assert err.count("\n") == 1 and "Traceback" not in err
        assert err.startswith(f"slingstab: error: {expected}"), err
    assert not out.exists()


def test_good_config_validates(tmp_path, run_cli):
    path = tmp_path / "good.yaml"
    path.write_text(GOOD)
    code, out, err = run_cli("validate", path)
    assert code == 0 and "2 chart(s)" in out


@pytest.mark.parametrize("name", ["paper", "ch54", "general-b"])
def test_shipped_configs_validate(name):
    conf, _ = config.load(ROOT / "configs" / f"{name}.yaml")
    assert conf.version == 1 and conf.charts


def test_units_errors_are_located(tmp_path, run_cli):
    path = tmp_path / "v.yaml"
    path.write_text("version: 1\ncharts:\n  - name: c\n    kind: critical-length-speed\n"
                    "    vehicle: {preset: ch54, helicopter_drag_area: 50kg}\n"
                    "    speed: {start: 20kt, stop: 200kt}\n")
    code, _, err = run_cli("validate", path)
    assert code == 2
    assert err.startswith("slingstab: error: v.yaml:5: charts[0].vehicle.helicopter_drag_area: '50kg' is not an area")


def test_yaml_syntax_error_is_located(tmp_path, run_cli):
    path = tmp_path / "s.yaml"
    path.write_text("version: 1\ncharts: [\n")
    code, _, err = run_cli("validate", path)
    assert code == 2 and err.startswith("slingstab: error: s.yaml:3: invalid YAML")


def test_validate_lists_every_error_of_a_chart_an_unknown_kind_included(tmp_path):
    """One run names them all: the kind, the misspelt keys, the bad name, the values, the axes."""
    import subprocess

    from conftest import SCRIPT

    path = tmp_path / "bad.yaml"
    path.write_text(textwrap.dedent("""\
        version: 1
        charts:
          - name: my chart
            kind: stability-regio
            subsytem: lateral
            overlay_analytc: true
            y: mass
            grid:
              mass_ratio: {start: 0.1, stop: 1, num: 3}
              length: {start: 0, stop: 5, num: 3}
              drag_weight: 1
          - name: b
            kind: zzz
            title: 5
            formats: [gif]
        """))
    r = subprocess.run([SCRIPT, "validate", path], capture_output=True, text=True, timeout=60)
    assert r.returncode == 2
    assert r.stderr.splitlines() == [
        "slingstab: error: bad.yaml:3: charts[0].name: must be a file-name stem: letters, digits, '_', '-', '.' "
        "(no '/' or spaces)",
        "slingstab: error: bad.yaml:4: charts[0].kind: unknown chart kind 'stability-regio', "
        "did you mean 'stability-region'?",
        "slingstab: error: bad.yaml:5: charts[0].subsytem: unknown key, did you mean 'subsystem'?",
        "slingstab: error: bad.yaml:6: charts[0].overlay_analytc: unknown key, did you mean 'overlay_analytic'?",
        "slingstab: error: bad.yaml:7: charts[0].y: must be 'mass_ratio', 'length', 'drag_weight', "
        "'ballistic_ratio' or 'thrust_lag' (got 'mass')",
        "slingstab: error: bad.yaml:10: charts[0].grid.length.start: must be > 0 (got 0)",
        f"slingstab: error: bad.yaml:13: charts[1].kind: unknown chart kind 'zzz' (one of: {', '.join(config.KINDS)})",
        "slingstab: error: bad.yaml:14: charts[1].title: input should be a valid string (got 5)",
        "slingstab: error: bad.yaml:15: charts[1].formats[0]: must be 'png', 'svg' or 'pdf' (got 'gif')",
    ]
