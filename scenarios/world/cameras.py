"""Analytic cameras: where an object's colour region lies in each image, without rendering [ours, DESIGN §4].

The robot has a perspective camera with a wide-angle lens looking forward and an omni-directional camera
[paper §3]. Each logical sensor reports the image centroid (x, y) of an object's colour region, in [0, 1] with x to
the right and y down, or None when the object is not seen.

- `PerspectiveCamera` is a pinhole pitched down from the horizon. An object's region is the image of its faces
  turned to the camera, inside the view, so the centroid tracks the colour centroid of the rendered image
  (`render.py` draws from the same camera). The ball and the opponent hide what stands behind.
- `OmniCamera` is a single-viewpoint mirror: the image radius grows with ground distance and saturates,
  r = 0.5 * rho / (rho + rho_half), up to a range limit; the robot's forward direction is up in the image.

The cameras hold the models' constants and pack the faces and their samples; `sensing.py` computes the centroids.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from scenarios.world.parts import Vec3
from scenarios.world.surfaces import Surfaces, bounding_sphere, spans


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
        self.sin_pitch = math.sin(math.radians(spec.pitch_deg))
        self.cos_pitch = math.cos(math.radians(spec.pitch_deg))
        self.min_area = spec.min_area_px / (spec.width * spec.height)
        """The smallest region seen, as a fraction of the image."""
        self.u_max = 0.5 / self.kx
        """|X / Z| at the image's side edges."""
        self.v_max = 0.5 / self.ky

    def pack(self, surfaces: Surfaces, corners: np.ndarray | None = None) -> Faces:
        """`surfaces` grouped into plane faces, as the sensing kernel reads them (see `Faces`); `corners` as there."""
        return Faces.of(surfaces, self.kx * self.ky, corners)

    def frame(self, x: float, y: float, heading: float) -> tuple[np.ndarray, np.ndarray]:
        """The camera's eye (3,) and rotation (3, 3) whose rows are image right, image down and forward."""
        ch, sh = math.cos(heading), math.sin(heading)
        sp, cp = self.sin_pitch, self.cos_pitch
        mf, ml, mz = self.mount
        eye = np.array((x + mf * ch - ml * sh, y + mf * sh + ml * ch, mz))
        rot = np.array(((sh, -ch, 0.0), (-sp * ch, -sp * sh, -cp), (cp * ch, cp * sh, -sp)))
        return eye, rot


@dataclass(frozen=True)
class Faces:
    """Surface samples grouped by the plane face they lie on, for the perspective camera.

    All samples of one face share its normal, so whether the face is turned to the camera and n.(e - p), the
    numerator of each sample's image area, are computed once per face; a face turned away, or wholly outside the
    view, costs one test instead of one per sample. A flat face with known corners is measured exactly from them
    (its image is a polygon); where an occluder may hide part of it, its samples take away what is hidden. A curved
    surface (the ball) is one face per sample.
    """

    samples: np.ndarray
    """(4, N): each sample's x, y, z and its area times f^2 (f in image fractions, so areas come out in image
    fractions)."""
    faces: np.ndarray
    """(F, 8): each face's normal, n . p on its plane, and a sphere (centre, radius) round its samples and corners."""
    spans: np.ndarray
    """(F, 2) int64: each face's [start, stop) of `samples`."""
    corners: np.ndarray
    """(F, 12): each face's four corners (x, y, z), in order round it; NaN where the face has none (a sample of a
    curved surface)."""

    @staticmethod
    def of(surfaces: Surfaces, f2: float, corners: np.ndarray | None = None) -> Faces:
        """Group consecutive samples with one normal and plane into faces; `f2` scales the areas. `corners`
        (F, 4, 3), one per face, make the faces flat polygons."""
        pts, nrm = surfaces.points, surfaces.normals
        offsets = np.einsum("ij,ij->i", pts, nrm)
        new = np.ones(len(pts), dtype=bool)
        new[1:] = (np.abs(nrm[1:] - nrm[:-1]).max(axis=1) > 1e-12) | (np.abs(offsets[1:] - offsets[:-1]) > 1e-9)
        starts = np.flatnonzero(new)
        lengths = np.diff(np.append(starts, len(pts))).tolist()
        face_spans = spans(lengths)
        if corners is None:
            flat = np.full((len(face_spans), 12), np.nan)
        elif len(corners) != len(face_spans):
            raise ValueError(f"{len(corners)} sets of corners for {len(face_spans)} faces")
        else:
            flat = np.asarray(corners, dtype=np.float64).reshape(len(face_spans), 12)
        # Each face's sphere holds its samples and its corners: the face's image lies inside the sphere's.
        faces = np.array(
            [
                (*nrm[a], offsets[a:b].mean(), *bounding_sphere(_with_corners(pts[a:b], c)))
                for (a, b), c in zip(face_spans.tolist(), flat, strict=True)
            ]
        ).reshape(-1, 8)
        samples = np.column_stack([pts, surfaces.areas * f2]).T
        return Faces(np.ascontiguousarray(samples, dtype=np.float64), faces, face_spans, np.ascontiguousarray(flat))

    def points(self) -> np.ndarray:
        """(M, 3) every sample and corner, e.g. for a sphere round the whole."""
        return _with_corners(self.samples[0:3].T, self.corners.ravel())

    def where(self, keep: np.ndarray) -> Faces:
        """Only the faces where `keep` (F,) is True, with their samples."""
        kept = self.spans[keep]
        index = np.concatenate([np.arange(a, b) for a, b in kept.tolist()]) if len(kept) else np.zeros(0, int)
        return Faces(
            np.ascontiguousarray(self.samples[:, index]),
            np.ascontiguousarray(self.faces[keep]),
            spans(np.diff(kept, axis=1).ravel().tolist()),
            np.ascontiguousarray(self.corners[keep]),
        )

    @staticmethod
    def stack(parts: list[Faces]) -> tuple[Faces, np.ndarray]:
        """All `parts` as one, and each part's [start, stop) of its faces (K, 2)."""
        at = spans([p.samples.shape[1] for p in parts])[:, 0]
        whole = Faces(
            np.ascontiguousarray(np.hstack([p.samples for p in parts])),
            np.ascontiguousarray(np.vstack([p.faces for p in parts])),
            np.ascontiguousarray(np.vstack([p.spans + a for p, a in zip(parts, at, strict=True)])),
            np.ascontiguousarray(np.vstack([p.corners for p in parts])),
        )
        return whole, spans([len(p.faces) for p in parts])


def _with_corners(points: np.ndarray, corners: np.ndarray) -> np.ndarray:
    """`points` (N, 3) and the corners (x, y, z, x, y, z, ...; NaN where none) together."""
    c = corners.reshape(-1, 3)
    return np.vstack([points, c[~np.isnan(c).any(axis=1)]])


class OmniCamera:
    """The omni-directional camera at the robot's centre: bearing is preserved, radius grows with distance."""

    def __init__(self, spec: OmniSpec) -> None:
        self.spec = spec

    @staticmethod
    def pack(surfaces: Surfaces) -> np.ndarray:
        """`surfaces` as the sensing kernel reads them: (N, 3) rows [x, y, area]. The mirror sees a sample by its
        ground place only, so the samples one above the other on an upright face are one row with their areas
        summed: the same centroid from a few times fewer rows."""
        ground, inverse = np.unique(surfaces.points[:, :2], axis=0, return_inverse=True)
        areas = np.bincount(inverse.ravel(), weights=surfaces.areas, minlength=len(ground))
        return np.ascontiguousarray(np.column_stack([ground, areas]), dtype=np.float64)
