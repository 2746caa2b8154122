"""Table 6 and Eq. (51): the model's profile."""

import numpy as np
import pytest

from hoistcable.analysis.reproduction.rows import TABLE6
from hoistcable.analysis.reproduction.table import printed_tolerance
from hoistcable.planning.quintic import quintic_for
from hoistcable.planning.scaled import model_profile, scale_profile
from hoistcable.symbolic.scaling import Similarity


def printed_entries(profile):
    for region, printed in TABLE6.items():
        yield printed[0], profile.breakpoints_s[region]
        for n in range(6):
            yield printed[n + 1], profile.coefficients[region - 1, n]


def test_table6_variant_reproduces_every_printed_entry(case):
    # The inputs the paper used (see planning.scaled) reproduce all 49 entries to the
    # printed digits.
    for text, value in printed_entries(model_profile(case, "table6")):
        assert abs(value - float(text)) <= printed_tolerance(text) * (1 + 1e-9), (text, value)


def test_literal_eq51_misses_some_entries(case):
    # Eq. (51) with Table 2 does not reproduce all of Table 6 (the reproduction table
    # explains why); the count is recorded so that a change shows.
    misses = [
        (text, value)
        for text, value in printed_entries(model_profile(case, "eq51"))
        if abs(value - float(text)) > printed_tolerance(text) * (1 + 1e-9)
    ]
    assert len(misses) == 17


def test_eq51_is_the_model_motion_with_equal_pi_groups(case):
    # Scaling the prototype profile by Eq. (51) and sampling equals sampling the prototype
    # at the prototype time and converting with the similarity (Eqs. 7-8).
    s = Similarity.between(case.prototype, case.model)
    proto = quintic_for(case.prototype.elevator)
    model = scale_profile(proto, s)
    tp = np.linspace(-1, 40, 301)
    tm = s.to_model("time", tp)
    np.testing.assert_allclose(
        model.position(tm), s.to_model("length", proto.position(tp)), atol=1e-14
    )
    np.testing.assert_allclose(
        model.velocity(tm), s.to_model("velocity", proto.velocity(tp)), rtol=1e-12, atol=1e-14
    )
    np.testing.assert_allclose(
        model.jerk(tm), s.to_model("jerk", proto.jerk(tp)), rtol=1e-12, atol=1e-9
    )
    back = scale_profile(model, s, to="prototype")
    np.testing.assert_allclose(back.coefficients, proto.coefficients, rtol=1e-13, atol=1e-15)


def test_direct_model_profile_uses_table2_limits(case):
    profile = model_profile(case, "direct")
    assert profile.peak_velocity_m_s == pytest.approx(3.53, rel=1e-12)
    assert profile.peak_acceleration_m_s2 == pytest.approx(25.4, rel=1e-12)
    assert profile.travel_m == pytest.approx(2.2, rel=1e-12)
