"""Sample points on coloured surfaces, for the analytic cameras.

A camera's logical sensor reports the centroid of an object's colour region in its image. Points spread evenly over
the object's faces stand for that region where it cannot be measured exactly (a curved surface, a face the ball may
partly hide, the omni mirror); each carries its face's outward normal and the area it stands for, so a camera can
drop faces turned away from it and weight the rest by their size in its image. A box's flat faces also come as
their corners (`box_corners`), from which the perspective camera measures them exactly.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np

from scenarios.world.parts import IDENTITY, Part

_LIFT = 1e-4
"""Points sit this far outside their face, so a ray to a point never grazes the point's own box."""


@dataclass(frozen=True)
class Surfaces:
    """Points (N, 3) on an object's faces, their outward unit normals (N, 3) and areas (N,), world frame."""

    points: np.ndarray
    normals: np.ndarray
    areas: np.ndarray

    def __len__(self) -> int:
        return len(self.areas)


def _box_faces(parts: list[Part], skip_ground: bool) -> Iterator[tuple[np.ndarray, np.ndarray, int, int, int, float]]:
    """(centre, half extents, normal axis, the two in-plane axes, sign of the normal) of every face of the boxes, in
    the order both `box_surfaces` and `box_corners` list them; faces lying on the ground are skipped."""
    for part in parts:
        _require_axis_aligned_box(part)
        centre = np.asarray(part.position)
        half = np.asarray(part.half_extents)
        for axis in range(3):
            u, v = [a for a in range(3) if a != axis]
            for sign in (-1.0, 1.0):
                if skip_ground and axis == 2 and sign < 0 and centre[2] - half[2] <= 1e-6:
                    continue
                yield centre, half, axis, u, v, sign


def box_surfaces(parts: list[Part], spacing: float, skip_ground: bool = True) -> Surfaces:
    """Points on the faces of axis-aligned boxes, about `spacing` apart, face after face (see `box_corners`)."""
    pts, nrm, area = [], [], []
    for centre, half, axis, u, v, sign in _box_faces(parts, skip_ground):
        nu = max(1, math.ceil(2 * half[u] / spacing))
        nv = max(1, math.ceil(2 * half[v] / spacing))
        # Cell centres of an nu x nv grid over the face, so each point stands for an equal share of its area.
        gu = (np.arange(nu) + 0.5) / nu * 2 - 1
        gv = (np.arange(nv) + 0.5) / nv * 2 - 1
        uu, vv = np.meshgrid(gu, gv, indexing="ij")
        p = np.empty((nu * nv, 3))
        p[:, axis] = centre[axis] + sign * (half[axis] + _LIFT)
        p[:, u] = centre[u] + uu.ravel() * half[u]
        p[:, v] = centre[v] + vv.ravel() * half[v]
        n = np.zeros((nu * nv, 3))
        n[:, axis] = sign
        pts.append(p)
        nrm.append(n)
        area.append(np.full(nu * nv, (2 * half[u] / nu) * (2 * half[v] / nv)))
    return Surfaces(np.concatenate(pts), np.concatenate(nrm), np.concatenate(area))


def box_corners(parts: list[Part], skip_ground: bool = True) -> np.ndarray:
    """The corners (F, 4, 3) of every face of the boxes, in `box_surfaces`' order of faces, going round each face;
    they sit as far outside the box as the points do."""
    out = []
    for centre, half, axis, u, v, sign in _box_faces(parts, skip_ground):
        face = np.empty((4, 3))
        face[:, axis] = centre[axis] + sign * (half[axis] + _LIFT)
        face[:, u] = centre[u] + half[u] * np.array((-1.0, 1.0, 1.0, -1.0))
        face[:, v] = centre[v] + half[v] * np.array((-1.0, -1.0, 1.0, 1.0))
        out.append(face)
    return np.array(out).reshape(-1, 4, 3)


def bounding_sphere(points: np.ndarray) -> tuple[float, float, float, float]:
    """A sphere (x, y, z, radius) round `points` (N, 3), centred on their mean; a hair wider, so every point lies
    strictly inside."""
    centre = points.mean(axis=0)
    radius = float(np.sqrt(((points - centre) ** 2).sum(axis=1)).max())
    return (*(float(c) for c in centre), radius * (1 + 1e-9) + 1e-12)


def spans(lengths: list[int]) -> np.ndarray:
    """[start, stop) of consecutive blocks of these lengths, as a (K, 2) int64 array."""
    stops = np.cumsum(lengths, dtype=np.int64)
    return np.column_stack([stops - np.asarray(lengths, dtype=np.int64), stops]).reshape(-1, 2)


def _require_axis_aligned_box(part: Part) -> None:
    if part.shape != "box" or part.quaternion != IDENTITY:
        raise ValueError(f"part {part.name!r}: only axis-aligned boxes can be sampled")


def sphere_surfaces(radius: float, centre: tuple[float, float, float], n: int) -> Surfaces:
    """`n` points spread evenly over a sphere (a Fibonacci lattice), each standing for an equal share of its area."""
    i = np.arange(n) + 0.5
    z = 1.0 - 2.0 * i / n
    ring = np.sqrt(1.0 - z * z)
    phi = i * math.pi * (3.0 - math.sqrt(5.0))  # the golden angle, so no two points line up
    normals = np.column_stack([ring * np.cos(phi), ring * np.sin(phi), z])
    points = np.asarray(centre) + normals * (radius + _LIFT)
    return Surfaces(points, normals, np.full(n, 4.0 * math.pi * radius * radius / n))
