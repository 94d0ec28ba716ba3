"""Pose conversions between pybullet and viser.

pybullet writes quaternions as (x, y, z, w) and viser as (w, x, y, z). Every pose that crosses from the world to
the viewer goes through `xyzw_to_wxyz`, so the convention lives in exactly one tested place.
"""

from __future__ import annotations

from collections.abc import Sequence

Quaternion = tuple[float, float, float, float]


def xyzw_to_wxyz(q: Sequence[float]) -> Quaternion:
    """Reorder a pybullet quaternion (x, y, z, w) into viser's (w, x, y, z), normalised."""
    if len(q) != 4:
        raise ValueError(f"a quaternion has 4 components, got {len(q)}: {tuple(q)!r}")
    x, y, z, w = (float(c) for c in q)
    norm = (x * x + y * y + z * z + w * w) ** 0.5
    if norm == 0.0:
        raise ValueError("the zero quaternion is not a rotation")
    # Normalise because a pose read back from physics drifts slightly off the unit sphere, and viser's
    # client composes node transforms without renormalising.
    return (w / norm, x / norm, y / norm, z / norm)
