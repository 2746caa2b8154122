"""A campaign of bad and odd inputs, as a new user would try them, across the seven kinds of
the input-handling rules: (1) no traceback, (2) no silent nonsense, (3) validate before
working, (4) files, (5) strict JSON, (6) the Python API, (7) CLI and library agree.

Each case is classified:

- ``handled``: refused with exit status 2 and one line ``hoistcable: error: KEY = ...``
  naming the expected key and saying what is allowed ("must"), a pre-existing output
  unchanged and no temporary file left (or, for the signal, pipe, file-mode, JSON and
  registry cases, the documented behaviour);
- ``traceback``: a Python traceback, an ``internal error`` line or an exception from the
  API that is not the project's ParameterError;
- ``meaningless``: accepted (status 0, or the API returned) although the input is bad;
- ``weak``: refused, but the message does not name the key or say what is allowed, or it
  is more than one line, or an output was damaged.

Usage: ``python benchmarks/bad_input_campaign.py [-v]`` (about a minute; most cases run
the CLI in-process through ``analysis.cli.commands.main``, the signal and pipe cases in a child).
"""

from __future__ import annotations

import contextlib
import copy
import dataclasses
import io
import json
import math
import os
import signal
import stat
import subprocess
import sys
import tempfile
import time
from collections import Counter
from collections.abc import Callable
from pathlib import Path

import hoistcable.symbolic.files as files
from hoistcable.analysis.cli.commands import _parser, main
from hoistcable.symbolic.errors import ParameterError

OLD = "old content\n"
KINDS = {
    1: "no traceback",
    2: "no silent nonsense",
    3: "validate before working",
    4: "files",
    5: "strict JSON",
    6: "Python API",
    7: "CLI and library agree",
}


@dataclasses.dataclass
class Outcome:
    verdict: str
    detail: str


MAX_CASE_S = 60  # a bad input still running after this was accepted, not refused


class RanOn(BaseException):
    """Raised by SIGALRM in a case that runs longer than MAX_CASE_S."""


def _ran_on(signum: int, frame: object) -> None:
    raise RanOn


def run_cli(argv: list[str]) -> tuple[int, str, str, float]:
    out, err = io.StringIO(), io.StringIO()
    started = time.perf_counter()
    previous = signal.signal(signal.SIGALRM, _ran_on)
    signal.alarm(MAX_CASE_S)
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            status = main([str(a) for a in argv])
        except RanOn:
            return 0, out.getvalue(), f"still running after {MAX_CASE_S} s", MAX_CASE_S
        except SystemExit as exit:  # an argparse that exits itself (status 2, usage lines)
            status = exit.code if isinstance(exit.code, int) else 2
        except BaseException as error:  # main must catch everything
            return -1, out.getvalue(), f"Traceback: {type(error).__name__}: {error}", 0.0
        finally:
            signal.alarm(0)
            signal.signal(signal.SIGALRM, previous)
    return status, out.getvalue(), err.getvalue(), time.perf_counter() - started


def judge_refusal(status: int, err: str, key: str, guarded: list[Path]) -> Outcome:
    first = err.strip().splitlines()[0] if err.strip() else ""
    if "Traceback" in err or "internal error" in err:
        return Outcome("traceback", first)
    if status == 0:
        return Outcome("meaningless", "accepted")
    damaged = [p for p in guarded if not p.exists() or p.read_text() != OLD]
    leftovers = [p for g in guarded for p in g.parent.glob(f".{g.name}.*")]
    lines = err.strip().splitlines()
    good = (
        status == 2
        and len(lines) == 1
        and first.startswith("hoistcable: error: ")
        and key in first
        and "must" in first
        and not damaged
        and not leftovers
    )
    return Outcome("handled" if good else "weak", first)


class Campaign:
    def __init__(self, root: Path) -> None:
        self.root = root
        self.cases: list[tuple[int, str, Callable[[], Outcome]]] = []

    def add(self, kind: int, label: str, check: Callable[[], Outcome]) -> None:
        self.cases.append((kind, label, check))

    def file(self, name: str, content: str | bytes) -> Path:
        path = self.root / name
        path.parent.mkdir(parents=True, exist_ok=True)
        if isinstance(content, str):
            content = content.encode("utf-8")
        path.write_bytes(content)
        return path

    def cli(
        self,
        kind: int,
        label: str,
        argv: list[object],
        key: str,
        guarded: tuple[str, ...] = (),
        max_seconds: float | None = None,
    ) -> None:
        def check() -> Outcome:
            paths = [self.root / g for g in guarded]
            for p in paths:
                p.write_text(OLD)
            status, _, err, seconds = run_cli([str(a) for a in argv])
            outcome = judge_refusal(status, err, key, paths)
            if outcome.verdict == "handled" and max_seconds is not None and seconds > max_seconds:
                return Outcome("weak", f"refused only after {seconds:.1f} s")
            return outcome

        self.add(kind, label, check)

    def api(self, label: str, call: Callable[[], object], key: str) -> None:
        def check() -> Outcome:
            try:
                call()
            except ParameterError as error:
                ok = error.key == key and "must" in str(error)
                return Outcome("handled" if ok else "weak", str(error))
            except Exception as error:
                return Outcome("traceback", f"{type(error).__name__}: {error}")
            return Outcome("meaningless", "returned")

        self.add(6, label, check)


# -- the cases ---------------------------------------------------------------------------


def config_cases(c: Campaign) -> None:
    import random

    rng = random.Random(14)
    for seed in range(4):
        data = bytes(rng.randrange(256) for _ in range(200 + 50 * seed))
        path = c.file(f"rand{seed}.toml", b"\xfe" + data)
        c.cli(1, f"config of random bytes #{seed}", ["design", "--config", path], "--config")
    texts: dict[str, bytes] = {
        "latin1": "base = 'paper'\n# café\n".encode("latin-1"),
        "bom": b"\xef\xbb\xbfbase = 'paper'\n",
        "utf16": "base = 'paper'\n".encode("utf-16"),
        "zeros": b"\x00" * 64,
        "invalid": b"base = \n",
        "unclosed": b"[model.elevator\n",
        "deep": b"x = " + b"[" * 5000 + b"]" * 5000 + b"\n",
        "empty": b"",
        "base_number": b"base = 5\n",
        "base_unknown": b"base = 'skyscraper'\n",
        "unknown_target": b"base = 'paper'\n[elevator]\nheight = 3\n",
        "building_typo": b"base = 'paper'\n[building]\nheight = 3\n",
        "target_not_table": b"base = 'paper'\nmodel = 3\n",
        "drive_false": b"base = 'paper'\n[model]\ndrive = false\n",
        "typo_key": b"base = 'paper'\n[model.elevator]\nnominal_tension = 150.0\n",
        "huge_file": b"# " + b"x" * (1 << 21) + b"\n",
    }
    keys = {
        "empty": "prototype",
        "base_number": "base",
        "base_unknown": "base",
        "unknown_target": "elevator",
        "building_typo": "building.height",
        "target_not_table": "model",
        "drive_false": "model.drive",
        "typo_key": "model.elevator.nominal_tension",
    }
    for name, content in texts.items():
        path = c.file(f"{name}.toml", content)
        c.cli(1, f"config: {name}", ["design", "--config", path], keys.get(name, "--config"))
    c.cli(1, "config: a folder", ["design", "--config", c.root], "--config")
    c.cli(1, "config: missing file", ["design", "--config", c.root / "absent.toml"], "--config")
    values = [
        ("prototype.elevator", "initial_length_m", "1e300"),
        ("prototype.elevator", "nominal_tension_N", "9" * 401),
        ("prototype.elevator", "nominal_tension_N", "-1.0"),
        ("prototype.elevator", "nominal_tension_N", "0.0"),
        ("prototype.elevator", "nominal_tension_N", "nan"),
        ("prototype.elevator", "nominal_tension_N", "inf"),
        ("prototype.elevator", "nominal_tension_N", "'7414'"),
        ("prototype.elevator", "nominal_tension_N", "true"),
        ("prototype.elevator", "nominal_tension_N", "[1.0, 2.0]"),
        ("prototype.elevator", "nominal_tension_N", "{ a = 1 }"),
        ("prototype.elevator", "linear_density_kg_m", "1e-300"),
        ("prototype.elevator", "car_mass_kg", "1e20"),
        ("prototype.elevator", "bending_stiffness_N_m2", "-inf"),
        ("prototype.elevator", "gravity_sign", "0"),
        ("prototype.elevator", "gravity_sign", "2"),
        ("prototype.elevator", "gravity_m_s2", "-9.81"),
        ("prototype.elevator", "final_length_m", "200.0"),
        ("prototype.disturbance", "particle_offset_m", "25.0"),
        ("model.band_loop", "motor_wrap_angle_rad", "7.0"),
        ("model.band_loop", "car_friction_N", "-1.0"),
        ("model.band_loop", "car_side_total_m", "2.0"),
        ("model.drive", "counts_per_revolution", "2.5"),
        ("model.drive", "counts_per_revolution", "100000000000000000000"),
        ("model.drive", "motor_working_speed_rpm", "5000.0"),
        ("model.band", "youngs_modulus_Pa", "1e300"),
    ]
    for n, (table, key, value) in enumerate(values):
        path = c.file(f"value{n}.toml", f"base = 'paper'\n[{table}]\n{key} = {value}\n")
        shown = value if len(value) < 12 else value[:8] + "..."
        c.cli(
            1,
            f"config value {table}.{key} = {shown}",
            ["profile", "--config", path, "-o", "out.json", "--force"],
            f"{table}.{key}",
            guarded=("out.json",),
        )


def argument_cases(c: Campaign) -> None:
    bad = [
        (["frequencies", "--modes", "1000000000"], "--modes"),
        (["frequencies", "--modes", "0"], "--modes"),
        (["simulate", "--modes", "0"], "--modes"),
        (["simulate", "--modes", "-5"], "--modes"),
        (["simulate", "--modes", "abc"], "--modes"),
        (["simulate", "--modes", "201"], "--modes"),
        (["simulate", "--modes", "3.5"], "--modes"),
        (["export", "--modes", "1000000000", "-o", "x"], "--modes"),
        (["optimize", "--modes", "500"], "--modes"),
        (["optimize", "--check-modes", "0"], "--check-modes"),
        (["tradeoff", "--modes", "1000"], "--modes"),
        (["compare", "--modes", "-1"], "--modes"),
        (["convergence", "--modes", "0,10"], "--modes"),
        (["convergence", "--modes", "10,abc"], "--modes"),
        (["convergence", "--modes", "1000"], "--modes"),
        (["convergence", "--modes", ""], "--modes"),
        (["frequencies", "--length", "1e300"], "--length"),
        (["frequencies", "--length", "0"], "--length"),
        (["frequencies", "--length", "-1"], "--length"),
        (["frequencies", "--length", "nan"], "--length"),
        (["frequencies", "--length", "inf"], "--length"),
        (["profile", "--kind", "ruckig", "--jerk", "1e300"], "--jerk"),
        (["profile", "--kind", "ruckig", "--jerk", "0"], "--jerk"),
        (["profile", "--kind", "ruckig", "--jerk", "-1"], "--jerk"),
        (["profile", "--kind", "ruckig", "--jerk", "nan"], "--jerk"),
        (["profile", "--kind", "ruckig", "--jerk", "1e5"], "--jerk"),
        (["profile", "--beta", "0.6"], "--beta"),
        (["profile", "--beta", "-0.1"], "--beta"),
        (["profile", "--beta", "1/0"], "--beta"),
        (["profile", "--beta", "abc"], "--beta"),
        (["profile", "--beta", "nan"], "--beta"),
        (["tradeoff", "--durations", "abc"], "--durations"),
        (["tradeoff", "--durations", "38,-1"], "--durations"),
        (["tradeoff", "--durations", ""], "--durations"),
        (["tradeoff", "--durations", "38,,x"], "--durations"),
        (["tradeoff", "--durations", "inf"], "--durations"),
        (["simulate", "--rtol", "0"], "--rtol"),
        (["simulate", "--rtol", "2"], "--rtol"),
        (["simulate", "--rtol", "nan"], "--rtol"),
        (["simulate", "--rtol", "abc"], "--rtol"),
        (["simulate", "--rtol=--"], "--rtol"),
        (["frequencies", "--length=--"], "--length"),
        (["simulate", "--modes=--"], "--modes"),
        (["simulate", "--intervals", "0"], "--intervals"),
        (["simulate", "--intervals", "1000000000"], "--intervals"),
        (["servo-table", "--cycle", "0", "-o", "x.csv"], "--cycle"),
        (["servo-table", "--cycle", "-1", "-o", "x.csv"], "--cycle"),
        (["servo-table", "--cycle", "1e9", "-o", "x.csv"], "--cycle"),
        (["servo-table", "--cycle", "nan", "-o", "x.csv"], "--cycle"),
        (["servo-table", "--cycle", "0.1", "-o", "x.csv"], "--cycle"),
        (["tension", "--mu", "-1"], "--mu"),
        (["tension", "--mu", "nan"], "--mu"),
        (["tension", "--mu", "abc"], "--mu"),
        (["optimize", "--duration", "-5"], "--duration"),
        (["optimize", "--duration", "0"], "--duration"),
        (["optimize", "--duration", "inf"], "--duration"),
        (["optimize", "--energy-max", "-1"], "--energy-max"),
        (["simulate", "--target", "foo"], "--target"),
        (["profile", "--variant", "eq52"], "--variant"),
        (["optimize", "--objective", "fastest"], "--objective"),
        (["simulate", "--backend", "c"], "--backend"),
        (["profile", "--kind", "spline"], "kind"),
    ]
    for argv, key in bad:
        c.cli(1, "args: " + " ".join(argv), argv, key)
    for argv, key in (
        (["simulate", "--no-such-option"], "--no-such-option"),
        (["frobnicate"], "frobnicate"),
        (["export"], "--output"),
    ):
        c.cli(1, "args: " + " ".join(argv), argv, key)


def _profile_dict() -> dict:
    from hoistcable.planning.catalog import named_profile
    from hoistcable.symbolic.config import paper_case

    return named_profile(paper_case(), "ruckig", "prototype").to_dict()


def profile_cases(c: Campaign) -> None:
    base = _profile_dict()
    rows = base["position_coefficients"]

    def variant(**changes) -> dict:
        d = copy.deepcopy(base)
        d.update(changes)
        return d

    def coefficient(region: int, power: int, delta: float) -> dict:
        d = copy.deepcopy(base)
        d["position_coefficients"][region][power] += delta
        return d

    texts: dict[str, str | bytes] = {
        "a JSON list": "[1, 2, 3]",
        "a JSON number": "42",
        "a JSON string": '"profile"',
        "JSON null": "null",
        "an empty object": "{}",
        "no breakpoints": json.dumps({k: v for k, v in base.items() if k != "breakpoints_s"}),
        "no coefficients": json.dumps(
            {k: v for k, v in base.items() if k != "position_coefficients"}
        ),
        "a wrong format": json.dumps(variant(format="other/2")),
        "empty coefficient rows": json.dumps(variant(position_coefficients=[[] for _ in rows])),
        "ragged rows": json.dumps(variant(position_coefficients=[[0.0], *rows[1:]])),
        "a string coefficient": json.dumps(
            variant(position_coefficients=[["0", *r[1:]] for r in rows])
        ),
        "a boolean coefficient": json.dumps(
            variant(position_coefficients=[[True, *r[1:]] for r in rows])
        ),
        "a null breakpoint": json.dumps(variant(breakpoints_s=[None, *base["breakpoints_s"][1:]])),
        "a NaN token": json.dumps(
            variant(breakpoints_s=[0.0, math.nan, *base["breakpoints_s"][2:]])
        ),
        "an Infinity token": json.dumps(
            variant(position_coefficients=[[math.inf, *r[1:]] for r in rows])
        ),
        "1e400": json.dumps(base).replace('"breakpoints_s": [0.0', '"breakpoints_s": [1e400', 1),
        "a 500-digit integer": json.dumps(
            variant(breakpoints_s=[10**500, *base["breakpoints_s"][1:]])
        ),
        "decreasing breakpoints": json.dumps(variant(breakpoints_s=base["breakpoints_s"][::-1])),
        "zero duration": json.dumps(variant(breakpoints_s=[0.0] * len(base["breakpoints_s"]))),
        "one breakpoint": json.dumps(variant(breakpoints_s=[0.0], position_coefficients=[])),
        "degree 20": json.dumps(variant(position_coefficients=[r + [0.0] * 17 for r in rows])),
        "a jump 0 to 5 m/s": json.dumps(
            variant(breakpoints_s=[0.0, 1.0, 31.0], position_coefficients=[[0.0, 0.0], [0.0, 5.0]])
        ),
        "a position jump": json.dumps(coefficient(3, 0, 1.0)),
        "an acceleration jump": json.dumps(coefficient(3, 2, 0.1)),
        "moving at the start": json.dumps(coefficient(0, 1, 0.5)),
        "moving at the end": json.dumps(
            variant(breakpoints_s=[0.0, 30.0], position_coefficients=[[0.0, 5.0]])
        ),
        "beyond the travel": json.dumps(
            variant(position_coefficients=[[1.1 * x for x in r] for r in rows])
        ),
        "starting at p = 5 m": json.dumps(coefficient(0, 0, 5.0)),
        "Latin-1 bytes": json.dumps(variant(kind="café"), ensure_ascii=False).encode("latin-1"),
        "invalid JSON": '{"format": ',
        "nested 100000 deep": "[" * 100000 + "]" * 100000,
        "a number kind": json.dumps(variant(kind=5)),
    }
    for n, (label, content) in enumerate(texts.items()):
        path = c.file(f"profile{n}.json", content)
        c.cli(
            1,
            f"profile file: {label}",
            ["servo-table", "--kind", path, "--target", "prototype", "-o", "servo.csv", "--force"],
            str(path),
            guarded=("servo.csv",),
        )
    fast = c.file("fast.json", json.dumps(base))
    # the prototype's own ruckig profile is too fast for the model's 2.2 m
    c.cli(
        2,
        "profile file of the prototype used for the model",
        ["servo-table", "--kind", fast, "--target", "model", "-o", "servo.csv", "--force"],
        str(fast),
        guarded=("servo.csv",),
    )
    c.cli(1, "profile file: missing", ["profile", "--kind", "absent.json"], "profile file")
    (c.root / "folder.json").mkdir()
    c.cli(
        1, "profile file: a folder", ["profile", "--kind", c.root / "folder.json"], "profile file"
    )


def output_cases(c: Campaign) -> None:
    (c.root / "outdir").mkdir()
    (c.root / "target.json").write_text(OLD)
    (c.root / "link.json").symlink_to(c.root / "target.json")
    (c.root / "dangling.json").symlink_to(c.root / "nowhere.json")
    (c.root / "existing.json").write_text(OLD)
    (c.root / "afile").write_text(OLD)
    os.mkfifo(c.root / "fifo")
    cases = [
        (["profile", "-o", c.root / "outdir"], "--output"),
        (["profile", "-o", c.root / "outdir", "--force"], "--output"),
        (["profile", "-o", c.root / "missing/x.json"], "--output"),
        (["profile", "-o", c.root / "existing.json"], "--output"),
        (["profile", "-o", c.root / "link.json", "--force"], "--output"),
        (["profile", "-o", c.root / "dangling.json"], "--output"),
        (["profile", "-o", ""], "--output"),
        (["profile", "-o", c.root / ("x" * 300 + ".json")], "--output"),
        (["profile", "-o", c.root / "afile/x.json"], "--output"),
        (["servo-table", "-o", c.root / "outdir", "--force"], "--output"),
        (["simulate", "-o", c.root / "outdir"], "--output"),
        (["export", "-o", c.root / "afile", "--force"], "--output"),
        (["run", "-o", c.root / "afile", "--force"], "--output"),
        (["profile", "--plot", c.root / "outdir"], "--plot"),
        (["profile", "-o", c.root / "fifo", "--force"], "--output"),
    ]
    for argv, key in cases:
        c.cli(1, "output: " + " ".join(str(a).replace(str(c.root), "") for a in argv), argv, key)

    def failing(code: int) -> Callable[[], Outcome]:
        def check() -> Outcome:
            path = c.root / f"failing{code}.json"
            path.write_text(OLD)
            real = files.os.fsync

            def fail(fd: int) -> None:
                raise OSError(code, os.strerror(code))

            files.os.fsync = fail
            try:
                status, _, err, _ = run_cli(["profile", "-o", path, "--force"])
            finally:
                files.os.fsync = real
            return judge_refusal(status, err, "output", [path])

        return check

    import errno

    c.add(1, "output: a full disk (ENOSPC while writing)", failing(errno.ENOSPC))
    c.add(1, "output: a read-only file system (EROFS while writing)", failing(errno.EROFS))
    c.add(1, "output: a quota (EDQUOT while writing)", failing(errno.EDQUOT))


def child(argv: list[str], slow_write: bool) -> subprocess.Popen:
    code = (
        "import os, sys, time\n"
        + (
            "def slow(fd):\n    print('writing', flush=True)\n    time.sleep(60)\nos.fsync = slow\n"
            if slow_write
            else ""
        )
        + "from analysis.cli.commands import main\nsys.exit(main(sys.argv[1:]))\n"
    )
    return subprocess.Popen(
        [sys.executable, "-c", code, *argv],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        cwd=tempfile.gettempdir(),
    )


def signal_cases(c: Campaign) -> None:
    def during_write(signum: int, status: int) -> Callable[[], Outcome]:
        def check() -> Outcome:
            folder = Path(tempfile.mkdtemp(dir=c.root))
            out = folder / "p.json"
            out.write_text(OLD)
            p = child(["profile", "-o", str(out), "--force"], True)
            p.stdout.readline()
            p.send_signal(signum)
            _, err = p.communicate(timeout=60)
            left = sorted(x.name for x in folder.iterdir())
            good = (
                p.returncode == status
                and len(err.strip().splitlines()) == 1
                and "Traceback" not in err
                and out.read_text() == OLD
                and left == ["p.json"]
            )
            return Outcome("handled" if good else "weak", f"{p.returncode} {err.strip()} {left}")

        return check

    def closed_stdout(argv: list[str]) -> Callable[[], Outcome]:
        def check() -> Outcome:
            p = child(argv, False)
            p.stdout.close()
            err = p.stderr.read()
            p.wait(timeout=120)
            p.stderr.close()
            if "Traceback" in err:
                return Outcome("traceback", err.strip().splitlines()[-1])
            good = p.returncode == 141 and err == ""
            return Outcome("handled" if good else "weak", f"{p.returncode} {err.strip()[:80]}")

        return check

    c.add(1, "Ctrl-C (SIGINT) during a write", during_write(signal.SIGINT, 130))
    c.add(1, "SIGTERM during a write", during_write(signal.SIGTERM, 143))
    c.add(1, "SIGHUP-free: SIGTERM at once after start", during_write(signal.SIGTERM, 143))
    for argv in (["design"], ["reproduce"], ["profile", "--json"], ["frequencies"]):
        c.add(1, "stdout closed: " + " ".join(argv), closed_stdout(argv))


def derived_cases(c: Campaign) -> None:
    weak = c.file("weak.toml", "base = 'paper'\n[prototype.elevator]\nnominal_tension_N = 1.0\n")
    weak500 = c.file(
        "weak500.toml", "base = 'paper'\n[prototype.elevator]\nnominal_tension_N = 500.0\n"
    )
    weak_model = c.file("weakm.toml", "base = 'paper'\n[model.elevator]\nnominal_tension_N = 1.0\n")
    friction = c.file("fric.toml", "base = 'paper'\n[model.band_loop]\ncar_friction_N = 1e6\n")
    pulley = c.file("pulley.toml", "base = 'paper'\n[model.band_loop]\npulley_friction_N = 1e5\n")
    counts = c.file(
        "counts.toml", "base = 'paper'\n[prototype.drive]\ncounts_per_revolution = 1073741824\n"
    )
    slow = c.file(
        "slow.toml",
        "base = 'paper'\n[prototype.drive]\nmotor_speed_limit_rpm = 100.0\n"
        "motor_working_speed_rpm = 90.0\n",
    )
    T0 = "prototype.elevator.nominal_tension_N"
    for argv, key in (
        (["tension", "--config", weak], T0),
        (["tension", "--config", weak500], T0),
        (["profile", "--config", weak, "--json"], T0),
        (["servo-table", "--config", weak, "--target", "prototype", "-o", "s.csv"], T0),
        (["simulate", "--config", weak, "--modes", "5"], T0),
        (["compare", "--config", weak, "--modes", "5"], T0),
        (["optimize", "--config", weak, "--modes", "5"], T0),
        (["tradeoff", "--config", weak, "--modes", "5"], T0),
        (
            ["tension", "--config", weak_model, "--target", "model"],
            "model.elevator.nominal_tension_N",
        ),
        (
            ["tension", "--config", friction, "--target", "model", "--json"],
            "model.band_loop.car_friction_N",
        ),
        (
            ["simulate", "--config", friction, "--target", "model", "--modes", "5"],
            "model.band_loop.car_friction_N",
        ),
        (["servo-table", "--config", friction, "-o", "s.csv"], "model.band_loop.car_friction_N"),
        (["tension", "--config", pulley, "--target", "model"], "model.band_loop.pulley_friction_N"),
        (
            ["servo-table", "--config", counts, "--target", "prototype", "-o", "s.csv"],
            "motor_position_counts",
        ),
        (["servo-table", "--config", slow, "--target", "prototype", "-o", "s.csv"], "motor speed"),
    ):
        c.cli(
            2,
            "derived: " + " ".join(str(a).replace(str(c.root) + "/", "") for a in argv),
            argv,
            key,
        )


def before_work_cases(c: Campaign) -> None:
    nodir = c.root / "nodir"
    for argv, key in (
        (["tradeoff", "--durations", "38,-1"], "--durations"),
        (["profile", "-o", c.root / "a.json", "--plot", nodir / "x.png"], "--plot"),
        (["simulate", "-o", nodir / "x.csv"], "--output"),
        (["simulate", "--plot", nodir / "x.png"], "--plot"),
        (["compare", "--plot", nodir / "x.png"], "--plot"),
        (["optimize", "-o", nodir / "x.json"], "--output"),
        (["optimize", "--plot", nodir / "x.png"], "--plot"),
        (["tradeoff", "--plot", nodir / "x.png"], "--plot"),
        (["export", "-o", nodir / "x"], "--output"),
        (["run", "-o", nodir / "x"], "--output"),
        (["convergence", "--modes", "10,abc"], "--modes"),
        (["tension", "--plot", nodir / "x.png"], "--plot"),
    ):
        c.cli(
            3,
            "before work: " + " ".join(str(a).replace(str(c.root), "") for a in argv),
            argv,
            key,
            max_seconds=2.0,
        )

    def nothing_written() -> Outcome:
        status, _, _err, _ = run_cli(
            ["profile", "-o", c.root / "b.json", "--plot", nodir / "y.png"]
        )
        exists = (c.root / "b.json").exists()
        return Outcome("weak" if exists else "handled", f"{status}: json written: {exists}")

    c.add(3, "before work: the JSON is not written when the plot path is bad", nothing_written)


def file_mode_cases(c: Campaign) -> None:
    def new_file_mode() -> Outcome:
        old = os.umask(0o022)
        try:
            path = c.root / "mode.json"
            status, _, _err, _ = run_cli(["profile", "-o", path])
            got = stat.S_IMODE(path.stat().st_mode)
        finally:
            os.umask(old)
        return Outcome("handled" if status == 0 and got == 0o644 else "weak", f"mode {got:o}")

    def force_keeps_mode() -> Outcome:
        path = c.root / "kept.json"
        path.write_text(OLD)
        path.chmod(0o600)
        run_cli(["profile", "-o", path, "--force"])
        got = stat.S_IMODE(path.stat().st_mode)
        return Outcome(
            "handled" if got == 0o600 and path.read_text() != OLD else "weak", f"{got:o}"
        )

    def folder_mode() -> Outcome:
        from hoistcable.symbolic.files import write_folder_atomic

        old = os.umask(0o022)
        try:
            folder = c.root / "exported"
            write_folder_atomic(folder, lambda tmp: (tmp / "f").write_text("x"))
            got = stat.S_IMODE(folder.stat().st_mode)
        finally:
            os.umask(old)
        return Outcome("handled" if got == 0o755 else "weak", f"{got:o}")

    def link_refused() -> Outcome:
        status, _, err, _ = run_cli(["profile", "-o", c.root / "link.json", "--force"])
        ok = status == 2 and "symbolic link" in err and str(c.root / "target.json") in err
        return Outcome("handled" if ok else "weak", err.strip())

    c.add(4, "files: a new file gets the umask (022 -> 644)", new_file_mode)
    c.add(4, "files: --force keeps the replaced file's mode (600)", force_keeps_mode)
    c.add(4, "files: an atomic folder gets the umask (022 -> 755)", folder_mode)
    c.add(4, "files: a symlink is refused, its target named", link_refused)


def json_cases(c: Campaign) -> None:
    def strict(argv: list[str]) -> Callable[[], Outcome]:
        def check() -> Outcome:
            status, out, err, _ = run_cli(argv)
            if status != 0:
                return Outcome("weak", err.strip())
            try:
                json.loads(
                    out, parse_constant=lambda token: (_ for _ in ()).throw(ValueError(token))
                )
            except ValueError as error:
                return Outcome("meaningless", f"not strict JSON: {error}")
            return Outcome("handled", "strict")

        return check

    for argv in (
        ["profile", "--beta", "0", "--json"],
        ["profile", "--beta", "0", "--kind", "quintic", "--target", "model", "--json"],
        ["profile", "--compare", "--beta", "0", "--json"],
        ["tension", "--beta", "0", "--json"],
        ["tension", "--target", "model", "--beta", "0", "--json"],
        ["design", "--json"],
        ["reproduce", "--json"],
        ["frequencies", "--modes", "20", "--json"],
    ):
        c.add(5, "strict JSON: " + " ".join(argv), strict(argv))


def api_cases(c: Campaign) -> None:
    from hoistcable.analysis.plots import save_figure
    from hoistcable.analysis.studies.comparison import compare_model_with_prototype
    from hoistcable.analysis.studies.frequency_table import frequency_table
    from hoistcable.analysis.studies.tension_study import tension_study
    from hoistcable.planning.catalog import named_profile
    from hoistcable.planning.motion import car_motion
    from hoistcable.planning.profile import PiecewiseProfile
    from hoistcable.planning.quintic import quintic_for
    from hoistcable.planning.ruckig_trajectory import plan_ruckig
    from hoistcable.planning.scaled import model_profile, scale_profile, table6_similarity
    from hoistcable.planning.servo import pvt_table, servo_table, write_servo_table
    from hoistcable.symbolic import Band, paper_case
    from hoistcable.symbolic.pigroups import characteristic_pi_groups, compare_pi_groups
    from hoistcable.symbolic.scaling import Similarity, fully_scaled_design, practical_design
    from hoistcable.symbolic.simulation import simulate

    case = paper_case()
    p = named_profile(case)
    drive = case.model.drive
    cases = [
        ("named_profile(case.prototype)", lambda: named_profile(case.prototype), "case"),
        ("named_profile(case, 42)", lambda: named_profile(case, 42), "kind"),
        ("named_profile(beta=0.7)", lambda: named_profile(case, beta=0.7), "beta"),
        ("named_profile(target='car')", lambda: named_profile(case, target="car"), "target"),
        (
            "named_profile(jerk='1.5')",
            lambda: named_profile(case, "ruckig", max_jerk_m_s3="1.5"),
            "max_jerk_m_s3",
        ),
        ("car_motion(p, '171')", lambda: car_motion(p, "171"), "initial_length_m"),
        (
            "car_motion(p, 100.0) shorter than the travel",
            lambda: car_motion(p, 100.0),
            "initial_length_m",
        ),
        ("car_motion(case, 171)", lambda: car_motion(case, 171.0), "profile"),
        ("servo_table(p, system)", lambda: servo_table(p, case.model), "drive"),
        ("servo_table(cycle_s='1ms')", lambda: servo_table(p, drive, cycle_s="1ms"), "cycle_s"),
        ("pvt_table(segment_s=-1)", lambda: pvt_table(p, drive, segment_s=-1.0), "segment_s"),
        ("write_servo_table('x', path)", lambda: write_servo_table("x", c.root / "w.csv"), "table"),
        (
            "Similarity.between(case, model)",
            lambda: Similarity.between(case, case.model),
            "prototype",
        ),
        (
            "fully_scaled_design(rho='x')",
            lambda: fully_scaled_design(
                case.prototype, linear_density_kg_m="x", bending_stiffness_N_m2=1.0
            ),
            "linear_density_kg_m",
        ),
        (
            "practical_design(speed=0)",
            lambda: practical_design(
                case.prototype,
                linear_density_kg_m=0.04,
                bending_stiffness_N_m2=1e-3,
                initial_length_m=2.5,
                max_velocity_m_s=0.0,
                car_mass_kg=1.0,
            ),
            "max_velocity_m_s",
        ),
        (
            "practical_design(rho=-1)",
            lambda: practical_design(
                case.prototype,
                linear_density_kg_m=-1.0,
                bending_stiffness_N_m2=1e-3,
                initial_length_m=2.5,
                max_velocity_m_s=3.5,
                car_mass_kg=1.0,
            ),
            "linear_density_kg_m",
        ),
        (
            "compare_pi_groups(rtol=-1)",
            lambda: compare_pi_groups(case.prototype, case.model, rtol=-1.0),
            "rtol",
        ),
        ("characteristic_pi_groups(case)", lambda: characteristic_pi_groups(case), "system"),
        ("frequency_table(case)", lambda: frequency_table(case), "system"),
        (
            "frequency_table(length_m=-1)",
            lambda: frequency_table(case.model, length_m=-1.0),
            "length_m",
        ),
        ("frequency_table(modes=0)", lambda: frequency_table(case.model, modes=0), "modes"),
        (
            "compare_model_with_prototype(system)",
            lambda: compare_model_with_prototype(case.prototype),
            "case",
        ),
        (
            "compare_model_with_prototype(modes=2.5)",
            lambda: compare_model_with_prototype(case, modes=2.5),
            "modes",
        ),
        ("tension_study(case, p)", lambda: tension_study(case, p), "system"),
        ("tension_study(system, 'p')", lambda: tension_study(case.prototype, "p"), "profile"),
        ("model_profile(system)", lambda: model_profile(case.prototype), "case"),
        ("scale_profile(p, 1.0)", lambda: scale_profile(p, 1.0), "similarity"),
        ("table6_similarity(system)", lambda: table6_similarity(case.model), "case"),
        ("quintic_for(case)", lambda: quintic_for(case), "elevator"),
        ("plan_ruckig(jerk='x')", lambda: plan_ruckig(150.0, 5.0, 0.75, "x"), "max_jerk_m_s3"),
        (
            "Band(width_m='x')",
            lambda: Band(width_m="x", thickness_m=1e-3, youngs_modulus_Pa=2e11),
            "width_m",
        ),
        ("save_figure('fig', path)", lambda: save_figure("fig", c.root / "f.png"), "fig"),
        (
            "simulate(system, motion, 38, rtol='1e-8')",
            lambda: simulate(case.prototype, car_motion(p, 171.0), 38.0, modes=5, rtol="1e-8"),
            "rtol",
        ),
        (
            "simulate(case, ...)",
            lambda: simulate(case, car_motion(p, 171.0), 38.0, modes=5),
            "system",
        ),
    ]
    for label, call, key in cases:
        c.api(label, call, key)
    c.api(
        "PiecewiseProfile([0, 1], [[]])", lambda: PiecewiseProfile([0.0, 1.0], [[]]), "coefficients"
    )


def registry_cases(c: Campaign) -> None:
    from hoistcable.planning.catalog import KINDS as PROFILE_KINDS
    from hoistcable.planning.catalog import TARGETS
    from hoistcable.planning.optimal import OBJECTIVES
    from hoistcable.planning.scaled import MODEL_VARIANTS

    def reachable(argv: list[str], dest: str, name: str) -> Callable[[], Outcome]:
        def check() -> Outcome:
            try:
                args = _parser().parse_args(argv)
            except SystemExit:
                return Outcome("meaningless", "refused by the parser")
            ok = getattr(args, dest) == name
            return Outcome("handled" if ok else "weak", str(getattr(args, dest)))

        return check

    for name in OBJECTIVES:
        c.add(
            7,
            f"registry: --objective {name}",
            reachable(["optimize", "--objective", name], "objective", name),
        )
    for name in TARGETS:
        c.add(
            7,
            f"registry: --target {name}",
            reachable(["simulate", "--target", name], "target", name),
        )
    for name in MODEL_VARIANTS:
        c.add(
            7,
            f"registry: --variant {name}",
            reachable(["profile", "--variant", name], "variant", name),
        )

    def kind_runs(name: str) -> Callable[[], Outcome]:
        def check() -> Outcome:
            status, out, err, _ = run_cli(["profile", "--kind", name, "--json"])
            ok = status == 0 and json.loads(out)["kind"] == name
            return Outcome("handled" if ok else "weak", err.strip())

        return check

    for name in PROFILE_KINDS:
        c.add(7, f"registry: --kind {name}", kind_runs(name))


def main_campaign(verbose: bool) -> dict[str, int]:
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        previous = Path.cwd()
        os.chdir(root)
        try:
            c = Campaign(root)
            for build in (
                config_cases,
                argument_cases,
                profile_cases,
                output_cases,
                signal_cases,
                derived_cases,
                before_work_cases,
                file_mode_cases,
                json_cases,
                api_cases,
                registry_cases,
            ):
                build(c)
            labels = [label for _, label, _ in c.cases]
            assert len(labels) == len(set(labels)), "cases must be distinct"
            totals: Counter[str] = Counter()
            by_kind: dict[int, Counter[str]] = {k: Counter() for k in KINDS}
            for kind, label, check in c.cases:
                outcome = check()
                totals[outcome.verdict] += 1
                by_kind[kind][outcome.verdict] += 1
                if verbose or outcome.verdict != "handled":
                    print(f"[{outcome.verdict:11}] ({kind}) {label}: {outcome.detail[:160]}")
        finally:
            os.chdir(previous)
    print(f"\n{len(c.cases)} distinct cases")
    for kind, name in KINDS.items():
        counts = ", ".join(f"{v} {k}" for k, v in sorted(by_kind[kind].items()))
        print(f"  ({kind}) {name:24} {counts}")
    print("total: " + ", ".join(f"{v} {k}" for k, v in sorted(totals.items())))
    return dict(totals)


if __name__ == "__main__":
    main_campaign("-v" in sys.argv[1:])
