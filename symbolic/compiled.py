"""Compiled right-hand sides: a CasADi Function expanded to SX, generated as C, built with
the system's C compiler and loaded with ``casadi.external``; the shared library is cached
on disk, keyed by a hash of the generated source and the CasADi version, so a repeated run
pays neither the symbolic build nor the compilation again."""

from __future__ import annotations

import hashlib
import os
import platform
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import casadi as ca

__all__ = ["build_library", "cache_folder", "compiled", "generated_c"]

_LOADED: dict[str, ca.Function] = {}


def cache_folder() -> Path:
    """``$HOISTCABLE_CACHE`` or ``~/.cache/hoistcable``."""
    return Path(os.environ.get("HOISTCABLE_CACHE", Path.home() / ".cache" / "hoistcable"))


def _processor() -> bytes:
    """What ``-march=native`` compiles for: the CPU's model and feature flags."""
    try:
        lines = Path("/proc/cpuinfo").read_text().splitlines()
    except OSError:
        return platform.processor().encode()
    wanted = [x for x in lines if x.startswith(("model name", "flags", "Features"))]
    return "\n".join(dict.fromkeys(wanted)).encode()


def _compiler() -> str | None:
    return shutil.which(os.environ.get("CC", "gcc")) or shutil.which("cc")


def generated_c(name: str, functions: list[ca.Function]) -> str:
    """The C source CasADi generates for ``functions`` in one file ``name.c``."""
    with tempfile.TemporaryDirectory() as tmp:
        generator = ca.CodeGenerator(f"{name}.c")
        for function in functions:
            generator.add(function)
        generator.generate(tmp + os.sep)
        return Path(tmp, f"{name}.c").read_text()


def build_library(
    name: str, source: str, *, flags: tuple[str, ...] = ("-O2",), notice: str = "uncompiled"
) -> Path | None:
    """The shared library of the C ``source``, from the disk cache (keyed by the source,
    the flags, the CasADi version and, for ``-march=native``, the processor) or compiled
    now; None, with a one-line notice on stderr naming the ``notice`` fallback, when no C
    compiler is found or it fails."""
    compiler = _compiler()
    if compiler is None:
        print(
            f"hoistcable: no C compiler found; using the {notice} right-hand side", file=sys.stderr
        )
        return None
    key = hashlib.sha256(
        source.encode()
        + ca.__version__.encode()
        + " ".join(flags).encode()
        + (_processor() if "-march=native" in flags else b"")
    ).hexdigest()[:20]
    folder = cache_folder()
    library = folder / f"{name}-{key}.so"
    if library.exists():
        return library
    folder.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        c_file = Path(tmp, f"{name}.c")
        c_file.write_text(source)
        partial = folder / f".{library.name}.{os.getpid()}.tmp"
        command = [compiler, *flags, "-fPIC", "-shared", str(c_file), "-o", str(partial), "-lm"]
        done = subprocess.run(command, capture_output=True, text=True)
        if done.returncode != 0:
            first = (done.stderr.strip().splitlines() or ["no message"])[0]
            print(
                f"hoistcable: {Path(compiler).name} failed on {name} ({first}); "
                f"using the {notice} right-hand side",
                file=sys.stderr,
            )
            partial.unlink(missing_ok=True)
            return None
        os.replace(partial, library)
    return library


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
    fingerprint = hashlib.sha256(function.serialize().encode()).hexdigest()
    if fingerprint in _LOADED:
        return _LOADED[fingerprint]
    expanded = function.expand() if expand and function.is_a("MXFunction") else function
    name = expanded.name()
    functions = [expanded]
    if "jacobian" in derivatives:
        functions.append(expanded.jacobian())
    if "reverse" in derivatives:
        functions.append(expanded.reverse(1))
    library = build_library(name, generated_c(name, functions), flags=flags)
    if library is None:
        return function
    _LOADED[fingerprint] = ca.external(name, str(library))
    return _LOADED[fingerprint]
