"""Compiled right-hand sides: a CasADi Function expanded to SX, generated as C, built with
the system's C compiler and loaded with ``casadi.external``; the shared library is cached
on disk, keyed by a hash of the generated source and the CasADi version, so a repeated run
pays neither the symbolic build nor the compilation again."""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import casadi as ca

__all__ = ["cache_folder", "compiled"]

_LOADED: dict[str, ca.Function] = {}


def cache_folder() -> Path:
    """``$HOISTCABLE_CACHE`` or ``~/.cache/hoistcable``."""
    return Path(os.environ.get("HOISTCABLE_CACHE", Path.home() / ".cache" / "hoistcable"))


def compiled(function: ca.Function, *, flags: tuple[str, ...] = ("-O2",)) -> ca.Function:
    """``function`` compiled to C (with its Jacobian, which CVODES asks for at set-up), or
    ``function`` itself with a one-line notice on stderr when no C compiler is found."""
    compiler = shutil.which(os.environ.get("CC", "gcc")) or shutil.which("cc")
    if compiler is None:
        print(
            "hoistcable: no C compiler found; using the uncompiled right-hand side", file=sys.stderr
        )
        return function
    fingerprint = hashlib.sha256(function.serialize().encode()).hexdigest()
    if fingerprint in _LOADED:
        return _LOADED[fingerprint]
    expanded = function.expand() if function.is_a("MXFunction") else function
    name = expanded.name()
    with tempfile.TemporaryDirectory() as tmp:
        generator = ca.CodeGenerator(f"{name}.c")
        generator.add(expanded)
        generator.add(expanded.jacobian())
        generator.generate(tmp + os.sep)
        source = Path(tmp, f"{name}.c").read_bytes()
        key = hashlib.sha256(
            source + ca.__version__.encode() + " ".join(flags).encode()
        ).hexdigest()[:20]
        folder = cache_folder()
        library = folder / f"{name}-{key}.so"
        if not library.exists():
            folder.mkdir(parents=True, exist_ok=True)
            partial = folder / f".{library.name}.{os.getpid()}.tmp"
            subprocess.run(
                [
                    compiler,
                    *flags,
                    "-fPIC",
                    "-shared",
                    str(Path(tmp, f"{name}.c")),
                    "-o",
                    str(partial),
                    "-lm",
                ],
                check=True,
            )
            os.replace(partial, library)
    _LOADED[fingerprint] = ca.external(name, str(library))
    return _LOADED[fingerprint]
