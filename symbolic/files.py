"""Output files that are written whole or not at all, and never replaced without force."""

from __future__ import annotations

import os
import shutil
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import TypeVar

from symbolic.errors import ParameterError

__all__ = ["check_writable", "write_bytes_atomic", "write_folder_atomic", "write_text_atomic"]

T = TypeVar("T")


def check_writable(path: str | Path, *, force: bool = False) -> Path:
    """Refuse an existing ``path`` unless ``force``, and a path in a missing folder."""
    path = Path(path)
    if path.exists() and not force:
        raise ParameterError("output", str(path), "exists already", "use --force to replace it")
    directory = path.parent if str(path.parent) else Path(".")
    if not directory.is_dir():
        raise ParameterError("output", str(path), "is in a folder that does not exist")
    return path


def write_bytes_atomic(path: str | Path, data: bytes, *, force: bool = False) -> Path:
    """Write ``data`` through a temporary file in the same folder and a rename."""
    path = check_writable(path, force=force)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as handle:
            handle.write(data)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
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
    replaced only with ``force``. Returns what ``build`` returns."""
    directory = check_writable(directory, force=force)
    tmp = Path(tempfile.mkdtemp(dir=directory.parent, prefix=f".{directory.name}."))
    try:
        result = build(tmp)
        if directory.exists():
            shutil.rmtree(directory)
        os.replace(tmp, directory)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return result
