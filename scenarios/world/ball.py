"""The orange ball [ours, DESIGN §4]: a size-5 football, radius 0.11 m, that rolls, slows on the carpet and bounces.

Rolling resistance on carpet is what stops a rolled ball; pybullet models it as a rolling-friction torque, tuned
so that a pushed ball soon stops and a kicked one rolls several metres. The carpet has no restitution, so the
ball does not hop; the walls and goals bounce it back with some of its speed (pybullet multiplies the two).
"""

from __future__ import annotations

from dataclasses import dataclass

import pybullet as pb

from scenarios.world.bodies import collision_shape, visual_shape
from scenarios.world.parts import ORANGE, Part


@dataclass(frozen=True)
class BallSpec:
    """Size, mass and contact parameters of the ball."""

    radius: float = 0.11
    mass: float = 0.43
    lateral_friction: float = 0.6
    rolling_friction: float = 0.012
    """pybullet's rolling-friction coefficient. Measured: a ball rolled at 1 m/s stops after about 0.6 m, and a
    kicked one (about 5 m/s, sliding at first) rolls about 5 m: a thick carpet."""
    spinning_friction: float = 0.001
    restitution: float = 0.5
    damping: float = 0.02
    """A little air drag, on both the ball's travel and its spin; pybullet's default (0.04) halves a rolling ball's
    speed too quickly."""

    def part(self) -> Part:
        """The ball as a drawable part, centred on its body frame."""
        r = self.radius
        return Part("ball", "sphere", (r, r, r), ORANGE, (0.0, 0.0, 0.0))


class Ball:
    """The ball's pybullet body: place it, read where it is and how fast it rolls."""

    def __init__(self, spec: BallSpec, cid: int) -> None:
        self.spec = spec
        self.cid = cid
        part = spec.part()
        self.body = pb.createMultiBody(
            baseMass=spec.mass,
            baseCollisionShapeIndex=collision_shape(part, cid),
            baseVisualShapeIndex=visual_shape(part, cid),
            basePosition=(0.0, 0.0, spec.radius),
            physicsClientId=cid,
        )
        pb.changeDynamics(
            self.body,
            -1,
            lateralFriction=spec.lateral_friction,
            rollingFriction=spec.rolling_friction,
            spinningFriction=spec.spinning_friction,
            restitution=spec.restitution,
            linearDamping=spec.damping,
            angularDamping=spec.damping,
            physicsClientId=cid,
        )

    def set_position(self, x: float, y: float) -> None:
        """Put the ball at rest on the carpet at (x, y)."""
        pb.resetBasePositionAndOrientation(self.body, (x, y, self.spec.radius), (0, 0, 0, 1), physicsClientId=self.cid)
        pb.resetBaseVelocity(self.body, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), physicsClientId=self.cid)

    def position(self) -> tuple[float, float, float]:
        """The ball centre (x, y, z)."""
        return pb.getBasePositionAndOrientation(self.body, physicsClientId=self.cid)[0]  # type: ignore[return-value]

    def velocity(self) -> tuple[float, float, float]:
        """The ball centre's linear velocity (m/s)."""
        return pb.getBaseVelocity(self.body, physicsClientId=self.cid)[0]  # type: ignore[return-value]
