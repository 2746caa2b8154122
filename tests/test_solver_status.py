"""A solve IPOPT does not converge: the iterate it keeps, what the result, the saved profile
and the CLI say of it, its exit status, the progress lines, and IPOPT's log off stdout."""

import json
import re

import numpy as np
import pytest

from hoistcable.planning import ipopt
from hoistcable.planning.optimal import (
    CONSTRAINT_TOLERANCE,
    Iterate,
    OptimizationError,
    optimize_profile,
)
from hoistcable.planning.profile import PiecewiseProfile
from hoistcable.planning.structured import optimize_structured
from hoistcable.planning.transcriptions.shooting import profile_from_controls

# clamped basis, few modes and intervals: IPOPT needs 33 iterations here (test_optimal.py)
SMALL = {"modes": 6, "intervals": 40, "basis": "clamped"}
# three iterations: the start and the first two steps miss the end state the linear
# equality constraints ask for (by 27, 15 and 1.7 mm), the third step meets it
STOPPED = {**SMALL, "max_iter": 3}
CLI = ["optimize", "--basis", "clamped", "--modes", "6", "--intervals", "40", "--no-comfort"]
CLI += ["--check-modes", "8", "--max-iter", "3"]


@pytest.fixture(scope="module")
def stopped(case):
    return optimize_profile(case.prototype, **STOPPED)


def test_a_stopped_solve_keeps_its_best_iterate(case, stopped):
    r = stopped
    assert not r.success and r.status == "Maximum_Iterations_Exceeded"
    assert r.iterations == 3 and [it.iteration for it in r.iterates] == [0, 1, 2, 3]
    feasible = [it for it in r.iterates if it.feasible]
    assert feasible, "no iterate met the constraints: the test would not test the choice"
    best = min(feasible, key=lambda it: it.objective)
    assert r.iteration == best.iteration
    # the energy and the objective are evaluated anew at the kept controls, the objective
    # IPOPT reported at that iterate by its callback: the same arithmetic, to rounding
    assert r.objective_value == pytest.approx(best.objective, rel=1e-12)
    assert r.residual_energy_nlp_J == pytest.approx(best.objective, rel=1e-12)
    assert r.residual_energy_nlp_J < r.quintic_residual_energy_nlp_J
    # the kept profile meets the constraints on its exact pieces, within IPOPT's tolerance
    p, e = r.profile, case.prototype.elevator
    end = p.end_time_s - 1e-12
    assert abs(p.end_position_m - e.travel_m) <= CONSTRAINT_TOLERANCE
    assert abs(p.velocity(end)) <= CONSTRAINT_TOLERANCE
    assert abs(p.acceleration(end)) <= CONSTRAINT_TOLERANCE
    assert p.peak_velocity_m_s <= e.max_velocity_m_s + CONSTRAINT_TOLERANCE
    assert p.peak_acceleration_m_s2 <= e.max_acceleration_m_s2 + CONSTRAINT_TOLERANCE
    assert p.peak_jerk_m_s3 <= r.info["max_jerk_m_s3"] + CONSTRAINT_TOLERANCE
    # the saved profile says it is not IPOPT's solution
    assert p.info["solver_status"] == "Maximum_Iterations_Exceeded"
    assert p.info["solver_success"] is False and p.info["solver_iteration"] == r.iteration
    assert re.search(r"kept iterate 3 \(meets the constraints\)", r.message)


def test_the_iterates_violation_is_that_of_their_profile(stopped):
    # the callback's violation at an iterate that misses the end state against the
    # profile of its controls: the end position and the end velocity are two of the
    # equality constraints, so the violation is at least their misses
    missed = stopped.iterates[1]
    p = profile_from_controls(missed.x[:40], 38.0, 3, {})
    end = p.end_time_s - 1e-12
    misses = [abs(p.end_position_m - 150.0), abs(p.velocity(end)), abs(p.acceleration(end))]
    assert missed.violation >= max(misses) * (1 - 1e-9)
    assert not missed.feasible


def test_a_failed_result_raises_only_when_asked(stopped):
    with pytest.raises(OptimizationError, match="Maximum_Iterations_Exceeded") as raised:
        stopped.raise_for_status()
    assert raised.value.result is stopped
    summary = stopped.summary()
    assert (summary["success"], summary["status"], summary["iteration"]) == (
        False,
        "Maximum_Iterations_Exceeded",
        3,
    )
    json.dumps(summary, default=str, allow_nan=False)


def test_the_kept_iterate_is_the_lowest_feasible_else_the_last():
    x = np.zeros(1)
    iterates = [
        Iterate(0, 5.0, 1.0, x),  # infeasible, lowest of all
        Iterate(1, 9.0, 0.0, x),
        Iterate(2, 7.0, CONSTRAINT_TOLERANCE, x),  # on the tolerance: meets it
        Iterate(3, 8.0, 0.0, x),
        Iterate(4, 1.0, 2 * CONSTRAINT_TOLERANCE, x),
    ]
    assert ipopt.kept_iterate(iterates, success=False).iteration == 2
    assert ipopt.kept_iterate(iterates, success=True).iteration == 4  # IPOPT's solution
    assert ipopt.kept_iterate([iterates[0], iterates[4]], success=False).iteration == 4
    assert ipopt.kept_iterate([], success=False) is None


def test_progress_lines_when_asked(case, stopped, monkeypatch):
    monkeypatch.setattr(ipopt, "PROGRESS_INTERVAL_S", 0.0)  # a line at every iteration
    lines: list[str] = []
    again = optimize_profile(case.prototype, progress=lines.append, **STOPPED)
    pattern = r"IPOPT iteration (\d+): objective (\S+), constraint violation (\S+), (\d+) s"
    parsed = [re.fullmatch(pattern, line) for line in lines]
    assert all(parsed) and len(parsed) == len(again.iterates)
    for match, it in zip(parsed, again.iterates, strict=True):
        assert int(match[1]) == it.iteration
        assert float(match[2]) == pytest.approx(it.objective, rel=1e-5)  # 6 digits printed
    # the same problem and start: the same iterates (IPOPT is deterministic)
    assert [it.objective for it in again.iterates] == [it.objective for it in stopped.iterates]


def test_ipopt_log_goes_to_stderr(case, capsys):
    optimize_profile(case.prototype, print_level=5, **STOPPED)
    out, err = capsys.readouterr()
    assert out == ""
    assert "EXIT: Maximum Number of Iterations Exceeded." in err


def test_a_stopped_structured_solve_keeps_its_iterate(case):
    r = optimize_structured(case.prototype, modes=4, max_jerk_m_s3=1.5, max_iter=3)
    assert not r.success and r.status == "Maximum_Iterations_Exceeded"
    kept = ipopt.kept_iterate(list(r.iterates), success=False)
    assert r.iteration == kept.iteration and r.profile.info["solver_success"] is False
    assert r.objective_value == pytest.approx(kept.objective, rel=1e-12)


def test_cli_on_a_stopped_solve(tmp_path, capsys):
    from hoistcable.analysis.cli.commands import main

    profile, log = tmp_path / "p.json", tmp_path / "ipopt.log"
    assert main([*CLI, "--json", "-o", str(profile), "--log", str(log)]) == 3
    out, err = capsys.readouterr()
    data = json.loads(out)  # stdout is the JSON and nothing else
    assert (data["success"], data["status"], data["iteration"]) == (
        False,
        "Maximum_Iterations_Exceeded",
        3,
    )
    assert "kept iterate 3" in data["message"]
    info = PiecewiseProfile.load(profile).info
    assert info["solver_success"] is False
    assert info["solver_status"] == "Maximum_Iterations_Exceeded"
    text = log.read_text()  # IPOPT's log in the file, not on the console
    assert "EXIT: Maximum Number of Iterations Exceeded." in text
    assert "EXIT:" not in err


def test_cli_text_on_a_stopped_solve(capsys):
    from hoistcable.analysis.cli.commands import main

    assert main(CLI) == 3
    out, err = capsys.readouterr()
    assert out.startswith("NOT CONVERGED: IPOPT stopped with Maximum_Iterations_Exceeded")
    assert "its iterate 3" in out.splitlines()[0]
    assert "EXIT: Maximum Number of Iterations Exceeded." in err and "EXIT:" not in out


def test_cli_log_is_checked_first(tmp_path, capsys):
    from hoistcable.analysis.cli.commands import main

    existing = tmp_path / "ipopt.log"
    existing.write_text("kept")
    assert main([*CLI, "--log", str(existing)]) == 2
    assert "--log" in capsys.readouterr().err and existing.read_text() == "kept"
