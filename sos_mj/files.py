"""Output files written whole or not at all, and only over regular files.

:func:`check_output` (and :func:`check_output_dir`) run before any work: a
target must be absent or a regular file (never a directory, a device, a FIFO
or a socket), and its folder must exist and take a new file. The writers
(:func:`write_text_atomic`, :func:`write_bytes_atomic`, and the video writer
through :class:`PendingFile`) go through a temporary file beside the target and
one rename; they check the target again, so a
device put there meanwhile is still never replaced. Every failure is an
:class:`OutputError` with one line that starts with the path.
"""

from __future__ import annotations

import contextlib
import os
import stat
import tempfile
from pathlib import Path

from sos_mj import jsontext


class OutputError(ValueError):
    """An output that cannot be written; one line for the user, starting with the path."""


_KINDS = (
    (stat.S_ISDIR, "a directory"),
    (stat.S_ISCHR, "a character device"),
    (stat.S_ISBLK, "a block device"),
    (stat.S_ISFIFO, "a FIFO"),
    (stat.S_ISSOCK, "a socket"),
)


def _kind(mode: int) -> str:
    return next((name for test, name in _KINDS if test(mode)), "not a regular file")


def _check_target(path: Path) -> None:
    try:
        mode = os.stat(path).st_mode
    except FileNotFoundError:
        return
    except OSError as err:
        raise OutputError(f"{path}: cannot write: {err.strerror or err}") from None
    if not stat.S_ISREG(mode):
        raise OutputError(f"{path}: is {_kind(mode)}; only a regular file may be replaced")


def _check_folder(folder: Path, path: Path) -> None:
    if not folder.is_dir():
        raise OutputError(f"{path}: directory {folder} does not exist")
    # probe with a real file: permissions, a read-only file system and root all answer truly
    try:
        fd, probe = tempfile.mkstemp(dir=folder, prefix=".sos-mj-probe-")
    except OSError as err:
        raise OutputError(f"{path}: cannot write in {folder}: {err.strerror or err}") from None
    os.close(fd)
    os.unlink(probe)


def check_output(path: str | os.PathLike, suffix: str | None = None) -> Path:
    """``path`` as a Path if a file can be written there; OutputError (one line) otherwise.

    ``suffix`` (e.g. ``".png"``): the name must end in it, so nothing is written elsewhere.
    """
    path = Path(path)
    if suffix is not None and path.suffix.lower() != suffix:
        raise OutputError(f"{path}: the file name must end in {suffix}")
    _check_target(path)
    _check_folder(path.parent, path)
    return path


def check_output_dir(path: str | os.PathLike, create: bool = False) -> Path:
    """A folder outputs go into: an existing directory that takes files, or (``create``) one
    that can be made in an existing folder; OutputError (one line) otherwise."""
    path = Path(path)
    if path.is_dir():
        _check_folder(path, path)
        return path
    if path.exists() or path.is_symlink():
        raise OutputError(f"{path}: is not a directory")
    if not create:
        raise OutputError(f"{path}: no such directory")
    _check_folder(path.parent, path)
    return path


class PendingFile:
    """A temporary file beside ``path`` that becomes ``path`` in one rename, or vanishes.

    The one atomic writer of the package: :func:`write_bytes_atomic` writes
    through it, and so does the video writer, whose encoder writes ``tmp`` itself.
    :meth:`commit` checks the target again (still absent or a regular file) and
    renames; :meth:`discard` removes the temporary file. As a context manager it
    commits when the block ends normally and discards on an exception.
    """

    def __init__(self, path: str | os.PathLike, suffix: str = ".tmp"):
        self.path = Path(path)
        _check_target(self.path)
        try:
            fd, tmp = tempfile.mkstemp(
                dir=self.path.parent, prefix=f".{self.path.name}.", suffix=suffix
            )
        except OSError as err:
            raise OutputError(f"{self.path}: cannot write: {err.strerror or err}") from None
        os.close(fd)
        self.tmp = tmp

    def commit(self) -> Path:
        try:
            os.chmod(self.tmp, 0o644)
            _check_target(self.path)  # still a regular file or nothing: replace it
            os.replace(self.tmp, self.path)
        except OSError as err:
            raise OutputError(f"{self.path}: cannot write: {err.strerror or err}") from None
        finally:
            self.discard()
        return self.path

    def discard(self) -> None:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(self.tmp)

    def __enter__(self) -> PendingFile:
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        if exc_type is None:
            self.commit()
        else:
            self.discard()


def write_bytes_atomic(path: str | os.PathLike, content: bytes) -> Path:
    """Write ``content`` to ``path`` through a temporary file beside it and one rename.

    A failure (unwritable, full, a directory or device in the way) leaves any
    previous file untouched and never a partial one; it raises OutputError.
    """
    with PendingFile(path) as pending:
        try:
            with open(pending.tmp, "wb") as f:
                f.write(content)
                f.flush()
                os.fsync(f.fileno())
        except OSError as err:
            raise OutputError(f"{pending.path}: cannot write: {err.strerror or err}") from None
    return pending.path


def write_text_atomic(path: str | os.PathLike, text: str) -> Path:
    """Write ``text`` (UTF-8) like :func:`write_bytes_atomic`; the parent directory must exist."""
    return write_bytes_atomic(path, text.encode("utf-8"))


def write_json_atomic(path: str | os.PathLike, doc) -> Path:
    """Write ``doc`` as :func:`sos_mj.jsontext.dumps` text and a newline, like
    :func:`write_text_atomic`: every JSON output of the CLI's."""
    return write_text_atomic(path, jsontext.dumps(doc) + "\n")
