"""Profile files say which case they belong to (planned_for: target, the case's travel, the
limits they were planned under), and every command that reads one refuses a profile of
another case in one line naming --kind."""

import json
from pathlib import Path

import pytest

from hoistcable.analysis.cli.commands import main
from hoistcable.analysis.studies.study import Study
from hoistcable.planning.catalog import TRAVEL_RTOL, ProfileFileWarning, named_profile
from hoistcable.planning.feasibility import LIMIT_RTOL
from hoistcable.planning.quintic import quintic_for
from hoistcable.planning.ruckig_trajectory import plan_ruckig
from hoistcable.symbolic.errors import ParameterError

TOWER = str(Path(__file__).parents[1] / "examples" / "tower_578m.toml")  # l0 - l_end = 578 m


def _errors(err):
    return [line for line in err.strip().splitlines() if line]


def _saved(tmp_path, capsys, *args, name="p.json"):
    path = tmp_path / name
    assert main(["profile", *args, "-o", str(path)]) == 0
    capsys.readouterr()
    return path


def _rewrite(path, change):
    data = json.loads(path.read_text())
    change(data)
    path.write_text(json.dumps(data))
    return path


def test_profile_file_records_its_case(tmp_path, capsys):
    data = json.loads(_saved(tmp_path, capsys).read_text())
    # Table 1: l0 = 171 m, l_end = 21 m, v_max 5 m/s, a_max 0.75 m/s²; Table 5's peak jerk of
    # the quintic at β = 1/6, 0.84375 m/s³ (all exact in binary but the jerk's rounding)
    planned = data["planned_for"]
    assert planned["target"] == "prototype" and planned["travel_m"] == 150.0
    assert (planned["max_velocity_m_s"], planned["max_acceleration_m_s2"]) == (5.0, 0.75)
    assert planned["max_jerk_m_s3"] == pytest.approx(0.84375, rel=1e-12)
    model = json.loads(_saved(tmp_path, capsys, "--target", "model", name="m.json").read_text())
    # Table 2: the model's 2.51 - 0.31 m, 3.53 m/s, 25.4 m/s²
    assert model["planned_for"]["target"] == "model"
    assert model["planned_for"]["travel_m"] == pytest.approx(2.2, rel=1e-15)
    assert model["planned_for"]["max_acceleration_m_s2"] == 25.4


@pytest.mark.parametrize(
    "command",
    [
        ["simulate"],
        ["servo-table", "--target", "prototype", "-o", "table.csv"],
        ["tension"],
        ["profile"],
    ],
)
def test_paper_quintic_refused_for_another_travel(tmp_path, capsys, monkeypatch, command):
    _saved(tmp_path, capsys)
    monkeypatch.chdir(tmp_path)  # a short path: the message shortens a long value
    assert main([*command, "--config", TOWER, "--kind", "p.json"]) == 2
    captured = capsys.readouterr()
    lines = _errors(captured.err)
    assert len(lines) == 1 and lines[0].startswith("hoistcable: error: --kind = 'p.json'")
    assert "578 m" in lines[0] and "150 m" in lines[0]  # expected, and what the file says
    assert captured.out == "" and not (tmp_path / "table.csv").exists()


def test_profile_of_the_other_target_is_refused(tmp_path, capsys, monkeypatch):
    _saved(tmp_path, capsys, "--target", "model")
    monkeypatch.chdir(tmp_path)  # a short path: the message shortens a long value
    assert main(["simulate", "--kind", "p.json", "--target", "prototype"]) == 2
    lines = _errors(capsys.readouterr().err)
    assert len(lines) == 1 and lines[0].startswith("hoistcable: error: --kind = 'p.json'")
    assert "must be a profile of the prototype" in lines[0] and "the model" in lines[0]


def test_file_without_planned_for_is_taken_with_one_warning(tmp_path, capsys):
    path = _rewrite(_saved(tmp_path, capsys), lambda d: d.pop("planned_for"))
    assert main(["profile", "--kind", str(path), "--json"]) == 0
    captured = capsys.readouterr()
    assert json.loads(captured.out)["travel_m"] == 150.0
    lines = _errors(captured.err)
    assert len(lines) == 1 and lines[0].startswith(f"hoistcable: warning: --kind {path}")
    for unchecked in ("planned_for", "prototype", "150 m travel", "jerk limit"):
        assert unchecked in lines[0]
    # what can be checked still is: its end against the tower's 578 m
    assert main(["profile", "--config", TOWER, "--kind", str(path)]) == 2
    lines = _errors(capsys.readouterr().err)
    assert len(lines) == 1 and "--kind" in lines[0] and "travels 150 m" in lines[0]


def test_python_callers_get_a_warning(tmp_path, case):
    path = named_profile(case).save(tmp_path / "p.json")
    _rewrite(path, lambda d: d.pop("planned_for"))
    with pytest.warns(ProfileFileWarning, match="planned_for"):
        named_profile(case, str(path))


@pytest.mark.parametrize(
    ("relative", "accepted"),
    [(0.1 * TRAVEL_RTOL, True), (10 * TRAVEL_RTOL, False)],
)
def test_recorded_travel_tolerance(tmp_path, case, relative, accepted):
    path = named_profile(case).save(tmp_path / "p.json")

    def shift(data):
        data["planned_for"]["travel_m"] *= 1 + relative

    _rewrite(path, shift)
    if accepted:
        assert named_profile(case, str(path)).planned_for.travel_m != 150.0
    else:
        with pytest.raises(ParameterError, match=r"planned_for\.travel_m") as info:
            named_profile(case, str(path), key="--kind")
        assert info.value.key == "--kind"


@pytest.mark.parametrize(("factor", "accepted"), [(1 + 0.8 * LIMIT_RTOL, True), (1.5, False)])
def test_peak_jerk_against_the_recorded_limit(tmp_path, capsys, case, factor, accepted):
    # the quintic's peak jerk over a recorded limit lowered by ``factor``: within the 0.5 %
    # leeway of the limits it loads, beyond it it is refused
    path = named_profile(case).save(tmp_path / "p.json")
    jerk = named_profile(case).peak_jerk_m_s3

    def lower(data):
        data["planned_for"]["max_jerk_m_s3"] = jerk / factor

    _rewrite(path, lower)
    status = main(["profile", "--kind", str(path)])
    lines = _errors(capsys.readouterr().err)
    if accepted:
        assert status == 0 and lines == []
    else:
        assert status == 2 and len(lines) == 1 and "--kind" in lines[0]
        assert "planned_for.max_jerk_m_s3" in lines[0]


def test_peaks_beyond_the_targets_limits_name_kind(tmp_path, capsys):
    # the paper's quintic for a case whose prototype allows 4 m/s: same travel and target,
    # its 5 m/s beyond the limit by more than the 0.5 % leeway
    path = _saved(tmp_path, capsys)
    case = tmp_path / "slow.toml"
    case.write_text('base = "paper"\n[prototype.elevator]\nmax_velocity_m_s = 4.0\n')
    assert main(["simulate", "--config", str(case), "--kind", str(path)]) == 2
    lines = _errors(capsys.readouterr().err)
    assert len(lines) == 1 and lines[0].startswith(f"hoistcable: error: --kind {path}: peak")
    assert "max_velocity_m_s = 4" in lines[0]


@pytest.mark.parametrize(
    ("field", "value", "allowed"),
    [
        ("target", "elevator", "must be one of prototype, model"),
        ("travel_m", "150", "must be a number"),
        ("max_velocity_m_s", -5.0, "must be a finite number > 0"),
    ],
)
def test_bad_planned_for_fields(tmp_path, capsys, field, value, allowed):
    path = _saved(tmp_path, capsys)
    _rewrite(path, lambda d: d["planned_for"].__setitem__(field, value))
    assert main(["profile", "--kind", str(path)]) == 2
    lines = _errors(capsys.readouterr().err)
    assert len(lines) == 1 and f"planned_for.{field}" in lines[0] and allowed in lines[0]


def test_the_reports_model_profiles_load_for_the_model(tmp_path, case):
    # the report saves the model's profiles of its prototype profiles (Table 6's scaling);
    # read back for the model they load without a warning (warnings are errors here)
    study = Study(case)
    prototype = quintic_for(case.prototype.elevator)
    v, a = prototype.peak_velocity_m_s, prototype.peak_acceleration_m_s2
    for profile in (prototype, plan_ruckig(prototype.travel_m, v, a, 1.5)):
        model = study.model_profile(profile)
        path = model.save(tmp_path / "m.json", force=True)
        assert json.loads(path.read_text())["planned_for"]["target"] == "model"
        loaded = named_profile(case, str(path), "model")
        # JSON keeps every float (shortest repr round trip): the same flight time
        assert loaded.duration_s == pytest.approx(model.duration_s, rel=1e-15)
    with pytest.raises(ParameterError, match="must be a profile of the prototype"):
        named_profile(case, str(path), "prototype")


def test_optimize_and_structured_write_planned_for(tmp_path, capsys):
    for extra in ([], ["--structured", "--max-jerk", "1.5"]):
        out = tmp_path / "opt.json"
        args = ["optimize", "--basis", "clamped", "--modes", "4", "--check-modes", "8"]
        assert main([*args, *extra, "--json", "-o", str(out), "--force"]) == 0
        capsys.readouterr()
        planned = json.loads(out.read_text())["planned_for"]
        assert planned["target"] == "prototype" and planned["travel_m"] == 150.0
        # the jerk limit of the NLP: the quintic's peak jerk by default, else --max-jerk
        expected = 1.5 if extra else 0.84375
        assert planned["max_jerk_m_s3"] == pytest.approx(expected, rel=1e-12)
        assert main(["profile", "--kind", str(out)]) == 0
        assert _errors(capsys.readouterr().err) == []
