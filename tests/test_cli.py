"""The `modes` and `critical-length` commands, in process and as a real console script."""
import json
import subprocess
import sys

import numpy as np
import pytest
from scipy.optimize import linear_sum_assignment

from slingstab import cli, nonlinear

from conftest import random_parameters


def run(capsys, *args):
    with pytest.raises(SystemExit) as exc:
        cli.main(list(args))
    out, err = capsys.readouterr()
    return exc.value.code, out, err


def test_ch54_text_and_json(capsys):
    code, out, _ = run(capsys, "critical-length", "--ch54")
    assert code == 0
    assert "ℓ̂c = 11.08" in out and "9806" in out and "ft" in out
    code, out, _ = run(capsys, "critical-length", "--ch54", "--json")
    d = json.loads(out)
    assert d["critical_length"] == pytest.approx(11.1, abs=0.05)
    assert d["critical_length_ft"] == pytest.approx(9800, rel=0.01)
    assert d["critical_length_m"] == pytest.approx(d["critical_length_ft"] * 0.3048)
    assert d["mass_ratio"] == pytest.approx(46.6 / 620) and d["drag_weight"] == 1.54
    assert d["ballistic_ratio"] == 1.0
    assert d["asymptote_ft"] == pytest.approx(8224, rel=1e-3)
    assert d["inputs"]["drag_weight_from_area"] == pytest.approx(1.445, abs=0.005)


def test_ch54_with_helicopter_drag_area_reports_b_and_both_lengths(capsys):
    code, out, _ = run(capsys, "critical-length", "--ch54", "--helicopter-drag-area", "50ft^2", "--json")
    d = json.loads(out)
    # b = (K_H/M)/(K_L/m) with K_H = ½ρ·50 ft², K_L from D/W = 1.54
    from slingstab.vehicle import FOOT, KNOT, SLUG
    kh = 0.5 * 1.225 * 50 * FOOT**2
    kl = 1.54 * 46.6 * SLUG * 9.80665 / (100 * KNOT) ** 2
    assert d["ballistic_ratio"] == pytest.approx((kh / 620) / (kl / 46.6))
    assert d["longitudinal"]["critical_length"] < d["lateral"]["critical_length"]  # b < 1: longitudinal first
    assert d["governing"] == "longitudinal" and d["critical_length"] == d["longitudinal"]["critical_length"]
    code, out, _ = run(capsys, "critical-length", "--ch54", "--helicopter-drag-area", "50ft^2")
    assert "b = 0.0" in out and "longitudinal, b ≠ 1" in out


def test_modes_json_matches_first_principles(capsys, rng):
    m, l, t, b = random_parameters(rng, 8)
    for p in zip(m, l, t, b):
        code, out, _ = run(capsys, "modes", "--mass-ratio", repr(float(p[0])), "--length", repr(float(p[1])),
                           "--drag-weight", repr(float(p[2])), "-b", repr(float(p[3])), "--json")
        assert code == 0
        d = json.loads(out)
        eig = [complex(e["real"], e["imag"]) for sub in ("longitudinal", "lateral") for e in d[sub]["eigenvalues"]]
        ref = nonlinear.eigenvalues(*p)
        cost = np.abs(np.array(eig)[:, None] - ref[None, :])
        i, j = linear_sum_assignment(cost)
        assert cost[i, j].max() < 1e-6 * (1 + np.abs(ref).max())
        assert d["stable"] == (d["longitudinal"]["stable"] and d["lateral"]["stable"])
        for sub in ("longitudinal", "lateral"):
            assert set(d[sub]["instability"]) <= {"static", "dynamic"}
            assert d[sub]["stable"] == (d[sub]["verdict"] == "stable")


def test_modes_dimensional_uses_seconds(capsys):
    code, out, _ = run(capsys, "modes", "--helicopter-mass", "620slug", "--load-mass", "46.6slug", "--speed",
                       "100kt", "--tether", "200ft", "--load-drag-area", "64ft^2", "--json")
    d = json.loads(out)
    assert d["time_unit"] == "s" and d["stable"] is True
    # the lightly trailing load at 200 ft swings with a period near 2π√(ℓ cos θe / g (1+m̂))-ish seconds
    periods = [e["period"] for e in d["lateral"]["eigenvalues"] if e["period"]]
    assert 10 < periods[0] < 20
    # mode shapes carry rates in the eigenvalue's unit: q = λ δ, r = λ ε with λ in 1/s
    for sub, rate, angle in (("longitudinal", "q", "delta"), ("lateral", "r", "epsilon")):
        for e in d[sub]["eigenvalues"][1:]:
            lam = complex(e["real"], e["imag"])
            shape = {k: complex(v["real"], v["imag"]) for k, v in e["shape"].items()}
            assert abs(shape[rate] - lam * shape[angle]) < 1e-9 * max(1.0, abs(lam))
    code, out, _ = run(capsys, "modes", "--ch54", "--tether", "12000ft", "--json")
    assert json.loads(out)["instability"] == ["static"]  # beyond the 9806 ft critical length


@pytest.mark.parametrize(
    "args, fragment",
    [
        (["modes", "--mass-ratio", "-1", "--length", "2", "--drag-weight", "1"], "--mass-ratio must be"),
        (["modes", "--mass-ratio", "0", "--length", "2", "--drag-weight", "1"], "--mass-ratio must be"),
        (["modes", "--mass-ratio", "1", "--length", "0", "--drag-weight", "1"], "--length must be"),
        (["modes", "--mass-ratio", "1", "--length", "-3", "--drag-weight", "1"], "--length must be"),
        (["modes", "--mass-ratio", "1", "--length", "2", "--drag-weight", "-0.1"], "--drag-weight must be"),
        (["modes", "--mass-ratio", "nan", "--length", "2", "--drag-weight", "1"], "'--mass-ratio': 'nan' is not a number"),
        (["modes", "--mass-ratio", "1", "--length", "inf", "--drag-weight", "1"], "'--length': 'inf' is not a number"),
        (["modes", "--mass-ratio", "1", "--length", "2", "--drag-weight", "1", "-b", "0"], "--ballistic-ratio"),
        (["modes", "--helicopter-mass", "620ft", "--load-mass", "46.6slug", "--speed", "100kt", "--tether",
          "200ft", "--drag-weight", "1.5"], "is not a mass"),
        (["modes", "--helicopter-mass", "620", "--load-mass", "46.6slug", "--speed", "100kt", "--tether",
          "200ft", "--drag-weight", "1.5"], "needs a unit"),
        (["modes", "--helicopter-mass", "620slug", "--load-mass", "46.6slug", "--speed", "100kg", "--tether",
          "200ft", "--drag-weight", "1.5"], "is not a speed"),
        (["modes", "--mass-ratio", "abc", "--length", "2", "--drag-weight", "1"], "--mass-ratio"),
        (["modes", "--mass-ratio", "1", "--drag-weight", "1"], "missing --length"),
        (["critical-length", "--mass-ratio", "0.5", "--drag-weight", "0"], "Case II"),
    ],
)
def test_bad_input_is_one_line_exit_2(capsys, args, fragment):
    code, out, err = run(capsys, *args)
    assert code == 2
    assert fragment in err
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err


def test_console_script_bad_unit_has_no_traceback():
    r = subprocess.run([sys.executable, "-m", "slingstab.cli", "critical-length", "--helicopter-mass", "3 m",
                        "--load-mass", "1kg", "--speed", "10m/s", "--drag-weight", "1"],
                       capture_output=True, text=True)
    assert r.returncode == 2 and r.stdout == ""
    assert r.stderr.strip() == "slingstab: error: --helicopter-mass: '3 m' is not a mass (it has dimension [length])"
