"""slingstab.ode (the DOP853 port) against scipy.integrate.solve_ivp and known solutions.

The port is meant to take SciPy's very steps: the same number of right-hand
side evaluations, the same event times and, at the t_eval points, the same
states to rounding (asserted to 1e-12 relative; in practice they are equal).
"""
import math
import subprocess
import sys

import numpy as np
import pytest
from scipy.integrate import solve_ivp as scipy_solve_ivp

from slingstab import nonlinear, ode, simulation

RTOL, ATOL = 1e-10, 1e-12


def assert_same(ours, theirs):
    assert ours.status == theirs.status
    assert ours.nfev == theirs.nfev
    assert ours.message == theirs.message
    t_theirs, y_theirs = np.asarray(theirs.t, dtype=float), np.asarray(theirs.y, dtype=float)
    assert ours.t.shape == t_theirs.shape
    np.testing.assert_array_equal(ours.t, t_theirs)
    y_theirs = y_theirs.reshape(ours.y.shape)
    scale = np.maximum(np.abs(y_theirs), 1e-300)
    assert np.all(np.abs(ours.y - y_theirs) <= 1e-12 * scale + 1e-300), np.max(np.abs(ours.y - y_theirs) / scale)
    if theirs.t_events is None:
        assert ours.t_events is None
    else:
        assert len(ours.t_events) == len(theirs.t_events)
        for a, b in zip(ours.t_events, theirs.t_events):
            np.testing.assert_allclose(a, b, rtol=1e-12, atol=0)


def slung_load_problem(params, perturbation, thrust_lag=0.0):
    """The extended system slingstab integrates: minimal coordinates + helicopter position, with its events."""
    sys_ = nonlinear.SlungLoad.from_parameters(*params, thrust_lag)
    y0 = sys_.trim_state()
    for name, x in perturbation.items():
        y0[simulation._INDEX[name]] += x
    n = y0.size

    def f(t, y):
        return nonlinear.rhs(t, y[:n], sys_, position=True)

    def slack(t, y):
        return nonlinear.tension(sys_, y[:n])

    def pole(t, y):
        return min(y[3] - 1e-3, math.pi - 1e-3 - y[3])

    for ev in (slack, pole):
        ev.terminal, ev.direction = True, -1
    return f, np.concatenate([y0, np.zeros(3)]), (slack, pole)


@pytest.mark.parametrize(
    "params, perturbation, thrust_lag, T, expect",
    [
        ((0.5, 2.0, 1.0, 0.7), {"delta": 1e-3}, 0.0, 20.0, 0),  # stable, longitudinal
        ((0.33, 0.55, 0.12, 1.0), {"delta": 0.01, "epsilon": 0.01}, 0.0, 15.0, 0),  # both subsystems
        ((0.5, 6.0, 1.0, 1.0), {"epsilon": 1e-3}, 0.0, 30.0, 0),  # statically unstable
        ((0.5, 2.0, 0.3, 1.0), {"delta": 1.5}, 0.0, 10.0, 1),  # goes slack: terminal event
        ((0.5, 2.0, 1.0, 0.7), {"delta": 1e-3, "phi": 0.01}, 0.5, 20.0, 0),  # thrust lag (9 states)
        ((0.5, 2.0, 1.0, 0.7), {"epsilon": 0.01}, math.inf, 10.0, 0),  # thrust fixed in inertial axes
    ],
)
def test_slung_load_runs_match_scipy(params, perturbation, thrust_lag, T, expect):
    f, y0, events = slung_load_problem(params, perturbation, thrust_lag)
    t_eval = np.linspace(0.0, T, 400)
    kw = dict(t_eval=t_eval, events=events, rtol=RTOL, atol=ATOL)
    ours = ode.solve_ivp(f, (0.0, T), y0, **kw)
    theirs = scipy_solve_ivp(f, (0.0, T), y0, method="DOP853", **kw)
    assert ours.status == expect
    assert_same(ours, theirs)
    if expect == 1:  # the run ends at the event, the last sample no later
        assert ours.t_events[0].size == 1 and 0 < ours.t_events[0][0] < T
        assert ours.t[-1] <= ours.t_events[0][0]
        assert ours.y_events[0][0] == pytest.approx(np.asarray(theirs.y_events[0][0]), rel=1e-12, abs=1e-15)


def test_max_step_and_failure_match_scipy():
    # a large swing over the pole of the tether angles: the step size collapses (status -1)
    f, y0, _ = slung_load_problem((0.33, 2.0, 0.1, 1.0), {"delta": 0.6})
    kw = dict(t_eval=np.linspace(0.0, 40.0, 400), rtol=RTOL, atol=ATOL)
    ours, theirs = ode.solve_ivp(f, (0.0, 40.0), y0, **kw), scipy_solve_ivp(f, (0.0, 40.0), y0, method="DOP853", **kw)
    assert ours.status == -1 and not ours.success
    assert_same(ours, theirs)
    f, y0, events = slung_load_problem((0.5, 2.0, 1.0, 0.7), {"delta": 1e-2})
    kw = dict(t_eval=np.linspace(0.0, 5.0, 101), events=events, rtol=1e-8, atol=1e-10, max_step=0.05)
    assert_same(ode.solve_ivp(f, (0.0, 5.0), y0, **kw), scipy_solve_ivp(f, (0.0, 5.0), y0, method="DOP853", **kw))


def harmonic(t, y):
    return [y[1], -y[0]]


def test_harmonic_oscillator_known_solution_and_event():
    # y'' = -y, y(0) = 1, y'(0) = 0: y = cos t; the first downward zero of y is at t = π/2
    def zero(t, y):
        return y[0]

    zero.terminal, zero.direction = True, -1
    t_eval = np.linspace(0.0, 3.0, 31)
    kw = dict(t_eval=t_eval, rtol=1e-12, atol=1e-14)
    ours = ode.solve_ivp(harmonic, (0.0, 3.0), [1.0, 0.0], **kw)
    assert_same(ours, scipy_solve_ivp(harmonic, (0.0, 3.0), [1.0, 0.0], method="DOP853", **kw))
    np.testing.assert_allclose(ours.y[0], np.cos(t_eval), rtol=0, atol=1e-11)
    np.testing.assert_allclose(ours.y[1], -np.sin(t_eval), rtol=0, atol=1e-11)

    ours = ode.solve_ivp(harmonic, (0.0, 3.0), [1.0, 0.0], events=zero, **kw)
    assert_same(ours, scipy_solve_ivp(harmonic, (0.0, 3.0), [1.0, 0.0], method="DOP853", events=zero, **kw))
    assert ours.status == 1 and ours.message == "A termination event occurred."
    assert ours.t_events[0][0] == pytest.approx(math.pi / 2, abs=1e-11)
    assert ours.t[-1] == pytest.approx(1.5)  # the t_eval points up to the event only


def test_non_terminal_events_every_step_output_and_backward():
    # every zero of y (no direction, not terminal) over three periods; output at the steps
    def zero(t, y):
        return y[0]

    kw = dict(events=zero, rtol=1e-9, atol=1e-12)
    ours = ode.solve_ivp(harmonic, (0.0, 6 * math.pi), [1.0, 0.0], **kw)
    assert_same(ours, scipy_solve_ivp(harmonic, (0.0, 6 * math.pi), [1.0, 0.0], method="DOP853", **kw))
    np.testing.assert_allclose(ours.t_events[0], (np.arange(6) + 0.5) * math.pi, rtol=0, atol=1e-8)
    assert ours.t[0] == 0.0 and ours.t[-1] == 6 * math.pi
    # backward in time, with t_eval decreasing
    kw = dict(t_eval=np.linspace(2.0, -1.0, 7), rtol=1e-10, atol=1e-12)
    ours = ode.solve_ivp(harmonic, (2.0, -1.0), [math.cos(2.0), -math.sin(2.0)], **kw)
    assert_same(ours, scipy_solve_ivp(harmonic, (2.0, -1.0), [math.cos(2.0), -math.sin(2.0)], method="DOP853", **kw))
    np.testing.assert_allclose(ours.y[0], np.cos(kw["t_eval"]), atol=1e-9)


def test_arenstorf_orbit_closes_after_one_period():
    # Hairer, Nørsett & Wanner I, Sec. II.0: the restricted three-body problem's periodic orbit
    mu = 0.012277471
    nu = 1.0 - mu
    period = 17.0652165601579625588917206249

    def arenstorf(t, y):
        x, z, u, w = y
        d1 = ((x + mu) ** 2 + z**2) ** 1.5
        d2 = ((x - nu) ** 2 + z**2) ** 1.5
        return [u, w, x + 2 * w - nu * (x + mu) / d1 - mu * (x - nu) / d2,
                z - 2 * u - nu * z / d1 - mu * z / d2]

    y0 = [0.994, 0.0, 0.0, -2.00158510637908252240537862224]
    kw = dict(t_eval=np.linspace(0.0, period, 50), rtol=1e-12, atol=1e-12)
    ours = ode.solve_ivp(arenstorf, (0.0, period), y0, **kw)
    assert_same(ours, scipy_solve_ivp(arenstorf, (0.0, period), y0, method="DOP853", **kw))
    np.testing.assert_allclose(ours.y[:, -1], y0, rtol=0, atol=1e-6)


def test_brentq_finds_roots_to_rounding():
    assert ode.brentq(lambda x: x * x - 2.0, 0.0, 2.0) == pytest.approx(math.sqrt(2.0), rel=4 * ode.EPS)
    assert ode.brentq(math.cos, 1.0, 2.0) == pytest.approx(math.pi / 2, rel=4 * ode.EPS)
    assert ode.brentq(lambda x: x, 0.0, 1.0) == 0.0
    with pytest.raises(ValueError, match="different signs"):
        ode.brentq(lambda x: x * x + 1.0, -1.0, 1.0)


def test_other_methods_still_use_scipy():
    a = simulation.simulate_response((0.5, 2.0, 1.0, 0.7), {"delta": 1e-3}, method="RK45", measure_odd=False)
    b = simulation.simulate_response((0.5, 2.0, 1.0, 0.7), {"delta": 1e-3}, measure_odd=False)
    assert a.method == "RK45" and a.nfev != b.nfev
    assert abs(a.fit.measured - b.fit.measured) < 1e-6 * abs(b.fit.measured)


def test_simulate_command_does_not_import_scipy_integrate(tmp_path):
    code = (
        "import sys\n"
        "from slingstab.entry import main\n"
        "try:\n"
        f"    main(['simulate', '--ch54', '--tether', '200ft', '--perturb', 'delta=0.01,epsilon=0.01', "
        f"'-o', {str(tmp_path)!r}, '--quiet'])\n"
        "except SystemExit as e:\n"
        "    assert not e.code, e.code\n"
        "print(sorted(m for m in sys.modules if m.startswith(('scipy.integrate', 'scipy.optimize'))))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=tmp_path)
    assert out.stdout.strip().splitlines()[-1] == "[]"
    assert (tmp_path / "simulate.png").stat().st_size > 0 and (tmp_path / "simulate.csv").exists()
