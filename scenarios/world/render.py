"""Rendered camera images for the viewer: pybullet's TinyRenderer from the analytic camera's own pose.

Rendering costs about 20 ms at 320 x 240 (FACTS), so it is never called inside `step()`; the logical sensors are
analytic (`cameras.py`). Both use one camera frame, so the image and the sensor agree on where things are.
"""

from __future__ import annotations

import numpy as np
import pybullet as pb

from scenarios.world.cameras import PerspectiveCamera

_LIGHT = (0.4, 0.2, 1.0)


def render_perspective(cid: int, camera: PerspectiveCamera, x: float, y: float, heading: float) -> np.ndarray:
    """An RGB image (height, width, 3) uint8 seen by `camera` on a robot at (x, y, heading)."""
    rgb, _ = _render(cid, camera, x, y, heading, with_mask=False)
    return rgb


def render_perspective_mask(
    cid: int, camera: PerspectiveCamera, x: float, y: float, heading: float
) -> tuple[np.ndarray, np.ndarray]:
    """The RGB image and pybullet's segmentation mask (body id per pixel, -1 for background)."""
    rgb, mask = _render(cid, camera, x, y, heading, with_mask=True)
    assert mask is not None
    return rgb, mask


def _render(
    cid: int, camera: PerspectiveCamera, x: float, y: float, heading: float, with_mask: bool
) -> tuple[np.ndarray, np.ndarray | None]:
    s = camera.spec
    eye, rot = camera.frame(x, y, heading)
    forward, up = rot[2], -rot[1]
    view = pb.computeViewMatrix(eye.tolist(), (eye + forward).tolist(), up.tolist(), physicsClientId=cid)
    proj = pb.computeProjectionMatrixFOV(camera.vfov_deg, s.width / s.height, s.near, s.far, physicsClientId=cid)
    flags = 0 if with_mask else pb.ER_NO_SEGMENTATION_MASK
    _, _, rgba, seg, _ = pb.getCameraImage(
        s.width,
        s.height,
        view,
        proj,
        lightDirection=_LIGHT,
        shadow=0,
        renderer=pb.ER_TINY_RENDERER,
        flags=flags,
        physicsClientId=cid,
    )
    rgb = np.asarray(rgba, dtype=np.uint8).reshape(s.height, s.width, 4)[:, :, :3].copy()
    mask = np.asarray(seg, dtype=np.int32).reshape(s.height, s.width) if with_mask else None
    return rgb, mask
