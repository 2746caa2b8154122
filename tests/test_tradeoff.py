"""The flight-time / residual-vibration front: ``hoistcable tradeoff`` as a view of the
study's front, the report's front section for the same settings."""

import json

import pytest

from hoistcable.analysis.cli.commands import main
from hoistcable.analysis.report.sections import front_section
from hoistcable.analysis.studies.study import Study, StudySettings
from hoistcable.analysis.studies.tradeoff import plot_tradeoff, tradeoff
from hoistcable.planning.quintic import quintic_for
from hoistcable.planning.yardstick import residual_energy
from hoistcable.symbolic.cable import CableModel

# small optima (clamped n = 4, whose NLPs solve in a second) and E(T) at n = 6, every
# solve in this process
SMALL = {
    "basis": "clamped",
    "basis_modes": 6,
    "optimal_modes": 4,
    "optimal_intervals": 40,
    "workers": 1,
}


def test_front_keeps_unsolved_points_and_plots(case):
    # 30 s is below ruckig's 37.56 s minimum at the quintic's limits: no profile exists.
    settings = StudySettings(
        **SMALL, front_durations_s=(30.0, 38.0), front_betas=(1 / 6,), front_jerks_m_s3=(0.84375,)
    )
    front = tradeoff(case, settings)
    assert (front["basis"], front["modes"], front["nlp_modes"]) == ("clamped", 6, 4)
    for kind in ("comfortable optimum", "structured optimum"):
        at = [p for p in front["points"] if p["kind"] == kind]
        assert [p["parameter"] for p in at] == [30.0, 38.0]
        assert at[0]["residual_energy_J"] is None and at[0]["note"].startswith("not solved")
        assert at[1]["residual_energy_J"] > 0
    json.dumps(front, allow_nan=False)  # strict JSON
    quintic = next(p for p in front["points"] if p["kind"] == "quintic")
    ruckig = next(p for p in front["points"] if p["kind"] == "ruckig")
    assert ruckig["flight_time_s"] < quintic["flight_time_s"] == 38.0
    # every E(T) is the yardstick's on the settings' basis and n
    model = CableModel(case.prototype, 6, "clamped")
    assert quintic["residual_energy_J"] == residual_energy(
        model, quintic_for(case.prototype.elevator)
    )
    plot_tradeoff(front["points"])


@pytest.mark.slow
def test_the_command_gives_the_reports_front(case, capsys):
    # the same settings through the command's options and through the report's section:
    # the same points, to the last digit (the same computation, each in its own study)
    argv = ["tradeoff", "--basis", "clamped", "--modes", "6", "--nlp-modes", "4"]
    argv += ["--intervals", "40", "--durations", "38,41", "--workers", "1", "--json"]
    assert main(argv) == 0
    shown = json.loads(capsys.readouterr().out)
    settings = StudySettings(**SMALL, front_durations_s=(38.0, 41.0))
    section = front_section(Study(case, settings)).data
    assert shown["points"] == section["points"]
    assert shown == section  # and the basis, n and note beside them
    kinds = {p["kind"] for p in shown["points"]}
    assert kinds == {"quintic", "ruckig", "comfortable optimum", "structured optimum"}
    assert all(p["residual_energy_J"] > 0 for p in shown["points"])
