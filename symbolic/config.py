"""Loading parameter sets from TOML: the built-in paper case and users' own files.

A user file has the tables ``[prototype.*]`` and ``[model.*]`` (each like the built-in
files ``symbolic/data/prototype.toml`` and ``model.toml``). With ``base = "paper"`` it
starts from a built-in case and overrides only the keys it gives.
"""

from __future__ import annotations

import copy
import functools
import tomllib
import types
import typing
from collections.abc import Mapping
from dataclasses import MISSING, fields, is_dataclass
from importlib import resources
from pathlib import Path
from typing import Any

from hoistcable.symbolic.errors import ParameterError
from hoistcable.symbolic.lab import Lab, Material, Motor
from hoistcable.symbolic.parameters import Case, System

if typing.TYPE_CHECKING:
    from hoistcable.symbolic.building import Building

__all__ = [
    "BUILTIN_CASES",
    "build",
    "case_from_mapping",
    "lab_from_mapping",
    "load_case",
    "load_lab",
    "paper_building",
    "paper_case",
    "paper_lab",
    "read_toml",
]

BUILTIN_CASES = ("paper",)


def _builtin_table(name: str) -> dict[str, Any]:
    text = (
        resources.files("hoistcable.symbolic").joinpath("data", f"{name}.toml").read_text("utf-8")
    )
    return tomllib.loads(text)


def _builtin_case_table(name: str) -> dict[str, Any]:
    if name not in BUILTIN_CASES:
        raise ParameterError("base", name, f"must be a built-in case: {', '.join(BUILTIN_CASES)}")
    return {"prototype": _builtin_table("prototype"), "model": _builtin_table("model")}


def _dataclass_of(annotation: Any) -> type | None:
    """The dataclass in an annotation such as ``Drive | None``, or None."""
    if is_dataclass(annotation):
        return annotation  # type: ignore[return-value]
    if isinstance(annotation, types.UnionType) or typing.get_origin(annotation) is typing.Union:
        for arg in typing.get_args(annotation):
            if is_dataclass(arg):
                return arg
    return None


def build(cls: type, data: Mapping[str, Any], key: str = "", **given: Any) -> Any:
    """Construct the dataclass ``cls`` from a TOML table, nested tables included.

    Unknown keys, missing keys and bad values raise :class:`ParameterError` with the full
    dotted key (``key`` is the prefix, e.g. ``"model."``).
    """
    if not isinstance(data, Mapping):
        raise ParameterError(key.rstrip("."), data, "must be a table")
    hints = typing.get_type_hints(cls)
    names = {f.name for f in fields(cls)} - set(given)
    for name in data:
        if name not in names:
            raise ParameterError.unknown_key(key + name, name, names)
    kwargs = dict(given)
    for f in fields(cls):
        if f.name in given:
            continue
        if f.name not in data:
            if f.default is MISSING and f.default_factory is MISSING:
                raise ParameterError.missing_key(key + f.name)
            continue
        sub = _dataclass_of(hints[f.name])
        value = data[f.name]
        kwargs[f.name] = build(sub, value, f"{key}{f.name}.") if sub else value
    try:
        return cls(**kwargs)
    except ParameterError as error:
        raise error.prefixed(key) from None


def _merge(base: dict[str, Any], override: Mapping[str, Any]) -> dict[str, Any]:
    merged = copy.deepcopy(base)
    for name, value in override.items():
        if isinstance(value, Mapping) and isinstance(merged.get(name), dict):
            merged[name] = _merge(merged[name], value)
        else:
            merged[name] = copy.deepcopy(value)
    return merged


CASE_TABLES = ("prototype", "model", "building", "lab", "operation")


def case_from_mapping(data: Mapping[str, Any], name: str = "user") -> Case:
    """A :class:`Case` from a parsed case table (see the module docstring).

    The building is the file's ``[building]`` (over the one assumed for its prototype,
    :func:`~symbolic.building.default_building_table`, when the file says ``base``), or that
    assumed one; the lab is the file's ``[lab]`` over the paper's. ``model_scaling`` at the
    top level chooses how profiles reach the model (:data:`~symbolic.scaling.MODEL_SCALINGS`).
    """
    from hoistcable.symbolic.building import building_from_mapping, default_building_table
    from hoistcable.symbolic.operation import operation_from_mapping

    data = dict(data)
    base = data.pop("base", None)
    scaling = data.pop("model_scaling", None)
    if scaling is not None and not isinstance(scaling, str):
        raise ParameterError("model_scaling", scaling, "must be a string")
    given = {table for table in CASE_TABLES if table in data}
    if base is not None:
        if not isinstance(base, str):
            raise ParameterError("base", base, "must be the name of a built-in case")
        data = _merge(_builtin_case_table(base), data)
    for target in data:
        if target not in CASE_TABLES:
            valid = ["base", "model_scaling", *CASE_TABLES]
            raise ParameterError.unknown_key(target, target, valid)
    lab = lab_from_mapping(data.get("lab", {}))
    operation = operation_from_mapping(data.get("operation", {}))
    systems = {}
    for target in ("prototype", "model"):
        if target not in data:
            raise ParameterError.missing_key(target)
        systems[target] = build(System, data[target], f"{target}.", name=target)
    table = data.get("building")
    assumed = default_building_table(systems["prototype"].elevator)
    if table is None:
        table = assumed
    elif base is not None and isinstance(table, Mapping):
        table = {**assumed, **table}
    return Case(
        name=name,
        **systems,
        building=building_from_mapping(table),
        lab=lab,
        operation=operation,
        builtin_tables=frozenset(CASE_TABLES) - given,
        model_scaling_given=scaling,
    )


@functools.cache
def paper_case() -> Case:
    """The paper's prototype (Table 1) and model (Tables 2-3), from the built-in TOML files,
    in the building and lab assumed for them."""
    return case_from_mapping(_builtin_case_table("paper"), name="paper")


def paper_building() -> Building:
    """The building assumed for the paper's prototype (``symbolic/data/building.toml``)."""
    return paper_case().building


MAX_CONFIG_BYTES = 1 << 20  # a case is a few kB; a larger file is not one


def read_toml(path: str | Path, key: str = "--config") -> dict[str, Any]:
    """The table in a user's TOML file, or a ParameterError on ``key`` that says why it is
    not one."""
    path = Path(path)
    if path.is_dir():
        raise ParameterError(key, str(path), "must be a TOML file, not a folder")
    try:
        with path.open("rb") as handle:
            raw = handle.read(MAX_CONFIG_BYTES + 1)
    except OSError as error:
        raise ParameterError(
            key,
            str(path),
            f"cannot be read ({error.strerror}): must be a readable TOML file",
        ) from None
    if len(raw) > MAX_CONFIG_BYTES:
        raise ParameterError(key, str(path), f"must be at most {MAX_CONFIG_BYTES} bytes")
    if raw.startswith(b"\xef\xbb\xbf"):
        raise ParameterError(
            key,
            str(path),
            "must be UTF-8 without a byte-order mark (it starts with one, which the TOML "
            "reader refuses)",
            "save it as UTF-8 without BOM",
        )
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as error:
        raise ParameterError(
            key,
            str(path),
            f"must be UTF-8 text (TOML); byte 0x{raw[error.start]:02x} at offset {error.start} "
            "is not UTF-8",
            "a Latin-1 or binary file? save it as UTF-8",
        ) from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise ParameterError(key, str(path), f"must be valid TOML: {error}") from None
    except RecursionError:
        raise ParameterError(key, str(path), "must be valid TOML: nested too deeply") from None


def load_case(path: str | Path | None = None) -> Case:
    """The case in a user's TOML file, or the paper case when ``path`` is None."""
    if path is None:
        return paper_case()
    return case_from_mapping(read_toml(path), name=Path(path).stem)


def lab_from_mapping(data: Mapping[str, Any], key: str = "lab.") -> Lab:
    """A :class:`~symbolic.lab.Lab` from a ``[lab]`` table: the paper's lab with the keys it
    gives replaced (lists replace whole lists)."""
    if not isinstance(data, Mapping):
        raise ParameterError(key.rstrip("."), data, "must be a table")
    merged = {**_builtin_table("lab"), **data}
    given = {}
    for name, cls in (("materials", Material), ("motors", Motor)):
        items = merged.get(name)
        if isinstance(items, list):
            given[name] = tuple(
                build(cls, item, f"{key}{name}[{i}].") for i, item in enumerate(items)
            )
    return build(Lab, {k: v for k, v in merged.items() if k not in given}, key, **given)


@functools.cache
def paper_lab() -> Lab:
    """The paper's lab (Secs. 4-5), from the built-in ``lab.toml``."""
    return lab_from_mapping({})


def load_lab(path: str | Path | None = None) -> Lab:
    """The lab of a case file (:attr:`Case.lab`), the paper's when no file is given."""
    return load_case(path).lab
