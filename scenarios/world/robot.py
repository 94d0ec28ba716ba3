"""The PWS (powered wheels steering) robot [paper §3]: a box body, two driven wheels and two free casters.

The wheels sit on the body's centre line, so opposite commands turn the robot in place. The motors use velocity
control with a torque cap: pybullet's torque control with joint damping makes the top speed depend on the time
step (FACTS). Each wheel has 3 command levels (-1, 0, +1) x the maximum wheel speed, so there are 9 actions
`a = 3 * left + right` (level indices 0, 1, 2), as in the paper's 3 x 3 tessellation of the two motor commands.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import pybullet as pb

from scenarios.world.bodies import box_collision_array, collision_shape, visual_shape, visual_shape_array
from scenarios.world.kicker import KickerSpec
from scenarios.world.parts import BLACK, GREY, IDENTITY, WHITE, Part, Quat, Vec3, quaternion_yaw, yaw_quaternion

N_ACTIONS = 9
STOP = 4
LEVELS = (-1.0, 0.0, 1.0)

_AXLE_TO_Y: Quat = (math.sin(math.pi / 4), 0.0, 0.0, math.cos(math.pi / 4))  # cylinder z axis -> wheel axle (y)


@dataclass(frozen=True)
class RobotSpec:
    """Sizes (m), masses (kg) and motor limits of the PWS robot; the base frame is the body box's centre."""

    body_size: Vec3 = (0.36, 0.30, 0.16)
    body_mass: float = 4.0
    ground_clearance: float = 0.06
    """Gap under the body box."""
    wheel_radius: float = 0.08
    wheel_width: float = 0.04
    wheel_track: float = 0.38
    """Distance between the wheels' mid-planes."""
    wheel_mass: float = 0.3
    caster_radius: float = 0.03
    caster_offset: float = 0.15
    """Forward (and backward) distance of the two casters from the axle."""
    caster_lift: float = 0.003
    """Casters hang this far above the ground, so the wheels carry the weight and do not slip."""
    top_speed: float = 1.0
    """Ground speed at full wheel speed, m/s."""
    wheel_torque: float = 1.5
    """Torque cap of each wheel motor, N m."""
    persp_camera: Vec3 = (0.19, 0.0, 0.60)
    """Perspective camera's optical centre: forward and left of the robot centre, and height above the ground.
    It stands above the 0.5 m goal: from 0.3 m the goal straddles the horizon and its centroid barely moves."""
    omni_height: float = 0.45
    """Top of the omni camera's mirror (drawn only; the mirror model uses ground distance)."""
    body_color: tuple[float, float, float] = GREY
    """The opponent is purple, so the cameras can tell it by colour."""
    kicker: KickerSpec | None = None
    """The S5 kicking device in front, or None."""

    @property
    def base_height(self) -> float:
        """Height of the base frame when all wheels and casters touch the ground."""
        return self.ground_clearance + self.body_size[2] / 2

    @property
    def reach(self) -> float:
        """How far the body box extends from the robot's centre on the ground at most: half its diagonal."""
        return math.hypot(self.body_size[0], self.body_size[1]) / 2

    @property
    def max_wheel_speed(self) -> float:
        """Wheel angular speed (rad/s) that gives `top_speed` on the ground."""
        return self.top_speed / self.wheel_radius

    def wheel_speeds(self, action: int) -> tuple[float, float]:
        """(left, right) wheel target speeds in rad/s for action `a = 3 * left_level + right_level`."""
        if not 0 <= action < N_ACTIONS:
            raise ValueError(f"action must be an int in [0, {N_ACTIONS}), got {action!r}")
        w = self.max_wheel_speed
        return (LEVELS[action // 3] * w, LEVELS[action % 3] * w)

    def parts(self) -> dict[str, list[Part]]:
        """The robot's parts, local to the base frame, grouped by link: base, wheels and casters."""
        sz = self.body_size[2]
        axle_z = self.wheel_radius - self.base_height
        caster_z = self.caster_radius + self.caster_lift - self.base_height
        cam_x, _, cam_z = self.persp_camera
        top = sz / 2
        cam_local_z = cam_z - self.base_height
        mast_h = cam_local_z - top
        omni_h = self.omni_height - self.base_height - top
        wheel = (self.wheel_radius, self.wheel_radius, self.wheel_width)
        caster = (self.caster_radius,) * 3
        groups = {
            "base": [
                Part("robot_body", "box", self.body_size, self.body_color, (0.0, 0.0, 0.0)),
                Part("robot_mast", "box", (0.03, 0.03, mast_h), BLACK, (cam_x - 0.05, 0.0, top + mast_h / 2)),
                # The camera box ends just behind the optical centre, so the camera never sees its own housing.
                Part("robot_camera", "box", (0.05, 0.06, 0.04), BLACK, (cam_x - 0.035, 0.0, cam_local_z)),
                Part("robot_omni", "cylinder", (0.03, 0.03, omni_h), WHITE, (0.0, 0.0, top + omni_h / 2)),
            ],
            "wheel_left": [
                Part("robot_wheel_left", "cylinder", wheel, BLACK, (0, self.wheel_track / 2, axle_z), _AXLE_TO_Y)
            ],
            "wheel_right": [
                Part("robot_wheel_right", "cylinder", wheel, BLACK, (0, -self.wheel_track / 2, axle_z), _AXLE_TO_Y)
            ],
            "caster_front": [Part("robot_caster_front", "sphere", caster, WHITE, (self.caster_offset, 0, caster_z))],
            "caster_back": [Part("robot_caster_back", "sphere", caster, WHITE, (-self.caster_offset, 0, caster_z))],
        }
        if self.kicker is not None:
            groups["base"].append(self.kicker.guide_part(self.body_size[0] / 2, self.base_height))
            groups["paddle"] = self.kicker.paddle_parts(self.base_height)
        return groups


class Robot:
    """The robot's pybullet body: build it, command its wheels, read and set its planar pose."""

    LEFT, RIGHT = 0, 1  # joint indices of the wheels
    PADDLE = 4  # joint index of the kicking device, when there is one

    def __init__(self, spec: RobotSpec, cid: int) -> None:
        self.spec = spec
        self.cid = cid
        self.body = self._build()
        self._speeds = [spec.wheel_speeds(a) for a in range(N_ACTIONS)]
        self._forces = (spec.wheel_torque, spec.wheel_torque)
        self._action = -1
        self._paddle = -1
        self.command(STOP)
        if spec.kicker is not None:
            self.command_paddle(0)

    def _build(self) -> int:
        cid, parts, s = self.cid, self.spec.parts(), self.spec
        base = parts["base"]
        links = [parts[k][0] for k in ("wheel_left", "wheel_right", "caster_front", "caster_back")]
        # A link frame sits at the part's position; its shapes carry only the rotation.
        shaped = [Part(p.name, p.shape, p.size, p.color, (0.0, 0.0, 0.0), p.quaternion) for p in links]
        masses = [s.wheel_mass, s.wheel_mass, 0.05, 0.05]
        collisions = [collision_shape(p, cid, local=True) for p in shaped]
        visuals = [visual_shape(p, cid, local=True) for p in shaped]
        positions = [p.position for p in links]
        joints = [pb.JOINT_REVOLUTE, pb.JOINT_REVOLUTE, pb.JOINT_FIXED, pb.JOINT_FIXED]
        axes = [(0.0, 1.0, 0.0)] * 4
        solid = [p for p in base if p.shape == "box" and p.name != "robot_camera" and p.name != "robot_mast"]
        base_collision = collision_shape(base[0], cid) if len(solid) == 1 else box_collision_array(solid, cid)
        if s.kicker is not None:
            paddle = parts["paddle"]
            masses.append(s.kicker.mass)
            collisions.append(box_collision_array(paddle, cid))
            visuals.append(visual_shape_array(paddle, cid))
            positions.append(s.kicker.hinge_local(s.base_height))
            joints.append(pb.JOINT_REVOLUTE)
            axes.append((0.0, 0.0, 1.0))
        n = len(masses)
        body = pb.createMultiBody(
            baseMass=s.body_mass,
            baseCollisionShapeIndex=base_collision,
            baseVisualShapeIndex=visual_shape_array(base, cid),
            basePosition=(0.0, 0.0, s.base_height),
            linkMasses=masses,
            linkCollisionShapeIndices=collisions,
            linkVisualShapeIndices=visuals,
            linkPositions=positions,
            linkOrientations=[IDENTITY] * n,
            linkInertialFramePositions=[(0.0, 0.0, 0.0)] * n,
            linkInertialFrameOrientations=[IDENTITY] * n,
            linkParentIndices=[0] * n,
            linkJointTypes=joints,
            linkJointAxis=axes,
            physicsClientId=cid,
        )
        pb.changeDynamics(body, -1, linearDamping=0.0, angularDamping=0.0, physicsClientId=cid)
        for link in (self.LEFT, self.RIGHT):
            pb.changeDynamics(body, link, lateralFriction=1.0, physicsClientId=cid)
        for link in (2, 3):
            # Casters must slide freely in every direction, or the robot could not turn in place.
            pb.changeDynamics(
                body, link, lateralFriction=0.0, rollingFriction=0.0, spinningFriction=0.0, physicsClientId=cid
            )
        return body

    def command(self, action: int) -> None:
        """Set the two wheel motors for `action`; pybullet holds the command until the next one."""
        if action == self._action:
            return  # the motors already run at this command; skip the call
        speeds = self._speeds[action]
        pb.setJointMotorControlArray(
            self.body,
            (self.LEFT, self.RIGHT),
            pb.VELOCITY_CONTROL,
            targetVelocities=speeds,
            forces=self._forces,
            physicsClientId=self.cid,
        )
        self._action = action

    def forget_commands(self) -> None:
        """Send the next wheel and paddle commands whatever the last ones were: pybullet keeps motor targets out of
        its saved states, so after a restore the motors may run at another timeline's command."""
        self._action = -1
        self._paddle = -1

    def pose(self) -> tuple[float, float, float]:
        """The planar pose (x, y, heading in rad)."""
        (x, y, _), q = pb.getBasePositionAndOrientation(self.body, physicsClientId=self.cid)
        return (x, y, quaternion_yaw(q))

    def set_pose(self, x: float, y: float, heading: float) -> None:
        """Place the robot at rest on the ground at (x, y) facing `heading` (rad), wheels stopped."""
        cid, body = self.cid, self.body
        pb.resetBasePositionAndOrientation(
            body, (x, y, self.spec.base_height), yaw_quaternion(heading), physicsClientId=cid
        )
        pb.resetBaseVelocity(body, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), physicsClientId=cid)
        for joint in (self.LEFT, self.RIGHT):
            pb.resetJointState(body, joint, 0.0, 0.0, physicsClientId=cid)
        self._action = -1
        self.command(STOP)
        if self.spec.kicker is not None:
            pb.resetJointState(body, self.PADDLE, self.spec.kicker.angles[0], 0.0, physicsClientId=cid)
            self._paddle = -1
            self.command_paddle(0)

    def command_paddle(self, level: int) -> None:
        """Drive the kicking device towards the angle of `level` (0 home, 1 catch, 2 kick) with its servo."""
        k = self.spec.kicker
        if k is None:
            raise ValueError("this robot has no kicking device")
        if level == self._paddle:
            return
        pb.setJointMotorControl2(
            self.body,
            self.PADDLE,
            pb.POSITION_CONTROL,
            targetPosition=k.angles[level],
            force=k.torques[level],
            maxVelocity=k.speeds[level],
            positionGain=k.gains[level],
            physicsClientId=self.cid,
        )
        self._paddle = level

    def paddle_angle(self) -> float:
        """The kicking device's joint angle (rad), 0 at home."""
        return float(pb.getJointState(self.body, self.PADDLE, physicsClientId=self.cid)[0])
