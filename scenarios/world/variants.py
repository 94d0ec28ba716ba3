"""The named world variants a scenario can ask for: which bodies exist and what the sensors report.

- `navigation` (S3): one blue goal, no ball; the camera looks over the goal. Tuned and tested: leave it be.
- `shooting` (S4): the full field (blue and yellow goals, centre circle), the ball; the perspective camera sits
  further back and looks further down, so a ball against the robot's front is at the bottom of the image.
- `kicker` (S5): `shooting` with the kicking device in front; actions are wheels x paddle levels.
- `coach` (S6): `shooting` with the opponent, and the omni distance and bearing of every object.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from mlrl_core import Variable
from scenarios.world.ball import BallSpec
from scenarios.world.cameras import PerspectiveSpec
from scenarios.world.field import FieldSpec, GoalSpec
from scenarios.world.kicker import KickerSpec
from scenarios.world.opponent import OpponentSpec
from scenarios.world.parts import YELLOW
from scenarios.world.robot import RobotSpec
from scenarios.world.sensors import SensorLayout, SensorRig, SensorSpec, object_names
from scenarios.world.world import PhysicsSpec, WorldSpec


@dataclass(frozen=True)
class WorldVariant:
    """A world's bodies, its sensors, and the goals the sensors report under which object names."""

    name: str
    world: WorldSpec = dataclasses.field(default_factory=WorldSpec)
    sensors: SensorSpec = dataclasses.field(default_factory=SensorSpec)
    sighted_goals: tuple[tuple[str, str], ...] = (("goal", "blue"),)
    """(object name in variable names, goal name on the field)."""

    def sensor_rig(self) -> SensorRig:
        """The logical sensors of this world (numpy only: no pybullet client is needed)."""
        w = self.world
        return SensorRig(w.field, w.robot, self.sensors, dict(self.sighted_goals), w.ball, w.opponent)

    def variables(self) -> list[Variable]:
        """The sensor variables the learner sees in this world (declared only: no surfaces are packed)."""
        w = self.world
        objects = object_names(dict(self.sighted_goals), w.ball is not None, w.opponent is not None)
        return SensorLayout(objects, self.sensors, w.robot.kicker).variables


FULL_FIELD = FieldSpec(
    goals=(GoalSpec("blue"), GoalSpec("yellow", color=YELLOW, side=-1)),
    centre_circle_radius=0.5,
)
"""Both goals and the centre circle."""

BALL_ROBOT = RobotSpec(persp_camera=(0.0, 0.0, 0.60))
"""The camera above the robot's centre, 0.6 m up; pitched 20 degrees down it sees from the top of a ball held
against the front to above the far goal, and none of the robot itself."""

BALL_SENSORS = SensorSpec(perspective=PerspectiveSpec(pitch_deg=20.0))

BALL_PHYSICS = PhysicsSpec(wall_restitution=0.8)
"""The ball bounces off walls and goals (0.8 x the ball's 0.5); everything else as in navigation."""


def _ball_world(robot: RobotSpec = BALL_ROBOT, opponent: OpponentSpec | None = None) -> WorldSpec:
    return WorldSpec(field=FULL_FIELD, robot=robot, physics=BALL_PHYSICS, ball=BallSpec(), opponent=opponent)


_GOALS = (("goal", "blue"), ("own_goal", "yellow"))

WORLD_VARIANTS: dict[str, WorldVariant] = {
    "navigation": WorldVariant("navigation"),
    "shooting": WorldVariant("shooting", _ball_world(), BALL_SENSORS, _GOALS),
    "kicker": WorldVariant(
        "kicker", _ball_world(dataclasses.replace(BALL_ROBOT, kicker=KickerSpec())), BALL_SENSORS, _GOALS
    ),
    "coach": WorldVariant(
        "coach", _ball_world(opponent=OpponentSpec()), dataclasses.replace(BALL_SENSORS, polar=True), _GOALS
    ),
}
