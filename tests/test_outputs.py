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
