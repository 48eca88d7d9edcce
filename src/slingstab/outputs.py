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
import secrets
import stat
import sys
import tempfile
from pathlib import Path

from . import errors
from .errors import InputError, OutputError, blocked_signals

#: Longest file name on the usual file systems (ext4, xfs, btrfs, tmpfs, APFS).
NAME_MAX = 255
#: Characters a temporary name adds to the target's name: "." + name + "." + 8 random + ".tmp"
TEMP_OVERHEAD = 14


#: Linux's FS_IOC_GETFLAGS ioctl and the inode flags that forbid replacing a file (chattr +i, +a).
FS_IOC_GETFLAGS = 0x80086601
FS_IMMUTABLE_FL, FS_APPEND_FL = 0x10, 0x20


def inode_flags(path) -> int:
    """The inode flags of ``path`` (``lsattr``'s), 0 where the file system or the OS has none."""
    try:
        import fcntl

        fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_NOFOLLOW", 0))
    except (ImportError, OSError):
        return 0
    try:
        buf = bytearray(8)
        fcntl.ioctl(fd, FS_IOC_GETFLAGS, buf, True)
        return int.from_bytes(buf[:4], sys.byteorder)
    except OSError:  # ENOTTY, EOPNOTSUPP: no such flags here
        return 0
    finally:
        os.close(fd)


def _flag_problem(path, what) -> str | None:
    flags = inode_flags(path)
    if flags & FS_IMMUTABLE_FL:
        return f"{what} {str(path)!r} is immutable (chattr +i)"
    if flags & FS_APPEND_FL:
        return f"{what} {str(path)!r} is append-only (chattr +a)"
    return None


def _name_too_long(path: Path) -> str | None:
    for part in path.parts:
        if len(os.fsencode(part)) > NAME_MAX:
            return f"File name too long: a path component is {len(os.fsencode(part))} bytes (at most {NAME_MAX})"
    return None


def check_target(target) -> None:
    """Refuse, before anything is written, a target that a rename could not replace.

    Checked: a name too long, a directory in the way, a directory that is not writable or whose
    flags (immutable, append-only) forbid creating or renaming files, a target (or the file a
    link points to) that is immutable or append-only, a device or FIFO that cannot be opened.

    Raises
    ------
    OutputError
        Naming the target and why.
    """
    _check_printable(str(target), "output path")
    target = Path(target)
    why = _name_too_long(target)
    real = Path(os.path.realpath(target))
    if why is None and real.is_dir():
        raise OutputError(target, IsADirectoryError(21, "Is a directory"))
    if why is None and is_special(real):
        if not os.access(real, os.W_OK):  # written in place, not renamed
            raise OutputError(target, PermissionError(13, "Permission denied"))
        return
    if why is None and real.parent.is_dir():
        why = (_flag_problem(real.parent, "its directory")
               or (None if os.access(real.parent, os.W_OK | os.X_OK) else f"its directory {str(real.parent)!r} "
                                                                          f"is not writable"))
    if why is None and os.path.lexists(real):
        why = (_flag_problem(target, "the file") if not os.path.islink(target)
               else _flag_problem(real, "the file it links to,"))
    if why is not None:
        raise OutputError(target, OSError(why))


def check_targets(targets) -> None:
    """:func:`check_target` for each of ``targets``."""
    for t in targets:
        check_target(t)


def ensure_directory(directory) -> Path:
    """Create ``directory`` if needed and check that it is writable."""
    d = Path(check_directory(directory))
    try:
        d.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(f"cannot create output directory {str(d)!r}: {exc.strerror}") from None
    if not os.access(d, os.W_OK | os.X_OK):
        raise InputError(f"output directory {str(d)!r} is not writable")
    return d


def check_directory(directory) -> Path:
    """Refuse ``directory`` as :func:`ensure_directory` would, without creating anything.

    The nearest existing ancestor must be a writable directory whose flags allow new files to be
    renamed (not immutable, not append-only); used before a run's work, so that a refused run
    leaves no new directory behind.
    """
    if str(directory) == "":
        raise InputError("the output directory is '' (empty); give a directory, e.g. '.'")
    d = Path(directory)
    _check_printable(str(d), "output directory")
    why = _name_too_long(d)
    if why is not None:
        raise InputError(f"output directory: {why}")
    if d.exists() and not d.is_dir():
        raise InputError(f"output path {str(d)!r} is not a directory")
    probe = d
    while not probe.exists() and probe != probe.parent:
        probe = probe.parent
    probe = probe if str(probe) else Path(".")
    if not probe.is_dir():
        raise InputError(f"cannot create output directory {str(d)!r}: {str(probe)!r} is not a directory")
    what = f"output directory {str(d)!r}" if probe == d else f"directory {str(probe)!r} (for {str(d)!r})"
    if not os.access(probe, os.W_OK | os.X_OK):
        raise InputError(f"{what} is not writable")
    why = _flag_problem(probe, "output directory" if probe == d else "directory")
    if why is not None:
        raise InputError(f"{why}: its files cannot be replaced")
    return d


def _check_printable(text: str, what: str) -> None:
    """Refuse control characters in a path: one status line must stay one line."""
    bad = next((c for c in text if ord(c) < 32 or ord(c) == 127), None)
    if bad is not None:
        raise InputError(f"{what} {text!r} contains the control character {bad!r}; refused")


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

    def __init__(self, targets=()):
        check_targets(targets)  # what a rename could not replace, refused before the first temporary
        self._pending: list[tuple[Path, Path, Path]] = []  # (temporary, real target, target as given)

    def path(self, target, suffix: str | None = None) -> Path:
        """The path to write ``target``'s content to (a new temporary file, or ``target`` if special)."""
        target = Path(target)
        check_target(target)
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
        """Write ``text`` as UTF-8 (newlines as given) for ``target``, renamed into place at commit.

        Parameters
        ----------
        target : str or os.PathLike
            The output path; a special file (device, FIFO) is written directly.
        text : str
            The content.

        Returns
        -------
        pathlib.Path
            ``target``.

        Raises
        ------
        OutputError
            The file could not be written; the message names ``target``.
        """
        with self.writing(target) as tmp, open(tmp, "w", encoding="utf-8", newline="") as fh:
            fh.write(text)
        return Path(target)

    def write_bytes(self, target, content: bytes) -> Path:
        """Write ``content`` for ``target``, renamed into place at commit (as :meth:`write_text`).

        Returns
        -------
        pathlib.Path
            ``target``.
        """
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
        """Rename every temporary over its target, all or none, with the interrupting signals deferred.

        Each old target first gets a second name aside (:func:`_keep_aside`; the target itself stays
        in place until its rename); if any rename fails, the new files already in place are removed
        and the old ones renamed back, so the set stays the complete old one.
        """
        errors.raise_if_interrupted()  # a signal whose exception was swallowed must not end in a commit
        with blocked_signals():
            done: list[tuple[Path, Path | None]] = []  # (real target, its old file's name aside or None)
            try:
                for tmp, real, target in self._pending:
                    try:
                        aside = _keep_aside(real) if os.path.lexists(real) else None
                        done.append((real, aside))
                        os.replace(tmp, real)
                    except OSError as exc:
                        raise OutputError(target, exc) from None
            except OutputError:
                _roll_back(done)
                raise
            for _, aside in done:
                if aside is not None:
                    with contextlib.suppress(OSError):
                        os.unlink(aside)
            for tmp, _, _ in self._pending:
                errors.forget_temporary(tmp)
            self._pending.clear()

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


def _keep_aside(real: Path) -> Path:
    """Give ``real``'s old file a second name beside it (for a roll-back) and return that name.

    A hard link, so that ``real`` itself never goes missing: a reader polling it sees the old
    file until the rename puts the new one in its place.  Where the file system has no hard
    links, the old file is renamed aside instead (then ``real`` is absent for that moment).
    """
    aside = _aside(real)
    try:
        os.link(real, aside, follow_symlinks=False)
    except OSError:
        os.replace(real, aside)
    return aside


def _aside(real: Path) -> Path:
    """A new name beside ``real`` for its old file while the set is renamed."""
    tag = secrets.token_hex(4)
    name = f".{real.name}.{tag}.old" if len(real.name) + TEMP_OVERHEAD <= NAME_MAX else f".slingstab.{tag}.old"
    return real.with_name(name)


def _roll_back(done) -> None:
    """Undo a partial commit: each new file removed, each old one renamed back (latest first)."""
    for real, aside in reversed(done):
        with contextlib.suppress(OSError):
            if aside is None:
                os.unlink(real)
            else:
                os.replace(aside, real)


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
