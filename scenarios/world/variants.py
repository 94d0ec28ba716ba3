"""The named world variants a scenario can ask for: which bodies exist and what the sensors report.

S3 `navigation` has one blue goal and no ball. Later variants (DESIGN §4) add the ball, the yellow goal, the
kicking paddle and an opponent here, each as its own entry, so a scenario names a world and nothing more.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from mlrl_core import Variable
from scenarios.world.sensors import SensorRig, SensorSpec
from scenarios.world.world import WorldSpec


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
        return SensorRig(self.world.field, self.world.robot, self.sensors, dict(self.sighted_goals))

    def variables(self) -> list[Variable]:
        """The sensor variables the learner sees in this world."""
        return self.sensor_rig().variables


WORLD_VARIANTS: dict[str, WorldVariant] = {
    "navigation": WorldVariant("navigation"),
}
