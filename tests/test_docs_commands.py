"""Every command and code block shown in README.md and the documentation's pages runs as shown.

Each page runs in a fresh directory holding a copy of ``configs/``, its blocks in order:

* ```` ```console ````: each ``$ `` line (``\\`` continues it) runs in bash with the installed
  ``slingstab`` first on PATH and must exit 0; the lines after it are output that must appear, in
  that order, in what it printed (stdout and stderr, spaces collapsed); ``...`` stands for
  anything.  A command that serves until Ctrl-C (``slingstab explore``) must print its address,
  answer it, and exit 130 on SIGINT.
* ```` ```bash ````: the block runs as one bash script and must exit 0.  Environment commands
  (making a venv, ``pip install``, the test run, the docs build; joined by ``&&`` or on lines of
  their own) are not run here but must be what ``.ci/run`` runs: the same ``pip install`` target
  with at least the same extras, the same ``python -m pytest``/``python -m sphinx`` command; the
  block's other commands run.
* ```` ```pycon ```` (or ```` ```python ```` starting with ``>>>``): Python examples run by
  :mod:`doctest` (one namespace per page, ELLIPSIS and NORMALIZE_WHITESPACE), outputs compared.
* ```` ```{code-block} LANG ```` with a ``:caption: NAME`` option: written to the file NAME, for
  the commands after it.
"""
import doctest
import importlib.util
import os
import re
import shlex
import shutil
import signal
import subprocess
import urllib.request
from pathlib import Path

import pytest

from conftest import ROOT, SCRIPT

CI_RUN = ROOT / ".ci" / "run"
PAGES = sorted([ROOT / "README.md", *(p for p in (ROOT / "docs").rglob("*.md")
                                      if not {"_build", "auto_examples"} & set(p.parts))])
FENCE = re.compile(r"^(?P<fence>```+)(?P<info>[^\n`]*)\n(?P<body>.*?)^(?P=fence)[ \t]*$", re.M | re.S)
ENVIRONMENT = ("python3 -m venv", ". .venv/bin/activate", "pip install", "python -m pip install",
               "python -m pytest", "python -m sphinx")
SERVERS = ("slingstab explore",)  # commands that serve until Ctrl-C
COMMAND_TIMEOUT = 300  # [s] one command; the slowest shown (a simulation) takes a few seconds


def blocks(page: Path):
    """(kind, body, caption) of each fenced block of a Markdown page, in order."""
    for m in FENCE.finditer(page.read_text(encoding="utf-8")):
        info, body = m["info"].strip(), m["body"]
        caption = None
        directive = re.fullmatch(r"\{code-block\}\s*(\S+)", info)
        if directive:
            options = re.findall(r"^:(\w+):\s*(.*)$", body, re.M)
            caption = dict(options).get("caption")
            body = re.sub(r"\A(?::\w+:.*\n)*\n?", "", body)
            info = directive[1]
        yield info.split()[0] if info else "", body, caption


def console_commands(body: str):
    """(command, expected output lines) of each ``$ `` line of a console block."""
    out, lines = [], body.splitlines()
    i = 0
    while i < len(lines):
        line = lines[i]
        if not line.startswith("$ "):
            raise AssertionError(f"console block output before any command: {line!r}")
        command = line[2:]
        while command.endswith("\\"):
            i += 1
            command = command[:-1] + " " + lines[i].strip()
        expected = []
        i += 1
        while i < len(lines) and not lines[i].startswith("$ "):
            expected.append(lines[i])
            i += 1
        out.append((command, expected))
    return out


def _collapse(text: str) -> str:
    return " ".join(text.split())


def assert_output(command: str, printed, expected: list[str]):
    """Each expected line (but ``...``) is in ``printed``, in order.

    ``printed`` is one text or the (stdout, stderr) pair: the order is then that within each stream,
    as the two are interleaved by buffering, not by the program.
    """
    streams = [_collapse(text) for text in ((printed,) if isinstance(printed, str) else printed)]
    for line in expected:
        want = _collapse(line)
        if not want or want == "...":
            continue
        found = [(i, text.find(want)) for i, text in enumerate(streams) if want in text]
        assert found, f"{command!r}: expected {line!r} (in this order) in:\n" + "\n".join(
            (printed,) if isinstance(printed, str) else printed)
        i, at = found[0]
        streams[i] = streams[i][at + len(want):]


def _env():
    path = os.pathsep.join([str(Path(SCRIPT).parent), os.environ.get("PATH", "")])
    return {**os.environ, "PATH": path, "SLINGSTAB_JOBS": "1", "COLUMNS": "200"}


def run_shell(script: str, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run(["bash", "-c", script], cwd=cwd, env=_env(), capture_output=True, text=True,
                          timeout=COMMAND_TIMEOUT)


def run_server(command: str, cwd: Path) -> str:
    """Start a serving command, read the address it prints, check the page answers, stop it with SIGINT."""
    proc = subprocess.Popen(["bash", "-c", "exec " + command], cwd=cwd, env=_env(), stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, start_new_session=True)
    try:
        url = proc.stdout.readline().strip()  # the server prints its address once it listens
        assert url.startswith("http://127.0.0.1:"), (command, url, proc.stderr.read() if proc.poll() else "")
        with urllib.request.urlopen(url, timeout=COMMAND_TIMEOUT) as page:
            assert page.status == 200
        proc.send_signal(signal.SIGINT)
        assert proc.wait(timeout=COMMAND_TIMEOUT) == 130, command  # Ctrl-C: exit 130
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    return url + "\n" + proc.stderr.read()


def is_environment(command: str) -> bool:
    return command.strip().startswith(ENVIRONMENT)


def ci_runs(command: str, ci_script: str) -> bool:
    """Whether ``.ci/run`` runs this environment command (see the module docstring)."""
    words = shlex.split(command)
    if "pip" in words and "install" in words:
        target = words[-1]
        base, _, extras = target.partition("[")
        wanted = set(filter(None, extras.rstrip("]").split(",")))
        for line in ci_script.splitlines():
            if "pip install" in line and not line.lstrip().startswith("#"):
                for word in shlex.split(line, comments=True):
                    b, _, e = word.partition("[")
                    if b == base and wanted <= set(filter(None, e.rstrip("]").split(","))):
                        return True
        return False
    if words[:3] == ["python3", "-m", "venv"]:
        return "-m venv" in ci_script
    if words[:2] == [".", ".venv/bin/activate"]:
        return "/bin/activate" in ci_script
    return command.strip() in ci_script


def environment_block(body: str, page: Path) -> list[str]:
    """Check the block's environment commands against ``.ci/run``; return its other commands, to run."""
    ci_script = CI_RUN.read_text(encoding="utf-8")
    rest = []
    for line in filter(None, (l.strip() for l in body.splitlines())):
        for part in (p.strip() for p in line.split("&&")):
            if is_environment(part):
                assert ci_runs(part, ci_script), f"{page.name}: .ci/run does not run {part!r}"
            else:
                rest.append(part)
    return rest


def run_page(page: Path, cwd: Path):
    shutil.copytree(ROOT / "configs", cwd / "configs")
    namespace: dict = {}
    ran = 0
    for kind, body, caption in blocks(page):
        if caption:
            (cwd / caption).write_text(body, encoding="utf-8")
        elif kind == "console":
            for command, expected in console_commands(body):
                if command.startswith(SERVERS):
                    if importlib.util.find_spec("bokeh") is None:
                        continue  # the explore extra is not installed (the floors run): tests/test_explore.py skips too
                    assert_output(command, run_server(command, cwd), expected)
                    ran += 1
                    continue
                r = run_shell(command, cwd)
                assert r.returncode == 0, f"{page.name}: {command!r} exited {r.returncode}:\n{r.stderr}"
                assert_output(command, (r.stdout, r.stderr), expected)
                ran += 1
        elif kind in ("bash", "sh", "shell"):
            script = body
            if any(is_environment(l) for l in body.splitlines()):
                script = "\n".join(environment_block(body, page))
            if script.strip():
                r = run_shell("set -euo pipefail\n" + script, cwd)
                assert r.returncode == 0, f"{page.name}: block exited {r.returncode}:\n{body}\n{r.stderr}"
            ran += 1
        elif kind == "pycon" or (kind == "python" and body.lstrip().startswith(">>>")):
            test = doctest.DocTestParser().get_doctest(body, namespace, page.name, str(page), 0)
            runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
            report = []
            old = os.getcwd()
            os.chdir(cwd)
            try:
                runner.run(test, out=report.append, clear_globs=False)
            finally:
                os.chdir(old)
            namespace = test.globs  # the next block of the page goes on from here (DocTest copies globs)
            assert runner.failures == 0, "".join(report)
            ran += 1
    return ran


@pytest.mark.parametrize("page", PAGES, ids=[str(p.relative_to(ROOT)) for p in PAGES])
def test_every_command_and_example_of_the_page_runs_as_shown(page, tmp_path):
    run_page(page, tmp_path)


def test_the_pages_have_commands_to_run():
    """The test above finds the blocks: the tutorials hold console and pycon blocks."""
    kinds = {kind for page in PAGES for kind, _, _ in blocks(page)}
    assert {"console", "pycon", "bash"} <= kinds, kinds


def test_a_wrong_output_line_is_caught():
    """The output check fails on a line that the command does not print (the check can fail)."""
    with pytest.raises(AssertionError, match="expected"):
        assert_output("echo", "ℓ̂c = 11.08 = 9806.1 ft\n", ["ℓ̂c = 11.1"])
    with pytest.raises(AssertionError, match="in this order"):
        assert_output("echo", "b\na\n", ["a", "b"])
    assert_output("echo", "a\n  b   c\n", ["a", "...", "b c"])


def test_environment_commands_are_those_ci_runs():
    ci_script = CI_RUN.read_text(encoding="utf-8")
    assert ci_runs("python -m pytest", ci_script)
    assert ci_runs("pip install -e '.[test,fast]'", ci_script)
    assert not ci_runs("pip install -e '.[nosuchextra]'", ci_script)
