"""Output files that are written whole or not at all, and never replaced without force.

Policy: a new file or folder gets the mode the user's umask gives (as ``open`` would); a
file or folder replaced with ``force`` keeps its mode. A path that is a symbolic link is
refused (the link is not followed, and not replaced by a file either): the message names
its target so the user can give that instead. Every ``OSError`` while writing (full disk,
read-only file system, permissions) becomes a one-line :class:`ParameterError`, and the
temporary file or folder is removed, also on Ctrl-C or SIGTERM.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import TypeVar

from hoistcable.symbolic.errors import ParameterError

__all__ = ["check_writable", "write_bytes_atomic", "write_folder_atomic", "write_text_atomic"]

T = TypeVar("T")


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def _new_mode(path: Path, default: int) -> int:
    """The mode of the file or folder at ``path`` if there is one, else ``default`` less
    the umask."""
    try:
        return path.stat().st_mode & 0o7777
    except FileNotFoundError:
        return default & ~_umask()


def _write_error(key: str, path: Path, error: OSError) -> ParameterError:
    reason = error.strerror or type(error).__name__
    return ParameterError(
        key,
        str(path),
        f"could not be written ({reason}): the disk must have room and the folder must be "
        "writable; nothing was changed",
    )


def check_writable(
    path: str | Path, *, force: bool = False, folder: bool = False, key: str = "output"
) -> Path:
    """Refuse an existing ``path`` unless ``force``, a path in a missing or unwritable
    folder, a symbolic link, and a folder where a file goes (or a file where a folder goes,
    ``folder=True``). ``key`` names the option in the messages."""
    path = Path(path)
    try:
        if path.is_symlink():
            raise ParameterError(
                key,
                str(path),
                "must not be a symbolic link (outputs are not written through links)",
                f"give its target {os.path.realpath(path)} instead",
            )
        if path.exists():
            if path.is_dir() and not folder:
                raise ParameterError(key, str(path), "must be a file name, not a folder")
            if folder and not path.is_dir():
                raise ParameterError(
                    key, str(path), "must be a folder name, not a file (a folder is written here)"
                )
            if not folder and not path.is_file():  # a device, a pipe, a socket
                raise ParameterError(
                    key, str(path), "must be a regular file (it is a device, pipe or socket)"
                )
            if not force:
                raise ParameterError(
                    key, str(path), "exists already: must be new", "use --force to replace it"
                )
        directory = path.parent if str(path.parent) else Path(".")
        if not directory.is_dir():
            raise ParameterError(key, str(path), "must be in a folder that exists")
        if not os.access(directory, os.W_OK | os.X_OK):
            raise ParameterError(
                key,
                str(path),
                "must be in a folder you can write to (permissions or a read-only file system)",
            )
    except OSError as error:  # a name too long, a loop of links, ...
        raise ParameterError(key, str(path), f"must be a usable path ({error.strerror})") from None
    return path


def write_bytes_atomic(path: str | Path, data: bytes, *, force: bool = False) -> Path:
    """Write ``data`` through a temporary file in the same folder, fsync and a rename."""
    path = check_writable(path, force=force)
    mode = _new_mode(path, 0o666)
    try:
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    except OSError as error:
        raise _write_error("output", path, error) from None
    try:
        with os.fdopen(fd, "wb") as handle:
            handle.write(data)
            handle.flush()
            os.fsync(handle.fileno())
        os.chmod(tmp, mode)
        os.replace(tmp, path)
    except BaseException as error:
        Path(tmp).unlink(missing_ok=True)
        if isinstance(error, OSError):
            raise _write_error("output", path, error) from None
        raise
    return path


def write_text_atomic(path: str | Path, text: str, *, force: bool = False) -> Path:
    """Write ``text`` (UTF-8) whole or not at all; see :func:`write_bytes_atomic`."""
    return write_bytes_atomic(path, text.encode("utf-8"), force=force)


def write_folder_atomic(
    directory: str | Path, build: Callable[[Path], T], *, force: bool = False
) -> T:
    """Call ``build(tmp)`` to fill a temporary folder beside ``directory``, then rename it
    to ``directory``: the folder is written whole or not at all, and an existing one is
    replaced only with ``force`` (moved aside first, so that it survives a failed rename).
    Returns what ``build`` returns."""
    directory = check_writable(directory, force=force, folder=True)
    mode = _new_mode(directory, 0o777)
    try:
        tmp = Path(tempfile.mkdtemp(dir=directory.parent, prefix=f".{directory.name}."))
    except OSError as error:
        raise _write_error("output", directory, error) from None
    old: Path | None = None
    try:
        result = build(tmp)
        os.chmod(tmp, mode)
        if directory.exists():
            old = Path(tempfile.mkdtemp(dir=directory.parent, prefix=f".{directory.name}.old."))
            os.replace(directory, old / directory.name)
        os.replace(tmp, directory)
    except BaseException as error:
        if old is not None and not directory.exists():
            os.replace(old / directory.name, directory)
        shutil.rmtree(tmp, ignore_errors=True)
        if old is not None:
            shutil.rmtree(old, ignore_errors=True)
        if isinstance(error, OSError):
            raise _write_error("output", directory, error) from None
        raise
    if old is not None:
        shutil.rmtree(old, ignore_errors=True)
    return result
