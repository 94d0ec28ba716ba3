"""Draw the learner's view onto a rendered camera image: the state grid and the sensed centroids.

The bottom layer's state is the cell of a 9×9 grid over an object's image centroid (S3). Drawing that grid and
the centroid the logical sensor reports onto the rendered picture lets a student see which state the robot is in
and check that the analytic sensor agrees with the picture. Both cameras take the same overlay: the omni image
is polar, but the learner's grid is square over its [0, 1]^2 image coordinates, so a square grid is what it sees.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

GRID_RGB = np.array((255, 255, 255), dtype=np.float32)
GRID_ALPHA = 0.35
MARK_RGB = (255, 64, 160)  # magenta: absent from the field, goals, ball and carpet


def centroids(observation: Mapping[str, float | None], camera: str) -> list[tuple[str, float, float]]:
    """(object, x, y) for every object `camera` ("persp" or "omni") sees now, from `<obj>_<camera>_x/_y` readings."""
    x_tag, y_tag = f"_{camera}_x", f"_{camera}_y"
    out = []
    for key, x in observation.items():
        if not key.endswith(x_tag):
            continue
        name = key[: -len(x_tag)]
        y = observation.get(name + y_tag)
        if x is not None and y is not None and x == x and y == y:
            out.append((name, float(x), float(y)))
    return out


def draw_overlay(image: np.ndarray, bins: int | None, marks: Sequence[tuple[str, float, float]]) -> np.ndarray:
    """A copy of `image` (H×W×3 uint8) with a `bins`×`bins` grid blended in (None: no grid) and a cross at each
    centroid of `marks`, whose (x, y) in [0, 1]^2 run right and down the image."""
    out = image.astype(np.float32, copy=True)
    height, width = out.shape[:2]
    n = bins or 0
    for i in range(1, n):
        col = round(i * width / n)
        row = round(i * height / n)
        out[:, col] = (1 - GRID_ALPHA) * out[:, col] + GRID_ALPHA * GRID_RGB
        out[row, :] = (1 - GRID_ALPHA) * out[row, :] + GRID_ALPHA * GRID_RGB
    result = out.astype(np.uint8)
    arm = max(4, width // 40)
    for _, x, y in marks:
        cx = min(max(round(x * (width - 1)), 0), width - 1)
        cy = min(max(round(y * (height - 1)), 0), height - 1)
        result[cy, max(0, cx - arm) : cx + arm + 1] = MARK_RGB
        result[max(0, cy - arm) : cy + arm + 1, cx] = MARK_RGB
        if cy + 1 < height:  # two pixels thick so the cross survives JPEG
            result[cy + 1, max(0, cx - arm) : cx + arm + 1] = MARK_RGB
        if cx + 1 < width:
            result[max(0, cy - arm) : cy + arm + 1, cx + 1] = MARK_RGB
    return result
