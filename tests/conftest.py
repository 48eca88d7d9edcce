import json
import os
import shutil
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import settings

# CI explores the same examples every run: a red CI then means a real regression, not a new draw
settings.register_profile("ci", derandomize=True, print_blob=True)
if os.environ.get("CI"):
    settings.load_profile("ci")

from slingstab import cli

ROOT = Path(__file__).resolve().parents[1]
#: The installed console script, as people run it (next to this interpreter, else on PATH).
SCRIPT = shutil.which("slingstab", path=str(Path(sys.executable).parent)) or shutil.which("slingstab")


def assert_one_line(err: str, start="slingstab: error: ", fragment=""):
    """``err`` is one line starting with ``start``, containing ``fragment``, and no traceback."""
    assert err.endswith("\n") and err.count("\n") == 1, repr(err)
    assert err.startswith(start) and "Traceback" not in err, err
    assert fragment in err, err


def assert_refused(r, fragment="", code=2):
    """A finished run refused with exit ``code`` and one line on stderr."""
    assert r.returncode == code, (r.returncode, r.stderr)
    assert_one_line(r.stderr, fragment=fragment)


@pytest.fixture
def rng():
    return np.random.default_rng(20261213)


def random_parameters(rng, n, *, b_one=False):
    """Log-uniform parameter points over the ranges a chart would cover."""
    m = np.exp(rng.uniform(np.log(0.02), np.log(5.0), n))
    l = np.exp(rng.uniform(np.log(0.05), np.log(100.0), n))
    t = np.exp(rng.uniform(np.log(0.01), np.log(5.0), n))
    b = np.ones(n) if b_one else np.exp(rng.uniform(np.log(0.05), np.log(20.0), n))
    return m, l, t, b


@pytest.fixture
def run_cli(capsys):
    """Run ``slingstab ARGS`` in-process; return (exit code, stdout, stderr)."""

    def run(*args):
        try:
            cli.main([str(a) for a in args])
            code = 0
        except SystemExit as exc:
            code = exc.code
        out = capsys.readouterr()
        return code, out.out, out.err

    return run


@pytest.fixture
def modes_json(run_cli):
    def get(m, l, dw, b):
        code, out, err = run_cli("modes", "--mass-ratio", m, "--length", l, "--drag-weight", dw,
                                 "--ballistic-ratio", b, "--json")
        assert code == 0, err
        return json.loads(out)

    return get
