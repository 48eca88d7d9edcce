"""`slingstab chart` end to end: files, sidecars, determinism."""
import csv

import yaml

from conftest import ROOT
from slingstab import config


def test_paper_config_writes_all_files(tmp_path, run_cli):
    out = tmp_path / "tmp"
    code, stdout, err = run_cli("chart", ROOT / "configs" / "paper.yaml", "--out-dir", out)
    assert code == 0, err
    names = ["fig2a", "fig2b", "fig3", "fig5a", "fig5b"]
    expected = {f"{n}.{ext}" for n in names for ext in ("png", "csv", "yaml")}
    assert {p.name for p in out.iterdir()} == expected
    for n in names:
        assert (out / f"{n}.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        # the copy of the chart's config is itself a valid config of that one chart
        conf = config.validate(yaml.safe_load((out / f"{n}.yaml").read_text()))
        assert [c.name for c in conf.charts] == [n]
    with open(out / "fig2a.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 161 * 161
    assert {r["longitudinal"] for r in rows} >= {"stable", "static", "dynamic"}
    with open(out / "fig3.csv", newline="") as fh:
        head = next(csv.reader(fh))
    assert head[:3] == ["drag_weight", "mass_ratio", "ballistic_ratio"]


SMALL = """\
version: 1
charts:
  - name: small
    kind: stability-region
    subsystem: combined
    grid:
      mass_ratio: {start: 0.05, stop: 3, num: 21}
      length: {start: 0.2, stop: 20, num: 21, spacing: log}
      drag_weight: 1.0
      ballistic_ratio: [0.5, 2]
    formats: [png, svg, pdf]
  - name: speed
    kind: critical-length-speed
    vehicle: {preset: ch54}
    speed: {start: 30kt, stop: 150kt, num: 20}
    formats: [svg]
"""


def test_output_is_byte_stable(tmp_path, run_cli):
    path = tmp_path / "small.yaml"
    path.write_text(SMALL)
    for d in ("a", "b"):
        code, _, err = run_cli("chart", path, "--out-dir", tmp_path / d, "-q")
        assert code == 0, err
    for name in ("small.png", "small.svg", "speed.svg", "small.csv", "speed.csv"):
        assert (tmp_path / "a" / name).read_bytes() == (tmp_path / "b" / name).read_bytes(), name
    assert b"Date" not in (tmp_path / "a" / "small.svg").read_bytes()
    assert (tmp_path / "a" / "small.pdf").stat().st_size > 1000


# --------------------------------------------------------------------------
# figure: {width, height, font_size}, honoured by every chart kind (through the installed script)
# --------------------------------------------------------------------------
import json  # noqa: E402
import subprocess  # noqa: E402

import numpy as np  # noqa: E402
import pytest  # noqa: E402

from conftest import SCRIPT, assert_refused  # noqa: E402

EVERY_KIND = """\
version: 1
charts:
  - name: region
    kind: stability-region
    figure: {FIGURE}
    grid:
      mass_ratio: {start: 0.05, stop: 3, num: 11}
      length: {start: 0.2, stop: 20, num: 11}
      drag_weight: 1.0
  - name: growth
    kind: growth-rate
    figure: {FIGURE}
    grid:
      mass_ratio: {start: 0.05, stop: 3, num: 11}
      length: {start: 0.2, stop: 20, num: 11}
      drag_weight: 1.0
  - name: critical
    kind: critical-length
    figure: {FIGURE}
    grid:
      mass_ratio: 0.5
      drag_weight: {start: 0.1, stop: 10, num: 10, spacing: log}
  - name: lag
    kind: critical-length-lag
    figure: {FIGURE}
    grid:
      mass_ratio: 0.5
      drag_weight: 1.0
      thrust_lag: {start: 0.01, stop: 10, num: 4, spacing: log}
  - name: speed
    kind: critical-length-speed
    figure: {FIGURE}
    vehicle: {preset: ch54}
    speed: {start: 30kt, stop: 150kt, num: 10}
  - name: speed-region
    kind: stability-region-speed
    figure: {FIGURE}
    vehicle: {preset: ch54}
    speed: {start: 30kt, stop: 150kt, num: 11}
    tether: {start: 100ft, stop: 30000ft, num: 11, spacing: log}
"""


def slingstab(*args, **kw):
    return subprocess.run([SCRIPT, *map(str, args)], capture_output=True, text=True, timeout=300, **kw)


def _png_size(path):
    from PIL import Image

    with Image.open(path) as im:
        return im.size


def test_figure_size_is_honoured_by_every_chart_kind(tmp_path):
    conf = tmp_path / "every.yaml"
    conf.write_text(EVERY_KIND.replace("{FIGURE}", "{width: 3.5in, height: 60mm, font_size: 7}"))
    r = slingstab("chart", conf, "-o", tmp_path / "out", "-q", "--dpi", "100")
    assert r.returncode == 0, r.stderr
    for name in ("region", "growth", "critical", "lag", "speed", "speed-region"):
        assert _png_size(tmp_path / "out" / f"{name}.png") == (350, round(60 / 25.4 * 100)), name
    # a width alone keeps each chart's own aspect ratio (the default region chart is 6.4 in × 4.5 in)
    conf.write_text(EVERY_KIND.replace("{FIGURE}", "{width: 89mm}"))
    r = slingstab("chart", conf, "-o", tmp_path / "w", "-q", "--dpi", "100")
    assert r.returncode == 0, r.stderr
    w, h = _png_size(tmp_path / "w" / "region.png")
    assert abs(w - 89 / 25.4 * 100) < 1 and abs(h - 89 / 25.4 * 4.5 / 6.4 * 100) < 1


@pytest.mark.parametrize("figure, where, message", [
    ("{width: 3.5}", "charts[0].figure.width", "needs a unit of length"),
    ("{width: 2m}", "charts[0].figure.width", "must be from 20 mm to 1000 mm"),
    ("{font_size: 100}", "charts[0].figure.font_size", "must be from 4 to 36"),
    ("{font: 8}", "charts[0].figure.font", "unknown key, did you mean 'font_size'?"),
])
def test_figure_keys_are_validated_with_their_line(tmp_path, figure, where, message):
    conf = tmp_path / "bad.yaml"
    conf.write_text(EVERY_KIND.split("  - name: growth")[0].replace("{FIGURE}", figure))
    r = slingstab("validate", conf)
    assert_refused(r, f"bad.yaml:5: {where}: ")
    assert message in r.stderr


def test_schema_describes_the_figure_keys_and_the_vehicle_region_kind():
    schema = json.loads(slingstab("schema", "config").stdout)
    text = json.dumps(schema)
    figure = schema["$defs"]["FigureSpec"]
    assert set(figure["properties"]) == {"width", "height", "font_size"}
    assert "[pt]" in figure["properties"]["font_size"]["description"]
    assert "stability-region-speed" in text and "TetherRange" in schema["$defs"]


# --------------------------------------------------------------------------
# The operational question in the user's units
# --------------------------------------------------------------------------
def _rows(text):
    return list(csv.DictReader(text.splitlines()))


def test_vehicle_sweep_is_the_nondimensional_sweep_at_the_converted_points(tmp_path):
    r = slingstab("sweep", "--ch54", "--speed", "40kt:120kt:5", "--tether", "500ft:20000ft:7:log", "--output", "-")
    assert r.returncode == 0, r.stderr
    rows = _rows(r.stdout)
    assert list(rows[0])[:8] == ["speed_kt", "speed_m_s", "tether_ft", "tether_m", "mass_ratio", "length",
                                 "drag_weight", "ballistic_ratio"]
    assert len(rows) == 5 * 7
    for row in rows:
        v, ell = float(row["speed_m_s"]), float(row["tether_m"])
        assert v == pytest.approx(float(row["speed_kt"]) * 1852 / 3600, rel=1e-9)
        assert ell == pytest.approx(float(row["tether_ft"]) * 0.3048, rel=1e-9)
        assert float(row["mass_ratio"]) == pytest.approx(46.6 / 620, rel=1e-9)  # the paper's CH-54
        assert float(row["length"]) == pytest.approx(ell * 9.80665 / v**2, rel=1e-9)
        assert float(row["drag_weight"]) == pytest.approx(1.54 * (float(row["speed_kt"]) / 100) ** 2, rel=1e-9)
    # the same verdicts from the nondimensional sweep at each speed's D/W, over the converted lengths
    for kt in ("40", "80", "120"):
        for row in [row for row in rows if row["speed_kt"] == kt][::3]:
            ref = slingstab("sweep", "--mass-ratio", row["mass_ratio"], "--length", row["length"],
                            "--drag-weight", row["drag_weight"], "--output", "-")
            (point,) = _rows(ref.stdout)
            assert [point[k] for k in ("longitudinal", "lateral", "combined")] == \
                [row[k] for k in ("longitudinal", "lateral", "combined")]
    verdicts = {(row["speed_kt"], row["tether_ft"]): row["combined"] for row in rows}
    assert verdicts[("100", "500")] == "stable" and verdicts[("100", "20000")] == "static"  # ℓc = 9806 ft


def test_readme_vehicle_sweep(tmp_path):
    """The README's command, as shown: the CH-54 with 50 ft² of helicopter drag over kt × ft."""
    r = subprocess.run([SCRIPT, "sweep", "--ch54", "--helicopter-drag-area", "50ft^2", "--speed", "20kt:120kt:51",
                        "--tether", "50ft:5000ft:60:log", "--output", "ch54-grid.csv"],
                       capture_output=True, text=True, timeout=300, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    rows = _rows((tmp_path / "ch54-grid.csv").read_text())
    assert len(rows) == 51 * 60
    at100 = [row for row in rows if row["speed_kt"] == "100"]
    assert {row["ballistic_ratio"][:6] for row in at100} == {"0.0551"}
    # 4000 ft is beyond the governing 3112 ft at 100 kt, 3000 ft within it
    unstable = [float(row["tether_ft"]) for row in at100 if row["combined"] != "stable"]
    assert 3112 < min(unstable) < 3112 * 1.1


def test_vehicle_sweep_in_metric_units_and_its_refusals(tmp_path):
    r = slingstab("sweep", "--helicopter-mass", "10000kg", "--load-mass", "2000kg", "--load-drag-area", "6m^2",
                  "--speed", "30kt:90kt:3", "--tether", "20m:2000m:4:log", "--output", tmp_path / "v.csv", "-q")
    assert r.returncode == 0, r.stderr
    rows = _rows((tmp_path / "v.csv").read_text())
    assert [float(x["tether_m"]) for x in rows[:4]] == pytest.approx([20, 92.832, 430.887, 2000], rel=1e-4)
    assert {float(x["mass_ratio"]) for x in rows} == {0.2}
    assert_refused(slingstab("sweep", "--ch54", "--tether", "100ft", "--mass-ratio", "1", "--output", "-"),
                   "a vehicle sweep")
    assert_refused(slingstab("sweep", "--ch54", "--output", "-"), "--tether is needed")
    assert_refused(slingstab("sweep", "--ch54", "--speed", "20kt:3:4", "--tether", "1ft", "--output", "-"),
                   "--speed")
    assert_refused(slingstab("sweep", "--ch54", "--speed", "20kt:90kt:1", "--tether", "1ft", "--output", "-"),
                   "NUM must be")
    for num in ("٣٠", "²", "3.0"):  # digits 0-9 only, as every count of the command line
        assert_refused(slingstab("sweep", "--ch54", "--speed", f"20kt:90kt:{num}", "--tether", "1ft", "--output", "-"),
                       f"NUM must be a whole number from 2 to 1,000,000 (got {num!r})")


def test_region_speed_chart_writes_its_grid_in_the_users_units(tmp_path):
    r = slingstab("chart", ROOT / "configs" / "ch54.yaml", "-o", tmp_path, "-q")
    assert r.returncode == 0, r.stderr
    rows = _rows((tmp_path / "ch54-region.csv").read_text())
    assert len(rows) == 71 * 121
    at100 = [row for row in rows if row["speed_kt"] == "100"]
    tethers = np.array([float(row["tether_ft"]) for row in at100])
    stable = np.array([row["combined"] == "stable" for row in at100])
    # the governing (longitudinal, b = 0.055) critical length at 100 kt is 3112 ft
    assert tethers[stable].max() < 3112 < tethers[~stable].min()
    assert _png_size(tmp_path / "ch54-region.png")[0] > 1000
    # sweep of that chart: the same rows
    r = slingstab("sweep", ROOT / "configs" / "ch54.yaml", "--chart", "ch54-region", "--output", tmp_path / "s.csv")
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "s.csv").read_text() == (tmp_path / "ch54-region.csv").read_text()


@pytest.mark.parametrize("vehicle_yaml, unit", [
    ("{preset: ch54}", "ft"),
    ("{helicopter_mass: 620slug, load_mass: 46.6slug, speed: 100kt, drag_weight: 1.54}", "ft"),
    ("{helicopter_mass: 10000kg, load_mass: 2000kg, speed: 60kt, load_drag_area: 6m^2}", "m"),
])
def test_vehicle_charts_draw_lengths_in_the_vehicles_own_unit(vehicle_yaml, unit):
    from slingstab import pipeline

    text = (f"version: 1\ncharts:\n  - name: s\n    kind: critical-length-speed\n    vehicle: {vehicle_yaml}\n"
            f"    speed: {{start: 30kt, stop: 150kt, num: 10}}\n")
    chart = config.validate(config.parse_yaml(text)).charts[0]
    fig = pipeline.figure(chart, pipeline.compute(chart))
    assert fig.axes[0].get_ylabel().endswith(f"[{unit}]")
    other = {"ft": "m", "m": "ft"}[unit]
    chart = config.validate(config.parse_yaml(text + f"    length_unit: {other}\n")).charts[0]
    assert pipeline.figure(chart, pipeline.compute(chart)).axes[0].get_ylabel().endswith(f"[{other}]")


def test_region_speed_chart_refuses_a_plane_outside_the_domain_at_its_line(tmp_path):
    conf = tmp_path / "far.yaml"
    conf.write_text("version: 1\ncharts:\n  - name: r\n    kind: stability-region-speed\n"
                    "    vehicle: {preset: ch54}\n    speed: {start: 1kt, stop: 100kt}\n"
                    "    tether: {start: 1ft, stop: 100000ft}\n")
    # ℓ̂ = ℓ g/v² = 30 480 m × 9.807 / (0.514 m/s)² ≈ 1.13e6 at 1 kt: beyond the domain's 1e6
    assert_refused(slingstab("validate", conf), "far.yaml:7: charts[0].tether.stop: length at 100000ft and 1kt")
    assert_refused(slingstab("chart", conf, "-o", tmp_path / "out"), "far.yaml:7")
    assert not (tmp_path / "out").exists()
