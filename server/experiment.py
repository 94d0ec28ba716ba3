"""One experiment: a scenario's world and its learner, stepped by the worker or by the headless CLI.

It knows nothing of processes or HTTP: the worker calls `learn` and `step_episode` in small chunks and publishes
what `snapshot` returns.
"""

from __future__ import annotations

from typing import Any

import numpy as np

import scenarios
from mlrl_core import Hierarchy, Observation, TaskRunner, auto_construction
from mlrl_core.adapter import EnvDriver
from scenarios.recipe import hierarchy_recipe, wheel_actions
from scenarios.scenario import Scenario

WHEELS = wheel_actions().actuator


def ended_by(info: dict[str, Any]) -> str:
    """What ended an episode, from the env's last info: "success", "failure" (the task's failure test) or "time
    limit"."""
    if info["success"]:
        return "success"
    return "failure" if info.get("failure") else "time limit"


class Experiment:
    """A scenario's world, its automatic construction (S3) and, once built, task runs on the hierarchy."""

    def __init__(self, scenario: str | Scenario, seed: int, learning_scale: float = 1.0) -> None:
        self.scenario = scenarios.load_scenario(scenario) if isinstance(scenario, str) else scenario
        self.seed = seed
        self.env = scenarios.make_env(self.scenario, seed=seed)
        self.world = self.env.unwrapped
        self.recipe = hierarchy_recipe(self.scenario, learning_scale)
        self.builder = auto_construction(self.recipe, self.world.variables, np.random.default_rng(seed))
        self.driver = EnvDriver(self.env, self.world.named, lambda commands: commands[WHEELS])
        self.driver.reset(seed=seed)
        self._runner: TaskRunner | None = None
        self._episode_steps = 0

    @property
    def hierarchy(self) -> Hierarchy:
        return self.builder.hierarchy

    @property
    def learning_done(self) -> bool:
        return self.builder.done

    @property
    def progress(self) -> dict[str, int]:
        p = self.builder.progress
        return {
            "steps_done": p.steps_done,
            "steps_total": p.steps_total,
            "level": p.level,
            "levels_built": p.levels_built,
        }

    @property
    def _obs(self) -> Observation:
        assert self.driver.obs is not None
        return self.driver.obs

    def learn(self, max_steps: int) -> int:
        """Advance the learning stage by up to `max_steps` control steps; returns the steps taken."""
        return self.driver.learn(self.builder, max_steps)

    def task_names(self) -> list[str]:
        return list(self.scenario.tasks)

    def start_episode(self, task: str, seed: int) -> None:
        """Place the robot for `task` and hand control to the hierarchy."""
        if task not in self.scenario.tasks:
            raise ValueError(f"unknown task {task!r}; scenario {self.scenario.name!r} has {self.task_names()}")
        if not self.learning_done:
            raise RuntimeError("the learning stage is not finished; tasks run on the built hierarchy")
        self._runner = self.task_runner(task, seed)
        self.driver.reset(seed, {"task": task})
        self._episode_steps = 0

    def task_runner(self, task: str, seed: int) -> TaskRunner:
        """A runner of `task` on the hierarchy, as the lab runs tasks: the hierarchy's own holds and the scenario's
        tolerance among near-best actions."""
        target = self.world.named(self.world.target_observation(task))
        near = self.scenario.hierarchy.task_near_steps
        return TaskRunner(self.hierarchy, target, None, np.random.default_rng(seed), near_steps=near)

    def step_episode(self) -> dict[str, Any] | None:
        """One control step of the running episode; the result once it has ended."""
        if self._runner is None:
            raise RuntimeError("no episode is running; call start_episode first")
        ended, _, info = self.driver.step(self._runner)
        self._episode_steps += 1
        if ended:
            return {"success": bool(info["success"]), "steps": self._episode_steps, "ended_by": ended_by(info)}
        return None

    def run_episode(self, task: str, seed: int) -> dict[str, Any]:
        """A whole episode at full speed."""
        self.start_episode(task, seed)
        while (result := self.step_episode()) is None:
            pass
        return result

    def hierarchy_structure(self) -> dict[str, Any]:
        structure = self.hierarchy.structure()
        structure["growth_log"] = list(self.builder.growth_log)
        return structure

    def activations(self) -> dict[str, Any]:
        controller = self._runner.controller if self._runner is not None else self.builder.controller
        states = self.hierarchy.states(self._obs)
        chain = self._runner.chain if self._runner is not None else controller.chain
        return {
            "g": self.hierarchy.activations(states),
            "chain": chain,
            "states": self.hierarchy.describe_states(states),
            "action": controller.commands.get(WHEELS, -1),
        }

    def snapshot(self) -> dict[str, Any]:
        """What the viewer and REST need of this instant."""
        return {
            "poses": self.world.world.body_poses(),
            "observation": {k: (None if v != v else float(v)) for k, v in self._obs.items()},
            "activations": self.activations(),
        }

    def scene(self) -> list[dict[str, Any]]:
        return self.world.world.scene()

    def render_perspective(self) -> np.ndarray:
        return self.world.render_perspective()
