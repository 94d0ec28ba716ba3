"""The soccer world: one pybullet client holding the field and the robot, stepped at the control period.

This is the dm_control "physics" half: it answers questions about bodies and moves them. What an experiment wants
(start poses, success tests, rewards) lives in `scenarios.tasks`; what the robot sees lives in `sensors`.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import pybullet as pb

from scenarios.world.ball import Ball, BallSpec
from scenarios.world.bodies import create_static_bodies
from scenarios.world.field import FieldSpec
from scenarios.world.opponent import GuardPolicy, OpponentSpec
from scenarios.world.parts import quaternion_yaw, wrap_angle
from scenarios.world.robot import N_ACTIONS, STOP, Robot, RobotSpec

Pose = tuple[tuple[float, float, float], tuple[float, float, float, float]]


@dataclass(frozen=True)
class WorldSave:
    """A point of the world to come back to (`SoccerWorld.save`): pybullet's saved state and the world's own."""

    state: int
    steps: int
    contact: bool
    opponent_active: bool
    guard_post: tuple[float, float] | None


START_GAP = 0.1
"""Metres kept free between the opponent's body and the ball or the robot when it is brought into play."""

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
    wall_restitution: float = 0.0
    """Bounce of walls and goals; pybullet multiplies it by the ball's. The robots have none, so only the ball
    bounces, and worlds without a ball keep 0."""


@dataclass(frozen=True)
class WorldSpec:
    """Everything that fixes the bodies of one world variant."""

    field: FieldSpec = dataclasses.field(default_factory=FieldSpec)
    robot: RobotSpec = dataclasses.field(default_factory=RobotSpec)
    physics: PhysicsSpec = dataclasses.field(default_factory=PhysicsSpec)
    ball: BallSpec | None = None
    opponent: OpponentSpec | None = None

    @property
    def n_actions(self) -> int:
        """Discrete actions: the 9 wheel commands, times the 3 paddle levels when the robot has a kicker."""
        return N_ACTIONS * (3 if self.robot.kicker is not None else 1)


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
        if ph.wall_restitution > 0.0:
            for name, body in self.static_bodies.items():
                if name.startswith(("wall_", "goal_")):
                    pb.changeDynamics(body, -1, restitution=ph.wall_restitution, physicsClientId=cid)
        self.robot = Robot(spec.robot, cid)
        self.bodies: dict[str, int] = {"robot": self.robot.body}
        """Movable bodies by name (what `body_poses` reports)."""
        self.ball = Ball(spec.ball, cid) if spec.ball is not None else None
        if self.ball is not None:
            self.bodies["ball"] = self.ball.body
        self.opponent: Robot | None = None
        self.guard: GuardPolicy | None = None
        self.opponent_active = False
        """False while the opponent is parked off the field (tasks without one)."""
        if spec.opponent is not None:
            self.opponent = Robot(spec.opponent.robot, cid)
            self.bodies["opponent"] = self.opponent.body
            self.guard = GuardPolicy(spec.opponent, spec.field.mouth_centre(spec.field.goal(spec.opponent.goal)))
        self.contact = False
        """Whether the robot touched the opponent during the last step."""
        self._person: int | None = None
        self.steps = 0
        # Nothing may overlap in the saved state, or the first episode would start from different contacts.
        if self.ball is not None:
            self.ball.set_position(0.0, spec.field.half_width / 2)
        if self.opponent is not None:
            self.park_opponent()
        self._initial_state = pb.saveState(physicsClientId=cid)

    # -- stepping ---------------------------------------------------------------------------------------------
    def step(self, action: int) -> None:
        """Apply `action` and advance one control period: `action % 9` drives the wheels and, with a kicker,
        `action // 9` is the paddle level. A wheel command set by `set_person_command` replaces this step's."""
        if self._person is not None:
            action = action - action % N_ACTIONS + self._person
            self._person = None
        if self.spec.robot.kicker is None:
            self.robot.command(action)
        else:
            self.robot.command(action % N_ACTIONS)
            self.robot.command_paddle(action // N_ACTIONS)
        if self.opponent is not None and self.opponent_active:
            assert self.guard is not None and self.ball is not None
            self.opponent.command(self.guard.act(self.opponent_pose(), self.ball_xy()))
        pb.stepSimulation(physicsClientId=self.cid)
        if self.opponent is not None and self.opponent_active:
            self.contact = bool(pb.getContactPoints(self.robot.body, self.opponent.body, physicsClientId=self.cid))
        self.steps += 1

    def set_person_command(self, wheels: int) -> None:
        """The wheel command (0-8) a person chose for the next step; it overrides the learner's or coach's wheels
        for that one step, so a browser can drive demonstrations (S6)."""
        if not 0 <= wheels < N_ACTIONS:
            raise ValueError(f"wheel command must be in [0, {N_ACTIONS}), got {wheels!r}")
        self._person = int(wheels)

    def reset(self) -> None:
        """Return every body to the state just after construction, so history cannot leak into a new episode."""
        pb.restoreState(self._initial_state, physicsClientId=self.cid)
        if self.ball is not None:
            self._forget_contacts()
        self.robot.set_pose(0.0, 0.0, 0.0)
        if self.opponent is not None:
            self.park_opponent()
        self.contact = False
        self._person = None
        self.steps = 0

    def save(self) -> WorldSave:
        """The world as it stands, to `restore` later (`discard` it when done: pybullet keeps it in memory).

        Bullet's contact caches stay out of saved states, so both the world going on from here and a restored one
        start without them: the same commands then move both alike."""
        self._forget_contacts()
        state = pb.saveState(physicsClientId=self.cid)
        post = self.guard.post if self.guard is not None else None
        return WorldSave(state, self.steps, self.contact, self.opponent_active, post)

    def restore(self, save: WorldSave) -> None:
        """Put every body back as it was at `save`; the episode clock too."""
        pb.restoreState(save.state, physicsClientId=self.cid)
        self._forget_contacts()
        self.robot.forget_commands()
        if self.opponent is not None:
            self.opponent.forget_commands()
            if not save.opponent_active:
                self.opponent.command(STOP)
        if self.guard is not None:
            self.guard.post = save.guard_post
        self.steps, self.contact, self.opponent_active = save.steps, save.contact, save.opponent_active
        self._person = None

    def discard(self, save: WorldSave) -> None:
        """Free a save that will not be restored again."""
        pb.removeState(save.state, physicsClientId=self.cid)

    def _forget_contacts(self) -> None:
        """Drop every cached contact of the movable bodies. restoreState keeps Bullet's contact caches, whose
        warm-start impulses would carry the last episode into the next; taking the bodies out of collision for
        one detection pass destroys them. (Navigation's lone robot never showed the leak; it is left as tuned.)"""
        cid = self.cid
        links = [(b, link) for b in self.bodies.values() for link in range(-1, pb.getNumJoints(b, physicsClientId=cid))]
        for b, link in links:
            pb.setCollisionFilterGroupMask(b, link, 0, 0, physicsClientId=cid)
        pb.performCollisionDetection(physicsClientId=cid)
        for b, link in links:
            pb.setCollisionFilterGroupMask(b, link, 1, -1, physicsClientId=cid)

    # -- the ball and the opponent --------------------------------------------------------------------------
    def ball_xy(self) -> tuple[float, float]:
        """The ball centre on the ground plane."""
        assert self.ball is not None, "this world has no ball"
        x, y, _ = self.ball.position()
        return (x, y)

    def set_ball_position(self, x: float, y: float) -> None:
        """Put the ball at rest at (x, y)."""
        assert self.ball is not None, "this world has no ball"
        self.ball.set_position(x, y)

    def opponent_pose(self) -> tuple[float, float, float]:
        """The opponent's planar pose (x, y, heading)."""
        assert self.opponent is not None, "this world has no opponent"
        return self.opponent.pose()

    def place_opponent(self) -> None:
        """Bring the opponent into play at its guard point for the ball's current position."""
        assert self.opponent is not None and self.guard is not None and self.ball is not None
        self.opponent.set_pose(*self.guard.start_pose(self.ball_xy()))
        self.opponent_active = True

    def opponent_start_clear(self, robot: tuple[float, float], ball: tuple[float, float]) -> bool:
        """Whether the opponent, brought into play at its guard point for `ball`, would stand clear of the ball and
        of a robot at `robot`: a ball near the guarded goal pulls the guard point onto it."""
        opponent, ball_spec = self.spec.opponent, self.spec.ball
        assert opponent is not None and ball_spec is not None and self.guard is not None
        reach = opponent.robot.reach
        gx, gy = self.guard.guard_point(ball)
        return (
            math.hypot(gx - ball[0], gy - ball[1]) >= reach + ball_spec.radius + START_GAP
            and math.hypot(gx - robot[0], gy - robot[1]) >= reach + self.spec.robot.reach + START_GAP
        )

    def park_opponent(self) -> None:
        """Take the opponent out of play: it waits behind the end wall."""
        assert self.opponent is not None and self.spec.opponent is not None
        self.opponent.set_pose(*self.spec.opponent.parking)
        self.opponent.command(STOP)
        self.opponent_active = False

    def paddle_angle(self) -> float:
        """The kicking device's angle (rad), 0 at home."""
        return self.robot.paddle_angle()

    @property
    def sim_time(self) -> float:
        """Simulated seconds since the last reset."""
        return self.steps * CONTROL_PERIOD

    # -- reading and moving bodies ----------------------------------------------------------------------------
    def robot_pose(self) -> tuple[float, float, float]:
        """The robot's planar pose (x, y, heading in rad)."""
        return self.robot.pose()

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
        if self.spec.robot.kicker is not None:
            link = pb.getLinkState(self.robot.body, Robot.PADDLE, computeForwardKinematics=True, physicsClientId=cid)
            out["paddle"] = (tuple(link[4]), tuple(link[5]))  # type: ignore[assignment]
        return out

    def set_body_poses(self, poses: dict[str, Pose]) -> None:
        """Move bodies to the given poses (velocities zeroed), e.g. to mirror another process's world for drawing."""
        movable = set(self.bodies) | ({"paddle"} if self.spec.robot.kicker is not None else set())
        unknown = sorted(set(poses) - movable)
        if unknown:
            raise KeyError(f"unknown bodies {unknown}; this world has {sorted(movable)}")
        for name, (pos, q) in poses.items():
            if name == "paddle":
                self._set_paddle_from(poses)
                continue
            body = self.bodies[name]
            pb.resetBasePositionAndOrientation(body, pos, q, physicsClientId=self.cid)
            pb.resetBaseVelocity(body, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), physicsClientId=self.cid)

    def scene(self) -> list[dict[str, object]]:
        """A static description of everything to draw, so a viewer needs no pybullet (see CONTRACT)."""
        entries = [p.scene_entry(None) for p in self._static_parts]
        for link, group in self.spec.robot.parts().items():
            body = "paddle" if link == "paddle" else "robot"
            entries.extend(p.scene_entry(body) for p in group)
        if self.spec.ball is not None:
            entries.append(self.spec.ball.part().scene_entry("ball"))
        if self.spec.opponent is not None:
            for group in self.spec.opponent.robot.parts().values():
                entries.extend(
                    dataclasses.replace(p, name="opponent" + p.name[5:]).scene_entry("opponent") for p in group
                )
        return entries

    def _set_paddle_from(self, poses: dict[str, Pose]) -> None:
        """Set the paddle joint so its link lands at the pose given (a mirrored world only needs the angle)."""
        rq = poses.get("robot", (None, pb.getBasePositionAndOrientation(self.robot.body, physicsClientId=self.cid)[1]))[
            1
        ]
        angle = wrap_angle(quaternion_yaw(poses["paddle"][1]) - quaternion_yaw(rq))
        pb.resetJointState(self.robot.body, Robot.PADDLE, angle, 0.0, physicsClientId=self.cid)

    def close(self) -> None:
        """Disconnect the client; safe to call twice."""
        if self.cid >= 0:
            pb.disconnect(physicsClientId=self.cid)
            self.cid = -1
