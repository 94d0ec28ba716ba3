"""The soccer world: one pybullet client holding the field and the robot, stepped at the control period.

This is the dm_control "physics" half: it answers questions about bodies and moves them. What an experiment wants
(start poses, success tests, rewards) lives in `scenarios.tasks`; what the robot sees lives in `sensors`.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import pybullet as pb

from scenarios.world.bodies import create_static_bodies
from scenarios.world.field import FieldSpec
from scenarios.world.parts import quaternion_yaw
from scenarios.world.robot import Robot, RobotSpec

Pose = tuple[tuple[float, float, float], tuple[float, float, float, float]]

CONTROL_PERIOD = 1.0 / 30.0
"""The paper's 33 ms camera cycle [paper]."""


@dataclass(frozen=True)
class PhysicsSpec:
    """Engine settings. pybullet does the substeps itself, which is much faster than stepping from Python (FACTS)."""

    substeps: int = 4
    """Internal steps per control period: 4 gives 1/120 s. Measured here with 10 solver iterations: about 10,000
    control steps/s against 5,500 at 8 substeps, with top speed, acceleration and turn rate within 1% of 16."""
    solver_iterations: int = 10
    carpet_friction: float = 1.0


@dataclass(frozen=True)
class WorldSpec:
    """Everything that fixes the bodies of one world variant."""

    field: FieldSpec = dataclasses.field(default_factory=FieldSpec)
    robot: RobotSpec = dataclasses.field(default_factory=RobotSpec)
    physics: PhysicsSpec = dataclasses.field(default_factory=PhysicsSpec)


class SoccerWorld:
    """A pybullet DIRECT client with the static field and the robot; stepped one control period at a time."""

    def __init__(self, spec: WorldSpec) -> None:
        self.spec = spec
        self.cid = pb.connect(pb.DIRECT)
        cid = self.cid
        ph = spec.physics
        pb.setGravity(0.0, 0.0, -9.81, physicsClientId=cid)
        pb.setPhysicsEngineParameter(
            fixedTimeStep=CONTROL_PERIOD,
            numSubSteps=ph.substeps,
            numSolverIterations=ph.solver_iterations,
            deterministicOverlappingPairs=1,
            physicsClientId=cid,
        )
        self._static_parts = spec.field.parts()
        self.static_bodies = create_static_bodies(self._static_parts, cid)
        pb.changeDynamics(self.static_bodies["carpet"], -1, lateralFriction=ph.carpet_friction, physicsClientId=cid)
        self.robot = Robot(spec.robot, cid)
        self.bodies: dict[str, int] = {"robot": self.robot.body}
        """Movable bodies by name (what `body_poses` reports)."""
        self.steps = 0
        self._initial_state = pb.saveState(physicsClientId=cid)

    # -- stepping ---------------------------------------------------------------------------------------------
    def step(self, action: int) -> None:
        """Apply `action` to the wheels and advance one control period."""
        self.robot.command(action)
        pb.stepSimulation(physicsClientId=self.cid)
        self.steps += 1

    def reset(self) -> None:
        """Return every body to the state just after construction, so history cannot leak into a new episode."""
        pb.restoreState(self._initial_state, physicsClientId=self.cid)
        self.robot.set_pose(0.0, 0.0, 0.0)
        self.steps = 0

    @property
    def sim_time(self) -> float:
        """Simulated seconds since the last reset."""
        return self.steps * CONTROL_PERIOD

    # -- reading and moving bodies ----------------------------------------------------------------------------
    def robot_pose(self) -> tuple[float, float, float]:
        """The robot's planar pose (x, y, heading in rad)."""
        (x, y, _), q = pb.getBasePositionAndOrientation(self.robot.body, physicsClientId=self.cid)
        return (x, y, quaternion_yaw(q))

    def set_robot_pose(self, x: float, y: float, heading: float) -> None:
        """Teleport the robot to rest at (x, y) facing `heading`."""
        self.robot.set_pose(x, y, heading)

    def body_poses(self) -> dict[str, Pose]:
        """Position and quaternion (xyzw) of every movable body, by name."""
        cid = self.cid
        out: dict[str, Pose] = {}
        for name, body in self.bodies.items():
            pos, q = pb.getBasePositionAndOrientation(body, physicsClientId=cid)
            out[name] = (tuple(pos), tuple(q))  # type: ignore[assignment]
        return out

    def set_body_poses(self, poses: dict[str, Pose]) -> None:
        """Move bodies to the given poses (velocities zeroed), e.g. to mirror another process's world for drawing."""
        unknown = sorted(set(poses) - set(self.bodies))
        if unknown:
            raise KeyError(f"unknown bodies {unknown}; this world has {sorted(self.bodies)}")
        for name, (pos, q) in poses.items():
            body = self.bodies[name]
            pb.resetBasePositionAndOrientation(body, pos, q, physicsClientId=self.cid)
            pb.resetBaseVelocity(body, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), physicsClientId=self.cid)

    def scene(self) -> list[dict[str, object]]:
        """A static description of everything to draw, so a viewer needs no pybullet (see CONTRACT)."""
        entries = [p.scene_entry(None) for p in self._static_parts]
        for group in self.spec.robot.parts().values():
            entries.extend(p.scene_entry("robot") for p in group)
        return entries

    def close(self) -> None:
        """Disconnect the client; safe to call twice."""
        if self.cid >= 0:
            pb.disconnect(physicsClientId=self.cid)
            self.cid = -1
