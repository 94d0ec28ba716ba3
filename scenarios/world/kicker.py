"""The kicking device of the S5 robot [paper §5, Fig. 13]: a pinball-like paddle in front, on a revolute joint.

The paddle is one rigid L-shaped link hinged about a vertical axis at the front-left corner [ours]:

- the *kick blade* lies across the front face at the home angle, so the ball rests against it;
- the *catch blade* points forward along the left side at home, so with a fixed guide on the right the front of
  the robot is a pocket a little wider than the ball.

Its 3 command levels are target angles held by a position servo with a torque cap:

- `home` (0 rad): pocket open, the ball can roll in;
- `catch` (negative): the catch blade swings in across the pocket's mouth and presses the ball against the kick
  blade and the right guide, so the ball stays in front while the robot turns and drives;
- `kick` (positive, fast): the kick blade sweeps forward like a pinball flipper and throws the ball ahead (a
  little to the left, because the blade turns about its left end).

The kick blade swings behind the front face when catching; pybullet does not collide a link with its parent
body, so that is harmless.
"""

from __future__ import annotations

from dataclasses import dataclass

from scenarios.world.parts import BLACK, GREY, Part, Vec3

PADDLE_LEVELS = ("home", "catch", "kick")
"""The kicking device's command levels, in action order."""


@dataclass(frozen=True)
class KickerSpec:
    """Geometry (m, robot base frame), servo settings and the three command angles of the paddle."""

    hinge: tuple[float, float] = (0.21, 0.16)
    """Hinge position (forward, left) from the robot centre: just ahead of the front-left corner."""
    blade_length: float = 0.30
    blade_thickness: float = 0.03
    bottom: float = 0.04
    """Height of the blades' lower edge above the ground; the ball's centre is at 0.11 m."""
    top: float = 0.14
    mass: float = 0.3
    guide_length: float = 0.22
    """The fixed right guide runs from the front face this far forward."""
    angles: tuple[float, float, float] = (0.0, -0.7, 0.6)
    """Target angle (rad) of each level, `PADDLE_LEVELS` order; positive turns the paddle anticlockwise."""
    torques: tuple[float, float, float] = (4.0, 4.0, 40.0)
    """Servo torque cap (N m) at each level: a gentle squeeze to catch, a hard hit to kick."""
    speeds: tuple[float, float, float] = (8.0, 8.0, 30.0)
    """Servo top speed (rad/s) at each level."""
    gains: tuple[float, float, float] = (0.1, 0.1, 1.0)
    """Servo position gain at each level; the kick's stiff servo reaches its top speed at once."""
    catch_zone: tuple[float, float, float, float] = (0.25, 0.45, -0.12, 0.12)
    """Ball centre (forward min, max, left min, max) in the robot frame that counts as being in the pocket."""

    @property
    def z_centre(self) -> float:
        """Height of the blades' middle above the ground."""
        return (self.bottom + self.top) / 2

    def paddle_parts(self, base_height: float) -> list[Part]:
        """The two blades, local to the hinge (the paddle link's frame) at angle 0."""
        L, t, h = self.blade_length, self.blade_thickness, self.top - self.bottom
        return [
            Part("robot_paddle_kick", "box", (t, L, h), BLACK, (0.0, -L / 2, 0.0)),
            Part("robot_paddle_catch", "box", (L, t, h), BLACK, (L / 2, 0.0, 0.0)),
        ]

    def guide_part(self, body_front: float, base_height: float) -> Part:
        """The fixed right guide, local to the robot base frame."""
        length, t = self.guide_length, self.blade_thickness
        y = -(self.hinge[1])
        return Part(
            "robot_guide_right",
            "box",
            (length, t, self.top - self.bottom),
            GREY,
            (body_front + length / 2, y, self.z_centre - base_height),
        )

    def hinge_local(self, base_height: float) -> Vec3:
        """The hinge (paddle link origin) in the robot base frame."""
        return (self.hinge[0], self.hinge[1], self.z_centre - base_height)

    @property
    def closed_below(self) -> float:
        """The paddle angle at or below which a ball in the pocket (`catch_zone`) is held: past a quarter of the way
        to the catch angle."""
        return self.angles[1] / 4
