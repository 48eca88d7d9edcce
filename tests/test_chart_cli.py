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
