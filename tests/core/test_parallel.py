"""Decomposed action spaces (S5): an upper layer activates one mover module and one gripper module at once."""

import numpy as np
import pytest

from mlrl_core import Hierarchy, Layer, Parallel, TaskRunner
from mlrl_core.control import Recorder

from .pickplace import GRIPPER, MOVER, TIMEOUTS, PickPlace, learn_hierarchy, success_rate


@pytest.fixture(scope="module")
def pickplace() -> tuple[PickPlace, Hierarchy]:
    world = PickPlace(0)
    return world, learn_hierarchy(world, np.random.default_rng(0), 6000, 8000)


def test_upper_state_is_the_pattern_of_goal_reached_bits(pickplace) -> None:
    world, h = pickplace
    upper = h.layer("U")
    assert upper.n_states == 2**5
    s = h.states(world.target())["U"]
    assert upper.describe(s) == "pattern V.m0=0 V.m1=1 O.m0=1 G.m0=1 G.m1=0"


def test_parallel_activation_does_pick_and_place(pickplace) -> None:
    world, h = pickplace
    runner = TaskRunner(h, world.target(), TIMEOUTS, np.random.default_rng(1))
    assert [t.layer.id for t in runner.targets] == ["U"]
    assert success_rate(world, runner, 20, 80) >= 0.95
    # Both actuator groups are driven by their own modules under one parallel activation.
    runner.reset()
    obs, used = world.reset(), set()
    for _ in range(80):
        used.update(runner.chain)
        if runner.reached:
            break
        obs = world.step(runner.act(obs))
    assert {"V.m0", "V.m1", "G.m1"} <= used


def test_parallel_splits_and_joins() -> None:
    p = Parallel((MOVER, GRIPPER))
    assert p.n == 6 and p.split(5) == (2, 1) and p.join((2, 1)) == 5
    with pytest.raises(ValueError, match="choice 3 is outside gripper"):
        p.join((0, 3))
    assert p.describe(p.join((0, 1))) == "mover left + gripper close"
    with pytest.raises(ValueError, match="at least two groups"):
        Parallel((MOVER,))


def test_recorder_counts_only_changes_of_its_own_state() -> None:
    world = PickPlace(0)
    vehicle = Layer("V", 1, world.spaces()["vehicle"], MOVER, gamma=0.9)
    rec = Recorder(vehicle, timeout=6)
    world.x = 0
    obs = world.observe()
    for cmd in [2, 2, 2, 1, 1]:
        rec.step(vehicle.state_of(obs), {"mover": cmd, "gripper": 0})
        obs = world.step({"mover": cmd, "gripper": 0})
    counts = vehicle.model.counts().toarray().reshape(7, 3, 7)
    assert counts[0, 2, 1] == 1 and counts[1, 2, 2] == 1 and counts[2, 2, 3] == 1
    assert vehicle.model.total == 3  # 'stay' has not timed out yet
