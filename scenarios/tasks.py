"""What an experiment wants of the world: where episodes start, what counts as success, the time limit.

These are dm_control's "task" half: small objects that read the world's state and never build bodies. A scenario
file's `[tasks.*]` tables become `ScenarioTask`s; the learning stage runs under `Explore`. Success is tested on
the world state (the robot's true pose), never on the sensors, so a task cannot be passed by fooling a camera.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from scenarios.scenario import SuccessSpec, TaskSpec
from scenarios.world.field import FieldSpec
from scenarios.world.parts import wrap_angle
from scenarios.world.world import CONTROL_PERIOD

Pose2D = tuple[float, float, float]

LEARNING_EPISODE_STEPS = 9000
"""The learning stage restarts from a fresh random pose every 5 minutes of simulated time."""

START_MARGIN = 0.35
"""Random start poses keep the robot's centre this far from the walls (its half-diagonal is about 0.24 m)."""


class Task(Protocol):
    """The interface `SoccerEnv` drives: a start distribution, a success test and a time limit in steps."""

    name: str
    max_steps: int

    def start_pose(self, rng: np.random.Generator) -> Pose2D:
        """A start pose (x, y, heading in rad) drawn with `rng`."""
        ...

    def success(self, pose: Pose2D) -> bool:
        """Whether the robot at `pose` has done the task."""
        ...


@dataclass(frozen=True)
class RobotInFrontOfGoal:
    """Success when the robot's centre is within `radius` of the goal mouth's centre, on the field side of the
    goal line, and its heading points at that centre within `angle_deg`."""

    mouth: tuple[float, float]
    side: int
    """+1 for a goal at +x: the field side is x < mouth x."""
    radius: float
    angle_deg: float

    def holds(self, pose: Pose2D) -> bool:
        """The test on one pose."""
        x, y, heading = pose
        mx, my = self.mouth
        dx, dy = mx - x, my - y
        if dx * self.side <= 0.0 or dx * dx + dy * dy > self.radius * self.radius:
            return False
        return abs(wrap_angle(math.atan2(dy, dx) - heading)) <= math.radians(self.angle_deg)


def success_test(spec: SuccessSpec, field: FieldSpec, goal: str) -> RobotInFrontOfGoal:
    """The success test a scenario's `success` table names."""
    g = field.goal(goal)
    if spec.kind == "robot_in_front_of_goal":
        return RobotInFrontOfGoal(field.mouth_centre(g), g.side, spec.radius, spec.angle_deg)
    raise ValueError(f"success.kind {spec.kind!r} has no test")  # the scenario model lists the allowed kinds


class ScenarioTask:
    """A task from a scenario file: start uniformly in a box with a heading relative to facing the goal."""

    def __init__(self, name: str, spec: TaskSpec, field: FieldSpec) -> None:
        self.name = name
        self.spec = spec
        self.mouth = field.mouth_centre(field.goal(spec.goal))
        self.test = success_test(spec.success, field, spec.goal)
        self.max_steps = round(spec.time_limit_s / CONTROL_PERIOD)

    def start_pose(self, rng: np.random.Generator) -> Pose2D:
        """x and y uniform in their ranges; heading = bearing to the goal mouth + a uniform offset (180 = away)."""
        s = self.spec.start
        x = float(rng.uniform(*s.x))
        y = float(rng.uniform(*s.y))
        offset = math.radians(float(rng.uniform(*s.heading_deg)))
        bearing = math.atan2(self.mouth[1] - y, self.mouth[0] - x)
        return (x, y, wrap_angle(bearing + offset))

    def success(self, pose: Pose2D) -> bool:
        """The scenario's success test on the robot's true pose."""
        return self.test.holds(pose)

    def target_pose(self) -> Pose2D:
        """The pose at which the task's target observation is read (heading in rad, world frame)."""
        t = self.spec.target
        return (t.x, t.y, math.radians(t.heading_deg))


class Explore:
    """The learning stage: start anywhere on the field facing anywhere; nothing to succeed at."""

    name = "explore"
    max_steps = LEARNING_EPISODE_STEPS

    def __init__(self, field: FieldSpec) -> None:
        self.x_max = field.half_length - START_MARGIN
        self.y_max = field.half_width - START_MARGIN

    def start_pose(self, rng: np.random.Generator) -> Pose2D:
        """Uniform over the field inside the margin, heading uniform."""
        x = float(rng.uniform(-self.x_max, self.x_max))
        y = float(rng.uniform(-self.y_max, self.y_max))
        return (x, y, float(rng.uniform(-math.pi, math.pi)))

    def success(self, pose: Pose2D) -> bool:
        """Never: the learning stage only gathers experience."""
        return False
