"""Pi groups, the designs of Eqs. (11)-(14) and the model/prototype converters."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hoistcable.symbolic.pigroups import characteristic_pi_groups, compare_pi_groups, pi3, pi5, pi6
from hoistcable.symbolic.scaling import (
    QUANTITY_DIMENSIONS,
    Similarity,
    fully_scaled_design,
    practical_design,
)


def test_fully_scaled_design_matches_every_group(case):
    # Eqs. (11)-(13) are derived so that Π4-Π9 are equal; only float rounding remains.
    m = case.model.elevator
    design = fully_scaled_design(
        case.prototype,
        linear_density_kg_m=m.linear_density_kg_m,
        bending_stiffness_N_m2=m.bending_stiffness_N_m2,
    )
    for row in compare_pi_groups(case.prototype.elevator, design, rtol=1e-12):
        assert row.matched, row


def test_practical_design_matches_pi4_pi5_pi6_only(case):
    m = case.model.elevator
    design = practical_design(
        case.prototype,
        linear_density_kg_m=m.linear_density_kg_m,
        bending_stiffness_N_m2=m.bending_stiffness_N_m2,
        initial_length_m=m.initial_length_m,
        max_velocity_m_s=m.max_velocity_m_s,
        car_mass_kg=m.car_mass_kg,
    )
    rows = {r.name: r for r in compare_pi_groups(case.prototype.elevator, design, rtol=1e-12)}
    assert {name for name, r in rows.items() if r.matched} == {"Pi4", "Pi5", "Pi6"}


def test_paper_model_unmatched_groups(case):
    # Sec. 8: "All the scaling laws are satisfied except those associated with Π7, Π8, Π9."
    rows = compare_pi_groups(case.prototype, case.model)
    assert [r.name for r in rows if not r.matched] == ["Pi7", "Pi8", "Pi9"]


def test_similarity_matches_pi3_pi5_pi6(case):
    # Converted times, speeds and accelerations have equal pi groups on both sides (Eqs. 7-8).
    s = Similarity.between(case.prototype, case.model)
    p, m = case.prototype.elevator, case.model.elevator
    t = np.linspace(0, 38, 7)
    np.testing.assert_allclose(pi3(m, s.to_model("time", t)), pi3(p, t), rtol=1e-14)
    np.testing.assert_allclose(pi5(m, s.to_model("velocity", 5.0)), pi5(p, 5.0), rtol=1e-14)
    np.testing.assert_allclose(pi6(m, s.to_model("acceleration", 0.75)), pi6(p, 0.75), rtol=1e-14)


def test_coefficient_ratio_is_eq51(case):
    # C_nm = C_np (l0m/l0p) (l0p/l0m √(ρp T0m/(ρm T0p)))^n, Eq. (51), written out.
    p, m = case.prototype.elevator, case.model.elevator
    s = Similarity.between(p, m)
    root = math.sqrt(
        p.linear_density_kg_m * m.nominal_tension_N / (m.linear_density_kg_m * p.nominal_tension_N)
    )
    for n in range(6):
        eq51 = (m.initial_length_m / p.initial_length_m) * (
            p.initial_length_m / m.initial_length_m * root
        ) ** n
        assert s.coefficient_ratio(n) == pytest.approx(eq51, rel=1e-14)


def test_energy_is_tension_times_length(case):
    s = Similarity.between(case.prototype, case.model)
    assert s.ratio("energy") == pytest.approx(s.ratio("tension") * s.length_ratio, rel=1e-14)
    assert s.ratio("tension") == pytest.approx(144.0 / 7414.0, rel=1e-14)


positive = st.floats(min_value=1e-3, max_value=1e3, allow_nan=False)


@settings(max_examples=200, deadline=None)
@given(
    quantity=st.sampled_from(sorted(QUANTITY_DIMENSIONS)),
    value=st.floats(min_value=-1e6, max_value=1e6, allow_nan=False),
    rho=positive,
    tension=positive,
)
def test_converters_are_inverse(case, quantity, value, rho, tension):
    from dataclasses import replace

    model = replace(case.model.elevator, linear_density_kg_m=rho, nominal_tension_N=tension)
    s = Similarity.between(case.prototype, model)
    back = s.to_prototype(quantity, s.to_model(quantity, value))
    assert back == pytest.approx(value, rel=1e-13, abs=1e-300)


def test_unknown_quantity(case):
    from hoistcable.symbolic.errors import ParameterError

    s = Similarity.between(case.prototype, case.model)
    with pytest.raises(ParameterError, match="quantity = 'speed'"):
        s.ratio("speed")


def test_characteristic_groups_keys(case):
    assert list(characteristic_pi_groups(case.model)) == [
        "Pi1", "Pi2", "Pi4", "Pi5", "Pi6", "Pi7", "Pi8", "Pi9",
    ]  # fmt: skip
