"""The library API: what the command line prints, as Python objects (slingstab.modes, Vehicle, sweep_response).

Results are checked against the closed forms of the paper and against the installed command line's
own output; bad arguments against the command line's refusal messages.
"""
import doctest
import importlib
import importlib.util
import json
import math
import os
import pkgutil
import subprocess
import sys
import warnings

import numpy as np
import pytest

import slingstab
from slingstab import config, model, scaling, schemas, stability, units
from slingstab.errors import InputError

from conftest import SCRIPT

#: The modules whose docstring examples are the API's documentation.
DOCTESTED = ("slingstab", "slingstab.domain", "slingstab.stability", "slingstab.modal", "slingstab.grid",
             "slingstab.vehicle", "slingstab.units", "slingstab.scaling", "slingstab.config")


def cli(*args):
    r = subprocess.run([SCRIPT, *map(str, args)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return r.stdout


@pytest.mark.parametrize("name", DOCTESTED)
def test_docstring_examples_run(name):
    result = doctest.testmod(importlib.import_module(name), optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    assert result.failed == 0 and result.attempted > 0


# -- modes ----------------------------------------------------------------------------------------------
def test_modes_lateral_pair_is_the_closed_form_quadratic():
    m, l, dw, b = 0.5, 2.0, 1.0, 0.7
    res = slingstab.modes(m, l, dw, ballistic_ratio=b)
    c1, c0 = (float(c) for c in model.lateral_coefficients(m, l, dw, b))  # s² + c₁s + c₀, deflated
    lam = res.lateral.eigenvalues
    assert lam.dtype == complex and lam[0] == 0  # the structural heading zero first
    assert sorted(lam[1:].imag) == pytest.approx([-math.sqrt(c0 - c1**2 / 4), math.sqrt(c0 - c1**2 / 4)])
    assert lam[1:].real == pytest.approx([-c1 / 2, -c1 / 2])
    pendulum = res.lateral.modes[1]
    assert pendulum.name == "lateral pendulum oscillation"
    assert pendulum.natural_frequency == pytest.approx(math.sqrt(c0))
    assert pendulum.damping_ratio == pytest.approx(c1 / (2 * math.sqrt(c0)))
    assert abs(pendulum.shape).max() == pytest.approx(1.0)
    assert res.stable and res.verdict == "stable" and res.instability == []


def test_modes_beyond_the_critical_length_is_static():
    lc = (1 + 0.5) / (0.5 * math.sin(math.pi / 4) * 1.0)  # Eq. (13) at D/W = 1
    res = slingstab.modes(0.5, 1.01 * lc, 1.0)
    assert res.verdict == "static" and not res.stable and res.instability == ["static"]
    assert res.lateral.eigenvalues.real.max() > 0 and res.lateral.verdict == stability.STATIC


@pytest.mark.parametrize("args,kwargs,cli_args", [
    ((0.5, 2.0, 1.0), {"ballistic_ratio": 0.7}, ["--mass-ratio", 0.5, "--length", 2, "--drag-weight", 1, "-b", 0.7]),
    ((0.3, 5.0, 0.8), {"thrust_lag": math.inf}, ["--mass-ratio", 0.3, "--length", 5, "--drag-weight", 0.8,
                                                 "--thrust-lag", "inf"]),
    ((), {"vehicle": slingstab.Vehicle.ch54(), "tether": "200 ft", "thrust_lag": "2 s"},
     ["--ch54", "--tether", "200ft", "--thrust-lag", "2s"]),
])
def test_modes_is_what_the_command_line_prints(args, kwargs, cli_args):
    res = slingstab.modes(*args, **kwargs)
    assert res.to_dict() == json.loads(cli("modes", *cli_args, "--json"))
    assert res.to_dict(matrices=True) == json.loads(cli("modes", *cli_args, "--json", "--matrices"))
    assert str(res) + "\n" == cli("modes", *cli_args)
    assert res.to_text(matrices=True) + "\n" == cli("modes", *cli_args, "--matrices")


@pytest.mark.parametrize("kwargs,cli_args", [
    ({}, []),  # b not given: assumed 1, as the command line says without -b
    ({"ballistic_ratio": 1.0}, ["-b", 1]),
    ({"thrust_lag": math.inf}, ["--thrust-lag", "inf"]),
    ({"ballistic_ratio": 2.0, "thrust_lag": 0.5}, ["-b", 2, "--thrust-lag", 0.5]),
])
def test_critical_length_is_what_the_command_line_prints(kwargs, cli_args):
    res = slingstab.critical_length(0.5, 1.0, **kwargs)
    args = ["critical-length", "--mass-ratio", 0.5, "--drag-weight", 1, *cli_args]
    assert res.to_dict() == json.loads(cli(*args, "--json"))
    assert str(res) + "\n" == cli(*args)
    assert res.ballistic_source == ("given" if "ballistic_ratio" in kwargs else "assumed b = 1")


def test_dimensional_modes_are_in_seconds():
    veh = slingstab.Vehicle.ch54()
    res = slingstab.modes(vehicle=veh, tether="200 ft")
    p = veh.point("200 ft")
    ref = slingstab.modes(*p.params)
    assert res.time_unit == "s" and ref.time_unit == "v/g"
    np.testing.assert_allclose(res.longitudinal.eigenvalues, ref.longitudinal.eigenvalues / veh.unit_time, rtol=1e-14)
    # the lateral pendulum: a 200 ft pendulum under g/cos θe, slowed by the helicopter's share of the motion
    period = res.lateral.modes[1].period
    assert period == pytest.approx(ref.lateral.modes[1].period * veh.unit_time, rel=1e-14)
    assert 2 * math.pi * math.sqrt(200 * 0.3048 / (9.80665 * math.hypot(1, 1.54))) < period < 1.1 * 11.0


def test_modes_html_names_every_mode_and_the_verdict():
    res = slingstab.modes(0.5, 2.0, 1.0)
    page = res._repr_html_()
    assert page.startswith("<table>") and page.endswith("</table>")
    for sub in (res.longitudinal, res.lateral):
        for m in sub.modes:
            assert m.name in page
    assert ": stable</caption>" in page


# -- Vehicle and units ----------------------------------------------------------------------------------
def test_vehicle_takes_strings_quantities_or_si_floats_alike():
    ureg = units.registry()
    ch54 = slingstab.Vehicle.ch54()
    typed = slingstab.Vehicle(helicopter_mass="620 slug", load_mass="46.6slug", speed="100kt",
                              load_drag_area="64ft^2", drag_weight=1.54)
    quantities = slingstab.Vehicle(helicopter_mass=620 * ureg.slug, load_mass=46.6 * ureg.slug,
                                   speed=100 * ureg.knot, load_drag_area=64 * ureg.ft**2, drag_weight=1.54,
                                   helicopter_drag_area=None)
    assert typed == ch54 == quantities  # bit for bit: one source of unit factors
    assert ch54.helicopter_mass == (620 * ureg.slug).to("kg").magnitude
    assert ch54.point(200 * ureg.ft) == ch54.point("200 ft") == ch54.point(200 * 0.3048) == ch54.point("60.96 m")


def test_vehicle_results_in_feet_metres_and_seconds():
    veh = slingstab.Vehicle.ch54()
    lc = (1 + 46.6 / 620) / ((46.6 / 620) * math.sin(math.atan(1.54)) * 1.54)  # Eq. (13): ≈ 11.1
    assert veh.to_length(lc, "ft") == pytest.approx(9800, rel=0.01)  # the paper's "about 9800 ft"
    assert veh.to_length(lc, "m") == pytest.approx(veh.to_length(lc, "ft") * 0.3048, rel=1e-15)
    assert veh.to_time(1.0) == veh.unit_time == pytest.approx(100 * 1852 / 3600 / 9.80665, rel=1e-15)
    with pytest.raises(ValueError, match="'kg' is not one of"):
        veh.to_length(lc, "kg")


@pytest.mark.parametrize("kwargs,error,message", [
    ({"helicopter_mass": "620 ft"}, InputError, "helicopter_mass: '620 ft' is not a mass"),
    ({"speed": 0}, InputError, "speed must be a finite number > 0 (got 0)"),
    ({"speed": [100]}, TypeError, "speed must be a number in SI units, a string with a unit"),
    ({"load_mass": None}, TypeError, "load_mass must be a number"),
])
def test_vehicle_refusals(kwargs, error, message):
    base = {"helicopter_mass": 9000.0, "load_mass": 700.0, "speed": 50.0, "drag_weight": 1.0}
    with pytest.raises(error) as exc:
        slingstab.Vehicle(**{**base, **kwargs})
    assert message in str(exc.value)


def test_vehicle_refuses_a_quantity_of_another_kind():
    ureg = units.registry()
    with pytest.raises(InputError, match=r"speed: 100 foot is not a speed \(it has dimension \[length\]\)"):
        slingstab.Vehicle(helicopter_mass=9000.0, load_mass=700.0, speed=100 * ureg.ft, drag_weight=1.0)


@pytest.mark.parametrize("command,extra", [("modes", ["--tether", "200ft"]), ("critical-length", []),
                                           ("critical-length", ["--tether", "200ft"])])
def test_both_ch54_paths_agree_bit_for_bit(command, extra):
    preset = json.loads(cli(command, "--ch54", *extra, "--json"))
    typed = json.loads(cli(command, "--helicopter-mass", "620slug", "--load-mass", "46.6slug", "--speed", "100kt",
                           "--load-drag-area", "64ft^2", "--drag-weight", "1.54", *extra, "--json"))
    assert preset == typed
    ureg = units.registry()
    assert preset["inputs"]["helicopter_mass_kg"] == (620 * ureg.slug).to("kg").magnitude


def test_unit_constants_are_pints_own_values():
    from slingstab import vehicle

    ureg = units.registry()
    for constant, unit in ((vehicle.SLUG, "slug"), (vehicle.FOOT, "ft"), (vehicle.KNOT, "knot"),
                           (vehicle.SQUARE_FOOT, "ft**2")):
        assert constant == ureg.Quantity(1.0, unit).to_base_units().magnitude


# -- sweep_response --------------------------------------------------------------------------------------
def test_sweep_response_shape_is_the_array_arguments_lengths():
    m, l, dw = [0.3, 0.9], np.linspace(0.5, 30, 7), [0.5, 1.0, 2.0]
    res = slingstab.sweep_response(m, l, dw, ballistic_ratio=0.7)
    assert res.shape == res.verdicts.shape == (2, 7, 3) and list(res.axes) == ["mass_ratio", "length", "drag_weight"]
    assert res.fixed == {"ballistic_ratio": 0.7, "thrust_lag": 0.0}
    M, L, T = np.meshgrid(m, l, dw, indexing="ij")
    lon, lat, both = stability.verdicts(M, L, T, 0.7)
    np.testing.assert_array_equal(res.verdicts, both)
    np.testing.assert_array_equal(res.longitudinal, lon)
    np.testing.assert_array_equal(res.lateral, lat)
    # Eq. (13) along ℓ̂ for the lateral subsystem (m̂ < 1: no Eq. (16) instability)
    lc = (1 + M) / (M * np.sin(np.arctan(T)) * T)
    np.testing.assert_array_equal(res.lateral == stability.STABLE, L < lc)


def test_every_export_resolves_and_the_figures_draw_the_results():
    assert all(getattr(slingstab, name) is not None for name in slingstab.__all__)
    from matplotlib.figure import Figure

    curves = slingstab.critical_length_vs_drag([0.1, 1.0, 10.0], mass_ratio=0.5)
    # each point of the curve is the point answer (Eq. (13) here)
    assert curves.critical_length[0, 1] == pytest.approx(slingstab.critical_length(0.5, 1.0).critical_length,
                                                         rel=1e-12)
    assert isinstance(slingstab.critical_length_plot(curves), Figure)
    lag = slingstab.critical_length_vs_lag([0.5], 1.0, 1.0, [0.01, 0.3])
    assert isinstance(slingstab.critical_length_lag_plot(lag), Figure)
    assert isinstance(slingstab.critical_length(0.5, 1.0), slingstab.CriticalLength)
    sim = slingstab.simulate_response(0.5, 2.0, 1.0, perturb={"delta": 0.01})
    assert isinstance(sim, slingstab.SimulationResult)
    assert isinstance(slingstab.response_figure(sim), Figure)


def test_sweep_response_with_a_thrust_lag_axis_and_scalars():
    res = slingstab.sweep_response(0.5, 5.0, 1.0, thrust_lag=[0.0, 1.0, math.inf])
    assert res.shape == (3,) and list(res.axes) == ["thrust_lag"]
    for k, tau in enumerate([0.0, 1.0, math.inf]):
        assert res.verdicts[k] == stability.verdicts(0.5, 5.0, 1.0, thrust_lag=tau)[2]
    point = slingstab.sweep_response(0.5, 2.0, 1.0)
    assert point.shape == () and point.names() == "stable"


def test_sweep_response_plot_returns_the_figure():
    from matplotlib.figure import Figure

    res = slingstab.sweep_response(0.5, np.linspace(0.5, 20, 30), np.linspace(0.1, 3, 20))
    fig = res.plot()
    assert isinstance(fig, Figure)
    ax = fig.axes[0]
    assert ax.get_xlabel().startswith("tether length") and ax.get_ylabel().startswith("load drag/weight")
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["stable", "static"]
    own = Figure().subplots()
    assert slingstab.sweep_response(0.5, np.linspace(0.5, 20, 30), 1.0).plot(ax=own) is own.figure
    with pytest.raises(ValueError, match="one or two array axes"):
        slingstab.sweep_response([0.3, 0.5], [1.0, 2.0], [0.5, 1.0]).plot()
    with pytest.raises(ValueError, match="plot: thrust_lag has a value that is not finite"):
        slingstab.sweep_response(0.5, [1.0, 2.0], 1.0, thrust_lag=[0.0, math.inf]).plot()


# -- refusals ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize("call,error,message", [
    (lambda: slingstab.verdicts(-1, 5, 1), ValueError, "mass_ratio must be > 0 (got -1)"),
    (lambda: slingstab.verdicts(0.5, 5, 1, thrust_lag=-1), ValueError, "thrust_lag must be >= 0 (got -1)"),
    (lambda: slingstab.verdicts(0.5, 5, 1, thrust_lag=-math.inf), ValueError, "thrust_lag must be >= 0 (got -inf)"),
    (lambda: slingstab.verdicts(0.5, math.nan, 1), ValueError, "length must be > 0 (got nan)"),
    (lambda: slingstab.verdicts(0.5, [2.0, math.nan], 1), ValueError, "length must be > 0 (got nan)"),
    (lambda: slingstab.verdicts(0.5, 5, -0.5), ValueError, "drag_weight must be >= 0 (got -0.5)"),
    (lambda: slingstab.verdicts(0.5, 5, 1, math.inf), ValueError, "ballistic_ratio must be from 1e-06 to 1e+06"),
    (lambda: slingstab.verdicts("0.5", 5, 1), TypeError, "mass_ratio must be a real number or an array of them"),
    (lambda: slingstab.verdicts(0.5, 5, 1, engine="bogus"), ValueError,
     "engine: 'bogus' is not one of 'hurwitz', 'eig'"),
    (lambda: slingstab.growth_rate(0.5, 5, 1, subsystem="both ways"), ValueError, "subsystem: 'both ways' is not"),
    (lambda: slingstab.verdict_name(99), ValueError, "verdict code must be one of 0, 1, 2, 3, 4 (got 99)"),
    (lambda: slingstab.verdict_name(1.0), TypeError, "verdict code must be an integer"),
    (lambda: slingstab.nondimensionalize(9000.0, 700.0, 0.0, drag_weight=1.0), ValueError,
     "speed must be a finite number > 0 (got 0)"),
    (lambda: config.validate([1, 2]), ValueError,
     "<config>:1: the config must be a mapping with 'version' and 'charts'"),
    (lambda: slingstab.modes(0.5, -2, 1), ValueError, "length must be > 0 (got -2)"),
    (lambda: slingstab.modes(0.5, 2, 1, thrust_lag=math.nan), ValueError, "thrust_lag must be >= 0 (got nan)"),
    (lambda: slingstab.modes(0.5, [2, 3], 1), TypeError, "length must be a real number"),
    (lambda: slingstab.modes(0.5, 2), TypeError, "modes() missing drag_weight"),
    (lambda: slingstab.modes(0.5, vehicle=slingstab.Vehicle.ch54(), tether="200ft"), ValueError,
     "give either nondimensional (mass_ratio, length) or dimensional inputs, not both"),
    (lambda: slingstab.modes(vehicle=slingstab.Vehicle.ch54()), ValueError, "tether is needed"),
    (lambda: slingstab.sweep_response(0.5, [1.0, -1.0], 1.0), ValueError, "length must be > 0 (got -1)"),
    (lambda: slingstab.sweep_response(0.5, [[1.0]], 1.0), TypeError, "length must be a number or a 1-D array"),
    (lambda: slingstab.sweep_response(0.5, 1.0, 1.0, engine="fast"), ValueError, "engine: 'fast' is not one of"),
])
def test_bad_arguments_are_refused_in_the_command_lines_words(call, error, message):
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no RuntimeWarning on the way to the refusal
        with pytest.raises(error) as exc:
            call()
    assert message in str(exc.value)


@pytest.mark.parametrize("option,value,call", [
    ("--mass-ratio", "-1", lambda: slingstab.modes(-1, 2, 1)),
    ("--length", "-2", lambda: slingstab.modes(0.5, -2, 1)),  # "nan" is no number of the CLI's grammar
    ("--thrust-lag", "-1", lambda: slingstab.modes(0.5, 2, 1, thrust_lag=-1)),
])
def test_the_library_and_the_command_line_refuse_alike(option, value, call):
    point = {"--mass-ratio": "0.5", "--length": "2", "--drag-weight": "1", "--thrust-lag": "0", option: value}
    r = subprocess.run([SCRIPT, "modes", *[x for kv in point.items() for x in kv]], capture_output=True, text=True)
    assert r.returncode == 2
    with pytest.raises(ValueError) as exc:
        call()
    name = option[2:].replace("-", "_")
    assert r.stderr == f"slingstab: error: {option}{str(exc.value)[len(name):]}\n"


# -- importing changes nothing global -------------------------------------------------------------------
STATE = """
import gc, json, signal, sys, warnings
import matplotlib
def state():
    handlers = {}
    for s in signal.valid_signals():
        try:
            handlers[int(s)] = repr(signal.getsignal(s))
        except (ValueError, OSError):
            pass
    return {"backend": matplotlib.get_backend(), "rc": repr(sorted(dict(matplotlib.rcParams).items())),
            "filters": repr(warnings.filters), "signals": handlers, "gc": [gc.isenabled(), gc.get_threshold(),
            gc.get_freeze_count()], "recursion": sys.getrecursionlimit()}
import importlib
ours = sys.argv[1:]
if ours[0] == "--dependencies":  # the other libraries these modules import, to be loaded first
    missing = {}
    for name in ours[1:]:
        try:
            importlib.import_module(name)
        except ModuleNotFoundError as exc:  # an optional extra that is not installed
            missing[name] = exc.name
    print(json.dumps({"theirs": sorted(m for m in list(sys.modules) if m.split(".")[0] not in ("slingstab", "__main__")),
                      "missing": missing}))
    sys.exit()
theirs = json.loads(sys.stdin.read())
for name in theirs:  # numpy, scipy, ... set their own warnings filters: not slingstab's doing
    try:
        importlib.import_module(name)
    except Exception:
        pass
before = state()
for name in ours:
    importlib.import_module(name)
after = state()
print(json.dumps({k: [before[k], after[k]] for k in before if before[k] != after[k]}))
"""


def test_importing_any_module_changes_no_global_state():
    names = ["slingstab." + m.name for m in pkgutil.iter_modules(slingstab.__path__)]  # __main__ included
    if importlib.util.find_spec("bokeh") is None:  # the explore extra is optional: its page needs Bokeh
        names.remove("slingstab.explore_app")
    assert "slingstab.charts" in names and "slingstab.cli" in names
    env = {**os.environ, "MPLBACKEND": "svg"}  # a user's backend, not Agg
    deps = json.loads(subprocess.run([sys.executable, "-c", STATE, "--dependencies", *names], capture_output=True,
                                     text=True, env=env, check=True).stdout)
    assert "matplotlib.figure" in deps["theirs"] and "numpy" in deps["theirs"]
    # only modules of an optional extra may be left out, and only for want of a package outside slingstab
    assert all(not pkg.startswith("slingstab") for pkg in deps["missing"].values()), deps["missing"]
    names = [n for n in names if n not in deps["missing"]]
    assert "slingstab.charts" in names and "slingstab.cli" in names
    r = subprocess.run([sys.executable, "-c", STATE, *names], input=json.dumps(deps["theirs"]), capture_output=True,
                       text=True, env=env)
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout) == {}


# -- the Python tutorial's first section (docs/tutorials/python-api.md) -----------------------------------------
def test_readme_python_examples_run(tmp_path, monkeypatch):
    """Every ```python block of the Python tutorial's "From Python (notebooks)" runs as shown (doctest)."""
    from conftest import ROOT

    text = (ROOT / "docs" / "tutorials" / "python-api.md").read_text(encoding="utf-8")
    section = text.split("## From Python (notebooks)\n", 1)[1].split("\n## ", 1)[0]
    blocks = [b.split("```", 1)[0] for b in section.split("```python\n")[1:]]
    assert len(blocks) >= 3
    monkeypatch.chdir(tmp_path)  # the example writes regions.png
    test = doctest.DocTestParser().get_doctest("\n".join(blocks), {}, "README", "README.md", 0)
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    runner.run(test)
    assert runner.failures == 0 and runner.tries >= 15
    assert (tmp_path / "regions.png").stat().st_size > 0


def test_nondimensionalize_takes_drag_areas_as_the_vehicle_does():
    veh = slingstab.Vehicle(helicopter_mass="620 slug", load_mass="46.6 slug", speed="100 kt",
                            load_drag_area="64 ft^2", helicopter_drag_area="50 ft^2", tether_length="200 ft")
    p = slingstab.nondimensionalize(veh.helicopter_mass, veh.load_mass, veh.speed, veh.tether_length,
                                    load_drag_area=veh.load_drag_area, helicopter_drag_area=veh.helicopter_drag_area)
    assert p.params == pytest.approx(veh.point().params, rel=1e-15)
    # b = (K_H/M)/(K_L/m) with K = ½ρ·area: the areas' ratio over the masses'
    assert p.ballistic_ratio == pytest.approx((50 / 620) / (64 / 46.6), rel=1e-12)
    with pytest.raises(ValueError, match="give the load drag as an area or as a constant, not both"):
        slingstab.nondimensionalize(9000.0, 700.0, 50.0, load_drag_area=5.9, load_drag_constant=3.6)


# -- each result and its JSON record ---------------------------------------------------------------------------
def test_a_subsystems_record_is_its_part_of_the_document():
    res = slingstab.modes(0.5, 2.0, 1.0, ballistic_ratio=0.7)
    lat = res.lateral.to_dict()
    assert lat == res.to_dict()["lateral"]
    pendulum = lat["eigenvalues"][1]  # the pair -c₁/2 ± i√(c₀ - c₁²/4) of the deflated quadratic
    c1, c0 = (float(c) for c in model.lateral_coefficients(0.5, 2.0, 1.0, 0.7))
    assert pendulum["mode"] == "lateral pendulum oscillation" and pendulum["real"] == pytest.approx(-c1 / 2)
    assert pendulum["damping_ratio"] == pytest.approx(c1 / (2 * math.sqrt(c0)))
    assert pendulum["time_to_half"] == pytest.approx(math.log(2) / (c1 / 2)) and pendulum["time_to_double"] is None
    rigid = lat["eigenvalues"][0]  # the heading zero: no damping ratio, period or doubling time
    assert rigid["structural"] and rigid["damping_ratio"] is rigid["period"] is rigid["time_to_double"] is None
    assert lat["matrix"] is None and res.lateral.to_dict(matrix=True)["matrix"] == res.lateral.matrix.tolist()


def test_a_critical_length_branch_is_its_part_of_the_document():
    res = slingstab.critical_length(0.5, 1.0)
    doc = res.to_dict()
    for name in ("longitudinal", "lateral"):
        sub = getattr(res, name)
        assert schemas.to_dict(sub.to_record(res.search_equation)) == doc[name]
    assert doc["lateral"]["critical_length"] == pytest.approx(1.5 / (0.5 * math.sin(math.pi / 4)))  # Eq. (13)
    ch54 = slingstab.critical_length(46.6 / 620, 1.54).lateral.to_record("", unit_length=100.0)
    assert ch54.critical_length_m == pytest.approx(100.0 * ch54.critical_length)
    assert ch54.critical_length_ft == pytest.approx(ch54.critical_length_m / 0.3048)


def test_a_simulations_verdict_and_drift_are_what_the_document_carries():
    res = slingstab.simulate_response(0.5, 2.0, 1.0, perturb={"delta": 0.01})
    doc = res.to_dict()
    assert schemas.to_dict(res.verdict) == doc["verdict"] and schemas.to_dict(res.drift) == doc["drift"]
    assert res.verdict.kind == "decays" and res.verdict.stable is True is doc["stable_in_simulation"]
    assert res.verdict.unstable is False and res.verdict.departure is None
    assert res.drift.state == "gamma" and 0 < res.drift.after_window < 0.02 and res.drift.rate >= 0
    fit = res.fits["longitudinal"]
    assert schemas.to_dict(fit.to_record()) == doc["subsystems"]["longitudinal"]
    assert fit.predicted == pytest.approx(-0.5 + 0.557369j, abs=1e-6)  # the pendulum pair at this point
