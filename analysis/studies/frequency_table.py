"""Appendix A: string and fixed-fixed beam frequencies of a cable at its end of travel."""

from __future__ import annotations

from typing import Any

from hoistcable.symbolic.checks import check_count, check_instance, check_positive
from hoistcable.symbolic.frequencies import (
    fixed_beam_frequencies,
    pinned_beam_frequencies,
    string_frequencies,
)
from hoistcable.symbolic.parameters import System

__all__ = ["format_frequencies", "frequency_table"]


def frequency_table(
    system: System,
    *,
    modes: int = 5,
    length_m: float | None = None,
    tension_N: float | None = None,
    basis: str | None = None,
    basis_modes: int = 26,
) -> dict[str, Any]:
    """Frequencies [Hz] at ``length_m`` (default l_end) and ``tension_N`` (default T0).

    ``percent_difference`` is (beam − string)/beam x 100, the definition Tables 7 and 8
    use (their printed differences follow from their printed frequencies only that way).
    With ``basis``, the Galerkin model's frequencies at the same length and uniform
    tension (``basis_modes`` functions) and their error against the fixed beam's are added.
    """
    check_instance("system", system, System)
    check_count("modes", modes)
    e = system.elevator
    l = e.final_length_m if length_m is None else check_positive("length_m", length_m, "m")
    T = e.nominal_tension_N if tension_N is None else check_positive("tension_N", tension_N, "N")
    rho, EI = e.linear_density_kg_m, e.bending_stiffness_N_m2
    string = string_frequencies(T, rho, l, modes)
    beam = fixed_beam_frequencies(T, rho, EI, l, modes)
    pinned = pinned_beam_frequencies(T, rho, EI, l, modes)
    table = {
        "target": system.name,
        "length_m": l,
        "tension_N": T,
        "mode": list(range(1, modes + 1)),
        "fixed_beam_Hz": beam.tolist(),
        "pinned_beam_Hz": pinned.tolist(),
        "string_Hz": string.tolist(),
        "percent_difference": (100 * (beam - string) / beam).tolist(),
    }
    if basis is not None:
        from hoistcable.symbolic.cable import CableModel

        model = CableModel(system, max(basis_modes, modes), basis)
        galerkin = model.frozen_frequencies_Hz(l, tension_N=T)[:modes]
        table["basis"] = model.basis.name
        table["basis_modes"] = model.n
        table["galerkin_Hz"] = galerkin.tolist()
        table["galerkin_relative_error"] = (galerkin / beam - 1).tolist()
    return table


def format_frequencies(table: dict[str, Any]) -> str:
    out = [
        f"Natural frequencies of the {table['target']} at l = {table['length_m']:g} m, "
        f"T = {table['tension_N']:g} N (Appendix A)",
        f"{'mode':>4}  {'fixed beam [Hz]':>16}  {'pinned beam [Hz]':>17}  {'string [Hz]':>12}  {'diff [%]':>9}",
    ]
    for i, b, p, s, d in zip(
        table["mode"],
        table["fixed_beam_Hz"],
        table["pinned_beam_Hz"],
        table["string_Hz"],
        table["percent_difference"],
        strict=True,
    ):
        out.append(f"{i:>4}  {b:>16.5g}  {p:>17.5g}  {s:>12.5g}  {d:>9.3f}")
    out.append("diff = (fixed beam − string) / fixed beam, as in Tables 7-8")
    if "galerkin_Hz" in table:
        out.append(
            f"Galerkin model, {table['basis']} basis, n = {table['basis_modes']}: "
            + ", ".join(
                f"{f:.6g} Hz ({e:+.1e})"
                for f, e in zip(table["galerkin_Hz"], table["galerkin_relative_error"], strict=True)
            )
        )
    return "\n".join(out)
