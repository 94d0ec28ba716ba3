"""The coloured objects the cameras look for, each packed for fast analytic sensing [ours, DESIGN §4].

- `Landmark`: a goal. It never moves, so its surface samples are packed once in world coordinates.
- `Mover`: the ball or the opponent. Its samples are packed once in its own frame; each step the camera is moved
  into that frame instead of moving the samples, which costs nothing extra.

The omni camera sees a mover by its centre on the ground (a ball or a robot is small in the mirror); a goal by
its surface samples, as it is large and near the image rim.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from scenarios.world.cameras import Occluder, OmniCamera, OmniTarget, PerspectiveCamera, PerspectiveTarget

Pose2D = tuple[float, float, float]
Centroid = tuple[float, float] | None
Frame = tuple[np.ndarray, np.ndarray]
"""A perspective camera's eye and rotation (`PerspectiveCamera.frame`)."""


@dataclass(frozen=True)
class Landmark:
    """A goal: surface samples in world coordinates for both cameras."""

    name: str
    persp: PerspectiveTarget
    omni: OmniTarget

    def see_persp(
        self,
        cam: PerspectiveCamera,
        x: float,
        y: float,
        h: float,
        occluders: Sequence[Occluder],
        frame: Frame | None = None,
    ) -> Centroid:
        """Its centroid in the perspective image from robot pose (x, y, h); `frame` is `cam.frame(x, y, h)`."""
        return cam.centroid(self.persp, x, y, h, occluders, frame)

    def see_omni(self, cam: OmniCamera, x: float, y: float, h: float) -> Centroid:
        """Its centroid in the omni image."""
        return cam.centroid(self.omni, x, y, h)


@dataclass(frozen=True)
class Mover:
    """The ball or the opponent: surface samples in its own frame (origin on the ground below its centre)."""

    name: str
    persp: PerspectiveTarget

    def see_persp(
        self,
        cam: PerspectiveCamera,
        x: float,
        y: float,
        h: float,
        pose: Pose2D,
        occluders: Sequence[Occluder],
        frame: Frame | None = None,
    ) -> Centroid:
        """Its centroid in the perspective image when it stands at `pose`, from robot pose (x, y, h)."""
        if not cam.in_view(self.persp, x, y, h, (pose[0], pose[1])):
            return None
        eye, rot = cam.frame_in(x, y, h, pose, frame)
        return cam.project_frame(self.persp, eye, rot, occluders)

    @staticmethod
    def see_omni(cam: OmniCamera, x: float, y: float, h: float, at: tuple[float, float]) -> Centroid:
        """Its centre's place in the omni image, or None beyond the mirror's range."""
        dx, dy = at[0] - x, at[1] - y
        rho = math.hypot(dx, dy)
        if rho > cam.spec.max_range:
            return None
        c, s = math.cos(h), math.sin(h)
        k = 0.5 / (rho + cam.spec.half_radius_distance)  # image radius per metre of ground distance
        return (0.5 - k * (-s * dx + c * dy), 0.5 - k * (c * dx + s * dy))


def mover_target(cam: PerspectiveCamera, surfaces_local) -> PerspectiveTarget:  # type: ignore[no-untyped-def]
    """Pack a mover's local samples; its quick-reject circle is centred on its own origin."""
    packed = cam.prepare(surfaces_local)
    radius = float(np.hypot(surfaces_local.points[:, 0], surfaces_local.points[:, 1]).max())
    return dataclasses.replace(packed, centre=(0.0, 0.0), radius=radius)


def omni_polar(cam: OmniCamera, centroid: tuple[float, float]) -> tuple[float, float]:
    """Ground distance (m) and bearing (rad, left positive) read back from an omni image centroid (S6)."""
    dx, dy = centroid[0] - 0.5, centroid[1] - 0.5
    r = min(math.hypot(dx, dy), 0.4999)
    rho = cam.spec.half_radius_distance * r / (0.5 - r)  # the inverse of r = 0.5 rho / (rho + half)
    return (min(rho, cam.spec.max_range), math.atan2(-dx, -dy))
