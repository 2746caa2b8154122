"""The flight-time / residual-vibration front."""

import json

from hoistcable.analysis.tradeoff import plot_tradeoff, tradeoff


def test_front_keeps_unsolved_points_and_plots(case):
    # 30 s is below ruckig's 37.56 s minimum at the quintic's limits: no profile exists.
    points = tradeoff(
        case.prototype,
        durations_s=(30.0, 38.0),
        betas=(1 / 6,),
        jerks_m_s3=(0.84375,),
        check_modes=4,
        nlp_modes=4,
        intervals=40,
    )
    optimal = [p for p in points if p["kind"] == "optimal"]
    assert optimal[0]["residual_energy_J"] is None and optimal[0]["note"].startswith("not solved")
    assert optimal[1]["residual_energy_J"] > 0
    json.dumps(points, allow_nan=False)  # strict JSON
    quintic = next(p for p in points if p["kind"] == "quintic")
    ruckig = next(p for p in points if p["kind"] == "ruckig")
    assert ruckig["flight_time_s"] < quintic["flight_time_s"] == 38.0
    plot_tradeoff(points)
