"""Rendered camera images for the viewer: pybullet's TinyRenderer from the analytic cameras' own models.

The perspective image is rendered from the perspective camera's frame. The omni image is a top-down orthographic
render of the field, warped pixel by pixel through the mirror model, so it and the omni sensor share one map.

Rendering the perspective image costs about 13 ms at 320 x 240 (with the field's long marks drawn in tiles,
`bodies.VISUAL_TILE`; 20 ms without), the omni image about 7, so neither is called inside `step()`; the logical
sensors are analytic (`cameras.py`). Both use one camera frame, so the image and the sensor agree on where things are.
"""

from __future__ import annotations

import functools
import math

import numpy as np
import pybullet as pb

from scenarios.world.cameras import OmniCamera, PerspectiveCamera
from scenarios.world.field import FieldSpec

_LIGHT = (0.4, 0.2, 1.0)


def render_perspective(cid: int, camera: PerspectiveCamera, x: float, y: float, heading: float) -> np.ndarray:
    """An RGB image (height, width, 3) uint8 seen by `camera` on a robot at (x, y, heading)."""
    s = camera.spec
    eye, rot = camera.frame(x, y, heading)
    forward, up = rot[2], -rot[1]
    view = pb.computeViewMatrix(eye.tolist(), (eye + forward).tolist(), up.tolist(), physicsClientId=cid)
    proj = pb.computeProjectionMatrixFOV(camera.vfov_deg, s.width / s.height, s.near, s.far, physicsClientId=cid)
    _, _, rgba, _, _ = pb.getCameraImage(
        s.width,
        s.height,
        view,
        proj,
        lightDirection=_LIGHT,
        shadow=0,
        renderer=pb.ER_TINY_RENDERER,
        flags=pb.ER_NO_SEGMENTATION_MASK,
        physicsClientId=cid,
    )
    return np.asarray(rgba, dtype=np.uint8).reshape(s.height, s.width, 4)[:, :, :3].copy()


OMNI_SIZE = 240
"""Side of the omni camera's square polar image (pixels)."""

_TOP_MPP = 0.035
"""Metres per pixel of the top-down render that the omni image is warped from."""


def render_top(cid: int, field: FieldSpec) -> tuple[np.ndarray, tuple[float, float]]:
    """An orthographic top-down RGB render of the whole carpet, and the world (x, y) of its top-left corner.

    Row 0 is the carpet's +y edge and column 0 its -x edge, `_TOP_MPP` metres per pixel.
    """
    depth = max((g.depth + g.panel for g in field.goals), default=0.0)
    hx, hy = field.half_length + field.carpet_margin + depth, field.half_width + field.carpet_margin
    w, h = int(round(2 * hx / _TOP_MPP)), int(round(2 * hy / _TOP_MPP))
    # TinyRenderer draws nothing with an orthographic matrix, so look from far above through a narrow lens: from
    # 200 m the 0.6 m height of the goals changes the scale by 0.3%, under a pixel at the carpet's edge.
    height = 200.0
    view = pb.computeViewMatrix((0.0, 0.0, height), (0.0, 0.0, 0.0), (0.0, 1.0, 0.0), physicsClientId=cid)
    fov = math.degrees(2 * math.atan(hy / height))
    proj = pb.computeProjectionMatrixFOV(fov, hx / hy, height - 5.0, height + 5.0, physicsClientId=cid)
    _, _, rgba, _, _ = pb.getCameraImage(
        w,
        h,
        view,
        proj,
        lightDirection=_LIGHT,
        shadow=0,
        renderer=pb.ER_TINY_RENDERER,
        flags=pb.ER_NO_SEGMENTATION_MASK,
        physicsClientId=cid,
    )
    return np.asarray(rgba, dtype=np.uint8).reshape(h, w, 4)[:, :, :3], (-hx, hy)


@functools.lru_cache(maxsize=4)
def _polar_grid(size: int, half_radius_distance: float, max_range: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Robot-frame (forward, left) ground point of every omni pixel, and which pixels the mirror fills."""
    c = (np.arange(size) + 0.5) / size - 0.5
    dx, dy = np.meshgrid(c, c)  # dx to the right, dy down the image
    r = np.hypot(dx, dy)
    inside = r < 0.5
    rr = np.where(inside, r, 0.25)
    rho = half_radius_distance * rr / (0.5 - rr)
    inside &= rho <= max_range
    scale = np.divide(rho, rr, out=np.zeros_like(rho), where=rr > 0)
    return -dy * scale, -dx * scale, inside


def render_omni(cid: int, camera: OmniCamera, field: FieldSpec, x: float, y: float, heading: float) -> np.ndarray:
    """The omni camera's polar image (OMNI_SIZE^2 x 3, uint8) of a robot at (x, y, heading): forward is up.

    Each pixel shows the carpet point that the mirror model (r = 0.5 rho / (rho + rho_half), `cameras.py`) maps
    there, looked up in one top-down render; pixels outside the mirror, or beyond its range, are black.
    """
    top, (x0, y0) = render_top(cid, field)
    fwd, left, inside = _polar_grid(OMNI_SIZE, camera.spec.half_radius_distance, camera.spec.max_range)
    ch, sh = math.cos(heading), math.sin(heading)
    wx = x + fwd * ch - left * sh
    wy = y + fwd * sh + left * ch
    col = ((wx - x0) / _TOP_MPP).astype(np.int64)
    row = ((y0 - wy) / _TOP_MPP).astype(np.int64)
    ok = inside & (col >= 0) & (col < top.shape[1]) & (row >= 0) & (row < top.shape[0])
    out = np.zeros((OMNI_SIZE, OMNI_SIZE, 3), dtype=np.uint8)
    out[ok] = top[row[ok], col[ok]]
    return out
