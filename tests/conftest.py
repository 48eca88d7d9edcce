import json
from pathlib import Path

import pytest

from slingstab import cli

ROOT = Path(__file__).resolve().parents[1]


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
