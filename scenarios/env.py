"""`SoccerEnv`: the soccer world as a Gymnasium environment, after dm_control's Environment(physics, task).

The world (`SoccerWorld`) holds the bodies, the sensor rig turns the robot's pose into the observation, and a task
object says where episodes start and when they succeed. `step()` is the learning loop's inner call, about 200,000
times per experiment, so it does one motor command, one physics step, the reads of the true state its tests need
(`step_world`) and the analytic sensors; it never renders.
"""

from __future__ import annotations

import copy
import dataclasses
from dataclasses import dataclass
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from mlrl_core import Variable
from scenarios.scenario import Scenario, load_scenario
from scenarios.tasks import Explore, Pose2D, ScenarioTask, Start, Task, WorldState
from scenarios.world.render import render_omni, render_perspective
from scenarios.world.sensors import Reading
from scenarios.world.variants import WORLD_VARIANTS
from scenarios.world.world import SoccerWorld, WorldSave


@dataclass(frozen=True)
class EnvSave:
    """A point of an episode to come back to (`SoccerEnv.save`)."""

    world: WorldSave
    task: Task
    rng: np.random.Generator
    """A copy of the env's generator (start poses)."""
    sensor_rng: np.random.Generator | None
    """A copy of the sensor noise generator; None while the sensors are perfect."""


class SoccerEnv(gym.Env[np.ndarray, int]):
    """The PWS robot on the soccer field with logical camera sensors.

    Actions are `Discrete(9)`, `a = 3 * left_level + right_level`; with the S5 kicking device `Discrete(27)`,
    `a = 9 * paddle_level + wheels` (paddle 0 home, 1 catch, 2 kick), so actions 0-8 are the plain wheel commands
    with the paddle at home. One flat index keeps every variant's action a single int for the learner's
    `Primitive` action spaces; `SoccerEnv.split_action` reads it back.

    reset(options={"task": name}) runs one of the scenario's tasks: reward 1 and `terminated` on success,
    `terminated` without reward on its failure test (e.g. touching the opponent), truncated at its time limit.
    Without a task it is the learning stage: a random start, no reward, truncated after 5 min.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}

    def __init__(
        self, scenario: str | Scenario = "navigation", render_mode: str | None = None, seed: int | None = None
    ) -> None:
        """`seed` seeds the first `reset()` when that gives none, and the action space."""
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be one of {self.metadata['render_modes']} or None, got {render_mode!r}")
        self.render_mode = render_mode
        self.scenario = load_scenario(scenario) if isinstance(scenario, str) else scenario
        variant = WORLD_VARIANTS[self.scenario.world]
        self.world = SoccerWorld(variant.world)
        """The physics: bodies, poses, scene description (`world.body_poses()`, `world.scene()`)."""
        self.sensors = variant.sensor_rig()
        self.sensors.noise_std = self.scenario.sensors.noise_std
        self.sensors.dropout = self.scenario.sensors.dropout
        field = variant.world.field
        self._has_ball = variant.world.ball is not None
        self._has_opponent = variant.world.opponent is not None
        self._has_kicker = variant.world.robot.kicker is not None
        self.tasks: dict[str, ScenarioTask] = {
            name: ScenarioTask(name, spec, field, self._has_ball) for name, spec in self.scenario.tasks.items()
        }
        self._explore = Explore(field, self._has_ball, self._has_opponent)
        self._task: Task = self._explore
        self._default_seed = seed
        self._limits = (field.half_length + max((g.depth for g in field.goals), default=0.0), field.half_width)
        self.n_actions = variant.world.n_actions
        self.action_space = spaces.Discrete(self.n_actions)
        low = np.array([v.low for v in self.obs_variables], dtype=np.float32)
        high = np.array([v.high for v in self.obs_variables], dtype=np.float32)
        self.observation_space = spaces.Box(low, high, dtype=np.float32)
        if seed is not None:
            self.action_space.seed(seed)

    # -- what the learner sees -----------------------------------------------------------------------------------
    @property
    def variables(self) -> list[Variable]:
        """The named sensor variables (no `_seen` flags), e.g. goal_persp_x ... goal_omni_y, each in [0, 1]."""
        return self.sensors.variables

    @property
    def obs_variables(self) -> list[Variable]:
        """One Variable per entry of the observation vector, `_seen` flags included."""
        return self.sensors.obs_variables

    def named(self, obs: np.ndarray) -> Reading:
        """The observation's sensor variables by name; NaN where the object is not seen."""
        return self.sensors.named(obs)

    # -- Gymnasium API -------------------------------------------------------------------------------------------
    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Start an episode: of the task `options["task"]`, or of the learning stage when it is None or absent."""
        if seed is None:
            seed = self._default_seed
        self._default_seed = None  # the constructor's seed is for the first reset only, given a seed or not
        super().reset(seed=seed)
        name = (options or {}).get("task")
        if name is None:
            self._task = self._explore
        elif name in self.tasks:
            self._task = self.tasks[name]
        else:
            raise ValueError(f"options['task']: unknown task {name!r}; allowed: {sorted(self.tasks)} or None")
        self.world.reset()
        start = self._start()
        self.world.set_robot_pose(*start.robot)
        if start.ball is not None:
            self.world.set_ball_position(*start.ball)
        if start.opponent:
            self.world.place_opponent()
        if self.sensors.noise_std > 0.0 or self.sensors.dropout > 0.0:
            self.sensors.seed(np.random.default_rng(self.np_random.integers(2**63)))
        state = self._state(start.robot)
        return self.observe(state), self._info(state, False, False)

    def _start(self) -> Start:
        """The task's start, drawn again while the opponent's guard point would fall on the ball or the robot."""
        for _ in range(100):
            start = self._task.start(self.np_random)
            if not start.opponent or start.ball is None:
                return start
            if self.world.opponent_start_clear(start.robot[:2], start.ball):
                return start
        raise RuntimeError(f"task {self._task.name!r}: no start in 100 draws leaves the opponent clear")

    def step(self, action: int) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """One control period (1/30 s); see the class for the action's layout."""
        state, reward, terminated, truncated, info = self.step_world(action)
        return self.observe(state), reward, terminated, truncated, info

    def step_world(self, action: int) -> tuple[WorldState, float, bool, bool, dict[str, Any]]:
        """`step` without the sensors: the physics, the true world state, the task's tests and the info, as
        (state, reward, terminated, truncated, info). `mlrl-lab bench` measures sensing and learning against it."""
        a = int(action)
        if not 0 <= a < self.n_actions:
            raise ValueError(f"action must be in [0, {self.n_actions}), got {action!r}")
        self.world.step(a)
        state = self._state(self.world.robot_pose())
        success = self._task.success(state)
        failure = not success and self._task.failure(state)
        truncated = not (success or failure) and self.world.steps >= self._task.max_steps
        return state, float(success), success or failure, truncated, self._info(state, success, failure)

    def save(self) -> EnvSave:
        """The episode as it stands (world, task, random streams), to `restore` later; `discard` it when done."""
        rngs = copy.deepcopy((self.np_random, self.sensors.noise_rng))
        return EnvSave(self.world.save(), self._task, *rngs)

    def restore(self, save: EnvSave) -> None:
        """Go back to `save`: the same bodies, clock, task and random draws from there on."""
        self.world.restore(save.world)
        self._task = save.task
        self.np_random, noise = copy.deepcopy((save.rng, save.sensor_rng))
        self.sensors.seed(noise)

    def discard(self, save: EnvSave) -> None:
        """Free a save that will not be restored again."""
        self.world.discard(save.world)

    def split_action(self, action: int) -> tuple[int, int]:
        """(wheel command 0-8, paddle level 0-2) of a flat action; the paddle level is 0 without a kicker."""
        return (int(action) % 9, int(action) // 9)

    def set_person_command(self, wheels: int) -> None:
        """A person's wheel command (0-8) for the next step, overriding the learner's or coach's wheels (S6)."""
        self.world.set_person_command(wheels)

    def _state(self, pose: Pose2D) -> WorldState:
        w = self.world
        return WorldState(pose, w.ball_xy() if self._has_ball else None, w.contact)

    def observe(self, state: WorldState, *, opponent: bool = True) -> np.ndarray:
        """The sensors' reading of `state` (as `step_world` returns it), with the opponent and the paddle where the
        world has them now: what `step` adds to `step_world`."""
        w = self.world
        in_play = w.opponent_pose() if opponent and self._has_opponent and w.opponent_active else None
        paddle = w.robot.paddle_angle() if self._has_kicker else 0.0
        return self.sensors.observe(*state.robot, state.ball, in_play, paddle)

    def render(self) -> np.ndarray | None:  # type: ignore[override]
        """The perspective camera image when render_mode is "rgb_array"; None otherwise."""
        return self.render_perspective() if self.render_mode == "rgb_array" else None

    def close(self) -> None:
        """Release the pybullet client."""
        self.world.close()

    # -- lab extras: what the server uses beyond Gymnasium ------------------------------------------------------
    def render_perspective(self) -> np.ndarray:
        """TinyRenderer image (240, 320, 3) uint8 from the robot's perspective camera, for the viewer only."""
        x, y, heading = self.world.robot_pose()
        return render_perspective(self.world.cid, self.sensors.perspective, x, y, heading)

    def render_omni(self) -> np.ndarray:
        """The omni camera's polar image (240, 240, 3) uint8: a top-down render warped by the mirror model."""
        x, y, heading = self.world.robot_pose()
        return render_omni(self.world.cid, self.sensors.omni, self.world.spec.field, x, y, heading)

    def observation_at(self, x: float, y: float, heading_rad: float) -> np.ndarray:
        """The observation the robot would read at this pose, with the ball and opponent where they are now. The
        sensors are analytic, so the world is not touched at all: every body stays where it is."""
        return self.observe(self._state((float(x), float(y), float(heading_rad))))

    def target_observation(self, task: str) -> np.ndarray:
        """The observation at the target pose of `task` (the paper's target situation), the ball at its target."""
        if task not in self.tasks:
            raise ValueError(f"unknown task {task!r}; allowed: {sorted(self.tasks)}")
        pose = self.tasks[task].target_pose()
        ball = self.tasks[task].spec.target.ball
        if ball is None or not self._has_ball:
            return self.observation_at(*pose)
        return self.observe(WorldState(pose, ball), opponent=False)

    def set_robot_pose(self, x: float, y: float, heading_rad: float) -> None:
        """Teleport the robot to rest at (x, y) facing `heading_rad` (an intervention); the episode clock runs on."""
        hx, hy = self._limits
        if not (abs(x) <= hx and abs(y) <= hy):
            raise ValueError(f"robot pose ({x}, {y}) is off the field: need |x| <= {hx} and |y| <= {hy}")
        self.world.set_robot_pose(float(x), float(y), float(heading_rad))

    def _info(self, state: WorldState, success: bool, failure: bool) -> dict[str, Any]:
        info: dict[str, Any] = {
            "success": success,
            "robot": state.robot,
            "sim_time": self.world.sim_time,
            "task": self._task.name,
        }
        if self._has_ball:
            info["ball"] = state.ball
            info["failure"] = failure
        if self._has_opponent:
            info["opponent_contact"] = state.contact
        return info


def with_render_mode(spec: gym.envs.registration.EnvSpec, render_mode: str | None) -> gym.envs.registration.EnvSpec:
    """`spec` with `render_mode` among its kwargs, as `gymnasium.make` would record it."""
    return dataclasses.replace(spec, kwargs={**spec.kwargs, "render_mode": render_mode})
