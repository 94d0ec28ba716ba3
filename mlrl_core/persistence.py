"""Save and load a hierarchy: its structure, its layers' models and its modules' values, as a checkpoint folder.

A checkpoint folder holds `manifest.json` and one `.npz` file of arrays per layer (DESIGN 3.9). The manifest has
the schema version, the hierarchy's recipe as a dict (`recipe_dict.py`), the observation variables its bottom
layers read, the caller's config, and for every layer its array file with each array's shape and dtype. There is
no pickle anywhere: arrays are read with `allow_pickle=False`, everything else is JSON.

    save(hierarchy, "runs/s3/checkpoint", config={"scenario": "navigation", "seed": 0})
    hierarchy, config = load("runs/s3/checkpoint")

Loading checks everything before it returns: the version, every field of the manifest, that every file exists
and reads, and every array's shape and dtype against the manifest and against the recipe. Any fault raises a
`CheckpointError` naming the file and the field. Loading only reads, so a failed load changes nothing.

Saving is atomic. It writes into a temporary sibling folder, fsyncs every file and the folder, and then swaps it
into place with two renames: the old checkpoint aside, the new one in. If the second rename fails, the old one
goes back. So a crash never leaves a half-written checkpoint under the name, and an existing checkpoint is only
replaced by a complete one. A crash between the two renames leaves the old checkpoint intact beside the name, as
`.<name>.old-<token>`; loading the name then says so.
"""

from __future__ import annotations

import json
import os
import re
import secrets
import shutil
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from .hierarchy import Hierarchy
from .layer import Layer, winner_of
from .learners import QLearning
from .planning import Plan
from .recipe import RecipeError, VariableSpec, join_path
from .recipe_build import build, recipe_of, variables_of
from .recipe_dict import from_dict, read, to_dict

SCHEMA_VERSION = 2
"""The manifest layout this module writes. Version 2 gives each layer's learner as a table of its kind and options;
version 1 gave its name only, and such a checkpoint loads with that learner's default options."""
READABLE_VERSIONS = (1, 2)
"""The manifest layouts this module reads; one reader serves both, since a learner's name is still a valid recipe."""
FORMAT = "mlrl-lab checkpoint"
MANIFEST = "manifest.json"
_FILE_NAME = re.compile(r"[A-Za-z0-9_-][A-Za-z0-9_.-]*\.npz")


class CheckpointError(ValueError):
    """A checkpoint that cannot be saved or loaded; names the file and the field at fault."""

    def __init__(self, file: str, field: str, problem: str) -> None:
        self.file = file
        self.field = field
        self.problem = problem
        super().__init__(f"{file}: {field}: {problem}" if field else f"{file}: {problem}")


def expected_arrays(layer: Layer) -> dict[str, tuple[tuple[int | None, ...], str]]:
    """Every array a layer's file holds, with its shape (None: any length) and dtype."""
    n, a, m = layer.n_states, layer.actions.n, layer.n_modules
    out: dict[str, tuple[tuple[int | None, ...], str]] = {
        "counts_keys": ((None,), "int64"),  # (s * n_actions + a) * n_states + s', as TransitionModel keys them
        "counts_values": ((None,), "int64"),
        "visits": ((n,), "int64"),
        "total": ((), "int64"),
        "values": ((n, m), "float64"),
        "q": ((n, a, m), "float64"),
        "goal_mask": ((n, m), "bool"),
        "winner": ((n,), "int64"),
    }
    if isinstance(layer.learner, QLearning):
        out["transitions"] = ((None, 3), "int64")
    return out


def layer_arrays(layer: Layer) -> dict[str, np.ndarray]:
    """A layer's learned state as arrays: model counts, visits, total, values, Q, goal mask, winner (transitions)."""
    keys, values = layer.model.to_arrays()  # in insertion order, so sums replay exactly
    out = {
        "counts_keys": keys,
        "counts_values": values,
        "visits": np.asarray(layer.model.visits, dtype=np.int64),
        "total": np.asarray(layer.model.total, dtype=np.int64),
        "values": np.asarray(layer.values, dtype=np.float64),
        "q": np.asarray(layer.q, dtype=np.float64),
        "goal_mask": np.asarray(layer.goal_mask, dtype=bool),
        "winner": np.asarray(layer.winner, dtype=np.int64),
    }
    if isinstance(layer.learner, QLearning):
        out["transitions"] = np.asarray(layer.learner.transitions, dtype=np.int64).reshape(-1, 3)
    return out


def save(hierarchy: Hierarchy, folder: str | os.PathLike[str], *, config: Mapping[str, Any] | None = None) -> Path:
    """Write `hierarchy` (and the caller's JSON-able `config`) to the checkpoint folder `folder`, atomically."""
    target = Path(folder)
    config = dict(config or {})
    try:
        json.dumps(config, allow_nan=False)
    except (TypeError, ValueError) as e:
        problem = f"must be plain JSON data (dicts, lists, strings, numbers): {e}"
        raise CheckpointError(MANIFEST, "config", problem) from None
    try:
        recipe = recipe_of(hierarchy)
        variables = [to_dict(VariableSpec.of(v)) for v in variables_of(hierarchy)]
    except RecipeError as e:
        raise CheckpointError(MANIFEST, join_path("recipe", e.field), e.problem) from None
    if target.exists() and not (target.is_dir() and ((target / MANIFEST).is_file() or not any(target.iterdir()))):
        raise CheckpointError(str(target), "", "exists and is not a checkpoint folder; refusing to replace it")
    files = {}
    layers = []
    for i, layer in enumerate(hierarchy.layers):
        name = f"layer-{i:02d}.npz"
        files[name] = arrays = layer_arrays(layer)
        layers.append(
            {
                "id": layer.id,
                "file": name,
                "sweeps": int(layer.plan_state.sweeps),
                "replans": int(layer.replans),
                "stale": int(layer.stale),
                "arrays": {k: {"shape": list(v.shape), "dtype": v.dtype.name} for k, v in arrays.items()},
            }
        )
    manifest = {
        "format": FORMAT,
        "schema_version": SCHEMA_VERSION,
        "variables": variables,
        "recipe": to_dict(recipe),
        "config": config,
        "layers": layers,
    }
    target.parent.mkdir(parents=True, exist_ok=True)
    tmp = target.with_name(f".{target.name}.tmp-{secrets.token_hex(4)}")
    tmp.mkdir()
    try:
        for name, arrays in files.items():
            _write_npz(tmp / name, arrays)
        _write_bytes(tmp / MANIFEST, json.dumps(manifest, indent=2, allow_nan=False).encode())
        _fsync_dir(tmp)
        _swap(tmp, target)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return target


def _write_npz(path: Path, arrays: Mapping[str, np.ndarray]) -> None:
    with open(path, "wb") as f:
        np.savez(f, allow_pickle=False, **arrays)
        f.flush()
        os.fsync(f.fileno())


def _write_bytes(path: Path, data: bytes) -> None:
    with open(path, "wb") as f:
        f.write(data)
        f.flush()
        os.fsync(f.fileno())


def _fsync_dir(path: Path) -> None:
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def _swap(tmp: Path, target: Path) -> None:
    """Put the complete folder `tmp` in the place of `target`; on failure `target` is as it was."""
    backup = None
    if target.exists():
        backup = target.with_name(f".{target.name}.old-{secrets.token_hex(4)}")
        os.rename(target, backup)
    try:
        os.rename(tmp, target)
    except BaseException:
        if backup is not None:
            os.rename(backup, target)
        raise
    _fsync_dir(target.parent)
    if backup is not None:
        shutil.rmtree(backup, ignore_errors=True)


def load(folder: str | os.PathLike[str]) -> tuple[Hierarchy, dict[str, Any]]:
    """The hierarchy and the config saved in `folder`; a CheckpointError names what is wrong and nothing changes."""
    root = Path(folder)
    if not root.is_dir():
        left = sorted(p.name for p in root.parent.glob(f".{root.name}.old-*")) if root.parent.is_dir() else []
        hint = f"; an interrupted save left the previous checkpoint at {left[0]}" if left else ""
        raise CheckpointError(str(root), "", f"no checkpoint folder{hint}")
    manifest = _read_manifest(root / MANIFEST)
    try:
        variables = [
            read(VariableSpec, v, f"variables[{k}]").build() for k, v in enumerate(_get(manifest, "variables", list))
        ]
    except RecipeError as e:
        raise CheckpointError(MANIFEST, e.field, e.problem) from None
    try:
        recipe = from_dict(_get(manifest, "recipe", dict))
        hierarchy = build(recipe, variables)
    except RecipeError as e:
        raise CheckpointError(MANIFEST, join_path("recipe", e.field), e.problem) from None
    config = _get(manifest, "config", dict)
    entries = _get(manifest, "layers", list)
    if len(entries) != len(hierarchy.layers):
        raise CheckpointError(MANIFEST, "layers", f"lists {len(entries)} layers, the recipe {len(hierarchy.layers)}")
    for i, (entry, layer) in enumerate(zip(entries, hierarchy.layers, strict=True)):
        _load_layer(root, entry, layer, f"layers[{i}]")
    return hierarchy, config


def _read_manifest(path: Path) -> dict[str, Any]:
    if not path.is_file():
        raise CheckpointError(MANIFEST, "", "missing; a checkpoint folder holds one")
    try:
        manifest = json.loads(path.read_bytes().decode("utf-8"))
    except UnicodeDecodeError as e:
        raise CheckpointError(MANIFEST, "", f"is not UTF-8 text: {e}") from None
    except json.JSONDecodeError as e:
        raise CheckpointError(MANIFEST, "", f"is not valid JSON (line {e.lineno}, column {e.colno}): {e.msg}") from None
    if not isinstance(manifest, dict):
        raise CheckpointError(MANIFEST, "", f"must hold a JSON object, got {type(manifest).__name__}")
    if _get(manifest, "format", str) != FORMAT:
        raise CheckpointError(MANIFEST, "format", f"must be {FORMAT!r}, got {manifest['format']!r}")
    version = _get(manifest, "schema_version", int)
    if version not in READABLE_VERSIONS:
        raise CheckpointError(
            MANIFEST,
            "schema_version",
            f"{version} is not supported; this version of mlrl_core reads schema versions {list(READABLE_VERSIONS)}",
        )
    return manifest


def _get(table: Mapping[str, Any], key: str, kind: type, where: str = "") -> Any:
    """`table[key]`, which must be of type `kind` (bool is no int here)."""
    field = join_path(where, key)
    if key not in table:
        raise CheckpointError(MANIFEST, field, "missing")
    value = table[key]
    if not isinstance(value, kind) or (kind is int and isinstance(value, bool)):
        want = {int: "an integer", str: "a string", list: "a list", dict: "an object"}[kind]
        raise CheckpointError(MANIFEST, field, f"must be {want}, got {type(value).__name__} {value!r}")
    return value


def _load_layer(root: Path, entry: Any, layer: Layer, where: str) -> None:
    if not isinstance(entry, dict):
        raise CheckpointError(MANIFEST, where, f"must be an object, got {type(entry).__name__}")
    if _get(entry, "id", str, where) != layer.id:
        raise CheckpointError(MANIFEST, f"{where}.id", f"{entry['id']!r} is not the recipe's layer {layer.id!r}")
    name = _get(entry, "file", str, where)
    if not _FILE_NAME.fullmatch(name):
        raise CheckpointError(MANIFEST, f"{where}.file", f"{name!r} is not a plain .npz file name in the folder")
    counters = {k: _get(entry, k, int, where) for k in ("sweeps", "replans", "stale")}
    declared = _declared_arrays(_get(entry, "arrays", dict, where), layer, f"{where}.arrays")
    path = root / name
    if not path.is_file():
        raise CheckpointError(name, "", f"missing; the manifest lists it for layer {layer.id!r}")
    arrays = _read_npz(path, declared)
    _check_consistent(name, layer, arrays)
    _restore(layer, arrays, counters)


def _declared_arrays(table: dict[str, Any], layer: Layer, where: str) -> dict[str, tuple[tuple[int, ...], str]]:
    """The manifest's shapes and dtypes, checked against what the recipe's layer must hold."""
    expected = expected_arrays(layer)
    if set(table) != set(expected):
        missing, extra = sorted(set(expected) - set(table)), sorted(set(table) - set(expected))
        raise CheckpointError(
            MANIFEST, where, f"must list the arrays {sorted(expected)}; missing {missing}, unexpected {extra}"
        )
    out = {}
    for key, (shape, dtype) in expected.items():
        spec = table[key]
        at = f"{where}.{key}"
        if not isinstance(spec, dict):
            raise CheckpointError(MANIFEST, at, f"must be an object with shape and dtype, got {spec!r}")
        got = _get(spec, "shape", list, at)
        if len(got) != len(shape) or any(isinstance(d, bool) or not isinstance(d, int) or d < 0 for d in got):
            raise CheckpointError(MANIFEST, f"{at}.shape", f"must be {len(shape)} non-negative integers, got {got}")
        if any(e is not None and e != d for e, d in zip(shape, got, strict=True)):
            want = tuple("any" if e is None else e for e in shape)
            raise CheckpointError(
                MANIFEST,
                f"{at}.shape",
                f"{tuple(got)} does not fit layer {layer.id!r} "
                f"({layer.n_states} states, {layer.actions.n} actions, {layer.n_modules} modules): "
                f"want {want}",
            )
        if _get(spec, "dtype", str, at) != dtype:
            raise CheckpointError(MANIFEST, f"{at}.dtype", f"must be {dtype}, got {spec['dtype']!r}")
        out[key] = (tuple(got), dtype)
    return out


def _read_npz(path: Path, declared: dict[str, tuple[tuple[int, ...], str]]) -> dict[str, np.ndarray]:
    out = {}
    try:
        with np.load(path, allow_pickle=False) as z:
            if set(z.files) != set(declared):
                raise CheckpointError(
                    path.name, "", f"holds the arrays {sorted(z.files)}, the manifest lists {sorted(declared)}"
                )
            for key, (shape, dtype) in declared.items():
                try:
                    arr = z[key]
                except Exception as e:  # zipfile, zlib and numpy each raise their own kind for a damaged member
                    raise CheckpointError(path.name, key, f"cannot be read ({type(e).__name__}: {e})") from None
                if arr.dtype.name != dtype or arr.shape != shape:
                    raise CheckpointError(
                        path.name, key, f"is {arr.dtype.name} {arr.shape}, the manifest says {dtype} {shape}"
                    )
                out[key] = arr
    except CheckpointError:
        raise
    except Exception as e:  # not a zip, truncated, or a member stored with pickle
        raise CheckpointError(path.name, "", f"is not a readable .npz archive ({type(e).__name__}: {e})") from None
    return out


def _check_consistent(name: str, layer: Layer, arrays: dict[str, np.ndarray]) -> None:
    """The arrays agree with each other and with the recipe's layer."""
    n, a, m = layer.n_states, layer.actions.n, layer.n_modules
    keys, counts = arrays["counts_keys"], arrays["counts_values"]
    problems = [
        (len(keys) == len(counts), "counts_values", f"has {len(counts)} entries for {len(keys)} counts_keys"),
        (bool(np.all((keys >= 0) & (keys < n * a * n))), "counts_keys", f"must lie in [0, {n * a * n})"),
        (len(np.unique(keys)) == len(keys), "counts_keys", "must not repeat a transition"),
        (bool(np.all(counts >= 1)), "counts_values", "must be positive counts"),
        (
            int(counts.sum()) == int(arrays["total"]),
            "total",
            f"is {int(arrays['total'])}, the counts sum to {int(counts.sum())}",
        ),
        (np.array_equal(arrays["goal_mask"], layer.goal_mask), "goal_mask", "disagrees with the recipe's goals"),
        (
            bool(np.all(np.isfinite(arrays["values"])) and np.all(np.isfinite(arrays["q"]))),
            "values",
            "values and q must be finite",
        ),
        (bool(np.all((arrays["winner"] >= 0) & (arrays["winner"] <= m))), "winner", f"must lie in [0, {m}]"),
        (
            bool(np.all((arrays["values"] >= 0.0) & (arrays["values"] <= 1.0))),
            "values",
            "goal state activations must lie in [0, 1]",
        ),
        (bool(np.all(arrays["values"][arrays["goal_mask"]] == 1.0)), "values", "must be 1 on every module's goal"),
        (bool(np.all((arrays["q"] >= 0.0) & (arrays["q"] <= 1.0))), "q", "action values must lie in [0, 1]"),
        (
            np.array_equal(arrays["winner"], winner_of(arrays["values"])),
            "winner",
            "is not the module with the highest g",
        ),
    ]
    for ok, key, problem in problems:
        if not ok:
            raise CheckpointError(name, key, problem)
    if not np.array_equal(np.bincount(keys // (a * n), weights=counts, minlength=n), arrays["visits"]):
        raise CheckpointError(name, "visits", "disagree with the counts: visits[s] sums the counts from s")
    if "transitions" in arrays:
        t = arrays["transitions"]
        if not np.all((t >= 0) & (t < np.array([n, a, n]))):
            raise CheckpointError(name, "transitions", f"must be (state < {n}, action < {a}, next state < {n}) rows")
        if len(t) != int(arrays["total"]):
            raise CheckpointError(name, "transitions", f"holds {len(t)} transitions, the counts {int(arrays['total'])}")


def _restore(layer: Layer, arrays: dict[str, np.ndarray], counters: dict[str, int]) -> None:
    """Put the arrays into a freshly built layer."""
    layer.model.restore(arrays["counts_keys"], arrays["counts_values"], arrays["visits"], int(arrays["total"]))
    plan = Plan(arrays["values"].copy(), arrays["q"].copy(), counters["sweeps"])
    layer.restore(plan, arrays["winner"], replans=counters["replans"], stale=counters["stale"])
    if isinstance(layer.learner, QLearning):
        layer.learner.transitions = [(int(s), int(a), int(t)) for s, a, t in arrays["transitions"]]


__all__ = ["FORMAT", "SCHEMA_VERSION", "CheckpointError", "expected_arrays", "layer_arrays", "load", "save"]
