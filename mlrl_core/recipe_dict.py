"""Recipes as plain dicts, for JSON checkpoints and TOML scenario files, checked field by field on the way in.

The dict mirrors the dataclasses of `recipe.py`: one key per field, tuples as lists, and a `kind` key where a
field takes one of several specs ("grid", "union", "product", "activation"; "primitive", "modules", "parallel").
A field with a default may be left out, and a field that is None is left out on the way out (TOML has no null).
`bins` takes one number or a list. `learner` takes a name, meaning that learner's defaults, or a table of its kind
and options, e.g. `learner = { kind = "q_learning", alpha = 0.5 }`; it is written out as the table. For example,
S3's bottom layer in a scenario file:

    [[hierarchy.layers]]
    id = "L1"
    level = 1

    [hierarchy.layers.space]
    kind = "union"
    a = { kind = "grid", variables = ["goal_persp_x", "goal_persp_y"], bins = 9 }
    b = { kind = "grid", variables = ["goal_omni_x", "goal_omni_y"], bins = 9 }

    [hierarchy.layers.actions]
    kind = "primitive"
    actuator = "wheels"
    labels = ["-,-", "-,0", "-,+", "0,-", "0,0", "0,+", "+,-", "+,0", "+,+"]
    rest = 4

    [hierarchy.auto]
    theta_cover = 0.6
"""

from __future__ import annotations

import dataclasses
import types
import typing
from collections.abc import Mapping
from functools import cache
from typing import Any, TypeVar

from .recipe import HierarchyRecipe, RecipeError, join_path

T = TypeVar("T")


def to_dict(spec: Any) -> dict[str, Any]:
    """A recipe (or any spec in it) as plain dicts, lists, strings and numbers."""
    out = _write(spec)
    assert isinstance(out, dict)
    return out


def from_dict(data: Any) -> HierarchyRecipe:
    """The recipe a plain dict describes; a RecipeError names the first wrong field."""
    return read(HierarchyRecipe, data)


def read(cls: type[T], data: Any, path: str = "") -> T:
    """An instance of the spec dataclass `cls` from a plain dict, every field checked."""
    if not isinstance(data, Mapping):
        raise RecipeError(path, f"must be a table of fields, got {_kind_of(data)}")
    hints = _hints(cls)
    fields = {f.name: f for f in dataclasses.fields(cls)}  # type: ignore[arg-type]
    allowed = list(fields) + (["kind"] if hasattr(cls, "kind") else [])
    for key in data:
        if key not in allowed:
            raise RecipeError(join_path(path, str(key)), f"unknown field; {cls.__name__} has {allowed}")
    if "kind" in data and data["kind"] != getattr(cls, "kind", None):
        raise RecipeError(join_path(path, "kind"), f"must be {getattr(cls, 'kind', None)!r}, got {data['kind']!r}")
    kwargs = {}
    for name, f in fields.items():
        if name in data:
            kwargs[name] = _read(hints[name], data[name], join_path(path, name))
        elif f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING:
            raise RecipeError(join_path(path, name), f"missing; {cls.__name__} needs it")
    try:
        return cls(**kwargs)
    except RecipeError as e:
        raise e.within(path) from None
    except ValueError as e:  # a core config's own check, e.g. ConstructionConfig's
        raise RecipeError(path, str(e)) from None


@cache
def _hints(cls: type) -> dict[str, Any]:
    return typing.get_type_hints(cls)


def _kind_of(value: Any) -> str:
    return f"{type(value).__name__} {value!r}"


def _read(hint: Any, value: Any, path: str) -> Any:
    origin = typing.get_origin(hint)
    if origin in (types.UnionType, typing.Union):
        return _read_union(typing.get_args(hint), value, path)
    if origin is tuple:
        (item, _) = typing.get_args(hint)
        if isinstance(value, str | bytes | Mapping) or not isinstance(value, list | tuple):
            raise RecipeError(path, f"must be a list, got {_kind_of(value)}")
        return tuple(_read(item, v, f"{path}[{k}]") for k, v in enumerate(value))
    if dataclasses.is_dataclass(hint):
        return read(hint, value, path)  # type: ignore[arg-type]
    if hint is bool:
        if not isinstance(value, bool):
            raise RecipeError(path, f"must be true or false, got {_kind_of(value)}")
        return value
    if hint is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise RecipeError(path, f"must be an integer, got {_kind_of(value)}")
        return value
    if hint is float:
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise RecipeError(path, f"must be a number, got {_kind_of(value)}")
        return float(value)
    if hint is str:
        if not isinstance(value, str):
            raise RecipeError(path, f"must be a string, got {_kind_of(value)}")
        return value
    raise TypeError(f"{path}: no reader for {hint!r}")  # a recipe field of a type this module does not know


def _read_union(options: tuple[Any, ...], value: Any, path: str) -> Any:
    if value is None and type(None) in options:
        return None
    options = tuple(o for o in options if o is not type(None))
    tagged = {o.kind: o for o in options if dataclasses.is_dataclass(o) and hasattr(o, "kind")}
    plain = tuple(o for o in options if o not in tagged.values())
    if tagged and (isinstance(value, Mapping) or not plain):  # a table; anything else, e.g. a learner's name, below
        if not isinstance(value, Mapping):
            raise RecipeError(path, f"must be a table with a kind among {list(tagged)}, got {_kind_of(value)}")
        if value.get("kind") not in tagged:
            raise RecipeError(join_path(path, "kind"), f"must be one of {list(tagged)}, got {value.get('kind')!r}")
        return read(tagged[value["kind"]], value, path)
    listed = isinstance(value, list | tuple)
    for o in plain:  # e.g. int | tuple[int, ...]: a list goes to the tuple, anything else to the scalar
        if (typing.get_origin(o) is tuple) == listed:
            return _read(o, value, path)
    return _read(plain[0], value, path)


def _write(value: Any) -> Any:
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        out: dict[str, Any] = {"kind": value.kind} if hasattr(value, "kind") else {}
        for f in dataclasses.fields(value):
            v = getattr(value, f.name)
            if v is not None:
                out[f.name] = _write(v)
        return out
    if isinstance(value, tuple | list):
        return [_write(v) for v in value]
    return value


__all__ = ["from_dict", "read", "to_dict"]
