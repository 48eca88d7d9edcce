"""``slingstab simulate`` verdicts, through the installed console script.

The expected values come from the linear model (``stability.modes``): the measured modes must sit
where the linear ones are, the neutral flight-path drift must be reported beside them (never as
their growth rate), a run that ends slack or at the pole of the tether angles is judged by what it
showed before, and ``--fail-if-unstable`` exits 1 exactly when the motion grows, whatever the
duration (default … 1e4 v/g) and the perturbation (1e-4 … 0.05).
"""
from __future__ import annotations

import json
import subprocess

import pytest

from slingstab import simulation, stability
from conftest import SCRIPT

TOL = 0.02  # measured within 2 % of |λ| of the predicted dominant eigenvalue


def simulate(tmp_path, *args):
    """Run ``slingstab simulate ARGS --fail-if-unstable --json``; return (exit code, document, stderr)."""
    proc = subprocess.run([SCRIPT, "simulate", *map(str, args), "--fail-if-unstable", "--json", "-o", tmp_path],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode in (0, 1), proc.stderr
    return proc.returncode, json.loads(proc.stdout), proc.stderr


def point(m, ell, dw):
    return ["--mass-ratio", m, "--length", ell, "--drag-weight", dw]


def dominant(m, ell, dw, subsystem):
    lon, lat = stability.modes(m, ell, dw)
    sub = lon if subsystem == "longitudinal" else lat
    lam = max((md.eigenvalue for md in sub.modes if not md.structural), key=lambda z: (z.real, z.imag))
    return complex(lam.real, abs(lam.imag))


def measured(fit):
    return complex(fit["measured"]["real"], fit["measured"]["imag"])


def test_stable_point_with_a_leftover_flight_path_angle_decays(tmp_path):
    code, d, _ = simulate(tmp_path, *point(0.5, 2, 1), "--perturb", "delta=0.01")
    lam = dominant(0.5, 2, 1, "longitudinal")
    assert lam == pytest.approx(complex(-0.5, 0.557369), abs=1e-6)
    assert code == 0 and d["verdict"]["kind"] == "decays" and not d["verdict"]["unstable"]
    fit = d["subsystems"]["longitudinal"]
    assert abs(measured(fit) - lam) / abs(lam) < TOL
    # every identified root carries its share and whether it is a linear mode, largest share first
    roots = fit["identified"]
    shares = [r["share"] for r in roots]
    assert shares == sorted(shares, reverse=True) and sum(shares) == pytest.approx(1.0)
    assert roots[0]["matched_mode"] == "pendulum oscillation" and roots[0]["share"] > 0.9
    assert all(r["share"] < 0.05 for r in roots if r["matched_mode"] is None)
    # the drift along the neutral rigid motion is named beside the modes, with its size
    drift = d["drift"]
    assert drift["state"] == "gamma" and 0.005 < drift["after_window"] < 0.02 and drift["rate"] >= 0


def test_divergence_until_the_tether_goes_slack_is_growth(tmp_path):
    code, d, err = simulate(tmp_path, *point(0.5, 10, 1), "--duration", "1e4")
    lam = dominant(0.5, 10, 1, "longitudinal")
    assert lam.real == pytest.approx(0.233395, abs=1e-6) and lam.imag == 0
    assert code == 1 and d["verdict"]["kind"] == "grows" and d["verdict"]["unstable"]
    assert d["slack"] and d["stop"] == "slack" and d["stop_time"] == pytest.approx(19.42, abs=0.01)
    assert d["verdict"]["text"] == "grows (unstable): measured +0.2334 1/(v/g) until the tether went slack at t = 19.42 v/g"
    assert abs(measured(d["subsystems"]["longitudinal"]) - lam) / abs(lam) < TOL
    assert d["drift"] is None  # the divergence, not the drift, carries γ away
    assert "the tether went slack at t = 19.42 v/g" in err


def test_divergence_until_the_pole_of_the_tether_angles_is_growth(tmp_path):
    code, d, _ = simulate(tmp_path, *point(2.5, 1, 1), "--perturb", "delta=-1e-3", "--duration", "200")
    assert code == 1 and d["stop"] == "pole" and d["verdict"]["kind"] == "grows"
    assert "until the tether reached the pole of its angles" in d["verdict"]["text"]
    lam = dominant(2.5, 1, 1, "longitudinal")
    assert lam.real > 0 and abs(measured(d["subsystems"]["longitudinal"]) - lam) / abs(lam) < TOL


@pytest.mark.parametrize("m, ell, q, code", [(0.5, 2, 0.5, 0), (0.5, 10, 0.05, 1)], ids=["stable", "unstable"])
def test_slack_after_a_large_q_follows_the_linear_model(tmp_path, m, ell, q, code):
    got, d, _ = simulate(tmp_path, *point(m, ell, 1), "--perturb", f"q={q}", "--duration", "100")
    assert d["slack"] and d["verdict"]["kind"] == "nonlinear" and "went slack" in d["verdict"]["text"]
    assert got == code and d["verdict"]["linear_model_stable"] is (code == 0)


# stable and unstable points of both subsystems, perturbations 1e-4 … 0.05, durations default … 1e4
CASES = [
    ((0.5, 2, 1), "delta", 1e-4, None),
    ((0.5, 2, 1), "delta", 0.05, "1e4"),
    ((0.5, 2, 1), "epsilon", 0.05, None),
    ((0.5, 2, 1), "epsilon", 1e-4, "1e4"),
    ((0.5, 10, 1), "delta", 1e-2, None),
    ((0.5, 10, 1), "delta", 0.05, "1e4"),
    ((0.5, 6, 1), "epsilon", 1e-2, "1e4"),
    ((0.5, 6, 1), "epsilon", 1e-4, None),
]


@pytest.mark.parametrize("pt, name, size, duration", CASES,
                         ids=[f"{p[1]}-{n}-{s:g}-{d or 'default'}" for p, n, s, d in CASES])
def test_exit_code_follows_the_linear_modes_whatever_the_size_and_duration(tmp_path, pt, name, size, duration):
    sub = simulation.PERTURBATIONS[name][1]
    lam = dominant(*pt, sub)
    code, d, _ = simulate(tmp_path, *point(*pt), "--perturb", f"{name}={size}",
                          *(("--duration", duration) if duration else ()))
    assert code == (1 if lam.real > 0 else 0), d["verdict"]
    assert d["verdict"]["kind"] in (("grows", "nonlinear") if lam.real > 0 else ("decays", "nonlinear"))
    fit = d["subsystems"][sub]
    if fit["measured"] is not None:  # a measurement is of the linear mode
        assert abs(measured(fit) - lam) / abs(lam) < TOL
        assert (measured(fit).real > 0) == (lam.real > 0)


def readme_commands():
    """(argv, expected stderr fragments, exit code) of each ``slingstab simulate`` command of the
    simulation guide (docs/guide/simulation.md, moved there from the README).

    Its console blocks show each command's output lines ("..." for the lines left out); a command
    run as ``… || echo "exit $?"`` shows its exit code as ``exit N``.
    """
    import re
    import shlex

    from conftest import ROOT
    from test_docs_commands import blocks, console_commands

    out = []
    for kind, body, _ in blocks(ROOT / "docs" / "guide" / "simulation.md"):
        if kind != "console":
            continue
        for command, expected in console_commands(body):
            command, _, rest = command.partition(" || ")
            code = re.search(r"^exit (\d+)$", "\n".join(expected), re.M) if rest else None
            fragments = [e.strip() for e in expected if e.strip() not in ("", "...")
                         and not re.match(r"^(exit \d+|outputs/\S+)$", e.strip())]
            out.append((shlex.split(command), fragments, int(code.group(1)) if code else 0))
    return out


README = readme_commands()


@pytest.mark.parametrize("argv, fragments, code", README, ids=[f"command{i}" for i in range(len(README))])
def test_readme_time_simulation_commands_print_what_it_shows(tmp_path, argv, fragments, code):
    assert argv[:2] == ["slingstab", "simulate"]
    proc = subprocess.run([SCRIPT, *argv[1:], "-o", tmp_path], capture_output=True, text=True, timeout=300)
    assert proc.returncode == code, proc.stderr
    printed = " ".join(proc.stderr.split())
    for fragment in fragments:
        assert " ".join(fragment.split()) in printed, fragment
