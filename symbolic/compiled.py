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


def compiled(
    function: ca.Function,
    *,
    flags: tuple[str, ...] = ("-O2",),
    expand: bool = True,
    derivatives: tuple[str, ...] = ("jacobian",),
) -> ca.Function:
    """``function`` compiled to C, or ``function`` itself with a one-line notice on stderr
    when no C compiler is found.

    ``expand`` turns an MX function into SX first (fast code, but loops such as
    ``mapaccum`` unroll: keep False for those). ``derivatives`` lists what to generate
    with it: ``jacobian`` (CVODES asks for it at set-up) and ``reverse`` (the adjoint that
    reverse-mode gradients through the compiled function need).
    """
    compiler = shutil.which(os.environ.get("CC", "gcc")) or shutil.which("cc")
    if compiler is None:
        print(
            "hoistcable: no C compiler found; using the uncompiled right-hand side", file=sys.stderr
        )
        return function
    fingerprint = hashlib.sha256(function.serialize().encode()).hexdigest()
    if fingerprint in _LOADED:
        return _LOADED[fingerprint]
    expanded = function.expand() if expand and function.is_a("MXFunction") else function
    name = expanded.name()
    with tempfile.TemporaryDirectory() as tmp:
        generator = ca.CodeGenerator(f"{name}.c")
        generator.add(expanded)
        if "jacobian" in derivatives:
            generator.add(expanded.jacobian())
        if "reverse" in derivatives:
            generator.add(expanded.reverse(1))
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
