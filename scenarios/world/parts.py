"""Shape parts: the one description of geometry that both pybullet and the viewer build from.

A `Part` is a box, cylinder or sphere with a colour and a pose. The field and the robot are lists of parts, so the
physics bodies and `SoccerWorld.scene()` can never disagree about where a goal post stands.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

Vec3 = tuple[float, float, float]
Quat = tuple[float, float, float, float]  # pybullet order: x, y, z, w

IDENTITY: Quat = (0.0, 0.0, 0.0, 1.0)

BLUE = (0.05, 0.15, 0.85)
GREEN = (0.12, 0.50, 0.16)
WHITE = (0.92, 0.92, 0.92)
GREY = (0.35, 0.35, 0.38)
BLACK = (0.08, 0.08, 0.08)
YELLOW = (0.90, 0.80, 0.05)
ORANGE = (1.00, 0.45, 0.00)
PURPLE = (0.55, 0.10, 0.60)
"""The opponent's body colour: no other object on the field is purple, so a colour blob finds it."""


@dataclass(frozen=True)
class Part:
    """One primitive shape: its size, colour and pose (world pose, or local to the body it moves with)."""

    name: str
    shape: Literal["box", "cylinder", "sphere"]
    size: Vec3
    """Box: full extents (sx, sy, sz). Cylinder: (radius, radius, length) along its local z. Sphere: (r, r, r)."""
    color: tuple[float, float, float]
    position: Vec3
    quaternion: Quat = IDENTITY
    collide: bool = True
    """False for marks that are only drawn, such as field lines."""

    @property
    def half_extents(self) -> Vec3:
        """Half the box extents."""
        return (self.size[0] / 2, self.size[1] / 2, self.size[2] / 2)

    def scene_entry(self, body: str | None) -> dict[str, object]:
        """This part as one `SoccerWorld.scene()` record; `body` names the body it moves with, if any."""
        size: object
        if self.shape == "box":
            size = list(self.size)
        elif self.shape == "cylinder":
            size = {"radius": self.size[0], "length": self.size[2]}
        else:
            size = {"radius": self.size[0]}
        return {
            "name": self.name,
            "shape": self.shape,
            "size": size,
            "color": list(self.color),
            "position": list(self.position),
            "quaternion_xyzw": list(self.quaternion),
            "body": body,
            "local": body is not None,
        }


def box_between(name: str, lo: Vec3, hi: Vec3, color: tuple[float, float, float], collide: bool = True) -> Part:
    """An axis-aligned box given by its two opposite corners; the field is easiest to read this way."""
    size = (hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2])
    if min(size) <= 0:
        raise ValueError(f"box {name!r} has a non-positive extent {size}")
    centre = ((lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2)
    return Part(name, "box", size, color, centre, IDENTITY, collide)


def yaw_quaternion(yaw: float) -> Quat:
    """The quaternion (xyzw) of a rotation by `yaw` radians about +z."""
    return (0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2))


def quaternion_yaw(q: Quat) -> float:
    """The heading (rotation about +z) of a quaternion (xyzw), in (-pi, pi]."""
    x, y, z, w = q
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def wrap_angle(a: float) -> float:
    """`a` wrapped into [-pi, pi)."""
    return (a + math.pi) % (2.0 * math.pi) - math.pi
