"""Derived quantities that are checked, not only inputs (a cable in compression, a slack band
loop, a profile file the car cannot follow), the Python API's argument checks, and the
agreement of the CLI's choices with the library's registries."""

import dataclasses
import io
import json
from contextlib import redirect_stderr, redirect_stdout

import numpy as np
import pytest

from hoistcable.analysis.cli.arguments import MAX_MODES
from hoistcable.analysis.cli.commands import _parser, main
from hoistcable.analysis.studies.comparison import compare_model_with_prototype
from hoistcable.analysis.studies.frequency_table import frequency_table
from hoistcable.analysis.studies.tension_study import tension_study
from hoistcable.planning.catalog import KINDS, TARGETS, named_profile
from hoistcable.planning.feasibility import check_profile_fits
from hoistcable.planning.motion import car_motion
from hoistcable.planning.optimal import OBJECTIVES
from hoistcable.planning.profile import PiecewiseProfile
from hoistcable.planning.scaled import MODEL_VARIANTS
from hoistcable.planning.servo import INT32_MAX, servo_table
from hoistcable.symbolic.errors import ParameterError
from hoistcable.symbolic.scaling import Similarity
from hoistcable.symbolic.strict_json import dumps


def run(argv):
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        status = main([str(a) for a in argv])
    return status, out.getvalue(), err.getvalue()


def with_elevator(system, **changes):
    return dataclasses.replace(system, elevator=dataclasses.replace(system.elevator, **changes))


# -- derived quantities ------------------------------------------------------------------


def test_cable_in_compression_names_the_tension_and_its_bound(case):
    # Eq. (19): T0a = T0 + m_e a at the car, lowest at the peak deceleration -a_max; the
    # sheave end adds ρ (g + a) l > 0. So T0 must exceed m_e a_max = 756 x 0.75 = 567 N.
    e = case.prototype.elevator
    weak = dataclasses.replace(case, prototype=with_elevator(case.prototype, nominal_tension_N=1.0))
    with pytest.raises(ParameterError) as info:
        named_profile(weak, "quintic", "prototype")
    assert info.value.key == "prototype.elevator.nominal_tension_N"
    assert f"must be > {e.car_mass_kg * e.max_acceleration_m_s2:.6g} N" in str(info.value)


def test_cli_tension_refuses_compression(tmp_path):
    config = tmp_path / "weak.toml"
    config.write_text('base = "paper"\n[prototype.elevator]\nnominal_tension_N = 1.0\n')
    status, out, err = run(["tension", "--config", config])
    assert status == 2 and out == "" and "prototype.elevator.nominal_tension_N = 1.0" in err


def test_slack_band_loop_names_the_friction(case):
    loop = dataclasses.replace(case.model.band_loop, car_friction_N=1e6)
    with pytest.raises(ParameterError, match="total elongation > 0") as info:
        tension_study(dataclasses.replace(case.model, band_loop=loop), named_profile(case))
    assert info.value.key == "model.band_loop.car_friction_N"


def _save(tmp_path, breakpoints, coefficients):
    path = tmp_path / "p.json"
    path.write_text(
        json.dumps(
            {
                "format": "hoistcable.profile/1",
                "breakpoints_s": breakpoints,
                "position_coefficients": coefficients,
            }
        )
    )
    return path


def test_velocity_jump_is_refused_at_its_breakpoint(tmp_path, case):
    # a file that is at rest, then at 5 m/s at once, over the 150 m
    path = _save(tmp_path, [0.0, 1.0, 31.0], [[0.0, 0.0], [0.0, 5.0]])
    with pytest.raises(ParameterError) as info:
        named_profile(case, str(path), "prototype")
    assert info.value.key == f"{path}: velocity jump at breakpoints_s[1] = 1 s"
    assert info.value.value == 5.0


def test_not_at_rest_at_the_end(tmp_path, case):
    path = _save(tmp_path, [0.0, 30.0], [[0.0, 5.0]])  # 150 m at constant 5 m/s
    with pytest.raises(ParameterError, match="velocity at the start"):
        named_profile(case, str(path), "prototype")


def test_small_jumps_within_the_tolerance_pass(case):
    # a saved quintic, its position coefficients perturbed by 1e-12 relative: continuous
    # to the 1e-9 of the check, within the travel up to the same rounding
    profile = named_profile(case)
    c = profile.coefficients * (1 + 1e-12 * np.sign(profile.coefficients))
    check_profile_fits(case.prototype, PiecewiseProfile(profile.breakpoints_s, c))


def test_profile_beyond_travel_or_limits(case):
    profile = named_profile(case)
    longer = PiecewiseProfile(profile.breakpoints_s, 1.01 * profile.coefficients)
    with pytest.raises(ParameterError, match=r"must stay in \[0, 150\] m"):
        check_profile_fits(case.prototype, longer)
    faster = with_elevator(case.prototype, max_velocity_m_s=4.0)
    with pytest.raises(ParameterError, match="max_velocity_m_s = 4 m/s"):
        check_profile_fits(faster, profile)


def test_motor_counts_beyond_int32(case):
    drive = dataclasses.replace(case.prototype.drive, counts_per_revolution=2**30)
    # 150 m on a 0.8 m sheave is 59.7 turns: 6.4e10 counts at 2^30 a turn
    with pytest.raises(ParameterError, match=f"<= {INT32_MAX}") as info:
        servo_table(named_profile(case), drive)
    assert info.value.key == "motor_position_counts"


def test_strict_json_has_null_and_reason(capsys):
    assert main(["profile", "--beta", "0", "--json"]) == 0
    text = capsys.readouterr().out
    data = json.loads(text, parse_constant=lambda c: pytest.fail(f"{c} in the JSON"))
    assert data["metrics"]["peak_jerk_m_s3"] is None
    assert "acceleration jumps" in data["metrics"]["peak_jerk_m_s3_reason"]
    assert dumps({"x": [1.0, float("nan")]}) == (
        '{"x": [1.0, null], "x_reason": "null entries are not finite numbers"}'
    )


# -- Python API ----------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("call", "key"),
    [
        (lambda c: named_profile(c.prototype), "case"),
        (lambda c: named_profile(c, 42), "kind"),
        (lambda c: named_profile(c, beta=0.7), "beta"),
        (lambda c: named_profile(c, "ruckig", max_jerk_m_s3="1.5"), "max_jerk_m_s3"),
        (lambda c: car_motion(named_profile(c), "171"), "initial_length_m"),
        (lambda c: car_motion(named_profile(c), 100.0), "initial_length_m"),
        (lambda c: car_motion(c, 171.0), "profile"),
        (lambda c: servo_table(named_profile(c), c.prototype), "drive"),
        (lambda c: Similarity.between(c, c.model), "prototype"),
        (lambda c: frequency_table(c, modes=5), "system"),
        (lambda c: frequency_table(c.model, length_m=-1.0), "length_m"),
        (lambda c: compare_model_with_prototype(c.prototype), "case"),
        (lambda c: compare_model_with_prototype(c, modes=2.5), "modes"),
        (lambda c: tension_study(c, named_profile(c)), "system"),
    ],
)
def test_api_names_the_argument(case, call, key):
    with pytest.raises(ParameterError) as info:
        call(case)
    assert info.value.key == key and "must" in str(info.value)


# -- CLI and library agree ---------------------------------------------------------------


def _choices(command, option):
    sub = next(a for a in _parser()._actions if a.dest == "command").choices[command]
    return next(a for a in sub._actions if option in a.option_strings).choices


@pytest.mark.parametrize(
    ("command", "option", "registry"),
    [
        ("optimize", "--objective", OBJECTIVES),
        ("profile", "--target", TARGETS),
        ("simulate", "--target", TARGETS),
        ("profile", "--variant", MODEL_VARIANTS),
        ("servo-table", "--variant", MODEL_VARIANTS),
    ],
)
def test_every_registered_name_is_reachable(command, option, registry):
    assert tuple(_choices(command, option)) == tuple(registry)
    required = ["-o", "x"] if command == "servo-table" else []
    for name in registry:
        args = _parser().parse_args([command, option, name, *required])
        assert getattr(args, option.lstrip("-")) == name


@pytest.mark.parametrize("kind", KINDS)
def test_every_profile_kind_runs(kind):
    status, out, _ = run(["profile", "--kind", kind, "--json"])
    assert status == 0 and json.loads(out)["kind"] == kind


def test_modes_bound_is_the_same_everywhere():
    for command in ("simulate", "compare", "export", "optimize", "tradeoff"):
        argv = [command, "--modes", str(MAX_MODES + 1)] + (
            ["-o", "x"] if command == "export" else []
        )
        status, _, err = run(argv)
        assert status == 2 and f"[1, {MAX_MODES}]" in err and "trial functions" in err


@pytest.mark.parametrize("target", TARGETS)
@pytest.mark.parametrize("variant", MODEL_VARIANTS)
@pytest.mark.parametrize("kind", KINDS)
def test_every_saved_profile_loads_again(tmp_path, case, target, variant, kind):
    # what `profile -o` writes, `--kind FILE.json` must take for the same target
    path = named_profile(case, kind, target, variant=variant).save(tmp_path / "p.json")
    loaded = named_profile(case, str(path), target)
    # JSON keeps every float exactly (shortest repr round trip): the same flight time
    assert loaded.duration_s == pytest.approx(
        named_profile(case, kind, target, variant=variant).duration_s, rel=1e-15
    )
