"""What an experiment wants of the world: where episodes start, what counts as success, the time limit.

These are dm_control's "task" half: small objects that read the world's state and never build bodies. A scenario
file's `[tasks.*]` tables become `ScenarioTask`s; the learning stage runs under `Explore`. Success is tested on
the world state (the robot's and ball's true positions, the contacts), never on the sensors, so a task cannot be
passed by fooling a camera.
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

BALL_MARGIN = 0.3
"""Random ball starts keep the ball this far from the walls, so it starts free."""


@dataclass(frozen=True)
class WorldState:
    """What success tests read: true poses and contacts, straight from the physics."""

    robot: Pose2D
    ball: tuple[float, float] | None = None
    contact: bool = False
    """The robot touched the opponent during the last step."""


@dataclass(frozen=True)
class Start:
    """An episode's start: the robot's pose, and the ball's place in worlds with a ball."""

    robot: Pose2D
    ball: tuple[float, float] | None = None
    opponent: bool = False
    """Whether the opponent plays (it then starts at its guard point)."""


class Task(Protocol):
    """The interface `SoccerEnv` drives: a start distribution, success and failure tests and a time limit."""

    name: str
    max_steps: int

    def start(self, rng: np.random.Generator) -> Start:
        """A start drawn with `rng`."""
        ...

    def success(self, state: WorldState) -> bool:
        """Whether the task is done."""
        ...

    def failure(self, state: WorldState) -> bool:
        """Whether the task has failed for good (the episode ends)."""
        ...


class Test(Protocol):
    """One test on the world state."""

    def holds(self, state: WorldState) -> bool:
        """Whether it holds in `state`."""
        ...


def near_and_facing(robot: Pose2D, point: tuple[float, float], radius: float, angle_deg: float) -> bool:
    """Whether `point` lies within `radius` of the robot's centre and within `angle_deg` of its heading."""
    x, y, heading = robot
    dx, dy = point[0] - x, point[1] - y
    if dx * dx + dy * dy > radius * radius:
        return False
    return abs(wrap_angle(math.atan2(dy, dx) - heading)) <= math.radians(angle_deg)


@dataclass(frozen=True)
class RobotInFrontOfGoal:
    """Success when the robot's centre is within `radius` of the goal mouth's centre, on the field side of the
    goal line, and its heading points at that centre within `angle_deg`."""

    mouth: tuple[float, float]
    side: int
    """+1 for a goal at +x: the field side is x < mouth x."""
    radius: float
    angle_deg: float

    def holds(self, state: WorldState) -> bool:
        """The test on the robot's pose."""
        on_field_side = (self.mouth[0] - state.robot[0]) * self.side > 0.0
        return on_field_side and near_and_facing(state.robot, self.mouth, self.radius, self.angle_deg)


@dataclass(frozen=True)
class RobotAtBall:
    """The ball's centre within `radius` of the robot's centre and within `angle_deg` of its heading."""

    radius: float
    angle_deg: float

    def holds(self, state: WorldState) -> bool:
        """The test on the robot's pose and the ball's position."""
        if state.ball is None:
            return False
        return near_and_facing(state.robot, (state.ball[0], state.ball[1]), self.radius, self.angle_deg)


@dataclass(frozen=True)
class BallInGoal:
    """The ball's centre is past the goal line (`line_x`, on `side`) and between the posts, inside the box."""

    line_x: float
    side: int
    half_width: float
    depth: float

    def holds(self, state: WorldState) -> bool:
        """The test on the ball's position."""
        if state.ball is None:
            return False
        bx, by = state.ball
        past = (bx - self.line_x) * self.side
        return 0.0 < past <= self.depth and abs(by) < self.half_width


@dataclass(frozen=True)
class BallInCircle:
    """The ball's centre lies within `radius` of the field's centre spot."""

    radius: float

    def holds(self, state: WorldState) -> bool:
        """The test on the ball's position."""
        return state.ball is not None and math.hypot(*state.ball) <= self.radius


@dataclass(frozen=True)
class OpponentContact:
    """The robot touched the opponent during the last step."""

    def holds(self, state: WorldState) -> bool:
        """The contact flag of the world state."""
        return state.contact


def success_test(spec: SuccessSpec, field: FieldSpec, goal: str) -> Test:
    """The test a scenario's `success` or `failure` table names."""
    g = field.goal(goal)
    if spec.kind == "robot_in_front_of_goal":
        radius = 1.0 if spec.radius is None else spec.radius
        return RobotInFrontOfGoal(field.mouth_centre(g), g.side, radius, spec.angle_deg)
    if spec.kind == "robot_at_ball":
        return RobotAtBall(0.4 if spec.radius is None else spec.radius, spec.angle_deg)
    if spec.kind == "ball_in_goal":
        return BallInGoal(g.side * field.half_length, g.side, g.mouth_width / 2, g.depth)
    if spec.kind == "ball_in_centre_circle":
        return BallInCircle(field.centre_circle_radius if spec.radius is None else spec.radius)
    if spec.kind == "opponent_contact":
        return OpponentContact()
    raise ValueError(f"success.kind {spec.kind!r} has no test")  # the scenario model lists the allowed kinds


class ScenarioTask:
    """A task from a scenario file: start uniformly in a box with a heading relative to facing the goal."""

    def __init__(self, name: str, spec: TaskSpec, field: FieldSpec, has_ball: bool = False) -> None:
        self.name = name
        self.spec = spec
        self.mouth = field.mouth_centre(field.goal(spec.goal))
        self.test = success_test(spec.success, field, spec.goal)
        self.fail_test = success_test(spec.failure, field, spec.goal) if spec.failure is not None else None
        self.max_steps = round(spec.time_limit_s / CONTROL_PERIOD)
        self._ball_box = _ball_box(field) if has_ball else None

    def start(self, rng: np.random.Generator) -> Start:
        """Robot x and y uniform in their ranges, heading = bearing to the goal mouth + a uniform offset (180 =
        away); then the ball, uniform in its box (or anywhere on the field)."""
        s = self.spec.start
        x = float(rng.uniform(*s.x))
        y = float(rng.uniform(*s.y))
        offset = math.radians(float(rng.uniform(*s.heading_deg)))
        bearing = math.atan2(self.mouth[1] - y, self.mouth[0] - x)
        robot = (x, y, wrap_angle(bearing + offset))
        ball = None
        if self._ball_box is not None:
            box = (s.ball.x, s.ball.y) if s.ball is not None else self._ball_box
            ball = _draw_ball(rng, box, robot)
        return Start(robot, ball, self.spec.opponent)

    def success(self, state: WorldState) -> bool:
        """The scenario's success test on the world state."""
        return self.test.holds(state)

    def failure(self, state: WorldState) -> bool:
        """The scenario's failure test, if it has one."""
        return self.fail_test is not None and self.fail_test.holds(state)

    def target_pose(self) -> Pose2D:
        """The pose at which the task's target observation is read (heading in rad, world frame)."""
        t = self.spec.target
        return (t.x, t.y, math.radians(t.heading_deg))


class Explore:
    """The learning stage: start anywhere on the field facing anywhere (the ball too); nothing to succeed at."""

    name = "explore"
    max_steps = LEARNING_EPISODE_STEPS

    def __init__(self, field: FieldSpec, has_ball: bool = False, has_opponent: bool = False) -> None:
        self.x_max = field.half_length - START_MARGIN
        self.y_max = field.half_width - START_MARGIN
        self._ball_box = _ball_box(field) if has_ball else None
        self._opponent = has_opponent

    def start(self, rng: np.random.Generator) -> Start:
        """Uniform over the field inside the margin, heading uniform; the ball uniform over the field."""
        x = float(rng.uniform(-self.x_max, self.x_max))
        y = float(rng.uniform(-self.y_max, self.y_max))
        robot = (x, y, float(rng.uniform(-math.pi, math.pi)))
        ball = _draw_ball(rng, self._ball_box, robot) if self._ball_box is not None else None
        return Start(robot, ball, self._opponent)

    def success(self, state: WorldState) -> bool:
        """Never: the learning stage only gathers experience."""
        return False

    def failure(self, state: WorldState) -> bool:
        """Never."""
        return False


def _ball_box(field: FieldSpec) -> tuple[tuple[float, float], tuple[float, float]]:
    hx, hy = field.half_length - BALL_MARGIN, field.half_width - BALL_MARGIN
    return ((-hx, hx), (-hy, hy))


BALL_CLEARANCE = 0.5
"""A drawn ball start closer than this to the robot's centre is drawn again, so the two never overlap."""


def _draw_ball(
    rng: np.random.Generator, box: tuple[tuple[float, float], tuple[float, float]], robot: Pose2D
) -> tuple[float, float]:
    for _ in range(100):
        ball = (float(rng.uniform(*box[0])), float(rng.uniform(*box[1])))
        if math.hypot(ball[0] - robot[0], ball[1] - robot[1]) >= BALL_CLEARANCE:
            return ball
    raise ValueError(f"cannot place the ball in {box} at least {BALL_CLEARANCE} m from the robot at {robot[:2]}")
