"""Structure, activations and the trace of a built hierarchy."""

import numpy as np

from mlrl_core import TaskRunner

from .test_construction import CONFIG, build
from .worlds import RoomsWorld


def test_structure_lists_levels_modules_and_edges() -> None:
    world = RoomsWorld(9, seed=1)
    builder = build(0, world)
    s = builder.hierarchy.structure()
    layers = builder.hierarchy.layers
    assert [lv["level"] for lv in s["levels"]] == list(range(1, len(layers) + 1))
    bottom = s["levels"][0]["layers"][0]
    assert bottom["n_states"] == 81 and bottom["action_space"] == "move (5)"
    assert [m["id"] for m in bottom["modules"]] == [f"L1.m{k}" for k in range(layers[0].n_modules)]
    assert bottom["modules"][0]["goal"].startswith("cell (")
    assert len(s["edges"]) == sum(up.n_modules * low.n_modules for low, up in zip(layers, layers[1:], strict=False))


def test_activations_follow_the_robot_and_trace_records_the_chain() -> None:
    world = RoomsWorld(9, seed=1)
    builder = build(0, world)
    h = builder.hierarchy
    goal_cell = next(iter(h.bottom.modules[0].goal))
    pos = (goal_cell // 9, goal_cell % 9)
    g = h.activations(h.states(world.observe(pos)))
    assert g["L1.m0"] == 1.0
    assert all(0.0 <= v <= 1.0 for v in g.values())
    assert len(g) == sum(layer.n_modules for layer in h.layers)

    runner = TaskRunner(h, world.observe((8, 8)), CONFIG.timeouts(), np.random.default_rng(0))
    obs = world.reset((0, 0))
    for _ in range(5):
        obs = world.step(runner.act(obs))
    steps = runner.controller.trace.last(5)
    assert [t.step for t in steps] == [1, 2, 3, 4, 5]
    assert all(len(t.chain) == len(h.layers) and len(t.states) == len(h.layers) for t in steps)
    assert steps[0].chain[0].startswith(("task@", "L"))


def test_snapshot_holds_activations_chain_states_and_structure() -> None:
    world = RoomsWorld(9, seed=1)
    builder = build(0, world)
    h = builder.hierarchy
    runner = TaskRunner(h, world.observe((8, 8)), CONFIG.timeouts(), np.random.default_rng(0))
    obs = world.reset((0, 0))
    obs = world.step(runner.act(obs))
    states = h.states(obs)
    snap = h.snapshot(states, runner.chain)
    assert snap["chain"] == runner.chain and len(snap["chain"]) == len(h.layers)
    assert snap["states"]["L1"] == "cell (0,1)"
    assert snap["g"] == h.activations(states)
    assert snap["structure"]["version"] == h.version
    assert [lv["level"] for lv in snap["structure"]["levels"]] == list(range(1, len(h.levels) + 1))
