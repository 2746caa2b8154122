"""Fuzzing the command line with bad input: mutated TOML values, mutated profile files and
bad argument lists. Every case must end with exit status 2 and exactly one line on stderr,
``hoistcable: error: KEY = VALUE: ...``, that names the key and says what is allowed (the
word "must"), without a traceback, and leave a pre-existing output file as it was.

The CLI runs in-process through ``analysis.cli.commands.main``; every bad value is refused before
any computation, so each example takes milliseconds."""

import copy
import io
import json
import math
import tempfile
import tomllib
from contextlib import redirect_stderr, redirect_stdout
from importlib import resources
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hoistcable.analysis.cli.commands import main
from hoistcable.planning.catalog import named_profile
from hoistcable.symbolic.config import paper_case

FUZZ = settings(
    max_examples=40,
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)
OLD = "old content that must survive\n"


def run(argv):
    """Exit status, stdout and stderr of the CLI run in-process."""
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        status = main([str(a) for a in argv])
    return status, out.getvalue(), err.getvalue()


def assert_one_line_error(status, err, *keys):
    lines = err.strip().splitlines()
    assert status == 2, err
    assert len(lines) == 1, err
    assert lines[0].startswith("hoistcable: error: "), err
    assert "Traceback" not in err
    assert any(k in lines[0] for k in keys), (keys, err)
    assert "must" in lines[0] or "is not a parameter" in lines[0], err  # what is allowed


# -- mutated TOML values ---------------------------------------------------------------


def _numeric_keys():
    keys = []
    for target in ("prototype", "model"):
        text = resources.files("symbolic").joinpath("data", f"{target}.toml").read_text("utf-8")
        for table, values in tomllib.loads(text).items():
            for key, value in values.items():
                if isinstance(value, int | float) and not isinstance(value, bool):
                    keys.append((target, table, key))
    return keys


NUMERIC_KEYS = _numeric_keys()


def _toml(value) -> str:
    """A TOML literal of a Python value (floats with TOML's nan and inf)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, int):
        return str(value)
    if isinstance(value, str):  # a basic string: control characters and DEL escaped
        return (
            '"'
            + "".join(
                f"\\u{ord(c):04x}" if ord(c) < 0x20 or ord(c) == 0x7F or c in '"\\' else c
                for c in value
            )
            + '"'
        )
    if isinstance(value, list):
        return "[" + ", ".join(_toml(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{k} = {_toml(v)}" for k, v in value.items()) + "}"
    raise TypeError(value)


# values that no rule of symbolic.parameters allows (-1 is a valid gravity_sign, 0 a valid
# friction or gravity, so neither is here)
BAD_VALUES = st.one_of(
    st.floats(max_value=-1.5, allow_nan=False, allow_infinity=False),
    st.floats(min_value=-0.99, max_value=-1e-6),
    st.sampled_from([math.nan, math.inf, -math.inf]),
    st.floats(min_value=1e16, max_value=1e308),
    st.integers(min_value=16, max_value=600).map(lambda k: 10**k),
    st.integers(min_value=16, max_value=600).map(lambda k: -(10**k)),
    st.text(max_size=12),
    st.booleans(),
    st.lists(st.integers(0, 9), max_size=3),
    st.just({"a": 1}),
)


@FUZZ
@given(where=st.sampled_from(NUMERIC_KEYS), value=BAD_VALUES)
def test_mutated_toml_value(tmp_path, where, value):
    target, table, key = where
    config = tmp_path / "case.toml"
    config.write_text(f'base = "paper"\n[{target}.{table}]\n{key} = {_toml(value)}\n', "utf-8")
    output = tmp_path / "out.json"
    output.write_text(OLD)
    status, _, err = run(["profile", "--config", config, "-o", output, "--force"])
    assert_one_line_error(status, err, f"{target}.{table}.{key}")
    assert output.read_text() == OLD


@FUZZ
@given(
    where=st.sampled_from(NUMERIC_KEYS),
    typo=st.text(alphabet="abcdefghijklmnopqrstuvwxyz_", min_size=1, max_size=3),
)
def test_misspelled_toml_key(tmp_path, where, typo):
    target, table, key = where
    config = tmp_path / "case.toml"
    config.write_text(f'base = "paper"\n[{target}.{table}]\n{key}{typo} = 1.0\n', "utf-8")
    status, _, err = run(["design", "--config", config])
    assert_one_line_error(status, err, f"{target}.{table}.{key}{typo}")


@FUZZ
@given(data=st.binary(min_size=1, max_size=200))
def test_config_of_random_bytes(tmp_path, data):
    config = tmp_path / "case.toml"
    # a file that is not a valid case: random bytes, behind a BOM or Latin-1 text
    config.write_bytes(b"\xff" + data)
    status, _, err = run(["design", "--config", config])
    assert_one_line_error(status, err, "--config")


@pytest.mark.parametrize(
    ("content", "reason"),
    [
        (b"\xef\xbb\xbfbase = 'paper'\n", "byte-order mark"),
        ("base = 'paper'\n# caf\xe9\n".encode("latin-1"), "UTF-8"),
        (b"base = \n", "valid TOML"),
        (b"[[[", "valid TOML"),
    ],
)
def test_config_encoding_errors_say_why(tmp_path, content, reason):
    config = tmp_path / "case.toml"
    config.write_bytes(content)
    status, _, err = run(["design", "--config", config])
    assert_one_line_error(status, err, "--config")
    assert reason in err


# -- mutated profile files -------------------------------------------------------------


@pytest.fixture(scope="module")
def saved_profile():
    return named_profile(paper_case(), "ruckig", "prototype").to_dict()


def _mutations(data):
    """Strategies of profile data that no check may accept."""
    rows = len(data["position_coefficients"])
    cols = len(data["position_coefficients"][0])
    junk = st.one_of(
        st.text(max_size=5),
        st.booleans(),
        st.none(),
        st.just([1.0]),
        st.just({"x": 1}),
        st.sampled_from([math.nan, math.inf, -math.inf, 10**400]),
    )

    def set_in(path, value):
        d = copy.deepcopy(data)
        target = d
        for p in path[:-1]:
            target = target[p]
        target[path[-1]] = value
        return d

    def shifted(region, power, relative):
        d = copy.deepcopy(data)
        c = d["position_coefficients"][region]
        # a jump far above the 1e-9 relative tolerance of the continuity check
        c[power] += relative * (150.0, 5.0, 0.75)[power]
        return d

    scale = st.sampled_from([1.5, 2.0, 10.0])
    return st.one_of(
        st.one_of(st.just([]), st.just([data]), st.integers(), st.text(max_size=5), st.none()),
        st.sampled_from(["format", "breakpoints_s", "position_coefficients"]).map(
            lambda k: {key: v for key, v in data.items() if key != k}
        ),
        st.text(max_size=10)
        .filter(lambda f: f != data["format"])
        .map(lambda f: set_in(["format"], f)),
        st.tuples(st.integers(0, rows), junk).map(lambda t: set_in(["breakpoints_s", t[0]], t[1])),
        st.tuples(st.integers(0, rows - 1), st.integers(0, cols - 1), junk).map(
            lambda t: set_in(["position_coefficients", t[0], t[1]], t[2])
        ),
        st.integers(0, rows - 1).map(lambda i: set_in(["position_coefficients", i], [])),
        st.integers(0, rows - 1).map(
            lambda i: set_in(["position_coefficients", i], [0.0] * (cols + 1))
        ),
        st.just(set_in(["breakpoints_s"], list(reversed(data["breakpoints_s"])))),
        st.just(set_in(["breakpoints_s"], data["breakpoints_s"][:-1])),
        st.tuples(st.integers(1, rows - 1), st.integers(0, 2), st.floats(1e-3, 1.0)).map(
            lambda t: shifted(*t)
        ),
        st.tuples(st.integers(1, 2), st.floats(1e-3, 1.0)).map(lambda t: shifted(0, *t)),
        scale.map(
            lambda k: set_in(
                ["position_coefficients"],
                [[k * x for x in r] for r in data["position_coefficients"]],
            )
        ),
    )


@FUZZ
@given(data=st.data())
def test_mutated_profile_file(tmp_path, saved_profile, data):
    mutated = data.draw(_mutations(saved_profile))
    path = tmp_path / "profile.json"
    path.write_text(json.dumps(mutated), "utf-8")
    output = tmp_path / "servo.csv"
    output.write_text(OLD)
    argv = ["servo-table", "--kind", path, "--target", "prototype", "-o", output, "--force"]
    status, _, err = run(argv)
    assert_one_line_error(status, err, str(path))
    assert output.read_text() == OLD


# -- argument lists ----------------------------------------------------------------------

NOT_NUMBERS = st.sampled_from(["abc", "", " ", "1,2", "0x10", "1e", "--", "nan", "inf", "-inf"])
BAD_OPTIONS = [
    (
        "simulate",
        "--modes",
        st.one_of(st.integers(max_value=0), st.integers(min_value=201), NOT_NUMBERS),
    ),
    ("compare", "--modes", st.one_of(st.integers(max_value=0), st.integers(min_value=201))),
    ("export", "--modes", st.integers(min_value=201, max_value=10**12)),
    ("optimize", "--modes", st.integers(min_value=201, max_value=10**12)),
    ("optimize", "--check-modes", st.integers(max_value=0)),
    ("tradeoff", "--modes", st.integers(min_value=201)),
    ("frequencies", "--modes", st.one_of(st.integers(max_value=0), st.integers(min_value=1001))),
    ("convergence", "--modes", st.sampled_from(["", "0", "10,abc", "10,201", "-5", ",,"])),
    (
        "frequencies",
        "--length",
        st.one_of(st.floats(max_value=0), st.floats(min_value=1e4 + 1), NOT_NUMBERS),
    ),
    (
        "profile",
        "--jerk",
        st.one_of(st.floats(max_value=0), st.floats(min_value=1e6 + 1), NOT_NUMBERS),
    ),
    (
        "profile",
        "--beta",
        st.one_of(st.floats(max_value=-1e-9), st.floats(min_value=0.5001), st.just("1/0")),
    ),
    (
        "tradeoff",
        "--durations",
        st.sampled_from(["abc", "38,-1", "0", "38,,x", "inf", "1e300", "38;39"]),
    ),
    (
        "simulate",
        "--rtol",
        st.one_of(st.floats(max_value=0), st.floats(min_value=0.11), NOT_NUMBERS),
    ),
    (
        "simulate",
        "--intervals",
        st.one_of(st.integers(max_value=0), st.integers(min_value=100_001)),
    ),
    (
        "servo-table",
        "--cycle",
        st.one_of(st.floats(max_value=0), st.floats(min_value=1.01), NOT_NUMBERS),
    ),
    ("tension", "--mu", st.one_of(st.floats(max_value=0), st.floats(min_value=10.01), NOT_NUMBERS)),
    ("optimize", "--duration", st.one_of(st.floats(max_value=0), st.floats(min_value=3601))),
    ("simulate", "--target", st.text(max_size=8).filter(lambda t: t not in ("prototype", "model"))),
    ("profile", "--variant", st.sampled_from(["eq52", "TABLE6", ""])),
    ("optimize", "--objective", st.sampled_from(["fastest", "robust2", ""])),
    ("simulate", "--backend", st.sampled_from(["c", "numba", ""])),
]


FILE_OUTPUT = ("profile", "simulate", "servo-table", "optimize")


@FUZZ
@given(data=st.data())
def test_bad_argument(tmp_path, data):
    command, option, values = data.draw(st.sampled_from(BAD_OPTIONS))
    value = data.draw(values)
    argv = [command, f"{option}={value}"]
    output = Path(tempfile.mkdtemp(dir=tmp_path)) / "out"  # tmp_path is shared by examples
    if command in FILE_OUTPUT:
        output.write_text(OLD)
        argv += ["-o", output, "--force"]
    elif command == "export":
        argv += ["-o", output]
    status, _, err = run(argv)
    assert_one_line_error(status, err, option)
    if command in FILE_OUTPUT:
        assert output.read_text() == OLD
    else:
        assert not output.exists()


@pytest.mark.parametrize(
    "argv",
    [
        ["simulate", "--no-such-option"],
        ["export"],  # -o is required
        ["no-such-command"],
        [],
    ],
)
def test_parser_errors_are_one_line(argv):
    status, _, err = run(argv)
    lines = err.strip().splitlines()
    assert status == 2 and len(lines) == 1 and lines[0].startswith("hoistcable: error: ")
