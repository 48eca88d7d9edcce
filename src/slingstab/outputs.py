"""Output files that cannot be corrupted.

A run writes each of its files to a temporary file beside the target and
renames them all at the end, with SIGINT/SIGTERM/SIGHUP deferred while it
renames (:class:`FileSet`): an interrupted or failed run leaves the complete
old set of files or the complete new one, never a mixture, never a truncated
file and never a temporary file.

Only regular files are replaced by a rename.  A target that exists and is not a
regular file (``/dev/null``, a FIFO, a terminal) is written directly, and a
symbolic link is followed (the file it points to is replaced, the link kept).
Every failure to write becomes an :class:`~slingstab.errors.OutputError` that
names the target.
"""
from __future__ import annotations

import contextlib
import io
import os
import stat
import tempfile
from pathlib import Path

from . import errors
from .errors import InputError, OutputError, blocked_signals

#: Longest file name on the usual file systems (ext4, xfs, btrfs, tmpfs, APFS).
NAME_MAX = 255
#: Characters a temporary name adds to the target's name: "." + name + "." + 8 random + ".tmp"
TEMP_OVERHEAD = 14


def ensure_directory(directory) -> Path:
    """Create ``directory`` if needed and check that it is writable."""
    d = Path(directory)
    if d.exists() and not d.is_dir():
        raise InputError(f"output path {str(d)!r} is not a directory")
    try:
        d.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(f"cannot create output directory {str(d)!r}: {exc.strerror}") from None
    if not os.access(d, os.W_OK | os.X_OK):
        raise InputError(f"output directory {str(d)!r} is not writable")
    return d


def check_directory(directory) -> Path:
    """Refuse ``directory`` as :func:`ensure_directory` would, without creating anything.

    The nearest existing ancestor must be a writable directory; used before a run's
    work, so that a refused run leaves no new directory behind.
    """
    d = Path(directory)
    if d.exists() and not d.is_dir():
        raise InputError(f"output path {str(d)!r} is not a directory")
    probe = d
    while not probe.exists() and probe != probe.parent:
        probe = probe.parent
    probe = probe if str(probe) else Path(".")
    if not probe.is_dir():
        raise InputError(f"cannot create output directory {str(d)!r}: {str(probe)!r} is not a directory")
    if not os.access(probe, os.W_OK | os.X_OK):
        what = "output directory" if probe == d else f"directory {str(probe)!r} (for {str(d)!r})"
        raise InputError(f"{what} is not writable")
    return d


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def is_special(path) -> bool:
    """True if ``path`` exists and is not a regular file (device, FIFO, socket, directory)."""
    try:
        return not stat.S_ISREG(os.stat(path).st_mode)
    except (FileNotFoundError, NotADirectoryError):
        return False


def _real(path: Path) -> Path:
    """Follow a symbolic link so that the rename replaces its target, not the link."""
    return Path(os.path.realpath(path)) if path.is_symlink() else path


class FileSet:
    """Temporary files for a set of outputs, committed together.

    Use as a context manager::

        with FileSet() as files:
            files.write_text("a.csv", text)
            files.save_figure(fig, "a.png")
        # both renamed here, signals deferred; on an exception both temporaries are removed

    Targets that are not regular files are written directly (:func:`is_special`).
    """

    def __init__(self):
        self._pending: list[tuple[Path, Path, Path]] = []  # (temporary, real target, target as given)

    def path(self, target, suffix: str | None = None) -> Path:
        """The path to write ``target``'s content to (a new temporary file, or ``target`` if special)."""
        target = Path(target)
        real = _real(target)
        if is_special(real):
            if real.is_dir():
                raise OutputError(target, IsADirectoryError(21, "Is a directory"))
            return real
        suffix = suffix or real.suffix or ".tmp"
        prefix = f".{real.name}." if len(real.name) + len(suffix) + TEMP_OVERHEAD <= NAME_MAX else ".slingstab."
        with blocked_signals():  # a signal between creating and recording it would orphan the file
            try:
                fd, tmp = tempfile.mkstemp(prefix=prefix, suffix=suffix[:16], dir=real.parent)
            except OSError as exc:
                raise OutputError(target, exc) from None
            tmp = Path(tmp)
            self._pending.append((tmp, real, target))
            errors.register_temporary(tmp)
        try:
            mode = stat.S_IMODE(os.stat(real).st_mode) if real.exists() else 0o666 & ~_umask()
            os.fchmod(fd, mode)  # mkstemp's 0600 is for secrets, not figures
        finally:
            os.close(fd)
        return tmp

    @contextlib.contextmanager
    def writing(self, target, suffix: str | None = None):
        """Yield the path to write ``target`` to; an OSError while writing names ``target``."""
        tmp = self.path(target, suffix)
        try:
            yield tmp
        except OSError as exc:
            raise OutputError(target, exc) from None

    def write_text(self, target, text: str) -> Path:
        with self.writing(target) as tmp, open(tmp, "w", encoding="utf-8", newline="") as fh:
            fh.write(text)
        return Path(target)

    def write_bytes(self, target, content: bytes) -> Path:
        with self.writing(target) as tmp, open(tmp, "wb") as fh:
            fh.write(content)
        return Path(target)

    def save_figure(self, fig, target, **kwargs) -> Path:
        """``fig.savefig`` (format from the suffix); special targets get the finished bytes."""
        target = Path(target)
        fmt = target.suffix.lstrip(".").lower() or "png"
        with self.writing(target) as tmp:
            if tmp == _real(target):  # a device or FIFO: render first (PDF seeks), then write
                buf = io.BytesIO()
                fig.savefig(buf, format=fmt, **kwargs)
                with open(tmp, "wb") as fh:
                    fh.write(buf.getvalue())
            else:
                fig.savefig(tmp, format=fmt, **kwargs)
        return target

    def commit(self) -> None:
        """Rename every temporary over its target, with the interrupting signals deferred."""
        errors.raise_if_interrupted()  # a signal whose exception was swallowed must not end in a commit
        with blocked_signals():
            while self._pending:
                tmp, real, target = self._pending[0]
                try:
                    os.replace(tmp, real)
                except OSError as exc:
                    raise OutputError(target, exc) from None
                errors.forget_temporary(self._pending.pop(0)[0])

    def discard(self) -> None:
        """Remove every temporary not yet renamed."""
        with blocked_signals():
            for tmp, _, _ in self._pending:
                with contextlib.suppress(OSError):
                    os.unlink(tmp)
                errors.forget_temporary(tmp)
            self._pending.clear()

    def __enter__(self):
        return self

    def __exit__(self, typ, exc, tb):
        if typ is None:
            try:
                self.commit()
            finally:
                self.discard()  # after a failed rename: the rest must not linger
        else:
            self.discard()
        return False


@contextlib.contextmanager
def atomic_path(path, suffix=None):
    """Yield the path to write ``path``'s content to; it replaces ``path`` on success.

    On any exception (KeyboardInterrupt and signals included) the temporary
    file is removed and ``path`` is left as it was.
    """
    with FileSet() as files, files.writing(path, suffix) as tmp:
        yield tmp


def write_text(path, text: str) -> Path:
    """Write ``text`` to ``path`` atomically."""
    with FileSet() as files:
        files.write_text(path, text)
    return Path(path)


def write_bytes(path, content: bytes) -> Path:
    """Write ``content`` to ``path`` atomically."""
    with FileSet() as files:
        files.write_bytes(path, content)
    return Path(path)


def save_figure(fig, path, **kwargs) -> Path:
    """``fig.savefig`` to ``path`` atomically (format from the suffix)."""
    with FileSet() as files:
        files.save_figure(fig, path, **kwargs)
    return Path(path)
