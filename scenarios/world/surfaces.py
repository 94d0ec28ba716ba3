"""Sample points on coloured surfaces, for the analytic cameras.

A camera's logical sensor reports the centroid of an object's colour region in its image. We approximate that
region by points spread evenly over the object's faces; each carries its face's outward normal and the area it
stands for, so a camera can drop faces turned away from it and weight the rest by their size in its image.
"""

from __future__ import annotations

import math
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


def box_surfaces(parts: list[Part], spacing: float, skip_ground: bool = True) -> Surfaces:
    """Points on the faces of axis-aligned boxes, about `spacing` apart; faces lying on the ground are skipped."""
    pts, nrm, area = [], [], []
    for part in parts:
        _require_axis_aligned_box(part)
        centre = np.asarray(part.position)
        half = np.asarray(part.half_extents)
        for axis in range(3):
            u, v = [a for a in range(3) if a != axis]
            nu = max(1, math.ceil(2 * half[u] / spacing))
            nv = max(1, math.ceil(2 * half[v] / spacing))
            # Cell centres of an nu x nv grid over the face, so each point stands for an equal share of its area.
            gu = (np.arange(nu) + 0.5) / nu * 2 - 1
            gv = (np.arange(nv) + 0.5) / nv * 2 - 1
            uu, vv = np.meshgrid(gu, gv, indexing="ij")
            cell = (2 * half[u] / nu) * (2 * half[v] / nv)
            for sign in (-1.0, 1.0):
                if skip_ground and axis == 2 and sign < 0 and centre[2] - half[2] <= 1e-6:
                    continue
                p = np.empty((nu * nv, 3))
                p[:, axis] = centre[axis] + sign * (half[axis] + _LIFT)
                p[:, u] = centre[u] + uu.ravel() * half[u]
                p[:, v] = centre[v] + vv.ravel() * half[v]
                n = np.zeros((nu * nv, 3))
                n[:, axis] = sign
                pts.append(p)
                nrm.append(n)
                area.append(np.full(nu * nv, cell))
    return Surfaces(np.concatenate(pts), np.concatenate(nrm), np.concatenate(area))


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
