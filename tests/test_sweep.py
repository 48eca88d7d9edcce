"""Sweeps agree with the eigenvalue engine, `modes --json` and the paper's closed forms."""
import csv
import math

import numpy as np
import pytest

from slingstab import analytic, critical, stability, sweep, vehicle

# values kept off the exact boundaries m̂ = 1, m̂ = 1 + cos²θe
M = np.array([0.1, 0.45, 0.9, 1.2, 1.8, 2.6])
L = np.array([0.3, 1.7, 4.0, 9.0, 60.0])
DW = np.array([0.05, 0.4, 1.0, 2.5])
B = np.array([0.2, 1.0, 3.0])


def test_sweep_matches_eig_engine_and_chunking():
    res = sweep.sweep_response(M, L, DW, B, chunk_size=37)
    m, l, t, b = np.meshgrid(M, L, DW, B, indexing="ij")
    lon, lat, both = stability.verdicts(m, l, t, b, engine="eig")
    np.testing.assert_array_equal(res.longitudinal, lon)
    np.testing.assert_array_equal(res.lateral, lat)
    np.testing.assert_array_equal(res.combined, both)
    # every kind of verdict is exercised by this grid
    assert {0, 1, 2} <= set(np.unique(res.combined).tolist())
    whole = sweep.sweep_response(M, L, DW, B)
    np.testing.assert_array_equal(whole.combined, res.combined)


def _read(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def test_sweep_csv_agrees_with_modes_json(tmp_path, run_cli, modes_json):
    out = tmp_path / "grid.csv"
    code, _, err = run_cli("sweep", "--mass-ratio", "0.3:2.7:4", "--length", "0.5:12:4", "--drag-weight", "1.0",
                           "--ballistic-ratio", "0.7", "--output", out)
    assert code == 0, err
    rows = _read(out)
    assert len(rows) == 16
    assert list(rows[0]) == ["mass_ratio", "length", "drag_weight", "ballistic_ratio",
                             "longitudinal", "lateral", "combined"]
    seen = set()
    for row in rows[::3]:
        j = modes_json(row["mass_ratio"], row["length"], row["drag_weight"], row["ballistic_ratio"])
        assert j["longitudinal"]["verdict"] == row["longitudinal"]
        assert j["lateral"]["verdict"] == row["lateral"]
        assert j["verdict"] == row["combined"]
        seen.add(row["combined"])
    assert len(seen) >= 2


@pytest.mark.parametrize("m, dw", [(0.5, 1.0), (0.2, 0.3)])
def test_longitudinal_static_boundary_is_eq13_for_b1(tmp_path, run_cli, m, dw):
    lc = float(analytic.critical_length(m, dw))
    out = tmp_path / "g.csv"
    code, _, err = run_cli("sweep", "--mass-ratio", m, "--length", f"{lc / 2}:{2 * lc}:300", "--drag-weight", dw,
                           "--output", out)
    assert code == 0, err
    rows = _read(out)
    verdicts = [r["longitudinal"] for r in rows]
    lengths = [float(r["length"]) for r in rows]
    k = verdicts.index("static")
    assert set(verdicts[:k]) == {"stable"} and set(verdicts[k:]) == {"static"}
    assert lengths[k - 1] < lc < lengths[k]


def test_fig3_value_and_ch54_numbers():
    c = critical.critical_length_vs_drag(np.array([1.54]), 46.6 / 620.0, [1.0, 0.25])
    assert c.lateral[0, 0] == pytest.approx(11.08, abs=0.01)  # paper: ℓ̂c = 11.1
    assert c.longitudinal[1, 0] < c.lateral[1, 0]  # b < 1: longitudinal divergence comes first
    s = sweep.critical_length_vs_speed(vehicle.ch54(), np.linspace(20, 200, 50) * vehicle.KNOT)
    assert s.reference_lateral / vehicle.FOOT == pytest.approx(9806, abs=1)  # paper: about 9800 ft
    assert np.all(np.diff(s.lateral) < 0) and np.all(s.lateral > s.asymptote)  # decreasing to (M+m)/K_L
    np.testing.assert_allclose(s.longitudinal, s.lateral)  # b = 1


@pytest.mark.parametrize("text", ["0.1:3", "a:b:3", "1:2:x", "1:2:3:cubic", "0:2:3:log"])
def test_bad_range_is_one_line(run_cli, text, tmp_path):
    code, _, err = run_cli("sweep", "--mass-ratio", text, "--length", "1", "--drag-weight", "1",
                           "--output", tmp_path / "x.csv")
    assert code == 2 and err.count("\n") == 1 and err.startswith("slingstab: error: --mass-ratio")
    assert not (tmp_path / "x.csv").exists()


def test_parse_range():
    assert sweep.parse_range("2.5", "x") == 2.5
    np.testing.assert_allclose(sweep.parse_range("1:100:3:log", "x"), [1, 10, 100])
    assert math.isclose(sweep.parse_range("0:1:5", "x")[1], 0.25)
