"""The CLI commands of the foundation: design and reproduce."""

import argparse
import json

import numpy as np
import pytest

from hoistcable.analysis.cli.commands import main
from hoistcable.symbolic import paper_case


def test_design_json(capsys):
    assert main(["design", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["unmatched"] == ["Pi7", "Pi8", "Pi9"]
    # Eq. (14) with Table 2's v_maxm: 144 N (printed to 3 digits).
    assert abs(data["practical_design"]["nominal_tension_N"] - 144) < 0.5


def test_design_text(capsys):
    assert main(["design"]) == 0
    out = capsys.readouterr().out
    assert "Pi7" in out and "fully scaled" in out


def test_reproduce_formats(capsys):
    assert main(["reproduce", "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)
    assert any(r["quantity"].startswith("Π7p") for r in rows)
    assert all(r["paper_case"] for r in rows)  # no --config: the paper's case
    assert main(["reproduce", "--markdown"]) == 0
    assert capsys.readouterr().out.startswith("| source |")
    assert main(["reproduce"]) == 0
    assert "printed values reproduced" in capsys.readouterr().out


def test_profile_text_and_json(capsys, tmp_path):
    assert main(["profile"]) == 0
    out = capsys.readouterr().out
    assert "150 m in 38 s" in out and "0.84375" in out
    assert main(["profile", "--target", "model", "--variant", "table6", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert abs(data["position_coefficients"][0][4] - 8277) < 0.5  # Table 6, C4 of region 1


def test_profile_compare_ruckig_never_slower(capsys):
    assert main(["profile", "--compare", "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)
    quintic = rows[0]["flight_time_s"]
    assert rows[0]["flight_time_s"] == 38.0
    assert all(r["flight_time_s"] <= quintic for r in rows[1:])
    assert not any(r["slower_than_quintic"] for r in rows)


def test_profile_saved_and_fed_back(capsys, tmp_path):
    path = tmp_path / "p.json"
    plot = tmp_path / "p.png"
    assert main(["profile", "--kind", "ruckig", "-o", str(path), "--plot", str(plot)]) == 0
    assert plot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    capsys.readouterr()
    out = tmp_path / "servo.csv"
    assert main(["servo-table", "--kind", str(path), "--target", "prototype", "-o", str(out)]) == 0
    assert "the longest csv cycle within the bound" in capsys.readouterr().out
    header = out.read_text().splitlines()[0]
    assert header == (
        "time_s,position_m,velocity_m_s,acceleration_m_s2,jerk_m_s3,motor_angle_rad,"
        "motor_speed_rpm,motor_position_counts"
    )
    assert main(["servo-table", "--kind", str(path), "--target", "prototype", "-o", str(out)]) == 2
    assert "--force" in capsys.readouterr().err


def test_servo_table_bad_cycle_is_one_line(capsys, tmp_path):
    code = main(["servo-table", "--cycle", "0.1", "-o", str(tmp_path / "x.csv")])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and "--cycle = 0.1" in err[0]
    assert not (tmp_path / "x.csv").exists()


def test_tension_json_and_plot(capsys, tmp_path):
    plot = tmp_path / "fig3.png"
    assert (
        main(["tension", "--target", "model", "--json", "--mu", "0.12", "--plot", str(plot)]) == 0
    )
    captured = capsys.readouterr()
    data = json.loads(captured.out)
    assert data["figures"]["top_of_car_constant_velocity_start_N"] == 144.0
    assert data["warnings"] and plot.read_bytes()[:4] == b"\x89PNG"


def test_simulate_csv_and_json(capsys, tmp_path):
    out = tmp_path / "sim.csv"
    assert (
        main(
            [
                "simulate",
                "--target",
                "model",
                "--basis",
                "clamped",
                "--modes",
                "6",
                "--intervals",
                "50",
                "-o",
                str(out),
                "--json",
            ]
        )
        == 0
    )
    data = json.loads(capsys.readouterr().out)
    assert data["energy_end_J"] > data["energy_start_J"] > 0
    header = out.read_text().splitlines()[0].split(",")
    assert header[:5] == [
        "time_s",
        "length_m",
        "particle_displacement_m",
        "particle_velocity_m_s",
        "particle_local_velocity_m_s",
    ]
    assert "energy_J" in header
    assert len(out.read_text().splitlines()) == 52


def test_frequencies_json(capsys):
    assert main(["frequencies", "--target", "model", "--length", "0.3", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert abs(data["string_Hz"][0] - 101.0) < 0.05  # Table 8 at l = 0.30 m
    assert abs(data["fixed_beam_Hz"][0] - 108.1) < 0.1


def test_compare_json_has_the_energy_error(capsys, tmp_path):
    plot = tmp_path / "fig6.png"
    assert (
        main(
            [
                *("compare", "--basis", "clamped", "--modes", "6", "--intervals", "100"),
                *("--json", "--plot", str(plot)),
            ]
        )
        == 0
    )
    data = json.loads(capsys.readouterr().out)
    assert 5 < data["energy_error_percent"] < 20
    assert plot.read_bytes()[:4] == b"\x89PNG"


def test_convergence_small(capsys):
    args = ["convergence", "--basis", "clamped", "--modes", "4,8", "--intervals", "50"]
    assert main([*args, "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["reference_modes"] == 8 and len(data["rows"]) == 2


def test_simulate_defaults_to_the_converged_basis(capsys):
    # outside the paper's reproduction the layered basis is the default, integrated in its
    # lowest frozen modes (at most half the parent's: 6 of 12 here; 20 of the default
    # parent's 40) by CVODES under error control; the default parent is
    # symbolic.bases.REDUCED_PARENT_MODES, and the Gauss method on the model itself takes
    # the n at which the paper's trip converges to 1 % in displacement (DEFAULT_MODES)
    from hoistcable.analysis.cli.arguments import resolve_modes
    from hoistcable.symbolic.cable import CableModel
    from hoistcable.symbolic.reduced import default_reduced_modes

    for method, n in ((None, 40), ("reduced", 40), ("magnus", 40), ("gauss", 22)):
        args = argparse.Namespace(command="simulate", basis="layered", modes=None, method=method)
        resolve_modes(args)
        assert args.modes == n, method
    assert default_reduced_modes(CableModel(paper_case().prototype, 40, "layered")) == 20
    assert main(["simulate", "--modes", "12", "--intervals", "20", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert (data["basis"], data["modes"], data["reduced_modes"]) == ("layered", 12, 6)
    assert data["stats"]["method"] == "reduced" and data["stats"]["error_control"] is True
    assert data["energy_end_J"] > 0
    assert main(["simulate", "--intervals", "20", "--method", "gauss", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert (data["modes"], data["reduced_modes"], data["stats"]["method"]) == (22, None, "gauss")
    assert data["stats"]["error_control"] is False


def test_bad_modes_is_one_line(capsys):
    assert main(["simulate", "--modes", "0"]) == 2
    assert "modes = 0" in capsys.readouterr().err


def test_bad_tolerance_is_one_line(capsys):
    assert main(["simulate", "--rtol", "0"]) == 2
    err = capsys.readouterr().err
    errors = [x for x in err.splitlines() if x.startswith("hoistcable: error")]
    assert errors == ["hoistcable: error: --rtol = 0.0: must be a number in [1e-14, 0.1]"]
    assert "Traceback" not in err


def test_simulate_backends_agree(capsys):
    # The same ODE through the compiled kernel and CasADi's VM: at rtol 1e-10 the energies
    # agree to about the tolerance (1e-8 allows 100x).
    energies = {}
    for backend in ("native", "mx"):
        args = ["simulate", "--target", "model", "--basis", "clamped", "--modes", "5"]
        args += ["--intervals", "20"]
        assert main([*args, "--rtol", "1e-10", "--backend", backend, "--json"]) == 0
        data = json.loads(capsys.readouterr().out)
        assert data["backend"] == backend
        energies[backend] = data["energy_end_J"]
    assert abs(energies["native"] / energies["mx"] - 1) < 1e-8


def test_optimize_json_and_profile_file(capsys, tmp_path):
    out = tmp_path / "opt.json"
    assert (
        main(
            [
                "optimize",
                "--basis",
                "clamped",
                "--modes",
                "4",
                "--intervals",
                "40",
                "--check-modes",
                "8",
                "--json",
                "-o",
                str(out),
            ]
        )
        == 0
    )
    data = json.loads(capsys.readouterr().out)
    assert data["success"] and data["status"] == "Solve_Succeeded"
    assert data["check"]["within_limits"] and data["check"]["check_modes"] == 8
    assert out.exists()
    # the saved optimum is a profile like any other: the servo table takes it
    table = tmp_path / "servo.csv"
    assert main(["servo-table", "--kind", str(out), "--target", "prototype", "-o", str(table)]) == 0


def test_optimize_failure_is_status_3_not_bad_input(capsys):
    # 20 jerk steps of 1.9 s cannot make the trip in 38 s: IPOPT finds it infeasible, which
    # is no fault of the input's (status 2) but a solve that did not converge (status 3)
    args = ["optimize", "--basis", "clamped", "--modes", "4", "--intervals", "20", "--json"]
    assert main(args) == 3
    out, err = capsys.readouterr()
    data = json.loads(out)
    assert data["success"] is False and data["status"] == "Infeasible_Problem_Detected"
    assert "IPOPT did not solve" in data["message"] and "too coarse" in data["message"]
    assert err == ""  # --json: nothing but the JSON, on stdout


def test_reproduce_without_the_models_tables_is_one_line(tmp_path, capsys):
    # a case of its own without [model.drive] and [model.band]: the paper's rows that need
    # them say which table is missing instead of failing inside
    lines = []
    for target, values in (
        (
            "prototype",
            "initial_length_m = 171.0\nfinal_length_m = 21.0\ncar_mass_kg = 756.0\n"
            "nominal_tension_N = 7414.0\nlinear_density_kg_m = 1.005\nmax_velocity_m_s = 5.0\n"
            "max_acceleration_m_s2 = 0.75\nbending_stiffness_N_m2 = 1.39\n",
        ),
        (
            "model",
            "initial_length_m = 2.51\nfinal_length_m = 0.31\ncar_mass_kg = 1.17\n"
            "nominal_tension_N = 144.0\nlinear_density_kg_m = 0.0392\nmax_velocity_m_s = 3.53\n"
            "max_acceleration_m_s2 = 25.4\nbending_stiffness_N_m2 = 0.012\ngravity_sign = -1\n",
        ),
    ):
        offset = 14.18 if target == "prototype" else 0.21
        amplitude = 0.068 if target == "prototype" else 0.001
        lines += [f"[{target}.elevator]", values, f"[{target}.disturbance]"]
        lines += [f"amplitude_m = {amplitude}\nparticle_offset_m = {offset}\n"]
    path = tmp_path / "own.toml"
    path.write_text("\n".join(lines))
    assert main(["reproduce", "--config", str(path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("hoistcable: error: model.")
    assert "table" in err[0]


# -- defaults that work, messages that name what was given ---------------------------------
def _read_back_error(fmt, raw, profile, drive):
    """The largest distance [counts] between what the drive runs through the written table
    (its bytes read by the format's rules, tests/test_drive_formats.py) and the profile,
    and the table's cycle [s]."""
    from tests.test_drive_formats import (
        cpm,
        read_commented_csv,
        read_galil,
        reader_error,
        solve_segment,
    )

    scale = cpm(drive)
    if fmt == "galil":  # cubic through each segment's end positions and velocities
        entries, _, _ = read_galil(raw)
        segments = entries[:-1]
        samples = np.array([s[2] for s in segments])
        t = np.concatenate(([0.0], np.cumsum(samples) / 1024)) + profile.start_time_s
        p = np.concatenate(([0], np.cumsum([s[0] for s in segments])))
        v = [0] + [s[1] for s in segments]
        pieces = [
            solve_segment(t[k + 1] - t[k], p[k], p[k + 1], v[k], v[k + 1])
            for k in range(len(segments))
        ]
    elif fmt == "csp":  # the drive's default linear interpolation between target positions
        _, cols = read_commented_csv(raw)
        t = np.array(cols["time_s"], dtype=float)
        p = np.array(cols["target_position_0x607A_counts"], dtype=float)
        pieces = [solve_segment(t[k + 1] - t[k], p[k], p[k + 1]) for k in range(t.size - 1)]
    else:  # XYVA: the quintic through neighbouring points' p, v, a
        _, cols = read_commented_csv(raw)
        t = np.array(cols["master_time_s"], dtype=float)
        p, v, a = (
            np.array(cols[f"slave_{n}"], dtype=float)
            for n in ("position_counts", "velocity_counts_s", "acceleration_counts_s2")
        )
        pieces = [
            solve_segment(t[k + 1] - t[k], p[k], p[k + 1], v[k], v[k + 1], a[k], a[k + 1])
            for k in range(t.size - 1)
        ]
    return reader_error(t[:-1], t[1:], pieces, profile, scale), float(t[1] - t[0])


@pytest.mark.parametrize("fmt", ["galil", "csp", "cam-points"])
def test_servo_table_default_cycle_meets_the_bound(tmp_path, capsys, case, fmt):
    # the model's table without --cycle: each of these formats' own default cycle misses
    # the 1-count bound there, the one picked meets it, read back independently
    import re

    from hoistcable.planning.catalog import named_profile

    out = tmp_path / f"model.{fmt}"
    assert main(["servo-table", "--format", fmt, "-o", str(out)]) == 0
    said = capsys.readouterr().out
    assert f"(the longest {fmt} cycle within the bound; --cycle S sets one)" in said
    cycle = float(re.search(r"rows every (\S+) s", said).group(1))
    profile = named_profile(case, "quintic", "model")
    error, spacing = _read_back_error(fmt, out.read_bytes(), profile, case.model.drive)
    assert error <= 1.0
    assert spacing == pytest.approx(cycle, rel=1e-5)  # the cycle said, printed to 6 digits


def test_servo_table_without_a_cycle_meeting_the_bound_names_the_bound(tmp_path, capsys):
    out = tmp_path / "t.csv"
    assert main(["servo-table", "--format", "csp", "--bound-counts", "1e-3", "-o", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("hoistcable: error: --bound-counts = 0.001: ")
    assert "cycle_s" not in err[0] and not out.exists()


def test_acceleration_phase_reaches_optimize_profile(monkeypatch, capsys):
    from hoistcable.planning import optimal
    from hoistcable.symbolic.errors import HoistcableError

    seen = []

    def recorded(system, **settings):
        seen.append(settings["comfort"])
        raise HoistcableError("stopped after the call")

    monkeypatch.setattr(optimal, "optimize_profile", recorded)
    assert main(["optimize", "--acceleration-phase", "7.5", "--json"]) == 2
    assert main(["optimize", "--json"]) == 2
    capsys.readouterr()
    assert seen[0].acceleration_phase_s == 7.5
    assert seen[1].acceleration_phase_s == optimal.COMFORT.acceleration_phase_s  # None: t3
    assert main(["optimize", "--acceleration-phase", "0"]) == 2
    assert "--acceleration-phase = 0.0" in capsys.readouterr().err


@pytest.mark.parametrize(
    ("basis", "named", "not_named"),
    [
        ("layered", "CVODES (Adams) on the reduced model", "Gauss"),
        ("clamped", "CVODES (Adams)", "reduced model"),
    ],
)
def test_simulate_names_the_integrator_that_ran(capsys, basis, named, not_named):
    # without --method: CVODES on the reduced model for the layered basis, CVODES's Adams
    # method on the model itself for the clamped
    args = ["simulate", "--target", "model", "--basis", basis, "--modes", "6", "--intervals", "10"]
    assert main(args) == 0
    out = capsys.readouterr().out
    assert named in out and not_named not in out


def test_simulation_message_names_the_integrator(case):
    from hoistcable.planning.catalog import named_profile
    from hoistcable.planning.motion import car_motion
    from hoistcable.symbolic.simulation import simulate

    profile = named_profile(case, "quintic", "model")
    motion = car_motion(profile, case.model.elevator.initial_length_m)
    for method, name in (("gauss", "the Gauss method"), ("bdf", "CVODES (BDF)")):
        result = simulate(
            case.model, motion, profile.end_time_s, modes=4, intervals=10, method=method
        )
        assert result.message == f"{name} reached the end of the grid"
        assert result.stats["method"] == method


def test_profile_compare_plot(tmp_path, capsys):
    plot = tmp_path / "compare.png"
    assert main(["profile", "--compare", "--plot", str(plot)]) == 0
    assert "ruckig" in capsys.readouterr().out
    written = plot.read_bytes()
    assert written[:8] == b"\x89PNG\r\n\x1a\n"
    assert main(["profile", "--compare", "--plot", str(plot)]) == 2  # no overwrite
    assert "--force" in capsys.readouterr().err and plot.read_bytes() == written
    assert main(["profile", "--compare", "--plot", str(plot), "--force"]) == 0
    capsys.readouterr()
    json_out = tmp_path / "p.json"
    assert main(["profile", "--compare", "-o", str(json_out)]) == 2
    assert "--output" in capsys.readouterr().err and not json_out.exists()


@pytest.mark.parametrize(
    ("argv", "option"),
    [
        (["sway", "--modes", "0"], "--modes"),
        (["sway", "--modes", "2"], "--modes"),  # fewer than the map's 3 rope modes
        (["sway", "--frequencies", "30"], "--frequencies"),
        (["sway", "--damping", "-1"], "--damping"),
        (["sway", "--building-period", "0"], "--building-period"),
        (["sway", "--top-amplitude", "-1"], "--top-amplitude"),
        (["sway", "--random", "-1"], "--random"),
        (["sway", "--no-optimal"], "--no-optimal"),
        (["servo-table", "--format", "galil", "--sample-s", "0", "-o", "x"], "--sample-s"),
        (["servo-table", "--sample-s", "0.002", "-o", "x"], "--sample-s"),
        (["servo-table", "--interpolation", "cubic", "-o", "x"], "--interpolation"),
        (["servo-table", "--bound-counts", "0", "-o", "x"], "--bound-counts"),
        (["servo-table", "--format", "csp", "--cycle", "0.003", "-o", "x"], "--cycle"),
        (["profile", "--kind", "spline"], "--kind"),
        (["profile", "--kind", "ruckig", "--jerk", "1e5"], "--jerk"),
        (["profile", "--jerk", "1"], "--jerk"),  # a quintic has no jerk limit to set
        (["profile", "--compare", "--kind", "ruckig"], "--kind"),
        (["simulate", "--modes", "4"], "--modes"),  # the layered basis needs 6
        (["simulate", "--basis", "sine", "--intervals", "10"], "--basis"),  # EI > 0
    ],
)
def test_messages_name_the_option_given(tmp_path, capsys, monkeypatch, argv, option):
    # the one line names the option the user gave, first, with its value
    monkeypatch.chdir(tmp_path)
    assert main(argv) == 2
    err = [e for e in capsys.readouterr().err.strip().splitlines() if "simulating" not in e]
    assert len(err) == 1 and err[0].startswith(f"hoistcable: error: {option} = "), err
    assert not (tmp_path / "x").exists()


def test_simulate_json_says_the_reduction_and_the_error_control(capsys):
    # the reduced method keeps simulate --json's keys and adds reduced_modes and whether the
    # integrator controlled its error; its arrival energy is the full Gauss run's to within
    # the energy the 8 kept modes leave out of the start and the trip's coupling to the
    # others: measured 5.0e-3 left out, 8.6e-3 apart at arrival; 2e-2 allows twice that
    args = ["simulate", "--target", "model", "--basis", "layered", "--modes", "16"]
    args += ["--intervals", "20", "--json"]
    assert main([*args, "--method", "reduced", "--reduced-modes", "8"]) == 0
    reduced = json.loads(capsys.readouterr().out)
    assert main([*args, "--method", "gauss"]) == 0
    full = json.loads(capsys.readouterr().out)
    assert set(full) <= set(reduced)
    assert (reduced["reduced_modes"], reduced["stats"]["method"]) == (8, "reduced")
    assert reduced["stats"]["error_control"] is True
    assert full["stats"]["error_control"] is False
    assert full["reduced_modes"] is None
    left_out = reduced["stats"]["initial_energy_left_out"]
    assert 0 < left_out < 2e-2
    assert abs(reduced["energy_end_J"] / full["energy_end_J"] - 1) < 2e-2
