"""The policy of output files (symbolic.files): the user's umask for new files and folders,
the old mode kept under --force, links and folders refused with a reason, write errors as
one line with the old file intact, and every output path checked before any work."""

import errno
import io
import os
import stat
from contextlib import redirect_stderr, redirect_stdout

import pytest

import hoistcable.symbolic.files as files
from hoistcable.analysis.cli.commands import main
from hoistcable.symbolic.errors import ParameterError
from hoistcable.symbolic.files import write_folder_atomic, write_text_atomic


def run(argv):
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        status = main([str(a) for a in argv])
    return status, err.getvalue()


@pytest.fixture
def umask_027():
    old = os.umask(0o027)
    yield
    os.umask(old)


def mode(path):
    return stat.S_IMODE(path.stat().st_mode)


def test_new_files_and_folders_get_the_umask(tmp_path, umask_027):
    path = write_text_atomic(tmp_path / "a.txt", "x")
    assert mode(path) == 0o666 & ~0o027  # as open() would create it
    folder = tmp_path / "out"
    write_folder_atomic(folder, lambda tmp: (tmp / "f.txt").write_text("y"))
    assert mode(folder) == 0o777 & ~0o027
    assert (folder / "f.txt").read_text() == "y"


def test_force_keeps_the_mode_of_the_replaced_file(tmp_path, umask_027):
    path = tmp_path / "a.txt"
    path.write_text("old")
    path.chmod(0o604)
    write_text_atomic(path, "new", force=True)
    assert path.read_text() == "new" and mode(path) == 0o604


def test_force_replaces_a_folder_whole(tmp_path):
    folder = tmp_path / "out"
    folder.mkdir()
    (folder / "old.txt").write_text("old")
    folder.chmod(0o750)
    write_folder_atomic(folder, lambda tmp: (tmp / "new.txt").write_text("new"), force=True)
    assert sorted(p.name for p in folder.iterdir()) == ["new.txt"]
    assert mode(folder) == 0o750
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]


def test_symbolic_links_are_refused_with_their_target(tmp_path):
    target = tmp_path / "real.json"
    target.write_text("old")
    link = tmp_path / "link.json"
    link.symlink_to(target)
    with pytest.raises(ParameterError, match="must not be a symbolic link") as info:
        write_text_atomic(link, "new", force=True)
    assert str(target) in str(info.value) and target.read_text() == "old" and link.is_symlink()


def test_folder_where_a_file_goes_and_back(tmp_path):
    with pytest.raises(ParameterError, match="must be a file name, not a folder"):
        write_text_atomic(tmp_path, "x", force=True)
    path = tmp_path / "file"
    path.write_text("old")
    with pytest.raises(ParameterError, match="must be a folder name, not a file"):
        write_folder_atomic(path, lambda tmp: None, force=True)
    assert path.read_text() == "old"


def test_devices_and_pipes_are_not_replaced(tmp_path):
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    with pytest.raises(ParameterError, match="must be a regular file"):
        write_text_atomic(fifo, "x", force=True)
    assert stat.S_ISFIFO(fifo.stat().st_mode)


@pytest.mark.parametrize(
    ("code", "reason"),
    [(errno.ENOSPC, "No space left on device"), (errno.EROFS, "Read-only file system")],
)
def test_write_errors_are_one_line_and_change_nothing(tmp_path, monkeypatch, code, reason):
    path = tmp_path / "a.json"
    path.write_text("old")

    def failing_fsync(fd):
        raise OSError(code, os.strerror(code))

    monkeypatch.setattr(files.os, "fsync", failing_fsync)
    with pytest.raises(ParameterError, match=f"could not be written \\({reason}\\)"):
        write_text_atomic(path, "new" * 1000, force=True)
    assert path.read_text() == "old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.json"]


def test_cli_write_error_is_one_line(tmp_path, monkeypatch):
    def full(fd):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(files.os, "fsync", full)
    status, err = run(["profile", "-o", tmp_path / "p.json"])
    assert status == 2 and len(err.strip().splitlines()) == 1 and "could not be written" in err


def test_every_output_is_checked_before_any_work(tmp_path):
    # the JSON would be written first, then the plot fail: now nothing is written
    status, err = run(["profile", "-o", tmp_path / "a.json", "--plot", tmp_path / "no/x.png"])
    assert status == 2 and "--plot" in err and "must be in a folder that exists" in err
    assert not (tmp_path / "a.json").exists()
    status, err = run(["profile", "-o", tmp_path / "b.json", "--plot", tmp_path / "b.json"])
    assert status == 2 and "must differ from --output" in err
    status, err = run(["export", "-o", tmp_path / "a" / "b"])
    assert status == 2 and "--output" in err
    status, err = run(["profile", "-o", tmp_path])
    assert status == 2 and "must be a file name, not a folder" in err


def test_interrupted_folder_write_keeps_the_old_folder(tmp_path):
    # Ctrl-C (or SIGTERM, which the CLI turns into an exception) while the folder is built
    folder = tmp_path / "report"
    folder.mkdir()
    (folder / "old.txt").write_text("old")

    def build(tmp):
        (tmp / "half.txt").write_text("half")
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        write_folder_atomic(folder, build, force=True)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["report"]
    assert sorted(p.name for p in folder.iterdir()) == ["old.txt"]
