"""The robot's logical sensors: each coloured object's centroid in the perspective and the omni image.

For every object and camera the observation holds three numbers, `<obj>_<cam>_x`, `<obj>_<cam>_y` and
`<obj>_<cam>_seen`. Unseen coordinates read 0 so the vector always lies in its Box; `named()` turns them into NaN,
which is how the learning system is told "not observed" (DESIGN §3.1).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from mlrl_core import Variable
from scenarios.world.cameras import (
    OmniCamera,
    OmniSpec,
    OmniTarget,
    PerspectiveCamera,
    PerspectiveSpec,
    PerspectiveTarget,
)
from scenarios.world.field import FieldSpec
from scenarios.world.robot import RobotSpec
from scenarios.world.surfaces import Surfaces, box_surfaces

CAMERAS = ("persp", "omni")
_CAMERA_DOC = {"persp": "perspective (wide-angle) image", "omni": "omni-directional image"}


@dataclass(frozen=True)
class SensorSpec:
    """Both cameras and how densely the objects' surfaces are sampled for them."""

    perspective: PerspectiveSpec = PerspectiveSpec()
    omni: OmniSpec = OmniSpec()
    persp_spacing: float = 0.05
    """Metres between surface samples for the perspective camera."""
    omni_spacing: float = 0.15
    """Coarser samples do for the omni camera, whose image of the goal is small."""


@dataclass(frozen=True)
class _Sighted:
    """One object as the cameras see it: its surface samples packed for each camera."""

    name: str
    persp: PerspectiveTarget
    omni: OmniTarget


class SensorRig:
    """Computes the observation vector from the robot's planar pose; no rendering, a few dozen microseconds."""

    def __init__(self, field: FieldSpec, robot: RobotSpec, spec: SensorSpec, goals: dict[str, str]) -> None:
        """`goals` maps an object name used in variable names (e.g. "goal") to a goal of `field` (e.g. "blue")."""
        self.spec = spec
        self.perspective = PerspectiveCamera(spec.perspective, robot.persp_camera)
        self.omni = OmniCamera(spec.omni)
        self._objects = [self._sight(name, field, goal) for name, goal in goals.items()]
        self.obs_variables: list[Variable] = []
        self.variables: list[Variable] = []
        self._layout: list[tuple[int, int, int, str, str]] = []
        for obj in self._objects:
            for cam in CAMERAS:
                base = f"{obj.name}_{cam}"
                where = f"{obj.name}'s centroid in the {_CAMERA_DOC[cam]}"
                xv = Variable(f"{base}_x", 0.0, 1.0, f"x of the {where}, 0 = left edge, 1 = right edge")
                yv = Variable(f"{base}_y", 0.0, 1.0, f"y of the {where}, 0 = top edge, 1 = bottom edge")
                sv = Variable(f"{base}_seen", 0.0, 1.0, f"1 if the {obj.name} is in the {_CAMERA_DOC[cam]}")
                i = len(self.obs_variables)
                self.obs_variables += [xv, yv, sv]
                self.variables += [xv, yv]
                self._layout.append((i, i + 1, i + 2, xv.name, yv.name))

    def _sight(self, name: str, field: FieldSpec, goal_name: str) -> _Sighted:
        goal = field.goal(goal_name)
        parts = field.goal_parts(goal)
        persp = _facing_somewhere(box_surfaces(parts, self.spec.persp_spacing), field, self.perspective.mount[2])
        return _Sighted(
            name,
            self.perspective.prepare(persp),
            self.omni.prepare(box_surfaces(parts, self.spec.omni_spacing)),
        )

    def persp_target(self, name: str) -> PerspectiveTarget:
        """The perspective camera's packed surface samples of object `name` (for tests and tools)."""
        for obj in self._objects:
            if obj.name == name:
                return obj.persp
        raise KeyError(f"no object {name!r}; objects: {[o.name for o in self._objects]}")

    def observe(self, x: float, y: float, heading: float) -> np.ndarray:
        """The observation (float32, laid out as `obs_variables`) of a robot at (x, y, heading)."""
        vals: list[float] = []
        for obj in self._objects:
            for seen in (
                self.perspective.centroid(obj.persp, x, y, heading),
                self.omni.centroid(obj.omni, x, y, heading),
            ):
                if seen is None:
                    vals += (0.0, 0.0, 0.0)
                else:
                    # Rounding can leave a mean a hair outside [0, 1]; the Box must still hold it.
                    vals += (min(1.0, max(0.0, seen[0])), min(1.0, max(0.0, seen[1])), 1.0)
        return np.array(vals, dtype=np.float32)

    def named(self, obs: np.ndarray) -> dict[str, float]:
        """The sensor variables of `obs` by name, NaN where the object is not seen."""
        vals = obs.tolist()
        out: dict[str, float] = {}
        for xi, yi, si, xn, yn in self._layout:
            if vals[si] > 0.5:
                out[xn] = vals[xi]
                out[yn] = vals[yi]
            else:
                out[xn] = math.nan
                out[yn] = math.nan
        return out


def _facing_somewhere(surfaces: Surfaces, field: FieldSpec, height: float) -> Surfaces:
    """Only the points on faces that some camera position over the field (or inside a goal) can face.

    The back of a goal's back panel, for one, never faces the camera; dropping such points makes every step cheaper.
    """
    depth = max((g.depth for g in field.goals), default=0.0)
    hx, hy = field.half_length + depth, field.half_width
    corners = np.array([(sx * hx, sy * hy, height) for sx in (-1, 1) for sy in (-1, 1)])
    # n . (c - p) is linear in c, so over a rectangle of camera positions it peaks at a corner.
    reach = (surfaces.normals @ corners.T - np.einsum("ij,ij->i", surfaces.normals, surfaces.points)[:, None]).max(1)
    keep = reach > 0.0
    return Surfaces(surfaces.points[keep], surfaces.normals[keep], surfaces.areas[keep])
