"""What the command line accepts: argument types with their bounds and reasons, a parser
that reports every error in one line, the checks of all outputs before any work starts,
and the handling of signals and closed pipes. ``analysis.cli.commands`` only declares the options
and runs the commands."""

from __future__ import annotations

import argparse
import contextlib
import math
import os
import re
import signal
import sys
import threading
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import NoReturn, TypeVar

from hoistcable.symbolic.errors import ParameterError
from hoistcable.symbolic.files import check_writable

__all__ = [
    "MAX_FREQUENCY_MODES",
    "MAX_INTERVALS",
    "MAX_JERK_INTERVALS",
    "MAX_MODES",
    "OneLineParser",
    "Terminated",
    "check_outputs",
    "check_planned_trip",
    "count",
    "durations",
    "fail_quietly_on_broken_pipe",
    "modes",
    "modes_list",
    "number",
    "resolve_modes",
    "sigterm_raises",
]

# The Galerkin model's clamped-beam trial functions are tested to n = 200
# (tests/test_trial_functions.py); the model's step count grows like n² beyond that.
MAX_MODES = 200
MODES_REASON = "the trial functions are tested to n = 200"
# A cable's n-th mode has half wavelength l/n; beam theory needs it well above the
# cable's thickness, which the model's 0.38 mm band reaches at n of about 1000.
MAX_FREQUENCY_MODES = 1000
FREQUENCY_MODES_REASON = (
    "beyond, beam theory fails: the half wavelength l/n nears the band thickness"
)
MAX_INTERVALS = 100_000  # output rows of a simulation: (rows x 2n) numbers held in memory
MAX_JERK_INTERVALS = 1000  # the optimal profile's NLP grows like intervals x modes


T = TypeVar("T")


class Terminated(BaseException):
    """SIGTERM arrived; raised in the main thread so that temporary files are removed."""


def _rejected(option: str, text: object, allowed: str) -> argparse.ArgumentTypeError:
    return argparse.ArgumentTypeError(str(ParameterError(option, text, allowed)))


def count(option: str, lo: int, hi: int, why: str = "") -> Callable[[str], int]:
    """An argparse type: a whole number in [lo, hi] (``why`` says where hi comes from)."""
    allowed = f"must be a whole number in [{lo}, {hi}]" + (f" ({why})" if why else "")

    def parse(text: str) -> int:
        try:
            value = int(text.strip())
        except ValueError:
            raise _rejected(option, text, allowed) from None
        if not lo <= value <= hi:
            raise _rejected(option, value, allowed)
        return value

    return parse


def modes(option: str = "--modes") -> Callable[[str], int]:
    """Number of trial functions of the cable model."""
    return count(option, 1, MAX_MODES, MODES_REASON)


def _comma_list(option: str, one: Callable[[str], T], allowed: str) -> Callable[[str], list[T]]:
    """An argparse type: comma-separated values, each parsed by ``one``."""

    def parse(text: str) -> list[T]:
        parts = [p for p in text.split(",") if p.strip()]
        if not parts:
            raise _rejected(option, text, allowed)
        try:
            return [one(p) for p in parts]
        except argparse.ArgumentTypeError:
            raise _rejected(option, text, allowed) from None

    return parse


def modes_list(option: str = "--modes") -> Callable[[str], list[int]]:
    """Comma-separated numbers of trial functions, sorted, without repeats."""
    allowed = f"must be whole numbers in [1, {MAX_MODES}] separated by commas ({MODES_REASON})"
    parse = _comma_list(option, modes(option), allowed)
    return lambda text: sorted(set(parse(text)))


def resolve_modes(args: argparse.Namespace) -> None:
    """Fill ``--modes`` left out by the user with the default of the command's ``--basis``
    (:data:`symbolic.bases.DEFAULT_MODES`; for ``optimize``
    :data:`~symbolic.bases.OPTIMAL_MODES`; for ``convergence`` the list
    :data:`~symbolic.bases.CONVERGENCE_MODES`; for a simulation by a reduced method, named
    or the default, the parent's :data:`~symbolic.bases.REDUCED_PARENT_MODES`)."""
    from hoistcable.symbolic.bases import (
        CONVERGENCE_MODES,
        DEFAULT_MODES,
        OPTIMAL_MODES,
        REDUCED_PARENT_MODES,
        STIFF_BASES,
    )
    from hoistcable.symbolic.integrators import METHODS, method_for

    basis = getattr(args, "basis", None)
    if getattr(args, "modes", 0) is not None or basis not in DEFAULT_MODES:
        return
    table = {"convergence": CONVERGENCE_MODES, "optimize": OPTIMAL_MODES}
    value = table.get(args.command, DEFAULT_MODES)[basis]
    if args.command in ("simulate", "compare"):
        method = getattr(args, "method", None) or method_for(stiff_basis=basis in STIFF_BASES)
        if METHODS[method].reduces:
            value = REDUCED_PARENT_MODES.get(basis, value)
    args.modes = list(value) if isinstance(value, tuple) else value


def number(
    option: str, lo: float, hi: float, unit: str = "", *, open_low: bool = True
) -> Callable[[str], float]:
    """An argparse type: a finite number in (lo, hi] (or [lo, hi] with ``open_low=False``)."""
    left = "(" if open_low else "["
    allowed = f"must be a number in {left}{lo:g}, {hi:g}]" + (f" [{unit}]" if unit else "")

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise _rejected(option, text, allowed) from None
        low_ok = value > lo if open_low else value >= lo
        if not (math.isfinite(value) and low_ok and value <= hi):
            raise _rejected(option, value, allowed)
        return value

    return parse


def durations(option: str = "--durations", hi: float = 3600.0) -> Callable[[str], list[float]]:
    """Comma-separated flight times, each a finite number in (0, hi] s."""
    allowed = f"must be numbers in (0, {hi:g}] [s] separated by commas"
    return _comma_list(option, number(option, 0.0, hi, "s"), allowed)


def _one_line(message: str) -> str:
    return " ".join(message.split())


class OneLineParser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are one line, ``hoistcable: error: ...``, status 2."""

    def _get_values(self, action: argparse.Action, arg_strings: list[str]) -> object:
        # argparse before Python 3.13 drops the value of ``--rtol=--`` and passes [] on,
        # unchecked: give "--" to the option's type and choices like any other value
        if action.option_strings and action.nargs is None and arg_strings == ["--"]:
            value = self._get_value(action, "--")
            self._check_value(action, value)
            return value
        return super()._get_values(action, arg_strings)

    def error(self, message: str) -> NoReturn:
        # "argument --modes: --modes = 'x': ..." -> "--modes = 'x': ..."
        match = re.match(r"argument (\S+): (.*)$", message, re.DOTALL)
        if match:
            names, rest = match.groups()
            option = names.split("/")[-1]
            choice = re.match(r"invalid choice: (.*) \(choose from (.*)\)$", rest, re.DOTALL)
            if choice:
                value, choices = choice.groups()
                rest = f"{option} = {value}: must be one of {choices.replace(chr(39), '')}"
            message = rest if rest.startswith(f"{option} = ") else f"{option}: {rest}"
        elif message.startswith("unrecognized arguments: "):
            extra = message.removeprefix("unrecognized arguments: ")
            message = f"{extra} = <unrecognized>: must be an option of {self.prog} (see --help)"
        elif message.startswith("the following arguments are required: "):
            needed = message.removeprefix("the following arguments are required: ")
            message = f"{needed} = <missing>: must be given (it is required)"
        command = self.prog.split()[0]
        self.exit(2, f"{command}: error: {_one_line(message)}\n")


_OUTPUTS = (("output", "--output"), ("plot", "--plot"))
_FOLDER_COMMANDS = ("export", "run")
# a sweep's folder is resumed, not replaced: the sweep checks it itself (analysis/sweeps/run.py)
_OWN_OUTPUT_COMMANDS = ("sweep",)


def check_outputs(args: argparse.Namespace) -> None:
    """Check every output path of a command before it computes anything: writable, not
    existing unless ``--force``, not a link, and no two options naming the same file."""
    seen: dict[Path, str] = {}
    force = bool(getattr(args, "force", False))
    for attr, option in _OUTPUTS:
        path = getattr(args, attr, None)
        if not path:
            if path == "":
                raise ParameterError(option, path, "must be a path, not empty")
            continue
        command = getattr(args, "command", None)
        if attr == "output" and command in _OWN_OUTPUT_COMMANDS:
            continue
        folder = command in _FOLDER_COMMANDS and attr == "output"
        check_writable(path, force=force, folder=folder, key=option)
        resolved = Path(os.path.abspath(path))
        if resolved in seen:
            raise ParameterError(option, path, f"must differ from {seen[resolved]}")
        seen[resolved] = option


def check_planned_trip(args: argparse.Namespace) -> None:
    """For the commands that take minutes before they look at a profile: check first that
    the case keeps the cable in tension under the quintic (``optimize`` and ``tradeoff``
    plan within its limits; ``compare`` runs the paper's profiles of both targets)."""
    command = getattr(args, "command", None)
    if command not in ("optimize", "tradeoff", "compare"):
        return
    from hoistcable.planning.catalog import named_profile
    from hoistcable.planning.feasibility import check_trip_tension
    from hoistcable.planning.quintic import quintic_for
    from hoistcable.symbolic.config import load_case

    case = load_case(args.config)
    if command == "compare":
        for target in ("prototype", "model"):
            named_profile(case, "quintic", target)  # checks the trip's tension
        return
    system = case.target(args.target)
    check_trip_tension(system, quintic_for(system.elevator))


@contextlib.contextmanager
def sigterm_raises() -> Iterator[None]:
    """While inside, SIGTERM raises :class:`Terminated` (main thread only), so that the
    atomic writers remove their temporary files; the old handler is restored after."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def handler(signum: int, frame: object) -> None:
        raise Terminated

    previous = signal.signal(signal.SIGTERM, handler)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


def fail_quietly_on_broken_pipe() -> int:
    """After a BrokenPipeError on stdout (``hoistcable reproduce | head -1``): point stdout
    at /dev/null, so that Python's final flush does not complain, and return the status a
    Unix tool killed by SIGPIPE has (128 + 13)."""
    with contextlib.suppress(OSError, ValueError):
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    return 128 + signal.SIGPIPE
