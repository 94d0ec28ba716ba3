"""Turn the world's static scene description into viser nodes.

The world describes what to draw as plain dicts (`world.scene()`, see the contract): boxes, cylinders and spheres
with a colour and a pose, each either fixed to the field or carried by a named body. Parts carried by a body hang
under one frame node per body, so moving a body later costs one pose update however many parts it has.
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from typing import Any

import viser

from server.poses import xyzw_to_wxyz

FIELD_ROOT = "/field"
BODY_ROOT = "/bodies"


def node_name(name: str) -> str:
    """A viser path segment for a scene item name: '/' would nest nodes, so anything unusual becomes '_'."""
    cleaned = re.sub(r"[^A-Za-z0-9_.-]", "_", name.strip())
    return cleaned or "_"


def body_frame_name(body: str) -> str:
    """The viser frame node that a body's parts hang under."""
    return f"{BODY_ROOT}/{node_name(body)}"


def _rgb255(color: Sequence[float]) -> tuple[int, int, int]:
    """The world gives colours as floats in [0, 1]; viser wants 0..255 integers."""
    r, g, b = (min(max(float(c), 0.0), 1.0) for c in list(color)[:3])
    return (round(r * 255), round(g * 255), round(b * 255))


def _radius_length(item: Mapping[str, Any]) -> tuple[float, float]:
    size = item["size"]
    if isinstance(size, Mapping):
        return float(size["radius"]), float(size.get("length", size.get("height", 0.0)))
    # A list size on a round shape holds the bounding box extents: diameter, diameter, length.
    values = [float(v) for v in size]
    return max(values[:2]) / 2.0, values[-1]


class SceneBuilder:
    """Owns the viser nodes drawn from one scene description and the frames of the bodies that move."""

    def __init__(self, scene_api: viser.SceneApi) -> None:
        self._scene = scene_api
        self._nodes: list[viser.SceneNodeHandle] = []
        self.bodies: dict[str, viser.FrameHandle] = {}

    def clear(self) -> None:
        """Remove every node this builder made (a new scenario brings a new field)."""
        for handle in self._nodes:
            handle.remove()
        for frame in self.bodies.values():
            frame.remove()
        self._nodes = []
        self.bodies = {}

    def build(self, scene: Sequence[Mapping[str, Any]]) -> None:
        """Replace what is drawn with `scene`."""
        self.clear()
        for item in scene:
            body = item.get("body")
            if body and body not in self.bodies:
                # Frames start hidden at the origin until the first pose arrives, so a robot never flashes
                # in the middle of the field.
                self.bodies[body] = self._scene.add_frame(body_frame_name(body), show_axes=False, visible=False)
            self._nodes.append(self._add_item(item))

    def _add_item(self, item: Mapping[str, Any]) -> viser.SceneNodeHandle:
        body = item.get("body")
        parent = body_frame_name(body) if body else FIELD_ROOT
        name = f"{parent}/{node_name(str(item['name']))}"
        color = _rgb255(item.get("color", (0.7, 0.7, 0.7)))
        position = tuple(float(v) for v in item.get("position", (0.0, 0.0, 0.0)))
        wxyz = xyzw_to_wxyz(item.get("quaternion_xyzw", (0.0, 0.0, 0.0, 1.0)))
        shape = item["shape"]
        if shape == "box":
            dims = tuple(float(v) for v in item["size"])
            return self._scene.add_box(
                name, color=color, dimensions=dims, position=position, wxyz=wxyz, cast_shadow=False
            )
        if shape == "cylinder":
            radius, length = _radius_length(item)
            # viser's cylinder already stands along +z, the same axis pybullet uses, so no extra rotation.
            return self._scene.add_cylinder(
                name, radius=radius, height=length, color=color, position=position, wxyz=wxyz, cast_shadow=False
            )
        if shape == "sphere":
            radius, _ = _radius_length(item)
            return self._scene.add_icosphere(
                name, radius=radius, color=color, position=position, wxyz=wxyz, subdivisions=2, cast_shadow=False
            )
        raise ValueError(f"scene item {item['name']!r}: shape must be 'box', 'cylinder' or 'sphere', got {shape!r}")

    def move(self, poses: Mapping[str, Any]) -> None:
        """Place each known body's frame at its pybullet pose (position, quaternion xyzw)."""
        for body, pose in poses.items():
            frame = self.bodies.get(body)
            if frame is None:
                continue
            position, quat_xyzw = pose
            frame.position = tuple(float(v) for v in position)
            frame.wxyz = xyzw_to_wxyz(quat_xyzw)
            if not frame.visible:
                frame.visible = True
