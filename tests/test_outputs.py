"""Atomic outputs: a failed or interrupted write keeps the previous file whole."""
import os

import pytest

from slingstab import outputs
from slingstab.errors import InputError


def test_write_text_replaces_whole_file(tmp_path):
    p = tmp_path / "grid.csv"
    outputs.write_text(p, "old\n")
    outputs.write_text(p, "new\n" * 1000)
    assert p.read_text() == "new\n" * 1000
    assert sorted(os.listdir(tmp_path)) == ["grid.csv"]


@pytest.mark.parametrize("exc", [RuntimeError("disk full"), KeyboardInterrupt()])
def test_failed_write_keeps_previous_file_and_leaves_no_temporary(tmp_path, exc):
    p = tmp_path / "fig.png"
    p.write_bytes(b"previous figure")
    with pytest.raises(type(exc)):
        with outputs.atomic_path(p) as tmp:
            tmp.write_bytes(b"half a fig")
            raise exc
    assert p.read_bytes() == b"previous figure"
    assert sorted(os.listdir(tmp_path)) == ["fig.png"]


def test_save_figure_failure_keeps_previous(tmp_path):
    from matplotlib.figure import Figure

    p = tmp_path / "a.png"
    p.write_bytes(b"previous")
    fig = Figure()
    fig.add_subplot().plot([0, 1], [0, 1])
    with pytest.raises(ValueError):
        outputs.save_figure(fig, tmp_path / "a.notaformat")
    assert p.read_bytes() == b"previous"
    outputs.save_figure(fig, p)
    assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert sorted(os.listdir(tmp_path)) == ["a.png"]


def test_output_directory_that_cannot_exist_is_a_clear_error(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    with pytest.raises(InputError, match="cannot create output directory"):
        outputs.ensure_directory(blocker / "sub")
    with pytest.raises(InputError, match="not a directory"):
        outputs.ensure_directory(blocker)


# --------------------------------------------------------------------------
# All-or-nothing sets where a rename cannot replace a file (immutable, append-only)
# --------------------------------------------------------------------------
import shutil  # noqa: E402
import subprocess  # noqa: E402

from conftest import SCRIPT, assert_refused  # noqa: E402

SMALL = """\
version: 1
charts:
  - name: a
    kind: stability-region
    grid:
      mass_ratio: {start: 0.1, stop: 1, num: 5}
      length: {start: 0.5, stop: 5, num: 5}
      drag_weight: 0.5
"""


def _chattr(flag, path):
    """``chattr flag path``; skip where the file system (or the user) cannot set inode flags."""
    if shutil.which("chattr") is None:
        pytest.skip("chattr is not installed")
    r = subprocess.run(["chattr", flag, str(path)], capture_output=True, text=True)
    if r.returncode != 0:
        pytest.skip(f"this file system refuses chattr {flag}: {r.stderr.strip()}")


@pytest.fixture
def unflag():
    """Paths to clear of +i/+a after the test, so that tmp_path can be removed."""
    paths = []
    yield paths
    for p in paths:
        subprocess.run(["chattr", "-i", "-a", str(p)], capture_output=True)


def _snapshot(d):
    return {p.name: p.read_bytes() for p in d.iterdir()}


def _slingstab(*args, cwd=None):
    return subprocess.run([SCRIPT, *map(str, args)], capture_output=True, text=True, timeout=120, cwd=cwd)


@pytest.mark.parametrize("immutable", ["a.yaml", "a.png"])
def test_chart_set_with_an_immutable_target_stays_the_complete_old_set(tmp_path, unflag, immutable):
    cfg = tmp_path / "small.yaml"
    cfg.write_text(SMALL)
    out = tmp_path / "o3"
    assert _slingstab("chart", cfg, "-o", out, "-q").returncode == 0
    old = _snapshot(out)
    unflag.append(out / immutable)
    _chattr("+i", out / immutable)
    r = _slingstab("chart", cfg, "-o", out, "--dpi", "50", "-q")
    assert_refused(r, f"is immutable (chattr +i)", code=74)
    assert _snapshot(out) == old  # every file old, and no temporary beside them


def test_simulate_set_with_an_immutable_target_stays_the_complete_old_set(tmp_path, unflag):
    out = tmp_path / "sim"
    point = ["--mass-ratio", "0.5", "--length", "2", "--drag-weight", "1", "--duration", "5"]
    assert _slingstab("simulate", *point, "-o", out, "-q").returncode == 0
    old = _snapshot(out)
    unflag.append(out / "simulate.csv")
    _chattr("+i", out / "simulate.csv")
    r = _slingstab("simulate", *point, "-o", out, "--dpi", "50", "-q")
    assert_refused(r, "simulate.csv' is immutable", code=74)
    assert _snapshot(out) == old


@pytest.mark.parametrize("command", ["chart", "simulate", "sweep", "example"])
def test_append_only_directory_is_refused_before_any_temporary(tmp_path, unflag, command):
    cfg = tmp_path / "small.yaml"
    cfg.write_text(SMALL)
    out = tmp_path / "ao"
    out.mkdir()
    unflag.append(out)
    _chattr("+a", out)
    args = {"chart": ("chart", cfg, "-o", out),
            "simulate": ("simulate", "--mass-ratio", "0.5", "--length", "2", "--drag-weight", "1", "-o", out),
            "sweep": ("sweep", cfg, "--output", out / "s.csv"),
            "example": ("example", "paper", "-o", out)}[command]
    r = _slingstab(*args)
    assert r.returncode in (2, 74) and "append-only (chattr +a)" in r.stderr, r.stderr
    assert_refused(r, code=r.returncode)
    assert list(out.iterdir()) == []  # no .NAME.* temporary it could not remove


def test_a_failed_rename_rolls_the_set_back(tmp_path, unflag):
    """A target made immutable after the checks: the renames already done are undone."""
    (tmp_path / "a.csv").write_text("old csv")
    (tmp_path / "a.yaml").write_text("old yaml")
    with pytest.raises(outputs.OutputError, match="a.yaml"):
        with outputs.FileSet() as files:
            files.write_text(tmp_path / "a.csv", "new csv")
            files.write_text(tmp_path / "a.yaml", "new yaml")
            unflag.append(tmp_path / "a.yaml")
            _chattr("+i", tmp_path / "a.yaml")
    assert _snapshot(tmp_path) == {"a.csv": b"old csv", "a.yaml": b"old yaml"}


POLL = """
import os, sys, time
path, stop = sys.argv[1], sys.argv[2]
missing = 0
while not os.path.exists(stop):
    try:
        os.stat(path)
    except FileNotFoundError:
        missing += 1
print(missing)
"""


def test_a_target_never_goes_missing_while_its_set_is_committed(tmp_path):
    """A reader polling an output (a viewer, a make rule) always finds it: old until the rename, then new."""
    import sys
    import time

    from slingstab import outputs

    target, stop = tmp_path / "a.csv", tmp_path / "stop"
    target.write_text("old\n")
    poller = subprocess.Popen([sys.executable, "-c", POLL, str(target), str(stop)], stdout=subprocess.PIPE, text=True)
    try:
        time.sleep(0.2)  # the poller is running
        for k in range(400):
            with outputs.FileSet() as files:
                files.write_text(target, f"{k}\n")
                files.write_text(tmp_path / "b.csv", f"{k}\n")
    finally:
        stop.touch()
        out, _ = poller.communicate(timeout=60)
    assert target.read_text() == "399\n"
    assert int(out) == 0, f"{out.strip()} polls found no file"
