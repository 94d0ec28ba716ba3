"""A rebuilt or loaded hierarchy learns and holds as the one it was made from: its learners' options and the
timeouts of S3's construction travel in the recipe and the checkpoint."""

import json
from dataclasses import replace

import numpy as np
import pytest

from mlrl_core import (
    AutoConstruction,
    Controller,
    Explorer,
    Hierarchy,
    ModelBasedOptions,
    QLearning,
    QLearningOptions,
    TaskRunner,
    Timeouts,
)
from mlrl_core.persistence import load, save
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
from mlrl_core.recipe_dict import from_dict, to_dict

from .test_construction import CONFIG
from .worlds import RoomsWorld

TUNED = QLearningOptions(alpha=0.6, replay_sweeps=3)
ROUGH = ModelBasedOptions(tol=0.05)
TASKS = (((8, 8), (0, 0)), ((0, 8), (8, 0)), ((1, 1), (7, 6)))
"""(target, start) cells."""
S3 = replace(CONFIG, min_hold=2, learner=ModelBasedOptions(tol=1e-4))
"""S3 with holds the controller's defaults would change: in this deterministic world only min_hold shows."""


def tuned_recipe(world: RoomsWorld) -> HierarchyRecipe:
    """Two layers whose learners are away from their defaults: Q-learning below, a coarse planner above."""
    space = world.space()
    corners = [space.index(world.observe(p)) for p in ((0, 0), (8, 8), (0, 8), (8, 0))]
    bottom = LayerSpec(
        "L1",
        1,
        GridSpec(("x", "y"), 9, name="cell"),
        PrimitiveSpec("move", ("N", "S", "E", "W", "stay"), 4),
        TUNED,
        modules=tuple(ModuleSpec((s,)) for s in corners),
    )
    top = LayerSpec("L2", 2, ActivationSpec(("L1",)), ModulesSpec(("L1",)), ROUGH, modules=(ModuleSpec((1,)),))
    return HierarchyRecipe((bottom, top))


def explore(hierarchy: Hierarchy, layer_id: str, steps: int, seed: int) -> None:
    """Random behaviour at one layer, every held action it ends counted there; then every layer replans."""
    world = RoomsWorld(9, seed=seed)
    controller = Controller(hierarchy, Timeouts(bottom=2, macro=5), np.random.default_rng(seed))
    layer = hierarchy.layer(layer_id)
    controller.take_control(layer, Explorer(f"explore {layer_id}", layer.actions.n), record=True)
    obs = world.reset()
    for _ in range(steps):
        obs = world.step(controller.act(obs))
    for la in hierarchy.layers:
        la.plan()


def task_commands(hierarchy: Hierarchy, timeouts: Timeouts | None) -> list[dict[str, int]]:
    """The motor commands of a few tasks, each from a fixed start and seed."""
    world = RoomsWorld(9, seed=6)
    out = []
    for k, (target, start) in enumerate(TASKS):
        runner = TaskRunner(hierarchy, world.observe(target), timeouts, np.random.default_rng(k))
        obs = world.reset(start)
        for _ in range(60):
            out.append(runner.act(obs))
            obs = world.step(out[-1])
    return out


def test_learner_options_survive_the_recipe_and_a_checkpoint_and_learning_goes_on_alike(tmp_path) -> None:
    world = RoomsWorld(9, seed=1)
    recipe = tuned_recipe(world)
    original = build(recipe, world.variables)
    explore(original, "L1", 600, seed=2)
    explore(original, "L2", 300, seed=3)
    assert recipe_of(original) == recipe
    assert from_dict(json.loads(json.dumps(to_dict(recipe)))) == recipe
    folder = save(original, tmp_path / "tuned")
    loaded, _ = load(folder)
    rebuilt = build(from_dict(json.loads(json.dumps(to_dict(recipe_of(loaded))))), world.variables)
    for h in (loaded, rebuilt):
        assert [la.learner.options for la in h.layers] == [TUNED, ROUGH]
    forgetful, _ = load(folder)  # what a checkpoint that kept only the learner's name would learn on with
    forgetful.bottom.learner = QLearning(transitions=list(forgetful.bottom.learner.transitions))
    for h in (original, loaded, forgetful):
        explore(h, "L1", 300, seed=4)
        explore(h, "L2", 200, seed=5)
    for a, b in zip(original.layers, loaded.layers, strict=True):
        np.testing.assert_array_equal(a.q, b.q)
        np.testing.assert_array_equal(a.values, b.values)
    assert not np.allclose(forgetful.bottom.q, original.bottom.q, atol=1e-3)
    assert task_commands(loaded, None) == task_commands(original, None)


@pytest.fixture(scope="module")
def s3() -> AutoConstruction:
    world = RoomsWorld(9, seed=1)
    builder = AutoConstruction(world.space(), world.actions(), S3, np.random.default_rng(0))
    obs = world.reset()
    while not builder.done:
        obs = world.step(builder.act(obs))
    assert len(builder.hierarchy.layers) >= 2
    return builder


def test_an_s3_hierarchy_runs_with_its_construction_timeouts_after_a_checkpoint(s3, tmp_path) -> None:
    held = S3.timeouts()
    assert held.min_hold == 2 and s3.hierarchy.timeouts == held
    loaded, _ = load(save(s3.hierarchy, tmp_path / "s3"))
    assert loaded.timeouts == held
    assert [la.learner.options for la in loaded.layers] == [ModelBasedOptions(tol=1e-4)] * len(loaded.layers)
    target = RoomsWorld(9).observe((8, 8))
    assert TaskRunner(loaded, target, None, np.random.default_rng(0)).controller.timeouts == held
    assert task_commands(loaded, None) == task_commands(s3.hierarchy, held)
    assert task_commands(loaded, None) != task_commands(s3.hierarchy, Timeouts())


def test_a_version_1_checkpoint_names_its_learners_and_loads_with_their_defaults(tmp_path) -> None:
    world = RoomsWorld(9, seed=1)
    folder = save(build(tuned_recipe(world), world.variables), tmp_path / "old")
    manifest = json.loads((folder / "manifest.json").read_text())
    manifest["schema_version"] = 1
    for layer in manifest["recipe"]["layers"]:
        layer["learner"] = layer["learner"]["kind"]  # as version 1 wrote it
    (folder / "manifest.json").write_text(json.dumps(manifest))
    loaded, _ = load(folder)
    assert [la.learner.options for la in loaded.layers] == [QLearningOptions(), ModelBasedOptions()]
