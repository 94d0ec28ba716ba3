"""Analytic cameras: where an object's colour region lies in each image, without rendering [ours, DESIGN §4].

The robot has a perspective camera with a wide-angle lens looking forward and an omni-directional camera
[paper §3]. Each logical sensor reports the image centroid (x, y) of an object's colour region, in [0, 1] with x to
the right and y down, or None when the object is not seen.

- `PerspectiveCamera` is a pinhole pitched down from the horizon. Points on faces turned away or outside the view
  drop out, and the rest are weighted by their area in the image, so the centroid tracks the colour centroid of
  the rendered image (`render.py` draws from the same camera).
- `OmniCamera` is a single-viewpoint mirror: the image radius grows with ground distance and saturates,
  r = 0.5 * rho / (rho + rho_half), up to a range limit; the robot's forward direction is up in the image.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from scenarios.world.parts import Vec3
from scenarios.world.surfaces import Surfaces


@dataclass(frozen=True)
class PerspectiveSpec:
    """Intrinsics and tilt of the wide-angle perspective camera."""

    hfov_deg: float = 100.0
    width: int = 320
    height: int = 240
    pitch_deg: float = 10.0
    """Tilt below the horizon (deg). The camera stands above the goal, so the goal sinks down the image as the
    robot comes close."""
    near: float = 0.02
    far: float = 20.0
    min_area_px: float = 12.0
    """A colour region smaller than this many pixels (of the width x height image) counts as not seen."""


@dataclass(frozen=True)
class OmniSpec:
    """The omni-directional mirror's radial map."""

    half_radius_distance: float = 1.0
    """Ground distance (m) that maps to half the image radius."""
    max_range: float = 8.0
    """Farther than this the mirror shows nothing; the field's diagonal is about 7.2 m."""


class PerspectiveCamera:
    """A forward pinhole camera mounted on the robot at `mount` = (forward, left, height) metres."""

    def __init__(self, spec: PerspectiveSpec, mount: Vec3) -> None:
        self.spec = spec
        self.mount = mount
        self.kx = 0.5 / math.tan(math.radians(spec.hfov_deg) / 2)
        """Focal length in image widths: x = 0.5 + kx * X / Z."""
        self.ky = self.kx * spec.width / spec.height
        """Focal length in image heights (square pixels)."""
        self.vfov_deg = math.degrees(2 * math.atan(0.5 / self.ky))
        self._sp = math.sin(math.radians(spec.pitch_deg))
        self._cp = math.cos(math.radians(spec.pitch_deg))
        self._min_area = spec.min_area_px / (spec.width * spec.height)
        self._u_max = 0.5 / self.kx  # |X / Z| at the image's side edges
        self._v_max = 0.5 / self.ky
        self._uv_max = np.array(((self._u_max,), (self._v_max,)))
        # Widest bearing off the heading that any pixel sees: the bottom corners of a pitched image reach past
        # half the horizontal field of view.
        corners = np.array([(sx * self._u_max, sy * self._v_max, 1.0) for sx in (-1, 1) for sy in (-1, 1)])
        self._rhs = np.zeros((4, 8))
        """`project_frame`'s camera matrix, refilled each call: only its pose entries change."""
        self._rhs[3, 6] = -1.0
        fwd = self._cp * corners[:, 2] - self._sp * corners[:, 1]
        self._half_azimuth = float(np.arctan2(np.abs(corners[:, 0]), fwd).max()) + 1e-3

    def frame(self, x: float, y: float, heading: float) -> tuple[np.ndarray, np.ndarray]:
        """The camera's eye (3,) and rotation (3, 3) whose rows are image right, image down and forward."""
        ch, sh = math.cos(heading), math.sin(heading)
        sp, cp = self._sp, self._cp
        mf, ml, mz = self.mount
        eye = np.array((x + mf * ch - ml * sh, y + mf * sh + ml * ch, mz))
        rot = np.array(((sh, -ch, 0.0), (-sp * ch, -sp * sh, -cp), (cp * ch, cp * sh, -sp)))
        return eye, rot

    def prepare(self, surfaces: Surfaces) -> PerspectiveTarget:
        """Pack `surfaces` so that one matrix product per step gives every point's camera coordinates."""
        pts, nrm = surfaces.points, surfaces.normals
        offsets = np.einsum("ij,ij->i", pts, nrm)
        lhs = np.column_stack([pts, nrm, offsets, np.ones(len(pts))])
        cx, cy = (float(c) for c in pts[:, :2].mean(axis=0))
        radius = float(np.hypot(pts[:, 0] - cx, pts[:, 1] - cy).max())
        # Image area of a small patch is f^2 * A * n.(c - p) / Z^3; fold f^2 (in image fractions) into the areas.
        sphere = pts.mean(axis=0)
        sphere_radius = float(np.sqrt(((pts - sphere) ** 2).sum(axis=1)).max()) * (1 + 1e-9)
        areas = surfaces.areas * self.kx * self.ky
        return PerspectiveTarget(np.ascontiguousarray(lhs.T), areas, (cx, cy), radius, sphere, sphere_radius)

    def centroid(
        self,
        target: PerspectiveTarget,
        x: float,
        y: float,
        heading: float,
        occluders: Sequence[Occluder] = (),
        frame: tuple[np.ndarray, np.ndarray] | None = None,
    ) -> tuple[float, float] | None:
        """The image centroid of the part of `target` in view from robot pose (x, y, heading), or None.

        Same answer as `project`, but a target wholly beside the field of view is rejected in a few microseconds,
        which is most steps of a random walk. `frame` is `self.frame(x, y, heading)` when the caller has it.
        """
        if not self.in_view(target, x, y, heading, target.centre):
            return None
        eye, rot = frame if frame is not None else self.frame(x, y, heading)
        return self.project_frame(target, eye, rot, occluders)

    def project(
        self,
        target: PerspectiveTarget,
        x: float,
        y: float,
        heading: float,
        occluders: Sequence[Occluder] = (),
    ) -> tuple[float, float] | None:
        """The image centroid of the part of `target` in view, computed over every surface point.

        Each surface point counts with its area in the image; points on faces turned away from the camera, behind
        it, outside the image or behind one of `occluders` count zero. The target's own boxes do not hide each
        other: the goal's parts are thin and all of one colour, and the rendered centroid still agrees to within a
        few hundredths of the image.
        """
        eye, rot = self.frame(x, y, heading)
        return self.project_frame(target, eye, rot, occluders)

    def project_frame(
        self, target: PerspectiveTarget, eye: np.ndarray, rot: np.ndarray, occluders: Sequence[Occluder] = ()
    ) -> tuple[float, float] | None:
        """`project` from a camera eye (3,) and rotation (3, 3) given in the target's own frame."""
        rhs = self._rhs  # rows: right, down, forward (camera frame) and n . (eye - p), over columns [p, n, n.p, 1]
        rhs[0:3, 0:3] = rot
        rhs[0:3, 7] = -(rot @ eye)
        rhs[3, 3:6] = eye
        # One row per camera coordinate keeps every per-point array below contiguous (a column of an (N, 4)
        # product would be strided); the products and so the centroids are the same to the bit.
        cam = rhs @ target.lhs
        z = cam[2]
        inv = 1.0 / np.maximum(z, self.spec.near)
        uv = cam[0:2] * inv
        u, v = uv
        inside = np.abs(uv) <= self._uv_max
        keep = (cam[3] > 0.0) & (z > self.spec.near) & inside[0] & inside[1]
        for occ in self._may_hide(target, eye, rot, occluders) if occluders else ():
            keep &= ~occ.hides(cam[0:3])
        w = target.areas * cam[3] * (inv * inv * inv) * keep
        total = float(w.sum())
        if total < self._min_area:
            return None
        return (0.5 + self.kx * float(w @ u) / total, 0.5 + self.ky * float(w @ v) / total)

    @staticmethod
    def _may_hide(
        target: PerspectiveTarget, eye: np.ndarray, rot: np.ndarray, occluders: Sequence[Occluder]
    ) -> list[Occluder]:
        """The occluders that could hide some point of `target`: a ray to one of its points must pass through an
        occluder's bounding sphere, so a sphere seen wholly beside the target's own bounding sphere hides nothing
        (most steps: the ball at the robot's feet, a goal far ahead) and its test over every point is skipped."""
        tx, ty, tz = (rot @ (target.sphere - eye)).tolist()
        dt = math.sqrt(tx * tx + ty * ty + tz * tz)
        if dt <= target.sphere_radius:
            return list(occluders)
        beta = math.asin(target.sphere_radius / dt)
        out = []
        for occ in occluders:
            cx, cy, cz = occ.centre
            dc = math.sqrt(cx * cx + cy * cy + cz * cz)
            if dc <= occ.radius:
                out.append(occ)
                continue
            cos_apart = (cx * tx + cy * ty + cz * tz) / (dc * dt)
            apart = math.acos(min(1.0, max(-1.0, cos_apart)))
            if apart <= math.asin(occ.radius / dc) + beta + 1e-6:
                out.append(occ)
        return out

    def frame_in(
        self,
        x: float,
        y: float,
        heading: float,
        pose: tuple[float, float, float],
        frame: tuple[np.ndarray, np.ndarray] | None = None,
    ) -> tuple:
        """The camera's eye and rotation expressed in the frame of a body at planar `pose` (x, y, yaw)."""
        eye, rot = frame if frame is not None else self.frame(x, y, heading)
        ox, oy, oh = pose
        c, s = math.cos(oh), math.sin(oh)
        dx, dy = eye[0] - ox, eye[1] - oy
        eye_local = np.array((c * dx + s * dy, -s * dx + c * dy, eye[2]))
        yaw = np.array(((c, -s, 0.0), (s, c, 0.0), (0.0, 0.0, 1.0)))
        return eye_local, rot @ yaw

    def in_view(self, target: PerspectiveTarget, x: float, y: float, heading: float, centre: tuple) -> bool:
        """The quick test of `centroid`: False when a circle round `centre` (world x, y) lies wholly beside the view."""
        ch, sh = math.cos(heading), math.sin(heading)
        ex, ey = x + self.mount[0] * ch - self.mount[1] * sh, y + self.mount[0] * sh + self.mount[1] * ch
        dx, dy = centre[0] - ex, centre[1] - ey
        dist = math.hypot(dx, dy)
        if dist > target.radius:
            off = abs(math.remainder(math.atan2(dy, dx) - heading, math.tau))
            if off > self._half_azimuth + math.asin(target.radius / dist):
                return False
        return True


class Occluder:
    """Something opaque that can stand between the camera and an object: it hides the points behind it."""

    centre: tuple[float, float, float]
    """Centre of a sphere that holds it, in the camera frame."""
    radius: float

    def hides(self, pts: np.ndarray) -> np.ndarray:
        """Bool (N,): which camera-frame points, given as rows of coordinates (3, N), are hidden from the camera's
        optical centre."""
        raise NotImplementedError


class SphereOccluder(Occluder):
    """A ball in the camera frame: a point is hidden when the ray to it passes through the ball before it."""

    def __init__(self, centre: np.ndarray, radius: float) -> None:
        self.c = centre
        self.centre = tuple(centre.tolist())
        self.radius = radius
        self.r2 = radius * radius
        self.cc = float(centre @ centre)

    def hides(self, pts: np.ndarray) -> np.ndarray:
        pc = self.c @ pts
        pp = np.einsum("ij,ij->j", pts, pts)
        # Closest approach of the ray 0 -> p to the centre lies between the eye and the point, within the radius.
        return (pc > 0.0) & (pc < pp) & (self.cc * pp - pc * pc < self.r2 * pp)


class BoxOccluder(Occluder):
    """An oriented box in the camera frame (centre, unit axes as rows, half extents), tested by slabs."""

    def __init__(self, centre: np.ndarray, axes: np.ndarray, half: np.ndarray) -> None:
        self.c = axes @ centre  # centre along each box axis
        self.axes = axes
        self.half = half
        self.centre = tuple(centre.tolist())
        self.radius = float(np.sqrt(half @ half))

    def hides(self, pts: np.ndarray) -> np.ndarray:
        d = self.axes @ pts  # (3, N): the ray direction's component on each axis, the ray being t * p, t in [0, 1]
        with np.errstate(divide="ignore", invalid="ignore"):
            t1 = (self.c - self.half)[:, None] / d
            t2 = (self.c + self.half)[:, None] / d
        lo = np.nan_to_num(np.minimum(t1, t2), nan=-np.inf).max(axis=0)
        hi = np.nan_to_num(np.maximum(t1, t2), nan=np.inf).min(axis=0)
        return (lo < hi) & (hi > 0.0) & (lo < 0.999)


@dataclass(frozen=True)
class PerspectiveTarget:
    """An object's surface samples packed for `PerspectiveCamera.centroid`: columns [p, n, n . p, 1], and areas."""

    lhs: np.ndarray
    """(8, N): one column per surface point."""
    areas: np.ndarray
    centre: tuple[float, float]
    radius: float
    """A circle on the ground (x, y) that holds every point, for the quick out-of-view test."""
    sphere: np.ndarray
    """(3,) centre of a sphere that holds every point, for the quick test of which occluders matter."""
    sphere_radius: float


class OmniCamera:
    """The omni-directional camera at the robot's centre: bearing is preserved, radius grows with distance."""

    def __init__(self, spec: OmniSpec) -> None:
        self.spec = spec

    def radius(self, distance: float | np.ndarray) -> float | np.ndarray:
        """Image radius (0 at the centre, 0.5 at the rim) of a point at this ground distance."""
        return 0.5 * distance / (distance + self.spec.half_radius_distance)

    def prepare(self, surfaces: Surfaces) -> OmniTarget:
        """Pack `surfaces` as rows [x, y, 1], so one product per step gives every point in the robot's frame."""
        pts = surfaces.points
        lhs = np.column_stack([pts[:, 0], pts[:, 1], np.ones(len(pts))])
        areas = np.ascontiguousarray(surfaces.areas, dtype=np.float64)
        cx, cy = (float(c) for c in pts[:, :2].mean(axis=0))
        reach = float(np.hypot(pts[:, 0] - cx, pts[:, 1] - cy).max())
        total = float((areas * np.ones(len(areas), dtype=bool)).sum())  # the sum `centroid` takes with all in range
        return OmniTarget(np.ascontiguousarray(lhs), areas, ((0, len(areas)),), ((cx, cy),), (reach,), (total,))

    def centroid(self, target: OmniTarget, x: float, y: float, heading: float) -> tuple[float, float] | None:
        """Area-weighted image centroid of the target's points within range, or None if none are."""
        return self.centroids(target, x, y, heading)[0]

    def centroids(self, target: OmniTarget, x: float, y: float, heading: float) -> list[tuple[float, float] | None]:
        """`centroid` of each object packed in `target` (see `OmniTarget.stack`), from one product for all."""
        ch, sh = math.cos(heading), math.sin(heading)
        rhs = np.array(((ch, -sh), (sh, ch), (-(x * ch + y * sh), x * sh - y * ch)))
        local = target.lhs @ rhs  # columns: forward, left
        fwd, left = local[:, 0], local[:, 1]
        rho = np.sqrt(fwd * fwd + left * left)  # as einsum("ij,ij->i") sums them, to the bit, at a third of its cost
        per_metre = 0.5 / (rho + self.spec.half_radius_distance)  # r / rho per point
        max_range = self.spec.max_range
        weighted: np.ndarray | None = None
        out: list[tuple[float, float] | None] = []
        for (a, b), (cx, cy), reach, total in zip(
            target.spans, target.centres, target.reaches, target.totals, strict=True
        ):
            if math.hypot(x - cx, y - cy) + reach < max_range - 1e-6:
                # Every point is in range (always so from the field, whose diagonal is shorter than the range):
                # the mask would keep every area as it is, and its sum is the one taken once in `prepare`.
                if weighted is None:
                    weighted = target.areas * per_metre
                wk = weighted[a:b]
            else:
                w = target.areas[a:b] * (rho[a:b] <= max_range)
                total = float(w.sum())
                if total <= 0.0:
                    out.append(None)
                    continue
                wk = w * per_metre[a:b]
            f, le = (wk @ local[a:b]).tolist()
            # Forward is up (y falls) and the robot's left is left in the image (x falls).
            out.append((0.5 - le / total, 0.5 - f / total))
        return out


@dataclass(frozen=True)
class OmniTarget:
    """Objects' surface samples packed for `OmniCamera.centroid`: rows [x, y, 1], and areas; each object's rows
    are one span."""

    lhs: np.ndarray
    areas: np.ndarray
    spans: tuple[tuple[int, int], ...]
    """[start, stop) of each object's rows."""
    centres: tuple[tuple[float, float], ...]
    reaches: tuple[float, ...]
    """Every point of an object lies within its reach of its centre on the ground, so from closer than
    `max_range - reach` all are in range."""
    totals: tuple[float, ...]
    """The sum of each object's areas."""

    @staticmethod
    def stack(targets: Sequence[OmniTarget]) -> OmniTarget:
        """One target holding every object of `targets`, so that one product per step serves them all."""
        spans, at = [], 0
        for t in targets:
            for a, b in t.spans:
                spans.append((at + a, at + b))
            at += len(t.areas)
        return OmniTarget(
            np.ascontiguousarray(np.vstack([t.lhs for t in targets])),
            np.ascontiguousarray(np.concatenate([t.areas for t in targets])),
            tuple(spans),
            tuple(c for t in targets for c in t.centres),
            tuple(r for t in targets for r in t.reaches),
            tuple(x for t in targets for x in t.totals),
        )
