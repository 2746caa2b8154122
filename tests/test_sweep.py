"""Design sweeps: the spec's validation, the sweep on a LocalCluster and on a running
scheduler with two workers, resume after an interruption, a failing point among good ones."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from hoistcable.analysis.cli.commands import main
from hoistcable.analysis.sweeps.fanout import fan_out
from hoistcable.analysis.sweeps.run import RECORDS, run_point, run_sweep
from hoistcable.analysis.sweeps.spec import load_spec, spec_from_mapping
from hoistcable.symbolic.config import case_from_mapping
from hoistcable.symbolic.errors import ParameterError
from tests.conftest import free_port

SHORT_TOWER = {
    "prototype.elevator.initial_length_m": 101.0,
    "prototype.elevator.final_length_m": 21.0,
}

# two towers, two cheap profiles each, at 4 modes: each point takes well under a second
SPEC = {
    "base": "paper",
    "simulation": {"modes": 4, "intervals": 50},
    "cases": [{"name": "150 m"}, {"name": "80 m", **SHORT_TOWER}],
    "profiles": [
        {"kind": "quintic", "beta": 1 / 6},
        {"kind": "ruckig", "max_jerk_m_s3": 1.5},
    ],
}

# 150 m at no more than 5 m/s needs more than 30 s: at 20 s no profile exists, IPOPT fails
INFEASIBLE = {"kind": "optimal", "duration_s": 20.0, "modes": 4, "intervals": 20, "max_iter": 50}


def write_spec(path: Path, data: dict) -> Path:
    def value(v):
        return json.dumps(v) if not isinstance(v, bool) else str(v).lower()

    lines = [f'base = "{data["base"]}"', "[simulation]"]
    lines += [f"{k} = {value(v)}" for k, v in data["simulation"].items()]
    for case in data["cases"]:
        lines.append("[[cases]]")
        lines += [f'"{k}" = {value(v)}' for k, v in case.items()]
    for profile in data["profiles"]:
        lines.append("[[profiles]]")
        lines += [f"{k} = {value(v)}" for k, v in profile.items()]
    path.write_text("\n".join(lines) + "\n")
    return path


def records(folder: Path) -> list[dict]:
    return [json.loads(line) for line in (folder / RECORDS).read_text().splitlines()]


def test_points_are_cases_times_grid_times_profiles():
    data = {
        **SPEC,
        "grid": {"prototype": {"elevator": {"max_velocity_m_s": [4.0, 5.0]}}},
        "profiles": [{"kind": "quintic", "beta": [0.1, 0.2, 0.3]}],
    }
    spec = spec_from_mapping(data)
    assert len(spec.points) == 2 * 2 * 3
    assert len({p.id for p in spec.points}) == 12
    # every point carries the value of every swept key, the base's where not overridden
    first = spec.points[0].overrides
    assert first["prototype.elevator.initial_length_m"] == 171.0  # Table 1's l0p
    assert {p.overrides["prototype.elevator.max_velocity_m_s"] for p in spec.points} == {4.0, 5.0}


def error_of(data: dict) -> str:
    with pytest.raises(ParameterError) as info:
        spec_from_mapping(data)
    return str(info.value)


def test_override_keys_fail_as_in_a_config_file():
    bad = {"prototype.elevator.maximum_speed_m_s": 5.0}
    message = error_of({**SPEC, "cases": [bad]})
    with pytest.raises(ParameterError) as config:
        case_from_mapping({"base": "paper", "prototype": {"elevator": {"maximum_speed_m_s": 5.0}}})
    assert message == str(config.value)
    assert "did you mean 'max_velocity_m_s'" in message
    # a bad value is the config's error too: the car mass must be > 0
    message = error_of({**SPEC, "grid": {"prototype.elevator.car_mass_kg": [756.0, -1.0]}})
    assert message.startswith("prototype.elevator.car_mass_kg = -1.0: must be a finite number > 0")


@pytest.mark.parametrize(
    ("change", "start"),
    [
        ({"profile": []}, "profile = '<unknown key>'"),
        ({"target": "car"}, "target = 'car'"),
        ({"studies": ["sway"]}, "studies = 'sway'"),
        ({"simulation": {"modes": 0}}, "simulation.modes = 0"),
        (
            {"grid": {"prototype.elevator.car_mass_kg": 700.0}},
            "grid.prototype.elevator.car_mass_kg",
        ),
        ({"profiles": [{"kind": "cubic"}]}, "profiles[0].kind = 'cubic'"),
        (
            {"profiles": [{"kind": "quintic", "beta": 0.7}]},
            "profiles[0].beta = 0.7: must be in [0, 0.5]",
        ),
        ({"profiles": [{"kind": "quintic", "jerk": 1.0}]}, "profiles[0].jerk = '<unknown key>'"),
        ({"profiles": [{"kind": "optimal", "objective": "min-time"}]}, "profiles[0].energy_max_J"),
        (
            {"profiles": [{"kind": "optimal", "duration_s": [38.0, -1.0]}]},
            "profiles[0].duration_s = -1.0",
        ),
    ],
)
def test_bad_spec_names_the_key(change, start):
    assert error_of({**SPEC, **change}).startswith(start)


def test_bad_spec_on_the_command_line_is_one_line(tmp_path, capsys):
    spec = write_spec(
        tmp_path / "bad.toml", {**SPEC, "profiles": [{"kind": "quintic", "beta": 0.9}]}
    )
    assert main(["sweep", str(spec), "-o", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip()
    assert err == "hoistcable: error: profiles[0].beta = 0.9: must be in [0, 0.5]"
    assert not (tmp_path / "out").exists()  # nothing ran


def test_fan_out_keeps_order_and_errors_on_two_workers():
    import math

    outcomes = fan_out(math.sqrt, [4.0, -1.0, 9.0], workers=2)
    assert [o.value for o in outcomes] == [2.0, None, 3.0]
    assert outcomes[1].error == "ValueError: math domain error"


def test_fan_out_in_this_process_gives_the_same_outcomes_and_progress():
    import math

    lines = []
    outcomes = fan_out(math.sqrt, [4.0, -1.0, 9.0], workers=0, progress=lines.append)
    assert [o.value for o in outcomes] == [2.0, None, 3.0]
    assert outcomes[1].error == "ValueError: math domain error"
    assert [line.split("]")[0] for line in lines] == [
        "[1/3 done, 0 failed, 0 s elapsed, about 0 s left",
        "[2/3 done, 1 failed, 0 s elapsed, about 0 s left",
        "[3/3 done, 1 failed, 0 s elapsed, about 0 s left",
    ]


@pytest.mark.slow
def test_sweep_on_two_workers_with_a_failing_point(tmp_path):
    data = {**SPEC, "profiles": [*SPEC["profiles"], INFEASIBLE]}
    spec = spec_from_mapping(data)
    summary = run_sweep(spec, tmp_path / "out", workers=2)
    assert (summary.points, summary.ok, summary.failed) == (6, 4, 2)
    rows = {r["id"]: r for r in records(tmp_path / "out")}
    assert len(rows) == 6
    for point in spec.points:
        row = rows[point.id]
        if point.profile["kind"] == "optimal":
            assert row["status"] == "failed" and row["error"].startswith("OptimizationError")
            continue
        # the worker's numbers are those of the same computation in this process
        assert row["outputs"] == pytest.approx(run_point(point.task), rel=1e-12)
        assert row["outputs"]["residual_energy_J"] > 0
    table = (tmp_path / "out" / "table.csv").read_text().splitlines()
    assert len(table) == 1 + 6
    assert (tmp_path / "out" / "residual_energy.png").stat().st_size > 0
    again = run_sweep(spec, tmp_path / "out", workers=2, retry_failed=True)
    assert (again.reused, again.computed, again.failed) == (4, 2, 2)  # only the failed ones


@pytest.mark.slow
def test_resume_after_an_interruption(tmp_path):
    spec = spec_from_mapping(SPEC)
    out = tmp_path / "out"

    def interrupt(text):  # Ctrl-C as the first point finishes
        raise KeyboardInterrupt

    first = run_sweep(spec, out, workers=2, progress=interrupt)
    assert first.interrupted and first.computed == 1
    kept = records(out)
    assert len(kept) == 1
    with (out / RECORDS).open("a") as handle:  # a line cut short by a kill
        handle.write('{"id": "')
    second = run_sweep(spec, out, workers=2)
    assert not second.interrupted
    assert (second.reused, second.computed, second.ok) == (1, 3, 4)
    ids = [r["id"] for r in records_lenient(out)]
    assert sorted(ids) == sorted(p.id for p in spec.points)  # each point once
    assert ids[0] == kept[0]["id"]
    third = run_sweep(spec, out, workers=1)
    assert (third.reused, third.computed) == (4, 0)  # nothing left: no cluster started
    # a spec with one more profile: only its two points are computed
    more = spec_from_mapping(
        {**SPEC, "profiles": [*SPEC["profiles"], {"kind": "quintic", "beta": 0.3}]}
    )
    fourth = run_sweep(more, out, workers=2)
    assert (fourth.points, fourth.reused, fourth.computed, fourth.ok) == (6, 4, 2, 6)


def records_lenient(folder: Path) -> list[dict]:
    out = []
    for line in (folder / RECORDS).read_text().splitlines():
        try:
            out.append(json.loads(line))
        except json.JSONDecodeError:
            pass
    return out


def test_folder_rules(tmp_path, capsys):
    other = tmp_path / "other"
    other.mkdir()
    (other / "notes.txt").write_text("mine")
    spec = write_spec(tmp_path / "s.toml", SPEC)
    assert main(["sweep", str(spec), "-o", str(other)]) == 2
    assert "holds no sweep" in capsys.readouterr().err
    assert (other / "notes.txt").read_text() == "mine"


@pytest.mark.slow
def test_sweep_through_a_running_scheduler(tmp_path, capsys, running_scheduler):
    address, workers = running_scheduler
    spec = write_spec(tmp_path / "s.toml", SPEC)
    assert main(["sweep", str(spec), "-o", str(tmp_path / "out"), "--scheduler", address]) == 0
    assert "4 ok, 0 failed of 4 points" in capsys.readouterr().out
    rows = records(tmp_path / "out")
    assert {r["status"] for r in rows} == {"ok"}
    assert {r["worker"] for r in rows} <= workers  # computed by those workers


@pytest.mark.slow
def test_ctrl_c_on_the_command_line_keeps_what_is_done(tmp_path):
    # six IPOPT solves of a few seconds each: Ctrl-C arrives while some are still running
    durations = [38.0, 39.0, 40.0, 41.0, 42.0, 43.0]
    data = {**SPEC, "cases": [{"name": "150 m"}]}
    data["profiles"] = [{"kind": "optimal", "duration_s": durations, "modes": 8}]
    spec = write_spec(tmp_path / "s.toml", data)
    out = tmp_path / "out"
    command = [sys.executable, "-m", "hoistcable", "sweep", str(spec), "-o", str(out)]
    process = subprocess.Popen(
        [*command, "--workers", "2"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,  # its own process group, as a terminal's foreground job
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    deadline = time.monotonic() + 120
    while not (out / RECORDS).exists() or not (out / RECORDS).read_text():
        assert process.poll() is None and time.monotonic() < deadline
        time.sleep(0.2)
    os.killpg(process.pid, signal.SIGINT)  # what Ctrl-C sends: every process of the group
    stdout, stderr = process.communicate(timeout=60)
    assert process.returncode == 130
    assert "Traceback" not in stderr  # the workers ignore it; the sweep stops them
    kept = records(out)
    assert 1 <= len(kept) < len(durations)
    assert f"{len(kept)} ok, 0 failed of {len(durations)} points" in stdout


def test_example_spec_is_two_towers_and_four_profiles():
    spec = load_spec(Path(__file__).resolve().parents[1] / "examples" / "sweep.toml")
    assert len(spec.points) == 8
    assert {p.case_name for p in spec.points} == {"150 m rise", "80 m rise"}
    rises = {
        p.overrides["prototype.elevator.initial_length_m"]
        - p.overrides["prototype.elevator.final_length_m"]
        for p in spec.points
    }
    assert rises == {150.0, 80.0}


@pytest.mark.slow
def test_no_scheduler_at_the_address_is_one_line_and_leaves_nothing(tmp_path, capsys):
    address = f"tcp://127.0.0.1:{free_port()}"  # nothing listens there
    spec = write_spec(tmp_path / "s.toml", SPEC)
    assert main(["sweep", str(spec), "-o", str(tmp_path / "out"), "--scheduler", address]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(f"hoistcable: error: --scheduler = '{address}'")
    assert not (tmp_path / "out").exists()


def test_a_scheduler_that_is_no_address_is_one_line(tmp_path, capsys):
    spec = write_spec(tmp_path / "s.toml", SPEC)
    assert main(["sweep", str(spec), "-o", str(tmp_path / "out"), "--scheduler", "host"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("hoistcable: error: --scheduler = 'host': is not an address such as")
    assert err.count("\n") == 1 and not (tmp_path / "out").exists()
