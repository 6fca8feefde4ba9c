"""Outputs replace only regular files, are checked before the work, and are whole or absent."""

import errno
import os
import shutil
import stat
import tempfile
from pathlib import Path

import pytest

from sos_mj import files
from sos_mj.files import (
    OutputError,
    check_output,
    check_output_dir,
    write_bytes_atomic,
    write_text_atomic,
)


def test_a_new_file_and_a_regular_file_are_written_whole(tmp_path):
    out = tmp_path / "a.json"
    write_text_atomic(out, "{}\n")
    assert out.read_text() == "{}\n"
    write_text_atomic(out, "[1]\n")
    assert out.read_text() == "[1]\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.json"]


@pytest.mark.parametrize(
    ("make", "kind"),
    [
        (lambda p: p.mkdir(), "a directory"),
        (lambda p: os.mkfifo(p), "a FIFO"),
    ],
)
def test_directories_and_fifos_are_never_replaced(tmp_path, make, kind):
    target = tmp_path / "out.json"
    make(target)
    with pytest.raises(OutputError, match=f"out.json: is {kind}; only a regular file"):
        check_output(target)
    with pytest.raises(OutputError, match=f"is {kind}"):
        write_text_atomic(target, "x")
    mode = os.stat(target).st_mode
    assert stat.S_ISDIR(mode) or stat.S_ISFIFO(mode)
    assert [p.name for p in tmp_path.iterdir()] == ["out.json"]  # no temporary file left


def test_a_character_device_is_refused_before_anything_is_written():
    # check_output only looks: /dev/null stays what it is
    with pytest.raises(OutputError, match="/dev/null: is a character device"):
        check_output("/dev/null")
    with pytest.raises(OutputError, match="is a character device"):
        write_bytes_atomic("/dev/null", b"x")
    assert stat.S_ISCHR(os.stat("/dev/null").st_mode)


def test_a_symlink_to_a_device_is_refused(tmp_path):
    (tmp_path / "link.json").symlink_to("/dev/null")
    with pytest.raises(OutputError, match="character device"):
        check_output(tmp_path / "link.json")


def test_the_suffix_is_required_so_nothing_is_written_elsewhere(tmp_path):
    with pytest.raises(OutputError, match="must end in .png"):
        check_output(tmp_path / "map", ".png")
    assert check_output(tmp_path / "map.PNG", ".png") == tmp_path / "map.PNG"


def test_a_missing_folder(tmp_path):
    with pytest.raises(OutputError, match="does not exist"):
        check_output(tmp_path / "no" / "a.json")
    with pytest.raises(OutputError, match="does not exist"):
        check_output_dir(tmp_path / "no" / "deeper", create=True)
    with pytest.raises(OutputError, match="no such directory"):
        check_output_dir(tmp_path / "absent")
    (tmp_path / "f").write_text("")
    with pytest.raises(OutputError, match="is not a directory"):
        check_output_dir(tmp_path / "f", create=True)


NOBODY = 65534  # the unprivileged user and group of Debian and most Linux systems


def _refused_a_read_only_folder(folder: Path) -> int:
    """0 if ``check_output`` refuses a file in ``folder`` for lack of permission, else 1-3."""
    try:
        check_output(folder / "a.json")
    except OutputError as err:
        return 0 if "cannot write in" in str(err) and "Permission denied" in str(err) else 1
    except BaseException:
        return 2
    return 3


def _as_user_without_root_rights(fn, *args) -> int:
    """``fn(*args)``'s return code, run in a forked child that is root no longer when the
    tests run as root (root writes anywhere, so a permission is tested as a user)."""
    pid = os.fork()
    if pid == 0:  # the child: nothing here may return into pytest
        code = 4
        try:
            if os.geteuid() == 0:
                os.setgid(NOBODY)
                os.setuid(NOBODY)
            code = fn(*args)
        finally:
            os._exit(code)
    return os.waitstatus_to_exitcode(os.waitpid(pid, 0)[1])


@pytest.mark.skipif(not hasattr(os, "fork"), reason="needs os.fork")
def test_a_read_only_folder_is_found_before_the_work():
    # a folder any user may enter (pytest's tmp_path is root's alone when root runs)
    top = Path(tempfile.mkdtemp(prefix="sos-mj-ro-"))
    ro = top / "ro"
    try:
        top.chmod(0o755)
        ro.mkdir()
        ro.chmod(0o555)
        assert _as_user_without_root_rights(_refused_a_read_only_folder, ro) == 0
        assert list(ro.iterdir()) == []
    finally:
        if ro.exists():
            ro.chmod(0o755)
        shutil.rmtree(top)


def test_a_read_only_file_system_is_found_before_the_work(tmp_path, monkeypatch):
    # what mkstemp meets on a read-only mount (root included)
    def refuse(*args, **kwargs):
        raise OSError(errno.EROFS, os.strerror(errno.EROFS))

    monkeypatch.setattr(tempfile, "mkstemp", refuse)
    with pytest.raises(OutputError, match="a.json: cannot write in .*: Read-only file system"):
        check_output(tmp_path / "a.json")
    with pytest.raises(OutputError, match="a.json: cannot write: Read-only file system"):
        write_text_atomic(tmp_path / "a.json", "x")
    assert not (tmp_path / "a.json").exists()


def test_a_failed_write_leaves_the_old_file_and_no_temporary(tmp_path, monkeypatch):
    out = tmp_path / "a.json"
    out.write_text("old")

    def full(*args, **kwargs):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(files.os, "replace", full)
    with pytest.raises(OutputError, match="No space left on device"):
        write_text_atomic(out, "new")
    assert out.read_text() == "old"
    assert [p.name for p in tmp_path.iterdir()] == ["a.json"]
