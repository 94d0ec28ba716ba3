"""Automatic construction (S3) and task execution in a grid world of rooms, where every answer is known."""

import numpy as np
import pytest

from mlrl_core import AutoConstruction, ConstructionConfig, TaskRunner
from mlrl_core.construction import assign_modules

from .worlds import RoomsWorld

CONFIG = ConstructionConfig(steps=(20_000, 20_000), theta_cover=0.6, gamma=0.9, hold_timeout=4, macro_timeout=21)


def build(seed: int, world: RoomsWorld, config: ConstructionConfig = CONFIG) -> AutoConstruction:
    builder = AutoConstruction(world.space(), world.actions(), config, np.random.default_rng(seed))
    obs = world.reset()
    while not builder.done:
        obs = world.step(builder.act(obs))
    return builder


@pytest.fixture(scope="module")
def rooms() -> tuple[RoomsWorld, AutoConstruction]:
    world = RoomsWorld(9, seed=1)
    return world, build(0, world)


def test_every_sufficiently_visited_state_is_covered(rooms) -> None:
    world, builder = rooms
    bottom = builder.hierarchy.bottom
    visited = bottom.model.visits >= CONFIG.min_visits
    assert visited.sum() == len(world.free)  # every free cell of the rooms
    assert np.all(bottom.values[visited].max(axis=1) >= CONFIG.theta_cover)
    assert 2 <= bottom.n_modules <= 16


def test_stacking_ends_with_a_single_top_module(rooms) -> None:
    _, builder = rooms
    layers = builder.hierarchy.layers
    assert len(layers) >= 2
    assert layers[-1].n_modules == 1
    assert all(low.n_modules > up.n_modules for low, up in zip(layers, layers[1:], strict=False))
    assert any("single module" in line for line in builder.growth_log)
    created = [line for line in builder.growth_log if "created" in line]
    assert len(created) == sum(layer.n_modules for layer in layers)


def test_the_hierarchy_reaches_every_cell_from_every_start(rooms) -> None:
    world, builder = rooms
    timeouts = CONFIG.timeouts()
    taken = shortest = 0
    for target in world.free:
        runner = TaskRunner(builder.hierarchy, world.observe(target), timeouts, np.random.default_rng(1))
        for start in world.free:
            runner.reset()
            obs = world.reset(start)
            d = world.distance(start, target)
            for _ in range(2 * d + 20):
                if world.pos == target:
                    break
                obs = world.step(runner.act(obs))
                taken += 1
            assert world.pos == target, f"from {start} to {target}: chain {runner.chain}"
            shortest += d
    assert taken < 1.5 * shortest  # hierarchical, so not optimal, but close


def test_control_descends_from_the_top(rooms) -> None:
    world, builder = rooms
    target, start = (8, 8), (0, 0)
    runner = TaskRunner(builder.hierarchy, world.observe(target), CONFIG.timeouts(), np.random.default_rng(1))
    obs = world.reset(start)
    levels = []
    while world.pos != target:
        obs = world.step(runner.act(obs))
        levels.append(runner.targets[runner.depth].layer.level)
    top = len(builder.hierarchy.layers)
    assert levels[0] == top
    assert levels == sorted(levels, reverse=True)
    assert runner.act(obs) == {"move": world.actions().rest} and runner.reached
    assert runner.controller.commands == {"move": world.actions().rest}  # what the viewer reports is what was sent


def test_same_seed_same_hierarchy() -> None:
    a = build(3, RoomsWorld(9, seed=2))
    b = build(3, RoomsWorld(9, seed=2))
    assert a.growth_log == b.growth_log
    for la, lb in zip(a.hierarchy.layers, b.hierarchy.layers, strict=True):
        np.testing.assert_array_equal(la.values, lb.values)
    c = build(4, RoomsWorld(9, seed=2))
    assert c.growth_log != a.growth_log


def test_assignment_skips_rarely_visited_states() -> None:
    world = RoomsWorld(9, seed=1)
    config = ConstructionConfig(steps=(200,), hold_timeout=4)
    builder = AutoConstruction(world.space(), world.actions(), config, np.random.default_rng(0))
    obs = world.reset((0, 0))
    for _ in range(199):
        obs = world.step(builder.act(obs))
    bottom = builder.hierarchy.bottom
    log = assign_modules(bottom, 0.6, min_visits=1000)
    assert log == [] and bottom.n_modules == 0


def test_progress_counts_steps() -> None:
    world = RoomsWorld(9, seed=1)
    builder = AutoConstruction(world.space(), world.actions(), CONFIG, np.random.default_rng(0))
    obs = world.reset()
    for _ in range(500):
        obs = world.step(builder.act(obs))
    p = builder.progress
    assert (p.steps_done, p.steps_total, p.level, p.done) == (500, 40_000, 1, False)
    while not builder.done:
        obs = world.step(builder.act(obs))
    p = builder.progress
    assert p.done and p.steps_total == p.steps_done  # the total it planned gives way to what it took


def test_bad_config_is_named() -> None:
    with pytest.raises(ValueError, match="theta_cover"):
        ConstructionConfig(theta_cover=0.0)
    with pytest.raises(ValueError, match="steps"):
        ConstructionConfig(steps=())


def test_assignment_gives_no_module_to_the_not_seen_state() -> None:
    from mlrl_core import Grid, Layer, Primitive, Variable

    layer = Layer("B", 1, Grid([Variable("x", 0, 3)], 3, lost=True, name="x"), Primitive("m", ("-", "+")), gamma=0.9)
    for _ in range(10):
        layer.observe(3, 0, 3)  # the robot sees nothing, often
        layer.observe(0, 1, 1)
        layer.observe(1, 1, 2)
    log = assign_modules(layer, 0.8, min_visits=5)
    assert all("not seen" not in line for line in log)
    assert sorted(next(iter(m.goal)) for m in layer.modules) == [0, 1]


def test_the_papers_q_learning_builds_a_hierarchy_that_reaches_its_targets() -> None:
    world = RoomsWorld(7, seed=1)
    config = ConstructionConfig(steps=(8000, 8000), hold_timeout=4, macro_timeout=21, learner="q_learning")
    builder = build(0, world, config)
    layers = builder.hierarchy.layers
    assert [la.learner.options.kind for la in layers] == ["q_learning"] * len(layers)
    assert len(layers) >= 2 and layers[-1].n_modules == 1
    reached = 0
    for target in world.free[::5]:
        runner = TaskRunner(builder.hierarchy, world.observe(target), config.timeouts(), np.random.default_rng(1))
        for start in world.free[::7]:
            runner.reset()
            obs = world.reset(start)
            for _ in range(2 * world.distance(start, target) + 20):
                if world.pos == target:
                    break
                obs = world.step(runner.act(obs))
            reached += world.pos == target
    assert reached == len(world.free[::5]) * len(world.free[::7])
    with pytest.raises(ValueError, match="unknown learner .sarsa.; the learners are"):
        ConstructionConfig(learner="sarsa")
