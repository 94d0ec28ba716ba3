"""A toy pick-and-place world with two actuator groups: a mover on a track and a gripper (for `Parallel`)."""

from __future__ import annotations

import numpy as np

from mlrl_core import (
    Activation,
    Controller,
    Explorer,
    Grid,
    Hierarchy,
    Layer,
    Modules,
    Parallel,
    Primitive,
    TaskRunner,
    Timeouts,
    Variable,
)
from mlrl_core.control import Recorder

OBJECT_START = 1
MOVER = Primitive("mover", ("left", "stay", "right"), rest=1)
GRIPPER = Primitive("gripper", ("open", "close"), rest=0)


class PickPlace:
    """The mover walks a track; a closed gripper over the object picks it up, opening puts it down."""

    def __init__(self, seed: int = 0, track: int = 7) -> None:
        self.rng = np.random.default_rng(seed)
        self.track = track
        self.place = track - 2
        self.variables = (
            Variable("x", 0, track, "mover position"),
            Variable("obj", 0, track, "object position"),
            Variable("closed", 0, 2, "gripper closed"),
            Variable("holding", 0, 2, "object in the gripper"),
        )
        self.x = 0
        self.obj = OBJECT_START
        self.closed = False
        self.holding = False

    def spaces(self) -> dict[str, Grid]:
        v = {var.name: var for var in self.variables}
        return {
            "vehicle": Grid([v["x"]], self.track, name="mover"),
            "object": Grid([v["obj"]], self.track, name="object"),
            "gripper": Grid([v["closed"], v["holding"]], 2, name="gripper"),
        }

    def observe(self) -> dict[str, float]:
        return {"x": self.x + 0.5, "obj": self.obj + 0.5, "closed": self.closed + 0.5, "holding": self.holding + 0.5}

    def reset(self) -> dict[str, float]:
        self.x = int(self.rng.integers(self.track))
        self.obj = OBJECT_START
        self.closed = self.holding = False
        return self.observe()

    def target(self) -> dict[str, float]:
        """The task's target situation: the object on its place, the gripper open, the mover beside it."""
        return {"x": self.place + 0.5, "obj": self.place + 0.5, "closed": 0.5, "holding": 0.5}

    def done(self) -> bool:
        return self.obj == self.place and not self.closed

    def step(self, commands: dict[str, int]) -> dict[str, float]:
        self.x = int(np.clip(self.x + commands["mover"] - 1, 0, self.track - 1))
        close = commands["gripper"] == 1
        if close and not self.closed and self.x == self.obj:
            self.holding = True
        if not close:
            self.holding = False
        self.closed = close
        if self.holding:
            self.obj = self.x
        return self.observe()


TIMEOUTS = Timeouts(bottom=7, macro=13)


def learn_hierarchy(world: PickPlace, rng: np.random.Generator, lower_steps: int, upper_steps: int) -> Hierarchy:
    """S5 in miniature: mover, object and gripper layers with designer goals, and an upper layer whose action
    activates one mover module and one gripper module at once (`Parallel`)."""
    spaces = world.spaces()
    vehicle = Layer("V", 1, spaces["vehicle"], MOVER, gamma=0.9)
    obj = Layer("O", 1, spaces["object"], MOVER, gamma=0.9)
    gripper = Layer("G", 1, spaces["gripper"], GRIPPER, gamma=0.9)
    h = Hierarchy([vehicle, obj, gripper])
    # Learning stage for the lower modules: random commands for both actuators, each layer counting its own moves.
    recorders = [Recorder(layer, timeout=7) for layer in (vehicle, obj, gripper)]
    obs = world.reset()
    commands: dict[str, int] = {}
    for t in range(lower_steps):
        if t % 3 == 0:
            commands = {"mover": int(rng.integers(3)), "gripper": int(rng.integers(2))}
        states = h.states(obs)
        for r in recorders:
            r.step(states[r.layer.id], commands)
        obs = world.step(commands)
    # Designer-given goals, as in S5: reach the object, reach the place; gripper open, object held; object placed.
    vehicle.add_module(frozenset({OBJECT_START}))
    vehicle.add_module(frozenset({world.place}))
    gripper.add_module(frozenset({0}))  # open, nothing held: cell (0, 0)
    gripper.add_module(frozenset({3}))  # closed and holding: cell (1, 1)
    obj.add_module(frozenset({world.place}))
    for layer in (vehicle, obj, gripper):
        layer.plan()
    upper = Layer(
        "U",
        2,
        Activation([vehicle, obj, gripper], "pattern", threshold=1.0),
        Parallel((Modules(tuple(vehicle.modules)), Modules(tuple(gripper.modules)))),
        gamma=0.9,
    )
    h.add(upper)
    # The upper layer explores by activating random pairs of lower modules, which act greedily.
    controller = Controller(h, TIMEOUTS, rng)
    controller.take_control(upper, Explorer("explore U", upper.actions.n), record=True)
    obs = world.reset()
    for t in range(1, upper_steps + 1):
        obs = world.step(controller.act(obs))
        if t % 150 == 0:
            obs = world.reset()
            controller.interrupt()
    upper.plan()
    return h


def success_rate(world: PickPlace, runner: TaskRunner, episodes: int, max_steps: int) -> float:
    """The share of episodes from random starts that end with the object placed."""
    wins = 0
    for _ in range(episodes):
        obs = world.reset()
        runner.reset()
        for _ in range(max_steps):
            commands = runner.act(obs)
            if runner.reached:
                break
            obs = world.step(commands)
        wins += world.done()
    return wins / episodes
