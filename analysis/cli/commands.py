"""The ``hoistcable`` command line."""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import os
import sys
from collections.abc import Callable, Iterator, Mapping, Sequence
from fractions import Fraction
from typing import TYPE_CHECKING

from hoistcable import __version__
from hoistcable.analysis.cli import arguments as types
from hoistcable.planning.catalog import KINDS, TARGETS
from hoistcable.planning.optimal import OBJECTIVES, OptimizationError
from hoistcable.planning.scaled import MODEL_VARIANTS
from hoistcable.symbolic import strict_json as json  # every --json is strict: no NaN, no Infinity
from hoistcable.symbolic.bases import BASES, CONVERGENCE_MODES, OPTIMAL_MODES
from hoistcable.symbolic.bases import DEFAULT_MODES as BASIS_MODES
from hoistcable.symbolic.config import load_case
from hoistcable.symbolic.errors import HoistcableError, ParameterError
from hoistcable.symbolic.files import check_writable, write_text_atomic
from hoistcable.symbolic.integrators import METHODS, RIGHT_HAND_SIDES, method_for
from hoistcable.symbolic.reduced import DEFAULT_REDUCED_MODES, EXPORT_REDUCED_MODES

if TYPE_CHECKING:
    from hoistcable.planning.profile import PiecewiseProfile
    from hoistcable.symbolic.parameters import Case

__all__ = ["main"]


def _cmd_design(args: argparse.Namespace) -> int:
    from hoistcable.analysis.design.summary import (
        design_summary,
        format_design,
        format_optimization,
        optimization_summary,
    )

    if args.workers is not None and args.scheduler is not None:
        raise ParameterError(
            "--workers", args.workers, "sizes the embedded cluster; not with --scheduler"
        )
    if not args.optimize:
        for option, value, default in (
            ("--objective", args.objective, "epsilon"),
            ("--profile", args.profile, None),
        ):
            if value != default:
                raise ParameterError(option, value, "is an option of --optimize")
    if args.profile is not None and args.objective != "gain":
        raise ParameterError("--profile", args.profile, "is the profile of --objective gain")
    case = load_case(args.config)
    lab = case.lab
    profile = None
    if args.profile is not None:
        from hoistcable.planning.catalog import named_profile

        profile = named_profile(case, args.profile, "prototype", key="--profile", warn=_warn)
    summary = design_summary(case, lab)
    if args.optimize:
        summary.update(
            optimization_summary(
                case,
                lab,
                objective=args.objective,
                profile=profile,
                modes=args.modes,
                basis=args.basis,
                max_simulations=args.max_simulations,
                speed_samples=args.speed_samples,
                workers=args.workers,
                scheduler=args.scheduler,
                progress=None if args.json else _progress,
            )
        )
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        print(format_design(summary) + (format_optimization(summary) if args.optimize else ""))
    return 0


def _cmd_reproduce(args: argparse.Namespace) -> int:
    from hoistcable.analysis.reproduction.table import build_table, format_markdown, format_text

    results = build_table(load_case(args.config))
    if args.json:
        print(json.dumps([r.as_dict() for r in results], indent=2))
    elif args.markdown:
        print(format_markdown(results))
    else:
        print(format_text(results))
    return 0


def _beta(text: str) -> float:
    allowed = "must be a number in [0, 0.5] such as 0.2 or 1/6"
    try:
        beta = float(Fraction(text.strip()))
    except (ValueError, ZeroDivisionError, OverflowError):
        raise argparse.ArgumentTypeError(str(ParameterError("--beta", text, allowed))) from None
    if not 0.0 <= beta <= 0.5:
        raise argparse.ArgumentTypeError(str(ParameterError("--beta", text, allowed)))
    return beta


@contextlib.contextmanager
def _named_as(options: Mapping[str, str]) -> Iterator[None]:
    """A ParameterError raised inside whose key is one of ``options`` (a library's name ->
    the CLI option the user gave for it) names the option instead."""
    try:
        yield
    except ParameterError as error:
        if error.key not in options:
            raise
        raise ParameterError(options[error.key], error.value, error.allowed, error.hint) from None


def _given(args: argparse.Namespace, names: Mapping[str, str]) -> dict[str, str]:
    """``names`` (a library's name -> the option's attribute) as library name -> option,
    for the options the user gave (not None)."""
    return {
        key: "--" + attr.replace("_", "-")
        for key, attr in names.items()
        if getattr(args, attr) is not None
    }


# the simulator's and the cable model's names of what simulate and compare take as options
_SIMULATION_OPTIONS = {
    k: f"--{k}" for k in ("modes", "basis", "intervals", "rtol", "method", "backend")
} | {"reduced_modes": "--reduced-modes", "step_s": "--step"}


def _warn(text: str) -> None:
    print(f"hoistcable: warning: {' '.join(text.split())}", file=sys.stderr, flush=True)


def _profile_from_args(
    args: argparse.Namespace, case: Case, target: str | None = None
) -> PiecewiseProfile:
    from hoistcable.planning.catalog import named_profile

    if args.jerk is not None and args.kind != "ruckig":
        raise ParameterError("--jerk", args.jerk, "is ruckig's jerk limit: give --kind ruckig")
    with _named_as(_given(args, {"max_jerk_m_s3": "jerk"})):
        return named_profile(
            case,
            args.kind,
            target or args.target,
            variant=args.variant,
            beta=args.beta,
            max_jerk_m_s3=args.jerk,
            key="--kind",
            warn=_warn,
        )


def _cmd_profile(args: argparse.Namespace) -> int:
    from hoistcable.analysis.studies.profile_report import (
        comparison_profiles,
        comparison_rows,
        format_comparison,
        format_profile,
        profile_summary,
    )

    case = load_case(args.config)
    if args.compare:
        for option, value, why in (
            ("--kind", None if args.kind == "quintic" else args.kind, "sets its own profiles"),
            ("--jerk", args.jerk, "takes the quintic's peak jerk and the comfort jerk"),
            ("--output", args.output, "compares profiles: save one without --compare"),
        ):
            if value is not None:
                raise ParameterError(option, value, f"is not for --compare, which {why}")
        profiles = comparison_profiles(case, args.target, variant=args.variant, beta=args.beta)
        rows = comparison_rows(profiles)
        if args.plot:
            from hoistcable.analysis.plots import plot_profiles, save_figure

            title = f"quintic against ruckig at equal v and a limits, {args.target}"
            save_figure(plot_profiles(profiles, title), args.plot, force=args.force)
        print(json.dumps(rows, indent=2) if args.json else format_comparison(rows, args.target))
        return 0
    profile = _profile_from_args(args, case)
    if args.output:
        profile.save(args.output, force=args.force)
    if args.plot:
        from hoistcable.analysis.plots import plot_profiles, save_figure

        title = (
            f"{profile.kind} profile, {args.target} (Fig. {4 if args.target == 'prototype' else 5})"
        )
        save_figure(plot_profiles({profile.kind: profile}, title), args.plot, force=args.force)
    print(
        json.dumps(profile_summary(profile), indent=2, default=str)
        if args.json
        else format_profile(profile)
    )
    return 0


def _cmd_servo_table(args: argparse.Namespace) -> int:
    from hoistcable.planning.drive_formats import (
        DriveOptions,
        InterpolationBoundError,
        drive_table,
        write_drive_table,
    )

    for option, value, only in (
        ("--sample-s", args.sample_s, "galil"),
        ("--interpolation", args.interpolation, "csp"),
    ):
        if value is not None and args.format != only:
            raise ParameterError(option, value, f"is for --format {only} only")
    case = load_case(args.config)
    drive = case.target(args.target).drive
    if drive is None:
        raise ParameterError(
            f"{args.target}.drive", None, "must be given for a servo table: add a [drive] table"
        )
    profile = _profile_from_args(args, case)
    given = {k: v for k, v in vars(args).items() if k in ("sample_s", "interpolation")}
    options = DriveOptions(**{k: v for k, v in given.items() if v is not None})
    # without --cycle, the longest of the format's cycles that meets the bound ("auto")
    auto = args.cycle is None or args.cycle == "auto"
    names = _given(args, {"cycle_s": "cycle", "sample_s": "sample_s"})
    with _named_as({**names, "bound_counts": "--bound-counts"}):
        try:
            table = drive_table(
                args.format,
                profile,
                drive,
                cycle_s="auto" if auto else args.cycle,
                bound_counts=args.bound_counts,
                options=options,
            )
        except InterpolationBoundError as error:
            if args.cycle is not None:
                raise
            raise ParameterError(
                "--bound-counts", args.bound_counts, error.allowed, "or give a --cycle"
            ) from None
    path = write_drive_table(table, args.output, force=args.force)
    error = table.error
    picked = auto and table.cycle_s is not None
    if args.json:
        print(
            json.dumps(
                {
                    "path": str(path),
                    "format": table.format,
                    "rows": table.rows,
                    "cycle_s": table.cycle_s,
                    "cycle_picked_for_the_bound": picked,
                    "interpolation": table.interpolation,
                    "interpolation_error_counts": error.position_counts,
                    "interpolation_error_m_s": error.velocity_m_s,
                    "bound_counts": args.bound_counts,
                    "peak_motor_speed_rpm": table.peak_motor_speed_rpm,
                    "motor_speed_limit_rpm": drive.motor_speed_limit_rpm,
                    **{k: v for k, v in table.info.items()},
                },
                indent=2,
            )
        )
        return 0
    every = (
        f"every {table.cycle_s:.6g} s"
        if table.cycle_s
        else "a point at each profile region's boundary"
    )
    if picked:
        every += f" (the longest {table.format} cycle within the bound; --cycle S sets one)"
    print(
        f"wrote {path}: {table.rows} rows {every}, peak motor speed "
        f"{table.peak_motor_speed_rpm:.1f} rpm of {drive.motor_speed_limit_rpm:g} rpm; "
        f"{table.interpolation} interpolation error {error.position_counts:.3g} counts "
        f"(bound {args.bound_counts:g}), {error.velocity_m_s:.3g} m/s"
    )
    return 0


def _cycle(text: str) -> float | str:
    if text == "auto":
        return text
    return types.number("--cycle", 0.0, 1.0, "s")(text)


def _cmd_tension(args: argparse.Namespace) -> int:
    from hoistcable.analysis.studies.tension_study import tension_study

    case = load_case(args.config)
    profile = _profile_from_args(args, case)
    study = tension_study(case.target(args.target), profile, friction_coefficient=args.mu)
    if args.plot:
        from hoistcable.analysis.plots import plot_tensions, save_figure

        panels = {}
        for target, letter in (("prototype", "a"), ("model", "b")):
            shown = study
            if target != args.target:
                shown = tension_study(case.target(target), _profile_from_args(args, case, target))
            panels[f"({letter}) {target}, {profile.kind} profile"] = shown
        save_figure(plot_tensions(panels), args.plot, force=args.force)
    if args.json:
        print(json.dumps(study.summary(), indent=2))
    else:
        print(f"Tensions of the {args.target} under the {profile.kind} profile (Sec. 5)")
        for key, value in study.figures.items():
            shown = (
                ", ".join(f"{v:.5g}" for v in value) if isinstance(value, list) else f"{value:.6g}"
            )
            print(f"  {key:42} {shown}")
        for warning in study.warnings:
            print(f"warning: {warning}", file=sys.stderr)
    return 0


def _cmd_simulate(args: argparse.Namespace) -> int:
    from hoistcable.planning.motion import car_motion
    from hoistcable.symbolic.simulation import simulate

    case = load_case(args.config)
    system = case.target(args.target)
    profile = _profile_from_args(args, case)
    if args.output:
        check_writable(args.output, force=args.force)
    _progress(f"simulating the {args.target}, n = {args.modes}, {profile.duration_s:.4g} s ...")
    with _named_as(_SIMULATION_OPTIONS):
        result = simulate(
            system,
            car_motion(profile, system.elevator.initial_length_m),
            profile.end_time_s,
            modes=args.modes,
            basis=args.basis,
            intervals=args.intervals,
            rtol=args.rtol,
            backend=args.backend,
            method=args.method,
            reduced_modes=args.reduced_modes,
            step_s=args.step,
            check=True,
        )
    if args.output:
        columns = {
            "time_s": result.time_s,
            "length_m": result.length_m,
            "particle_displacement_m": result.particle_displacement_m,
            "particle_velocity_m_s": result.particle_material_velocity_m_s,
            "particle_local_velocity_m_s": result.particle_local_velocity_m_s,
            "energy_J": result.energy_J,
            "top_of_car_tension_N": result.top_of_car_tension_N,
        }
        lines = [",".join(columns)] + [
            ",".join(f"{c[k]:.10g}" for c in columns.values()) for k in range(result.time_s.size)
        ]
        write_text_atomic(args.output, "\n".join(lines) + "\n", force=args.force)
    if args.plot:
        from hoistcable.analysis.plots import plot_simulation, save_figure

        title = f"{args.target}, {profile.kind} profile, n = {args.modes}"
        save_figure(plot_simulation(result, title), args.plot, force=args.force)
    summary = {
        "target": args.target,
        "modes": args.modes,
        "basis": result.basis,
        "energy_start_J": float(result.energy_J[0]),
        "energy_end_J": float(result.energy_J[-1]),
        "energy_max_J": float(result.energy_J.max()),
        "peak_particle_displacement_m": float(abs(result.particle_displacement_m).max()),
        "particle_offset_m": result.particle_offset_m,
        "backend": result.stats.get("backend"),
        "reduced_modes": result.stats.get("reduced_modes"),
        "stats": {**result.stats, "error_control": METHODS[result.stats["method"]].error_control},
    }
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        print(
            f"{args.target}, n = {args.modes}{_reduced_to(result.stats)}: energy "
            f"{summary['energy_start_J']:.5g} J -> "
            f"{summary['energy_end_J']:.5g} J (max {summary['energy_max_J']:.5g} J); peak displacement "
            f"of the particle {result.particle_offset_m:g} m above the car "
            f"{summary['peak_particle_displacement_m']:.4g} m; {result.stats['nsteps']} "
            f"{_steps_of(result.stats)}, {result.stats['wall_time_s']:.2f} s"
        )
    return 0


def _reduced_to(stats: Mapping[str, object]) -> str:
    """ ", reduced to its lowest m frozen modes" for a run of the reduced method."""
    m = stats.get("reduced_modes")
    return "" if m is None else f", reduced to its lowest {m} frozen modes"


def _steps_of(stats: Mapping[str, object]) -> str:
    """What the steps in a simulation's ``stats`` were: of which method, fixed or not, on
    which right-hand side."""
    name = METHODS[str(stats["method"])].label
    if "step_s" in stats:
        return f"steps of {name} (fixed, {stats['step_s']:.3g} s)"
    if "backend" in stats:
        return f"steps of {name} on the {stats['backend']} right-hand side"
    return f"steps of {name}"


def _cmd_frequencies(args: argparse.Namespace) -> int:
    from hoistcable.analysis.studies.frequency_table import format_frequencies, frequency_table

    case = load_case(args.config)
    table = frequency_table(
        case.target(args.target), modes=args.modes, length_m=args.length, basis=args.basis
    )
    print(json.dumps(table, indent=2) if args.json else format_frequencies(table))
    return 0


def _cmd_compare(args: argparse.Namespace) -> int:
    from hoistcable.analysis.studies.comparison import compare_model_with_prototype

    case = load_case(args.config)
    if args.plot:
        check_writable(args.plot, force=args.force)
    _progress(f"simulating prototype and model with n = {args.modes} ...")
    with _named_as(_SIMULATION_OPTIONS):
        comparison = compare_model_with_prototype(
            case, modes=args.modes, intervals=args.intervals, basis=args.basis
        )
    if args.plot:
        from hoistcable.analysis.plots import plot_comparison, save_figure

        save_figure(plot_comparison(comparison), args.plot, force=args.force)
    summary = comparison.summary()
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        printed = "; the paper prints 9.2 % for its case" if case.is_paper else ""
        print(
            f"n = {args.modes}: energy error ε = {summary['energy_error_percent']:.3f} % (Eq. 64{printed})\n"
            f"prototype energy {summary['prototype_energy_start_J']:.5g} J -> {summary['prototype_energy_end_J']:.5g} J; "
            f"predicted by the model {summary['predicted_energy_start_J']:.5g} J -> {summary['predicted_energy_end_J']:.5g} J"
        )
    return 0


def _cmd_convergence(args: argparse.Namespace) -> int:
    from hoistcable.analysis.studies.convergence import convergence_study, format_convergence

    study = convergence_study(
        load_case(args.config),
        args.modes,
        intervals=args.intervals,
        progress=_progress,
        basis=args.basis,
    )
    print(json.dumps(study, indent=2) if args.json else format_convergence(study))
    return 0


def _cmd_export(args: argparse.Namespace) -> int:
    from hoistcable.symbolic.export import write_export

    case = load_case(args.config)
    with _named_as({"reduced_modes": "--reduced-modes"}):
        export = write_export(
            case.target(args.target),
            args.modes,
            args.output,
            force=args.force,
            basis=args.basis,
            reduced_modes=args.reduced_modes,
        )
    if args.json:
        summary = {
            "output": str(export.path),
            "modes": export.modes,
            "basis": args.basis,
            "reduced_modes": export.reduced_modes,
            "stable_step_s": export.stable_step_s,
        }
        print(json.dumps(summary, indent=2))
        return 0
    reduced = (
        ""
        if export.reduced_modes is None
        else f" in its lowest {export.reduced_modes} frozen modes, RK4 stable for h <= "
        f"{export.stable_step_s:.4g} s"
    )
    print(
        f"wrote {export.path}: C code, header, .casadi functions and README.txt "
        f"(n = {args.modes}{reduced})"
    )
    return 0


def _cmd_run(args: argparse.Namespace) -> int:
    from hoistcable.analysis.report.build import build_report
    from hoistcable.analysis.studies.study import StudySettings

    case = load_case(args.config)
    settings = StudySettings.full_run() if args.full else StudySettings()
    build_report(case, args.output, settings=settings, force=args.force, progress=_progress)
    print(f"report written to {args.output}/index.html")
    return 0


def _cmd_optimize(args: argparse.Namespace) -> int:
    import tempfile
    from pathlib import Path

    from hoistcable.planning.optimal import Comfort, optimize_profile, verify_optimal

    case = load_case(args.config)
    system = case.target(args.target)
    if args.output:
        check_writable(args.output, force=args.force)
    if args.log is not None:
        check_writable(args.log, force=args.force, key="--log")
        for option, other in (("--output", args.output), ("--plot", args.plot)):
            if other and os.path.abspath(other) == os.path.abspath(args.log):
                raise ParameterError("--log", args.log, f"must differ from {option}")
    measured = None
    if args.initial_state:
        from hoistcable.planning.measured_state import measured_state_from_file
        from hoistcable.symbolic.cable import CableModel

        if args.structured:
            raise ParameterError("--initial-state", args.initial_state, "not with --structured")
        model = CableModel(system, args.modes, args.basis)
        measured = measured_state_from_file(
            model, args.initial_state, modes_estimated=args.estimate_modes
        )
        if not args.json:
            _progress(f"initial state from {args.initial_state}: {measured.note}")
    if not args.json:
        where = f"IPOPT's log goes to {args.log}" if args.log else "IPOPT follows on stderr"
        _progress(f"optimizing ({args.objective}, n = {args.modes}, N = {args.intervals}); {where}")
    with tempfile.TemporaryDirectory(prefix="hoistcable-ipopt-") as folder:
        # IPOPT writes its log itself, here first: --log is written whole after the solve
        log = os.path.join(folder, "ipopt.log") if args.log else None
        common = {
            "objective": args.objective,
            "duration_s": args.duration,
            "modes": args.modes,
            "basis": args.basis,
            "intervals": args.intervals,
            "energy_max_J": args.energy_max,
            "max_jerk_m_s3": args.max_jerk,
            "print_level": 5 if args.log or not args.json else 0,
            "log_file": log,
            "progress": _progress,
        }
        if args.max_iter is not None:
            common["max_iter"] = args.max_iter
        if args.structured:
            from hoistcable.planning.structured import optimize_structured

            result = optimize_structured(system, **common)
        else:
            comfort = (
                Comfort(
                    args.cruise_peak_to_peak,
                    args.jerk_variation,
                    acceleration_phase_s=args.acceleration_phase,
                )
                if args.comfort
                else None
            )
            sway = None
            if OBJECTIVES[args.objective].needs_sway:  # the case's [building], carried there
                from hoistcable.planning.sway_objective import sway_load_for

                sway = sway_load_for(case, case.building, args.target)
            result = optimize_profile(
                system,
                continuous_jerk=args.continuous_jerk,
                comfort=comfort,
                initial_state=measured,
                sway=sway,
                **common,
            )
        if log is not None:
            text = Path(log).read_text(errors="replace") if os.path.exists(log) else ""
            write_text_atomic(args.log, text, force=args.force)
    if not result.success:
        kept = result.kept_iterate
        which = (
            "the one with the lowest objective that meets the constraints"
            if kept is not None and kept.feasible
            else "the last one (none met the constraints)"
        )
        _progress(
            f"hoistcable: IPOPT did not converge ({result.status} after {result.iterations} "
            f"iterations); the profile is its iterate {result.iteration}, {which}"
        )
    check = verify_optimal(
        result, system, modes=args.check_modes, sway=None if args.structured else sway
    )
    if args.output:  # the profile's info carries solver_status and solver_success
        result.profile.save(args.output, force=args.force)
    if args.plot:
        from hoistcable.analysis.plots import plot_profiles, save_figure
        from hoistcable.planning.quintic import quintic_for

        title = f"Optimal profile ({args.objective})"
        if not result.success:
            title = f"IPOPT's iterate {result.iteration}, not converged ({args.objective})"
        fig = plot_profiles(
            {"optimal": result.profile, "quintic": quintic_for(system.elevator)}, title
        )
        save_figure(fig, args.plot, force=args.force)
    summary = {**result.summary(), "check": check}
    under = nlp = ""
    if check["check_sway"] is not None:
        w = check["check_sway"]
        under = (
            f" under the sway ({w['frequency_Hz']:.4g} Hz, {w['amplitude_m']:.4g} m, "
            f"ζ = {w['damping_ratio']:g}), worst over its phase"
        )
        nlp = f" (the NLP's {result.objective_value:.5g} J)"
    if args.json:
        print(json.dumps(summary, indent=2, default=str))
    else:
        if not result.success:
            print(
                f"NOT CONVERGED: IPOPT stopped with {result.status} after {result.iterations} "
                f"iterations; the numbers below are those of its iterate {result.iteration}, "
                f"{which}"
            )
        else:
            print(
                f"{result.status} in {result.iterations} iterations, "
                f"{result.solve_time_s:.1f} s (+ {result.build_time_s:.1f} s to build)"
            )
        print(
            f"flight time {result.profile.duration_s:.4g} s; residual energy in the NLP's model "
            f"{result.residual_energy_nlp_J:.5g} J against {result.quintic_residual_energy_nlp_J:.5g} J for its warm start, the quintic on the NLP grid "
            f"(gain {summary['gain_nlp_percent']:.2f} %)\n"
            f"re-simulated ({check['check_method']}, {check['check_basis']} n = {check['check_modes']}){under}: {check['residual_energy_J']:.5g} J{nlp} against "
            f"{check['quintic_residual_energy_J']:.5g} J (gain {check['gain_percent']:.2f} %); limits held: {check['within_limits']}\n"
            f"comfort {'by construction' if args.structured else 'on' if args.comfort else 'off'}: cruise peak-to-peak acceleration "
            f"(ISO 18738-1, 10 Hz) {check['ride_quality']['cruise_peak_to_peak_m_s2']:.3g} m/s², "
            f"the quintic's {check['quintic_ride_quality']['cruise_peak_to_peak_m_s2']:.3g} m/s²"
        )
        if measured is not None:
            print(
                f"initial state estimated: {measured.modes_estimated} modes from "
                f"{measured.points} points, condition number {measured.condition_number:.3g}, "
                f"residual {measured.residual_rms_m:.3g} m RMS, energy {measured.energy_J:.4g} J"
            )
    return 0 if result.success else EXIT_NOT_CONVERGED


def _cmd_tradeoff(args: argparse.Namespace) -> int:
    from hoistcable.analysis.studies.study import StudySettings
    from hoistcable.analysis.studies.tradeoff import plot_tradeoff, tradeoff

    case = load_case(args.config)
    if args.plot:
        check_writable(args.plot, force=args.force)
    given = {
        "basis": args.basis,
        "basis_modes": args.basis_modes,
        "optimal_modes": args.nlp_modes,
        "optimal_intervals": args.intervals,
        "front_durations_s": None if args.durations is None else tuple(args.durations),
        "full": args.full,
        "workers": args.workers,
    }
    settings = StudySettings(**{k: v for k, v in given.items() if v is not None})
    front = tradeoff(case, settings, progress=_progress)
    if args.plot:
        from hoistcable.analysis.plots import save_figure

        save_figure(plot_tradeoff(front["points"]), args.plot, force=args.force)
    if args.json:
        print(json.dumps(front, indent=2))
    else:
        print(
            f"the prototype's front: E(T) on the {front['basis']} basis, "
            f"n = {front['modes']}; optima planned with n = {front['nlp_modes']}, "
            f"{front['intervals']} intervals"
        )
        print(
            f"{'kind':19} {'parameter':>10} {'T [s]':>8} {'E(T) [J]':>10} {'cruise p-p [m/s²]':>17}"
        )
        for p in front["points"]:
            energy = "-" if p["residual_energy_J"] is None else f"{p['residual_energy_J']:.5g}"
            ride = p["cruise_peak_to_peak_m_s2"]
            ride = "-" if ride is None else f"{ride:.3g}"
            print(
                f"{p['kind']:19} {p['parameter']:>10.4g} {p['flight_time_s']:>8.3f} "
                f"{energy:>10} {ride:>17} {p['note'][:60]}"
            )
        if front["optima_note"]:
            print(front["optima_note"])
    return 0


def _cmd_sweep(args: argparse.Namespace) -> int:
    from hoistcable.analysis.sweeps.run import run_sweep
    from hoistcable.analysis.sweeps.spec import load_spec

    spec = load_spec(args.spec)
    if args.workers is not None and args.scheduler is not None:
        raise ParameterError(
            "--workers", args.workers, "sizes the embedded cluster; not with --scheduler"
        )
    summary = run_sweep(
        spec,
        args.output,
        workers=args.workers,
        scheduler=args.scheduler,
        force=args.force,
        retry_failed=args.retry_failed,
        progress=_progress,
    )
    plot = f", plot {summary.plot}" if summary.plot else ""
    print(
        f"sweep: {summary.ok} ok, {summary.failed} failed of {summary.points} points "
        f"({summary.computed} computed now, {summary.reused} before); table {summary.table}{plot}"
    )
    if summary.interrupted:
        print(
            f"interrupted: {summary.points - summary.ok - summary.failed} points left; "
            "run the same command again to compute only those",
            file=sys.stderr,
        )
        return 130
    return 0


def _cmd_sway(args: argparse.Namespace) -> int:
    from hoistcable.analysis.sway.study import format_sway, plot_sway, sway_study
    from hoistcable.symbolic.building import narrow_band_sway

    if args.plot:
        check_writable(args.plot, force=args.force)
    if args.record and args.random is not None:
        raise ParameterError("--random", args.random, "is a sway of its own; not with --record")
    for option, value, needs in (
        ("--trip-plot", args.trip_plot, "draws the trips: give --trip too"),
        ("--no-optimal", args.no_optimal or None, "leaves a trip out: give --trip too"),
    ):
        if value is not None and not args.trip:
            raise ParameterError(option, value, needs)
    frequencies = 3 if args.frequencies is None else args.frequencies
    if args.modes < frequencies:
        if args.frequencies is None:
            raise ParameterError(
                "--modes",
                args.modes,
                "must be >= 3, the rope modes the resonance map shows (--frequencies, default 3)",
            )
        raise ParameterError(
            "--frequencies",
            args.frequencies,
            f"must be a whole number from 3 to --modes = {args.modes}",
        )
    names = {
        "period_s": "building_period",
        "top_amplitude_m": "top_amplitude",
        "damping_ratio": "damping",
        "mode_shape": "mode_shape",
    }
    case = load_case(args.config)
    with _named_as(_given(args, names)):
        building = case.building.with_options(**{k: getattr(args, v) for k, v in names.items()})
    case = dataclasses.replace(case, building=building)
    sway = None if args.random is None else narrow_band_sway(building, seed=args.random)
    study = sway_study(
        case,
        target=args.target,
        record=args.record,
        sway=sway,
        band=args.band,
        clearance_m=args.clearance,
        modes=args.modes,
        basis=args.basis,
        frequencies=frequencies,
    )
    trips = None
    if args.trip:
        from hoistcable.analysis.sway.trips import trip_study

        if args.trip_plot:
            check_writable(args.trip_plot, force=args.force)
        trips = trip_study(case, study, optimal=not args.no_optimal)
    if args.plot or args.trip_plot:
        from hoistcable.analysis.plots import save_figure
    if args.plot:
        save_figure(plot_sway(study), args.plot, force=args.force)
    if trips and args.trip_plot:
        from hoistcable.analysis.sway.trips import plot_trips

        save_figure(plot_trips(trips), args.trip_plot, force=args.force)
    if args.json:
        summary = study.summary()
        if trips:
            summary["trips"] = trips.summary()
        print(json.dumps(summary, indent=2))
    else:
        print(format_sway(study))
        if trips:
            from hoistcable.analysis.sway.trips import format_trips

            print(format_trips(trips))
    return 0


SEED_MAX = 2**64 - 1  # numpy's generators take any whole number >= 0; one of 64 bits suffices

_QUIET = {"json": False}  # set per command: --json output stays alone, no progress lines


def _progress(text: str) -> None:
    """One line of progress on stderr, none under --json."""
    if not _QUIET["json"]:
        print(text, file=sys.stderr, flush=True)


def _parser() -> argparse.ArgumentParser:
    parser = types.OneLineParser(
        prog="hoistcable",
        description="Hoist-cable vibration, scaled-model design and movement planning "
        "(Zhu & Teppo, J. Sound Vib. 2003).",
        epilog=EXIT_STATUSES,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--version", action="version", version=f"hoistcable {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    def command(
        name: str, help: str, run: Callable[[argparse.Namespace], int]
    ) -> argparse.ArgumentParser:
        p = sub.add_parser(name, help=help, description=help)
        p.add_argument(
            "--config",
            metavar="FILE",
            help="TOML file with the user's case (may start from 'base = \"paper\"'); "
            "default: the paper's prototype and model",
        )
        p.set_defaults(run=run)
        return p

    from hoistcable.analysis.design.objectives import OBJECTIVES as DESIGN_OBJECTIVES
    from hoistcable.analysis.design.search import SEARCH_MODES, SPEED_SAMPLES

    p = command(
        "design",
        "pi groups, fully scaled, practical and your design with the lab's checks",
        _cmd_design,
    )
    p.add_argument("--json", action="store_true", help="print JSON")
    p.add_argument(
        "--optimize",
        action="store_true",
        help="search the lab's designs for the feasible one with the smallest error of "
        "--objective; when none is feasible, the smallest change that makes one so",
    )
    p.add_argument(
        "--objective",
        choices=list(DESIGN_OBJECTIVES),
        default="epsilon",
        help="what --optimize minimises: "
        + "; ".join(f"{name}: {o.title}" for name, o in DESIGN_OBJECTIVES.items())
        + " (default: epsilon)",
    )
    p.add_argument(
        "--profile",
        metavar="FILE.json",
        default=None,
        help="the prototype's optimal profile of --objective gain (default: the comfortable "
        "final-energy optimum, planned on --basis at --modes)",
    )
    p.add_argument(
        "--modes",
        type=types.modes(),
        default=SEARCH_MODES,
        metavar="N",
        help=f"modes of --optimize (default: {SEARCH_MODES})",
    )
    p.add_argument(
        "--basis",
        choices=sorted(BASES),
        default="layered",
        help="trial functions of --optimize's simulations (default: layered, converged)",
    )
    p.add_argument(
        "--max-simulations",
        type=int,
        default=200,
        metavar="N",
        help="designs --optimize simulates at most (evenly spaced over the feasible ones, "
        "some of them refining the best in speed)",
    )
    p.add_argument(
        "--speed-samples",
        type=int,
        default=SPEED_SAMPLES,
        metavar="N",
        help=f"drive speeds --optimize screens each set of hardware at (default: {SPEED_SAMPLES})",
    )
    p.add_argument(
        "--scheduler",
        metavar="tcp://HOST:PORT",
        help="a running dask scheduler for --optimize (default: an embedded cluster)",
    )
    p.add_argument(
        "--workers",
        type=int,
        default=None,
        metavar="N",
        help="worker processes of --optimize's embedded cluster (default: one per core; "
        "0: none, in this process)",
    )
    p = command(
        "reproduce",
        "the reproduction table: the paper's numbers beside the project's",
        _cmd_reproduce,
    )
    fmt = p.add_mutually_exclusive_group()
    fmt.add_argument("--json", action="store_true", help="print JSON")
    fmt.add_argument("--markdown", action="store_true", help="print a Markdown table")

    def basis_option(p: argparse.ArgumentParser) -> None:
        p.add_argument(
            "--basis",
            choices=sorted(BASES),
            default="layered",
            help="trial functions: layered (default: converges for a string-like cable; "
            "stiff, integrated by the Gauss method), clamped (Appendix B, the paper's), "
            "legendre, sine (strings only); --modes defaults by basis (simulations: "
            + ", ".join(f"{n} ({b})" for b, n in BASIS_MODES.items())
            + ")",
        )

    def profile_options(p: argparse.ArgumentParser, *, default_target: str) -> None:
        p.add_argument(
            "--kind", default="quintic", help=f"{', '.join(KINDS)} or a saved profile FILE.json"
        )
        p.add_argument("--target", choices=TARGETS, default=default_target)
        p.add_argument(
            "--variant",
            choices=MODEL_VARIANTS,
            default=None,
            help="the model's quintic: Eq. (51) with the case's prototype and model (eq51), with "
            "the inputs behind Table 6 (table6: the travels' ratio as length scale), or planned "
            "at the model's own limits (direct); default: the case's model_scaling (table6 for "
            "the paper's case, whose eq51 trip runs 1.8 mm too far; eq51 for another case "
            "where it keeps the trip within the model's travel, else table6)",
        )
        p.add_argument(
            "--beta", type=_beta, default=1 / 6, help="quintic's β in [0, 0.5] (default 1/6)"
        )
        p.add_argument(
            "--jerk",
            type=types.number("--jerk", 0.0, 1e6, "m/s^3"),
            default=None,
            metavar="J",
            help="ruckig's jerk limit [m/s³] (default: the quintic's peak jerk)",
        )
        p.add_argument("--force", action="store_true", help="replace existing output files")

    p = command(
        "profile", "a movement profile: regions, ride metrics, plot (Figs. 4-5)", _cmd_profile
    )
    profile_options(p, default_target="prototype")
    p.add_argument("--compare", action="store_true", help="quintic against ruckig at equal limits")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.add_argument("--plot", metavar="FILE.png", help="draw p, v, a, j")
    p.add_argument(
        "-o", "--output", metavar="FILE.json", help="save the profile for later commands"
    )

    p = command(
        "tension",
        "tensions at the top of the car and around the band loop (Sec. 5, Fig. 3)",
        _cmd_tension,
    )
    profile_options(p, default_target="prototype")
    p.add_argument(
        "--mu",
        type=types.number("--mu", 0.0, 10.0),
        default=None,
        help="band-pulley friction coefficient to check slip against",
    )
    p.add_argument("--json", action="store_true", help="print JSON")
    p.add_argument("--plot", metavar="FILE.png", help="draw Fig. 3")

    p = command(
        "simulate",
        "the cable's lateral vibration under a profile (the Gauss method or CVODES)",
        _cmd_simulate,
    )
    profile_options(p, default_target="prototype")
    p.add_argument(
        "--modes",
        type=types.modes(),
        default=None,
        metavar="N",
        help="number of trial functions (default: by --basis)",
    )
    basis_option(p)
    p.add_argument(
        "--method",
        choices=tuple(METHODS),
        default=None,
        help="integrator: "
        + ", ".join(f"{name} ({m.label})" for name, m in METHODS.items())
        + f"; default: {method_for(stiff_basis=True)} for a stiff basis (see --basis), "
        f"{method_for(stiff_basis=False)} otherwise",
    )
    p.add_argument(
        "--intervals",
        type=types.count("--intervals", 1, types.MAX_INTERVALS),
        default=1000,
        help="output intervals (default 1000)",
    )
    p.add_argument(
        "--rtol",
        type=types.number("--rtol", 1e-14, 0.1, open_low=False),
        default=1e-8,
        help="CVODES relative tolerance (default 1e-8; the Gauss method's step is fixed)",
    )
    p.add_argument(
        "--backend",
        choices=tuple(RIGHT_HAND_SIDES),
        default=None,
        help="CVODES's right-hand side: "
        + ", ".join(f"{name} ({rhs.description})" for name, rhs in RIGHT_HAND_SIDES.items())
        + "; default: the first that can run the model",
    )
    p.add_argument(
        "--reduced-modes",
        type=types.modes("--reduced-modes"),
        default=None,
        metavar="M",
        help="frozen modes the reduced methods (reduced, magnus) keep of the --modes model "
        f"(default {DEFAULT_REDUCED_MODES}, at most half of --modes: the parent's converged "
        "modes)",
    )
    p.add_argument(
        "--step",
        type=types.number("--step", 0.0, 10.0, "s"),
        default=None,
        metavar="S",
        help="the longest fixed step of the magnus and gauss methods [s] (default: theirs)",
    )
    p.add_argument("--json", action="store_true", help="print JSON")
    p.add_argument("-o", "--output", metavar="FILE.csv", help="write the response as CSV")
    p.add_argument("--plot", metavar="FILE.png", help="draw displacement, velocity and energy")

    p = command(
        "frequencies",
        "string and fixed-fixed beam frequencies (Appendix A, Tables 7-8)",
        _cmd_frequencies,
    )
    p.add_argument("--target", choices=TARGETS, default="prototype")
    p.add_argument(
        "--modes",
        type=types.count("--modes", 1, types.MAX_FREQUENCY_MODES, types.FREQUENCY_MODES_REASON),
        default=5,
    )
    p.add_argument(
        "--length",
        type=types.number("--length", 1e-3, 1e4, "m", open_low=False),
        default=None,
        metavar="L",
        help="cable length [m] (default l_end)",
    )
    p.add_argument(
        "--basis",
        choices=sorted(BASES),
        default="layered",
        help="the Galerkin model's frequencies in this basis (26 functions) and their "
        "error against the fixed beam (default layered)",
    )
    p.add_argument("--json", action="store_true", help="print JSON")

    p = command(
        "compare",
        "the model's prediction against the prototype (Fig. 6, ε of Eq. 64)",
        _cmd_compare,
    )
    p.add_argument("--modes", type=types.modes(), default=None, metavar="N")
    basis_option(p)
    p.add_argument(
        "--intervals", type=types.count("--intervals", 1, types.MAX_INTERVALS), default=1000
    )
    p.add_argument("--json", action="store_true", help="print JSON")
    p.add_argument("--plot", metavar="FILE.png", help="draw Fig. 6")
    p.add_argument("--force", action="store_true", help="replace existing output files")

    p = command(
        "convergence",
        "convergence of energies, displacement and ε in the number of modes",
        _cmd_convergence,
    )
    p.add_argument(
        "--modes",
        type=types.modes_list(),
        default=None,
        help="comma-separated n (default by --basis: "
        + "; ".join(f"{b} {','.join(map(str, n))}" for b, n in CONVERGENCE_MODES.items())
        + ")",
    )
    p.add_argument(
        "--intervals", type=types.count("--intervals", 1, types.MAX_INTERVALS), default=1000
    )
    basis_option(p)
    p.add_argument("--json", action="store_true", help="print JSON")

    p = command("export", "C code, Jacobians and .casadi files of the cable model", _cmd_export)
    p.add_argument("--target", choices=TARGETS, default="prototype")
    p.add_argument("--modes", type=types.modes(), default=None, metavar="N")
    basis_option(p)
    p.add_argument(
        "--reduced-modes",
        type=types.modes("--reduced-modes"),
        default=None,
        metavar="M",
        help="frozen modes a stiff basis (layered) is exported in "
        f"(default {EXPORT_REDUCED_MODES}; at most --modes)",
    )
    p.add_argument("-o", "--output", required=True, metavar="DIR")
    p.add_argument("--force", action="store_true", help="replace an existing folder")
    p.add_argument("--json", action="store_true", help="print what was written as JSON")

    p = command(
        "run",
        "the main job: the full comparison report of a case (HTML, JSON, servo tables, C code)",
        _cmd_run,
    )
    p.add_argument(
        "-o", "--output", default="report", metavar="DIR", help="report folder (default report/)"
    )
    p.add_argument("--force", action="store_true", help="replace an existing report folder")
    p.add_argument(
        "--full",
        action="store_true",
        help="add the long studies (convergence to n = 150, the design search over 200 "
        "designs, the free optimum on the front); the page lists what a run without it "
        "left out",
    )

    from hoistcable.planning.optimal import COMFORT

    p = command("optimize", "a vibration-optimal profile (CasADi + IPOPT)", _cmd_optimize)
    p.add_argument("--target", choices=TARGETS, default="prototype")
    p.add_argument("--objective", choices=OBJECTIVES, default="final-energy")
    p.add_argument(
        "--comfort",
        action=argparse.BooleanOptionalAction,
        default=True,
        help="bound the cruise's peak-to-peak acceleration and the jerk's total variation "
        "(default on; --no-comfort for research)",
    )
    p.add_argument(
        "--cruise-peak-to-peak",
        type=float,
        default=COMFORT.cruise_peak_to_peak_m_s2,
        metavar="M_S2",
        help=f"cruise peak-to-peak acceleration bound [m/s²] (default "
        f"{COMFORT.cruise_peak_to_peak_m_s2:g})",
    )
    p.add_argument(
        "--jerk-variation",
        type=float,
        default=COMFORT.jerk_variation,
        metavar="X",
        help=f"the jerk's total variation bound, a multiple of the quintic's (default "
        f"{COMFORT.jerk_variation:g})",
    )
    p.add_argument(
        "--acceleration-phase",
        type=types.number("--acceleration-phase", 0.0, 3600.0, "s"),
        default=COMFORT.acceleration_phase_s,
        metavar="S",
        help="length of the acceleration (and of the deceleration) phase that the cruise "
        "bound leaves out [s] (default: t3 of the quintic stretched to the flight time)",
    )
    p.add_argument(
        "--duration",
        type=types.number("--duration", 0.0, 3600.0, "s"),
        default=None,
        metavar="T",
        help="flight time [s] (default: the quintic's)",
    )
    p.add_argument(
        "--energy-max",
        type=types.number("--energy-max", 0.0, 1e15, "J"),
        default=None,
        metavar="J",
        help="E(T) bound for min-time [J]",
    )
    p.add_argument(
        "--modes",
        type=types.modes(),
        default=None,
        metavar="N",
        help="cable modes in the NLP (default by --basis: "
        + ", ".join(f"{n} ({b})" for b, n in OPTIMAL_MODES.items())
        + ")",
    )
    basis_option(p)
    p.add_argument(
        "--intervals",
        type=types.count("--intervals", 1, types.MAX_JERK_INTERVALS),
        default=40,
        metavar="N",
        help="jerk intervals (default 40)",
    )
    p.add_argument(
        "--check-modes",
        type=types.modes("--check-modes"),
        default=None,
        help="modes of the re-simulation (default twice --modes)",
    )
    p.add_argument(
        "--max-iter",
        type=types.count("--max-iter", 1, 100000),
        default=None,
        metavar="N",
        help="IPOPT's iteration limit (default 300; 200 with --structured)",
    )
    p.add_argument(
        "--continuous-jerk",
        action="store_true",
        help="piecewise-constant snap, |snap| <= the quintic's: a continuous jerk",
    )
    p.add_argument(
        "--structured",
        action="store_true",
        help="optimise the seven-region quintic family itself (comfortable by construction)",
    )
    p.add_argument(
        "--max-jerk",
        type=float,
        default=None,
        metavar="M_S3",
        help="jerk limit [m/s³] (default: the quintic's peak jerk)",
    )
    p.add_argument(
        "--initial-state",
        metavar="FILE.csv",
        help="plan for the rope's measured state at departure: x_m,y_m[,y_t_m_s] at points "
        "from the sheave (default: the paper's disturbance, Eq. 62)",
    )
    p.add_argument(
        "--estimate-modes",
        type=types.count("--estimate-modes", 1, 200),
        default=None,
        metavar="K",
        help="natural modes fitted to --initial-state (default: as many as points, at most "
        "--modes)",
    )
    p.add_argument("--json", action="store_true", help="print JSON")
    p.add_argument(
        "-o",
        "--output",
        metavar="FILE.json",
        help="save the optimal profile (its info gives solver_status and solver_success: "
        "after a failed solve, the kept iterate's profile)",
    )
    p.add_argument("--plot", metavar="FILE.png", help="draw the optimal profile beside the quintic")
    p.add_argument(
        "--log",
        metavar="FILE",
        help="write IPOPT's log (print level 5) into FILE instead of stderr",
    )
    p.add_argument("--force", action="store_true", help="replace existing output files")
    p.formatter_class = argparse.RawDescriptionHelpFormatter
    p.epilog = (
        "IPOPT's log goes to stderr (or to --log FILE), with a progress line every 10 s;\n"
        "stdout carries the result only. A solve IPOPT does not converge keeps its best\n"
        "iterate (the lowest objective among those that meet the constraints, else the\n"
        "last), reports it as not converged and exits with status 3.\n\n" + EXIT_STATUSES
    )

    from hoistcable.analysis.studies.study import StudySettings

    study = StudySettings()
    p = command(
        "tradeoff",
        "the report's front: the prototype's residual vibration against flight time, quintic "
        "over β, ruckig over its jerk limit, comfortable and structured optima",
        _cmd_tradeoff,
    )
    p.set_defaults(target="prototype")  # the study's front is the prototype's
    p.add_argument(
        "--durations",
        type=types.durations(),
        default=None,
        help="flight times of the optima [s] (default the report's three: 1 %% above "
        "ruckig's minimum at the quintic's limits, the quintic's flight time and 1.1 times it)",
    )
    p.add_argument(
        "--basis",
        choices=sorted(BASES),
        default=study.basis,
        help=f"trial functions of every point's E(T) and of the optima (default "
        f"{study.basis}, the report's)",
    )
    p.add_argument(
        "--modes",
        dest="basis_modes",
        type=types.modes(),
        default=None,
        metavar="N",
        help=f"trial functions of every point's E(T) (default {study.basis_modes}, the report's)",
    )
    p.add_argument(
        "--nlp-modes",
        type=types.modes("--nlp-modes"),
        default=None,
        metavar="N",
        help=f"trial functions of the optima's NLP (default {study.optimal_modes})",
    )
    p.add_argument(
        "--intervals",
        type=types.count("--intervals", 1, types.MAX_JERK_INTERVALS),
        default=None,
        metavar="N",
        help=f"jerk intervals of the optima (default {study.optimal_intervals})",
    )
    p.add_argument(
        "--full",
        action="store_true",
        help="add the free (uncomfortable) optimum at each flight time, as 'run --full' does",
    )
    p.add_argument(
        "--workers",
        type=types.count("--workers", 0, 1024),
        default=None,
        metavar="N",
        help=f"processes for the optima (default {study.workers}; below 2, all in this one)",
    )
    p.add_argument("--json", action="store_true", help="print JSON")
    p.add_argument("--plot", metavar="FILE.png", help="draw the front")
    p.add_argument("--force", action="store_true", help="replace an existing plot")
    p.formatter_class = argparse.RawDescriptionHelpFormatter
    p.epilog = (
        "The front section of the report ('hoistcable run') for the same settings: every\n"
        "point's E(T) is the prototype's energy at arrival, simulated on --basis with\n"
        "--modes functions from the case's disturbance (Eq. 62); the optima are the\n"
        "comfortable one (optimize --comfort) and the structured one (seven regions),\n"
        "planned at --nlp-modes and --intervals on --basis, --workers at a time. A flight\n"
        "time IPOPT cannot solve is listed with its status."
    )

    from hoistcable.planning.drive_formats import DRIVE_FORMATS, GALIL_SAMPLE_S, INTERPOLATIONS

    p = command(
        "servo-table",
        "servo setpoints in a controller's format, its interpolation error checked",
        _cmd_servo_table,
    )
    profile_options(p, default_target="model")
    p.add_argument(
        "--cycle",
        type=_cycle,
        default=None,
        help="cycle or segment time [s], or 'auto' (the default): the longest of the "
        "format's cycles that meets --bound-counts (cam-poly5 has none)",
    )
    p.add_argument(
        "--format",
        choices=tuple(DRIVE_FORMATS),
        default="csv",
        help="; ".join(f"{k}: {f.summary}" for k, f in DRIVE_FORMATS.items()),
    )
    p.add_argument(
        "--bound-counts",
        type=float,
        default=1.0,
        metavar="N",
        help="largest interpolation error allowed [counts] (default 1)",
    )
    p.add_argument(
        "--interpolation",
        choices=INTERPOLATIONS,
        default=None,
        help="the CSP drive's interpolation between cycles (--format csp; default linear)",
    )
    p.add_argument(
        "--sample-s",
        type=float,
        default=None,
        metavar="S",
        help=f"Galil servo sample period [s] (--format galil; default {GALIL_SAMPLE_S:g}, TM 1000)",
    )
    p.add_argument("--json", action="store_true", help="print JSON")
    p.add_argument("-o", "--output", required=True, metavar="FILE")

    from hoistcable.analysis.sway.study import DEFAULT_BAND, DEFAULT_CLEARANCE_M, DEFAULT_MODES
    from hoistcable.symbolic.building import MODE_SHAPES

    p = command(
        "sway",
        "building sway at the parking floors: resonance map, steady state, safe floors",
        _cmd_sway,
    )
    p.add_argument("--target", choices=("prototype", "model"), default="prototype")
    p.add_argument(
        "--building-period",
        type=float,
        default=None,
        metavar="S",
        help="first-mode period [s] (default: [building] period_s, else 0.025 H)",
    )
    p.add_argument(
        "--top-amplitude",
        type=float,
        default=None,
        metavar="M",
        help="sway at the machine room [m]",
    )
    p.add_argument(
        "--damping", type=float, default=None, metavar="ZETA", help="the rope's modal damping ratio"
    )
    p.add_argument("--mode-shape", choices=sorted(MODE_SHAPES), default=None)
    p.add_argument(
        "--clearance",
        type=float,
        default=DEFAULT_CLEARANCE_M,
        metavar="M",
        help=f"rope to shaft wall [m] (default {DEFAULT_CLEARANCE_M:g})",
    )
    p.add_argument(
        "--band",
        type=float,
        default=DEFAULT_BAND,
        help=f"relative half-width of the building's band (default {DEFAULT_BAND:g})",
    )
    p.add_argument(
        "--record",
        metavar="FILE.csv",
        help="sway record: time_s and displacement_m or acceleration_m_s2",
    )
    p.add_argument(
        "--random",
        type=types.count("--random", 0, SEED_MAX, "a seed of numpy's random generator"),
        default=None,
        metavar="SEED",
        help="a seeded narrow-band random sway",
    )
    p.add_argument(
        "--modes",
        type=types.modes(),
        default=DEFAULT_MODES,
        metavar="N",
        help=f"modes of the rope model (default {DEFAULT_MODES})",
    )
    p.add_argument("--basis", choices=sorted(BASES), default="layered")
    p.add_argument(
        "--frequencies",
        type=types.count("--frequencies", 3, types.MAX_MODES, "and at most --modes"),
        default=None,
        metavar="N",
        help="rope modes in the map (3 to --modes; default 3)",
    )
    p.add_argument("--json", action="store_true", help="print JSON")
    p.add_argument("--plot", metavar="FILE.png", help="draw the resonance map and the amplitudes")
    p.add_argument(
        "--trip",
        action="store_true",
        help="trips through the resonance band under the harmonic sway: quintic, ruckig, "
        "the optimal profile and slower ruckig runs",
    )
    p.add_argument("--no-optimal", action="store_true", help="--trip without the optimal profile")
    p.add_argument("--trip-plot", metavar="FILE.png", help="draw the trips' envelopes (--trip)")
    p.add_argument("--force", action="store_true", help="replace an existing plot")

    from hoistcable.analysis.monitor import command as monitor_command

    p = command("monitor", monitor_command.HELP, monitor_command.run)
    monitor_command.add_arguments(p)

    p = sub.add_parser(
        "sweep",
        help="a design sweep over cases and profiles on dask workers (see examples/sweep.toml)",
        description="Every point of SPEC.toml (its cases times its profiles) on dask workers; "
        "one JSON line per point as it finishes, a CSV table and a plot at the end. "
        "Rerunning with the same -o computes only the points not done yet.",
    )
    p.set_defaults(run=_cmd_sweep)
    p.add_argument("spec", metavar="SPEC.toml", help="the sweep: base case, overrides, profiles")
    p.add_argument("-o", "--output", required=True, metavar="DIR", help="output folder")
    p.add_argument(
        "--scheduler",
        metavar="tcp://HOST:PORT",
        help="a running dask scheduler (default: an embedded cluster on this machine)",
    )
    p.add_argument(
        "--workers",
        type=int,
        default=None,
        metavar="N",
        help="worker processes of the embedded cluster (default: one per core)",
    )
    p.add_argument("--force", action="store_true", help="start afresh in an earlier sweep's folder")
    p.add_argument(
        "--retry-failed", action="store_true", help="compute the failed points of DIR again"
    )
    return parser


EXIT_NOT_CONVERGED = 3
EXIT_STATUSES = """exit status:
  0    done
  1    a bug in hoistcable (one line; HOISTCABLE_TRACEBACK=1 shows the traceback)
  2    bad input: an option, a key of --config or an input file (one line names it)
  3    IPOPT did not converge (optimize: the kept iterate's numbers are printed, -o is
       written with solver_success false)
  130  interrupted (Ctrl-C)
  141  stdout closed early (e.g. piped into head)
  143  terminated (SIGTERM)"""


def _fail(text: str, status: int) -> int:
    print(f"hoistcable: {' '.join(text.split())}", file=sys.stderr)
    return status


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI (its exit statuses: :data:`EXIT_STATUSES`). Errors in the user's input
    print one line and return status 2; a solve IPOPT does not converge returns 3; Ctrl-C
    returns 130 and SIGTERM 143 (each after one line, temporary files removed); a closed
    stdout returns 141 quietly; a bug prints one line and returns 1
    (``HOISTCABLE_TRACEBACK=1`` shows its traceback)."""
    with types.sigterm_raises():
        try:
            args = _parser().parse_args(argv)
            _QUIET["json"] = bool(getattr(args, "json", False))
            types.resolve_modes(args)
            types.check_outputs(args)
            types.check_planned_trip(args)
            status = args.run(args)
            sys.stdout.flush()
            return status
        except SystemExit as exit:  # argparse: --help (0) or a bad argument (2)
            return exit.code if isinstance(exit.code, int) else 2
        except OptimizationError as error:  # not the input: IPOPT did not converge
            return _fail(f"error: {error}", EXIT_NOT_CONVERGED)
        except HoistcableError as error:
            return _fail(f"error: {error}", 2)
        except BrokenPipeError:
            return types.fail_quietly_on_broken_pipe()
        except KeyboardInterrupt:
            return _fail("interrupted", 130)
        except types.Terminated:
            return _fail("terminated", 143)
        except Exception as error:
            if os.environ.get("HOISTCABLE_TRACEBACK"):
                raise
            return _fail(
                f"internal error: {type(error).__name__}: {error} (a bug in hoistcable, not "
                "in your input; HOISTCABLE_TRACEBACK=1 shows where)",
                1,
            )
