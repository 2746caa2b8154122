"""The spec of a design sweep (TOML), validated whole before anything runs.

A spec is a case file (``base = "paper"`` and ``[prototype.*]`` / ``[model.*]``
overrides shared by every point, as ``--config`` takes) plus what to sweep::

    target = "prototype"                        # the system that moves
    studies = ["residual-energy", "largest-displacement"]

    [simulation]                                # the CVODES check of every profile
    modes = 30
    intervals = 200

    [[cases]]                                   # an explicit list of overrides ...
    name = "150 m rise"
    [[cases]]
    name = "80 m rise"
    "prototype.elevator.initial_length_m" = 101.0
    "prototype.elevator.final_length_m" = 21.0

    [grid]                                      # ... and/or every combination of these
    "prototype.elevator.max_velocity_m_s" = [4.0, 5.0]

    [[profiles]]                                # a list value gives one profile per value
    kind = "quintic"
    beta = [0.1, 0.25]
    [[profiles]]
    kind = "optimal"
    objective = "final-energy"
    duration_s = [38.0, 40.0]

For ``target = "model"`` the quintic's (and ruckig's) ``variant`` is the one of
:func:`planning.catalog.named_profile`: by default the case's own ``model_scaling``, which
scales the prototype's quintic, so it does not follow overrides of the model's limits;
``direct`` plans at them.

Override keys are the dotted paths of the case file (``prototype.elevator.car_mass_kg``,
quoted or as TOML dotted keys) and are checked by the case loader itself, so a bad one
gives the same one-line error as in a ``--config`` file. The points are every case (with
every grid combination) times every profile.
"""

from __future__ import annotations

import copy
import hashlib
import itertools
import json
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from hoistcable.planning.catalog import TARGETS, named_profile
from hoistcable.planning.limits import check_positive, check_range
from hoistcable.planning.optimal import OBJECTIVES
from hoistcable.planning.scaled import MODEL_VARIANTS
from hoistcable.symbolic.config import case_from_mapping, read_toml
from hoistcable.symbolic.errors import ParameterError
from hoistcable.symbolic.parameters import Case

__all__ = [
    "PROFILE_KINDS",
    "STUDIES",
    "Point",
    "Study",
    "SweepSpec",
    "load_spec",
    "spec_from_mapping",
]

CASE_KEYS = ("base", "prototype", "model")
SWEEP_KEYS = ("target", "studies", "simulation", "cases", "grid", "profiles")


def _whole(lo: int) -> Callable[[str, Any], int]:
    def check(key: str, value: Any) -> int:
        if isinstance(value, bool) or not isinstance(value, int) or value < lo:
            raise ParameterError(key, value, f"must be a whole number >= {lo}")
        return value

    return check


def _flag(key: str, value: Any) -> bool:
    if not isinstance(value, bool):
        raise ParameterError(key, value, "must be true or false")
    return value


def _choice(options: tuple[str, ...]) -> Callable[[str, Any], str]:
    def check(key: str, value: Any) -> str:
        if value not in options:
            raise ParameterError(key, value, "must be one of " + ", ".join(options))
        return value

    return check


def _positive(unit: str) -> Callable[[str, Any], float]:
    return lambda key, value: check_positive(key, value, unit)


def _beta(key: str, value: Any) -> float:
    return check_range(key, value, 0.0, 0.5)


@dataclass(frozen=True)
class ProfileKind:
    """A kind of profile the sweep plans: its parameters (name -> check) and defaults."""

    parameters: Mapping[str, Callable[[str, Any], Any]]
    defaults: Mapping[str, Any]
    label: Callable[[Mapping[str, Any]], str]
    # planned while the spec is checked (cheap), or only on the worker (an NLP)
    planned_in_check: bool


def _variant(p: Mapping[str, Any]) -> str:
    return "" if p["variant"] is None else f" ({p['variant']})"


def _quintic_label(p: Mapping[str, Any]) -> str:
    return f"quintic beta={p['beta']:.4g}{_variant(p)}"


def _ruckig_label(p: Mapping[str, Any]) -> str:
    jerk = p["max_jerk_m_s3"]
    limits = "the quintic's jerk" if jerk is None else f"jerk={jerk:.4g} m/s3"
    beta = "" if p["beta"] == 1 / 6 else f", quintic beta={p['beta']:.4g}"
    return f"ruckig {limits}{beta}{_variant(p)}"


PROFILE_KINDS: dict[str, ProfileKind] = {
    "quintic": ProfileKind(
        {"beta": _beta, "variant": _choice(MODEL_VARIANTS)},
        {"beta": 1 / 6, "variant": None},  # None: the case's model_scaling
        _quintic_label,
        True,
    ),
    "ruckig": ProfileKind(
        {"max_jerk_m_s3": _positive("m/s^3"), "beta": _beta, "variant": _choice(MODEL_VARIANTS)},
        {"max_jerk_m_s3": None, "beta": 1 / 6, "variant": None},
        _ruckig_label,
        True,
    ),
    "optimal": ProfileKind(
        {
            "objective": _choice(OBJECTIVES),
            "duration_s": _positive("s"),
            "energy_max_J": _positive("J"),
            "max_jerk_m_s3": _positive("m/s^3"),
            "modes": _whole(1),
            "intervals": _whole(4),
            "continuous_jerk": _flag,
            "max_iter": _whole(1),
        },
        {
            "objective": "final-energy",
            "duration_s": None,
            "energy_max_J": None,
            "max_jerk_m_s3": None,
            "modes": 10,
            "intervals": 40,
            "continuous_jerk": False,
            "max_iter": 300,
        },
        lambda p: (
            f"optimal {p['objective']}"
            + ("" if p["duration_s"] is None else f" T={p['duration_s']:.4g} s")
            + ("" if p["energy_max_J"] is None else f" E<={p['energy_max_J']:.4g} J")
            + f" n={p['modes']} N={p['intervals']}"
        ),
        False,
    ),
}


@dataclass(frozen=True)
class Study:
    """What a point reads off the CVODES response of its profile: a column and how."""

    column: str
    value: Callable[[Any], float]  # SimulationResult -> value


STUDIES: dict[str, Study] = {
    "residual-energy": Study("residual_energy_J", lambda r: float(r.energy_J[-1])),
    "largest-displacement": Study(
        "largest_displacement_m", lambda r: float(np.max(np.abs(r.particle_displacement_m)))
    ),
}

SIMULATION_CHECKS = {"modes": _whole(1), "intervals": _whole(1)}
SIMULATION_DEFAULTS = {"modes": 30, "intervals": 200}


@dataclass(frozen=True)
class Point:
    """One case and one profile: what a worker needs, as plain data, and its identity.

    ``id`` is a hash of everything that determines the result, so that a rerun finds the
    points it has already computed."""

    id: str
    case_name: str
    overrides: dict[str, Any]  # every swept key, with this point's value
    target: str
    profile: dict[str, Any]
    profile_label: str
    task: dict[str, Any]

    @property
    def label(self) -> str:
        return f"{self.case_name} | {self.profile_label}"


@dataclass(frozen=True)
class SweepSpec:
    """The validated spec: its points in order, and what every point computes."""

    target: str
    studies: tuple[str, ...]
    simulation: dict[str, int]
    points: tuple[Point, ...]


def _table(key: str, value: Any) -> Mapping[str, Any]:
    if not isinstance(value, Mapping):
        raise ParameterError(key, value, "must be a table")
    return value


def _flatten(table: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    """``{"a": {"b": 1}}`` -> ``{"a.b": 1}``: quoted and TOML dotted keys alike."""
    out: dict[str, Any] = {}
    for name, value in table.items():
        key = f"{prefix}{name}"
        if isinstance(value, Mapping):
            out.update(_flatten(value, key + "."))
        else:
            out[key] = value
    return out


def _merge(base: dict[str, Any], overrides: Mapping[str, Any]) -> dict[str, Any]:
    merged = copy.deepcopy(base)
    for key, value in overrides.items():
        *path, last = key.split(".")
        node = merged
        for part in path:
            child = node.get(part)
            if not isinstance(child, dict):
                child = node[part] = {}
            node = child
        node[last] = value
    return merged


def _check_system_keys(overrides: Mapping[str, Any], prefix: str) -> None:
    """Override keys name a value of the prototype or the model (the loader checks the rest)."""
    for key in overrides:
        first = key.split(".", 1)[0]
        if first not in TARGETS or "." not in key:
            raise ParameterError.unknown_key(prefix + key, first, [f"{t}.…" for t in TARGETS])


def _case_sets(data: Mapping[str, Any]) -> list[tuple[str, dict[str, Any]]]:
    """(name, overrides) of every explicit case, each with every grid combination."""
    cases = data.get("cases", [{}])
    if not isinstance(cases, list) or not cases:
        raise ParameterError("cases", cases, "must be a non-empty list of tables ([[cases]])")
    named = []
    for i, entry in enumerate(cases):
        entry = dict(_table(f"cases[{i}]", entry))
        name = entry.pop("name", None)
        overrides = _flatten(entry)
        _check_system_keys(overrides, f"cases[{i}].")
        if name is None:
            name = ", ".join(f"{k.rsplit('.', 1)[-1]}={v}" for k, v in overrides.items())
        elif not isinstance(name, str) or not name:
            raise ParameterError(f"cases[{i}].name", name, "must be a non-empty string")
        named.append((name, overrides))
    if len({name for name, _ in named}) < len(named):
        raise ParameterError("cases", [n for n, _ in named], "names must differ")
    grid = _flatten(_table("grid", data.get("grid", {})))
    _check_system_keys(grid, "grid.")
    for key, values in grid.items():
        if not isinstance(values, list) or not values:
            raise ParameterError(f"grid.{key}", values, "must be a non-empty list of values")
    out = []
    for name, overrides in named:
        for combination in itertools.product(*grid.values()):
            extra = dict(zip(grid, combination, strict=True))
            clash = set(extra) & set(overrides)
            if clash:
                key = sorted(clash)[0]
                raise ParameterError(f"grid.{key}", grid[key], f"is set by case '{name}' too")
            label = ", ".join(f"{k.rsplit('.', 1)[-1]}={v}" for k, v in extra.items())
            out.append((", ".join(filter(None, (name, label))) or "base", {**overrides, **extra}))
    return out


def _profile_sets(data: Mapping[str, Any]) -> list[dict[str, Any]]:
    """Every profile of the spec, its parameters checked and defaults filled in."""
    profiles = data.get("profiles")
    if not isinstance(profiles, list) or not profiles:
        raise ParameterError(
            "profiles", profiles, "must be a non-empty list of tables ([[profiles]])"
        )
    out = []
    for i, entry in enumerate(profiles):
        entry = dict(_table(f"profiles[{i}]", entry))
        kind_name = entry.pop("kind", None)
        if kind_name not in PROFILE_KINDS:
            raise ParameterError(
                f"profiles[{i}].kind", kind_name, "must be one of " + ", ".join(PROFILE_KINDS)
            )
        kind = PROFILE_KINDS[kind_name]
        for name in entry:
            if name not in kind.parameters:
                raise ParameterError.unknown_key(f"profiles[{i}].{name}", name, kind.parameters)
        axes = {}
        for name, value in entry.items():
            values = value if isinstance(value, list) else [value]
            if not values:
                raise ParameterError(f"profiles[{i}].{name}", value, "must not be an empty list")
            axes[name] = [kind.parameters[name](f"profiles[{i}].{name}", v) for v in values]
        for combination in itertools.product(*axes.values()):
            params = {**kind.defaults, **dict(zip(axes, combination, strict=True))}
            if params.get("objective") == "min-time" and params["energy_max_J"] is None:
                raise ParameterError(
                    f"profiles[{i}].energy_max_J", None, "is needed for objective 'min-time'"
                )
            out.append({"kind": kind_name, **params})
    return out


def _value(case: Case, key: str) -> Any:
    """The value of a dotted case key in a built case (a base value where not overridden)."""
    value: Any = case
    for part in key.split("."):
        value = getattr(value, part)
    return value


def _point_id(task: Mapping[str, Any]) -> str:
    text = json.dumps(task, sort_keys=True, allow_nan=False)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def spec_from_mapping(data: Mapping[str, Any]) -> SweepSpec:
    """Check a parsed spec whole: every key, every value, every point's case (built now),
    every profile that is cheap to plan (planned now). Raises :class:`ParameterError`."""
    for key in data:
        if key not in CASE_KEYS + SWEEP_KEYS:
            raise ParameterError.unknown_key(key, key, CASE_KEYS + SWEEP_KEYS)
    base = {k: copy.deepcopy(data[k]) for k in CASE_KEYS if k in data}
    target = data.get("target", "prototype")
    if target not in TARGETS:
        raise ParameterError("target", target, "must be 'prototype' or 'model'")
    studies = data.get("studies", list(STUDIES))
    if not isinstance(studies, list) or len(set(studies)) < len(studies):
        raise ParameterError("studies", studies, "must be a list of different study names")
    for name in studies:
        if name not in STUDIES:
            raise ParameterError("studies", name, "must be one of " + ", ".join(STUDIES))
    simulation = dict(SIMULATION_DEFAULTS)
    for key, value in _table("simulation", data.get("simulation", {})).items():
        if key not in SIMULATION_CHECKS:
            raise ParameterError.unknown_key(f"simulation.{key}", key, SIMULATION_CHECKS)
        simulation[key] = SIMULATION_CHECKS[key](f"simulation.{key}", value)
    profiles = _profile_sets(data)
    case_sets = _case_sets(data)
    swept = list(dict.fromkeys(key for _, overrides in case_sets for key in overrides))
    points = []
    for case_name, overrides in case_sets:
        table = _merge(base, overrides)
        case = case_from_mapping(table, name=case_name)  # the config's own checks
        values = {key: _value(case, key) for key in swept}
        for params in profiles:
            kind = PROFILE_KINDS[params["kind"]]
            if kind.planned_in_check:
                plan_profile(case, target, params)
            label = f"{case_name} | {kind.label(params)}"  # = Point.label
            task = {
                "case": table,
                "target": target,
                "profile": params,
                "studies": list(studies),
                "simulation": simulation,
            }
            points.append(
                Point(
                    id=_point_id(task),
                    case_name=case_name,
                    overrides=values,
                    target=target,
                    profile=params,
                    profile_label=kind.label(params),
                    task={**task, "name": case_name, "label": label},
                )
            )
    ids = [p.id for p in points]
    if len(set(ids)) < len(ids):
        raise ParameterError("profiles", "<repeated>", "two points of the spec are the same")
    return SweepSpec(target, tuple(studies), simulation, tuple(points))


def plan_profile(case: Case, target: str, params: Mapping[str, Any]):
    """The quintic or ruckig profile of ``params`` (the cheap kinds) for ``target``."""
    return named_profile(
        case,
        params["kind"],
        target,
        variant=params["variant"],
        beta=params["beta"],
        max_jerk_m_s3=params.get("max_jerk_m_s3"),
    )


def load_spec(path: str | Path) -> SweepSpec:
    """The validated spec in a TOML file."""
    return spec_from_mapping(read_toml(path, key="spec"))
