"""Checkpoints: save, load, the same actions afterwards; clear errors for broken folders; atomic replacement."""

import hashlib
import json
import os
import re
import shutil
from pathlib import Path

import numpy as np
import pytest

from mlrl_core import AutoConstruction, ConstructionConfig, TaskRunner, Variable
from mlrl_core import persistence as persistence_module
from mlrl_core.persistence import SCHEMA_VERSION, CheckpointError, load, save
from mlrl_core.recipe import (
    ActivationSpec,
    GridSpec,
    HierarchyRecipe,
    LayerSpec,
    ModuleSpec,
    ModulesSpec,
    PrimitiveSpec,
)
from mlrl_core.recipe_build import build, recipe_of

from .test_construction import CONFIG
from .worlds import RoomsWorld

RUN = {"scenario": "rooms", "seed": 0, "theta_cover": 0.6, "note": "tests"}


@pytest.fixture(scope="module")
def built() -> AutoConstruction:
    world = RoomsWorld(9, seed=1)
    builder = AutoConstruction(world.space(), world.actions(), CONFIG, np.random.default_rng(0))
    obs = world.reset()
    while not builder.done:
        obs = world.step(builder.act(obs))
    assert len(builder.hierarchy.layers) >= 2 and builder.hierarchy.top.n_modules == 1
    return builder


@pytest.fixture
def folder(built, tmp_path) -> Path:
    return save(built.hierarchy, tmp_path / "ck", config=RUN)


def fingerprint(root: Path) -> dict[str, str]:
    """Every file under the folder's parent, by relative path, with a hash of its bytes."""
    base = root.parent
    return {
        str(p.relative_to(base)): hashlib.sha256(p.read_bytes()).hexdigest() for p in base.rglob("*") if p.is_file()
    }


def run_task(hierarchy, target, start, seed: int) -> list[tuple[dict, tuple]]:
    world = RoomsWorld(9, seed=5)
    runner = TaskRunner(hierarchy, world.observe(target), CONFIG.timeouts(), np.random.default_rng(seed))
    obs = world.reset(start)
    out = []
    for _ in range(80):
        commands = runner.act(obs)
        out.append((commands, tuple(runner.chain)))
        obs = world.step(commands)
    return out


def test_after_load_the_same_observations_give_the_same_actions_and_g(built, folder) -> None:
    loaded, config = load(folder)
    assert config == RUN
    world = RoomsWorld(9, seed=1)
    for pos in world.free:
        obs = world.observe(pos)
        assert loaded.activations(loaded.states(obs)) == built.hierarchy.activations(built.hierarchy.states(obs))
    for k, (target, start) in enumerate([((8, 8), (0, 0)), ((0, 8), (8, 0)), ((2, 6), (6, 2)), ((1, 1), (7, 6))]):
        a = run_task(built.hierarchy, target, start, seed=k)
        b = run_task(loaded, target, start, seed=k)
        assert a == b
        assert a[-1][0] == {"move": 4}  # the task was done: the rest command is held
        assert sum(c != {"move": 4} for c, _ in a) >= world.distance(start, target) > 0
    for la, lb in zip(built.hierarchy.layers, loaded.layers, strict=True):
        np.testing.assert_array_equal(la.q, lb.q)
        assert (la.model.total, la.replans, la.stale) == (lb.model.total, lb.replans, lb.stale)
        np.testing.assert_array_equal(la.model.probabilities().toarray(), lb.model.probabilities().toarray())
    assert recipe_of(loaded) == recipe_of(built.hierarchy)


def test_the_manifest_lists_version_recipe_files_shapes_and_dtypes(built, folder) -> None:
    manifest = json.loads((folder / "manifest.json").read_text())
    assert manifest["schema_version"] == SCHEMA_VERSION == 2
    assert manifest["recipe"]["layers"][0]["learner"] == {"kind": "model_based", "tol": 1e-6}
    assert manifest["variables"] == [
        {"name": "x", "low": 0.0, "high": 9.0, "doc": ""},
        {"name": "y", "low": 0.0, "high": 9.0, "doc": ""},
    ]
    assert manifest["config"] == RUN
    bottom = built.hierarchy.bottom
    entry = manifest["layers"][0]
    assert (entry["id"], entry["file"]) == ("L1", "layer-00.npz")
    assert entry["arrays"]["values"] == {"shape": [81, bottom.n_modules], "dtype": "float64"}
    assert entry["arrays"]["q"] == {"shape": [81, 5, bottom.n_modules], "dtype": "float64"}
    assert entry["arrays"]["goal_mask"]["dtype"] == "bool" and entry["arrays"]["total"]["shape"] == []
    assert manifest["recipe"]["layers"][1]["space"] == {
        "kind": "activation",
        "sources": ["L1"],
        "mode": "winner",
        "levels": 2,
        "name": "winner of L1",
    }
    files = [f"layer-{i:02d}.npz" for i in range(len(built.hierarchy.layers))] + ["manifest.json"]
    assert sorted(p.name for p in folder.iterdir()) == files
    with np.load(folder / "layer-00.npz", allow_pickle=False) as z:
        assert int(z["total"]) == bottom.model.total > 1000
        assert z["counts_values"].sum() == z["visits"].sum() == bottom.model.total
        np.testing.assert_array_equal(z["values"], bottom.values)


def q_learning_hierarchy():
    x = GridSpec(("x",), 5)
    move = PrimitiveSpec("move", ("-", "+"))
    recipe = HierarchyRecipe(
        (
            LayerSpec("L1", 1, x, move, "q_learning", 0.9, (ModuleSpec((0,)), ModuleSpec((4,), "right_end"))),
            LayerSpec("L2", 2, ActivationSpec(("L1",)), ModulesSpec(("L1",)), modules=(ModuleSpec((1,)),)),
        )
    )
    h = build(recipe, [Variable("x", 0.0, 5.0)])
    rng = np.random.default_rng(0)
    for _ in range(200):
        s, a = int(rng.integers(5)), int(rng.integers(2))
        h.bottom.observe(s, a, max(0, min(4, s + (1 if a else -1))))
    return h


def test_q_learning_layers_keep_their_transitions_and_go_on_learning_alike(tmp_path) -> None:
    h = q_learning_hierarchy()
    loaded, config = load(save(h, tmp_path / "q"))
    assert config == {}
    a, b = h.bottom, loaded.bottom
    assert b.learner.options.kind == "q_learning" and b.learner.transitions == a.learner.transitions
    assert len(b.learner.transitions) == 200 and [m.id for m in b.modules] == ["L1.m0", "L1.right_end"]
    np.testing.assert_array_equal(a.q, b.q)
    for layer in (a, b):
        layer.observe(3, 1, 4)
        layer.plan()
    np.testing.assert_array_equal(a.values, b.values)
    assert b.values[4, 1] == 1.0 and 0.8 < b.values[3, 1] <= 1.0


def test_a_checkpoint_taken_during_the_learning_stage_keeps_the_counts(tmp_path) -> None:
    world = RoomsWorld(9, seed=1)
    builder = AutoConstruction(world.space(), world.actions(), CONFIG, np.random.default_rng(0))
    obs = world.reset()
    for _ in range(500):
        obs = world.step(builder.act(obs))
    bottom = builder.hierarchy.bottom
    loaded, _ = load(save(builder.hierarchy, tmp_path / "early"))
    assert loaded.bottom.n_modules == 0 and loaded.bottom.values.shape == (81, 0)
    assert loaded.bottom.model.total == bottom.model.total > 100
    np.testing.assert_array_equal(loaded.bottom.model.visits, bottom.model.visits)
    assert (loaded.bottom.model.counts() != bottom.model.counts()).nnz == 0


def edit_manifest(folder: Path, change) -> None:
    manifest = json.loads((folder / "manifest.json").read_text())
    change(manifest)
    (folder / "manifest.json").write_text(json.dumps(manifest))


def rewrite_npz(path: Path, **replace) -> None:
    with np.load(path, allow_pickle=False) as z:
        arrays = {k: z[k] for k in z.files}
    arrays.update(replace)
    with open(path, "wb") as f:
        np.savez(f, **arrays)


def set_path(manifest: dict, keys: list, value) -> None:
    for k in keys[:-1]:
        manifest = manifest[k]
    if value is KeyError:
        del manifest[keys[-1]]
    else:
        manifest[keys[-1]] = value


@pytest.mark.parametrize(
    ("keys", "value", "message"),
    [
        (
            ["schema_version"],
            3,
            "manifest.json: schema_version: 3 is not supported; this version of mlrl_core reads schema versions [1, 2]",
        ),
        (["schema_version"], KeyError, "manifest.json: schema_version: missing"),
        (["schema_version"], "1", "manifest.json: schema_version: must be an integer, got str '1'"),
        (["format"], "zip", "manifest.json: format: must be 'mlrl-lab checkpoint', got 'zip'"),
        (["layers"], KeyError, "manifest.json: layers: missing"),
        (["config"], [], "manifest.json: config: must be an object, got list []"),
        (["layers", 0, "file"], "../x.npz", "manifest.json: layers[0].file: '../x.npz' is not a plain .npz file name"),
        (
            ["layers", 0, "arrays", "values", "shape"],
            [81, 2],
            "manifest.json: layers[0].arrays.values.shape: (81, 2) does not fit layer 'L1' (81 states, 5 actions,",
        ),
        (
            ["layers", 0, "arrays", "q", "dtype"],
            "float32",
            "manifest.json: layers[0].arrays.q.dtype: must be float64, got 'float32'",
        ),
        (["layers", 0, "arrays", "winner"], KeyError, "manifest.json: layers[0].arrays: must list the arrays "),
        (["layers", 1, "id"], "L9", "manifest.json: layers[1].id: 'L9' is not the recipe's layer 'L2'"),
        (
            ["recipe", "layers", 1, "space", "mode"],
            "mean",
            "manifest.json: recipe.layers[1].space.mode: must be one of",
        ),
        (
            ["recipe", "layers", 0, "space", "variables"],
            ["x", "z"],
            "manifest.json: recipe.layers[0] ('L1').space.variables[1]: unknown variable 'z'",
        ),
        (["variables", 0, "high"], -1.0, "manifest.json: variables[0]: Variable 'x': need finite low < high"),
        (
            ["recipe", "layers", 0, "learner", "tol"],
            0,
            "manifest.json: recipe.layers[0].learner: tol must be a positive number, got 0.0",
        ),
        (
            ["recipe", "layers", 1, "learner"],
            {"kind": "model_based", "sweeps": 3},
            "manifest.json: recipe.layers[1].learner.sweeps: unknown field; ModelBasedOptions has ['tol', 'kind']",
        ),
    ],
)
def test_a_broken_manifest_gets_a_clear_error_and_changes_nothing(folder, keys, value, message) -> None:
    edit_manifest(folder, lambda m: set_path(m, keys, value))
    before = fingerprint(folder)
    with pytest.raises(CheckpointError) as e:
        load(folder)
    assert str(e.value).startswith(message), str(e.value)
    assert fingerprint(folder) == before


def test_a_manifest_that_is_not_json_or_missing(folder) -> None:
    (folder / "manifest.json").write_text('{"schema_version": 1,\n  "layers": [}')
    with pytest.raises(CheckpointError, match=r"^manifest.json: is not valid JSON \(line 2, column 14\)"):
        load(folder)
    (folder / "manifest.json").write_text("[1, 2]")
    with pytest.raises(CheckpointError, match=r"^manifest.json: must hold a JSON object, got list$"):
        load(folder)
    (folder / "manifest.json").unlink()
    with pytest.raises(CheckpointError, match=r"^manifest.json: missing; a checkpoint folder holds one$"):
        load(folder)
    with pytest.raises(CheckpointError, match=r"nowhere: no checkpoint folder$"):
        load(folder.parent / "nowhere")


def test_a_missing_truncated_or_wrong_array_file_gets_a_clear_error(folder, built) -> None:
    n = built.hierarchy.bottom.n_modules
    data = (folder / "layer-00.npz").read_bytes()
    (folder / "layer-00.npz").write_bytes(data[: len(data) // 2])
    with pytest.raises(CheckpointError, match=r"^layer-00.npz: is not a readable .npz archive \(BadZipFile: "):
        load(folder)
    (folder / "layer-00.npz").write_bytes(data)
    rewrite_npz(folder / "layer-00.npz", values=np.zeros((81, n), dtype=np.float32))
    with pytest.raises(CheckpointError, match=rf"^layer-00.npz: values: is float32 \(81, {n}\), the manifest says "):
        load(folder)
    rewrite_npz(folder / "layer-00.npz", values=np.zeros((81, n + 1)))
    with pytest.raises(CheckpointError, match=rf"^layer-00.npz: values: is float64 \(81, {n + 1}\), the manifest "):
        load(folder)
    rewrite_npz(folder / "layer-00.npz", values=np.array([[None] * n] * 81, dtype=object))
    with pytest.raises(CheckpointError, match=r"^layer-00.npz: values: cannot be read \(ValueError: Object arrays"):
        load(folder)
    (folder / "layer-00.npz").write_bytes(data)
    rewrite_npz(folder / "layer-00.npz", total=np.array(3, dtype=np.int64))
    with pytest.raises(CheckpointError, match=r"^layer-00.npz: total: is 3, the counts sum to \d+"):
        load(folder)
    (folder / "layer-00.npz").write_bytes(data)
    (folder / "layer-01.npz").unlink()
    before = fingerprint(folder)
    with pytest.raises(CheckpointError, match=r"^layer-01.npz: missing; the manifest lists it for layer 'L2'$"):
        load(folder)
    assert fingerprint(folder) == before


def test_arrays_that_disagree_with_the_recipe(folder, built) -> None:
    data = (folder / "layer-00.npz").read_bytes()
    with np.load(folder / "layer-00.npz", allow_pickle=False) as z:
        mask, visits = z["goal_mask"], z["visits"]
    rewrite_npz(folder / "layer-00.npz", goal_mask=~mask)
    with pytest.raises(CheckpointError, match=r"^layer-00.npz: goal_mask: disagrees with the recipe's goals$"):
        load(folder)
    (folder / "layer-00.npz").write_bytes(data)
    rewrite_npz(folder / "layer-00.npz", visits=visits + 1)
    with pytest.raises(CheckpointError, match=r"^layer-00.npz: visits: disagree with the counts"):
        load(folder)


def test_saving_replaces_a_checkpoint_whole_and_leaves_no_temporary_folder(built, folder) -> None:
    other = q_learning_hierarchy()
    save(other, folder, config={"run": 2})
    loaded, config = load(folder)
    assert config == {"run": 2} and [la.id for la in loaded.layers] == ["L1", "L2"] and loaded.bottom.n_states == 5
    assert sorted(p.name for p in folder.parent.iterdir()) == ["ck"]
    assert sorted(p.name for p in folder.iterdir()) == ["layer-00.npz", "layer-01.npz", "manifest.json"]


def test_a_failed_save_leaves_the_previous_checkpoint_intact(built, folder, monkeypatch) -> None:
    before = fingerprint(folder)
    with pytest.raises(
        CheckpointError, match=r"^manifest.json: config: must be plain JSON data .*not JSON serializable"
    ):
        save(q_learning_hierarchy(), folder, config={"rng": np.random.default_rng(0)})
    assert fingerprint(folder) == before

    calls = []
    real_write = persistence_module._write_npz

    def failing_write(path, arrays) -> None:
        calls.append(path.name)
        if len(calls) == 2:
            raise OSError(28, "No space left on device")
        real_write(path, arrays)

    monkeypatch.setattr(persistence_module, "_write_npz", failing_write)
    with pytest.raises(OSError, match="No space left"):
        save(q_learning_hierarchy(), folder)
    assert calls == ["layer-00.npz", "layer-01.npz"]
    assert fingerprint(folder) == before
    monkeypatch.undo()

    real_rename = os.rename

    def failing_rename(src, dst) -> None:
        if Path(src).name.startswith(".ck.tmp-"):
            raise OSError(5, "Input/output error")
        real_rename(src, dst)

    monkeypatch.setattr(persistence_module.os, "rename", failing_rename)
    with pytest.raises(OSError, match="Input/output error"):
        save(q_learning_hierarchy(), folder)
    monkeypatch.undo()
    assert fingerprint(folder) == before  # the old checkpoint was put back under its name
    loaded, config = load(folder)
    assert config == RUN and [la.n_modules for la in loaded.layers] == [la.n_modules for la in built.hierarchy.layers]


def test_save_refuses_to_replace_a_folder_that_is_no_checkpoint(built, tmp_path) -> None:
    notes = tmp_path / "notes"
    notes.mkdir()
    (notes / "thesis.txt").write_text("precious")
    with pytest.raises(CheckpointError, match=r"notes: exists and is not a checkpoint folder; refusing to replace it$"):
        save(built.hierarchy, notes)
    assert (notes / "thesis.txt").read_text() == "precious" and sorted(p.name for p in tmp_path.iterdir()) == ["notes"]
    empty = tmp_path / "empty"
    empty.mkdir()
    assert load(save(built.hierarchy, empty))[1] == {}


def test_a_save_interrupted_between_its_renames_is_reported(folder) -> None:
    backup = folder.with_name(".ck.old-1234abcd")
    os.rename(folder, backup)
    with pytest.raises(
        CheckpointError,
        match=r"ck: no checkpoint folder; an interrupted save left the previous "
        r"checkpoint at \.ck\.old-1234abcd$",
    ):
        load(folder)
    shutil.move(backup, folder)
    assert load(folder)[1] == RUN


@pytest.mark.parametrize(
    ("mutate", "message"),
    [
        (lambda a: a.__setitem__("values", a["values"] * 5.0), "goal state activations must lie in [0, 1]"),
        (lambda a: a.__setitem__("values", np.where(a["goal_mask"], 0.5, a["values"])), "must be 1 on"),
        (lambda a: a.__setitem__("q", a["q"] - 2.0), "action values must lie in [0, 1]"),
        (
            lambda a: a.__setitem__("winner", (a["winner"] + 1) % (a["values"].shape[1] + 1)),
            "is not the module with the highest g",
        ),
    ],
)
def test_learned_values_out_of_range_are_refused(tmp_path, mutate, message) -> None:  # type: ignore[no-untyped-def]
    world = RoomsWorld(5, seed=0)
    config = ConstructionConfig(steps=(2000, 1000), hold_timeout=4, macro_timeout=11)
    builder = AutoConstruction(world.space(), world.actions(), config, np.random.default_rng(0))
    obs = world.reset()
    while not builder.done:
        obs = world.step(builder.act(obs))
    folder = tmp_path / "ckpt"
    save(builder.hierarchy, folder)
    layer_file = next(folder.glob("layer-*.npz"))
    arrays = dict(np.load(layer_file, allow_pickle=False))
    mutate(arrays)
    np.savez(layer_file, **arrays)
    with pytest.raises(CheckpointError, match=re.escape(message)):
        load(folder)
