"""Turning `Part`s into pybullet shapes and bodies; the only place that knows pybullet's shape arguments."""

from __future__ import annotations

import math

import pybullet as pb

from scenarios.world.parts import IDENTITY, Part


def shape_kwargs(part: Part) -> dict[str, object]:
    """The geometry arguments shared by `createVisualShape` and `createCollisionShape` for `part`."""
    if part.shape == "box":
        return {"shapeType": pb.GEOM_BOX, "halfExtents": part.half_extents}
    if part.shape == "cylinder":
        return {"shapeType": pb.GEOM_CYLINDER, "radius": part.size[0], "height": part.size[2]}
    return {"shapeType": pb.GEOM_SPHERE, "radius": part.size[0]}


def visual_shape(part: Part, cid: int, local: bool = False) -> int:
    """A visual shape for `part`; with `local`, the part's pose becomes the shape's frame in its link."""
    kw = shape_kwargs(part)
    if part.shape == "cylinder":
        kw["length"] = kw.pop("height")  # createVisualShape spells the cylinder's height "length"
    frame = {"visualFramePosition": part.position, "visualFrameOrientation": part.quaternion} if local else {}
    return pb.createVisualShape(**kw, rgbaColor=(*part.color, 1.0), **frame, physicsClientId=cid)


def collision_shape(part: Part, cid: int, local: bool = False) -> int:
    """A collision shape for `part`; with `local`, the part's pose becomes the shape's frame in its link."""
    frame = {"collisionFramePosition": part.position, "collisionFrameOrientation": part.quaternion} if local else {}
    return pb.createCollisionShape(**shape_kwargs(part), **frame, physicsClientId=cid)


VISUAL_TILE = 0.4
"""Metres: the longest piece a long thin box (a line, a wall) is drawn in. TinyRenderer scans the whole bounding
box of each triangle on the screen, and a long box seen at a slant has thin triangles whose bounding boxes fill
the screen: drawn in tiles, the perspective image costs 13 ms instead of 20-22 (measured in the coach world), and
comes out the same but for a rare pixel on a seam between two tiles (2 of 300 random images, one pixel each)."""

MAX_SHAPES = 16
"""Shapes in one visual shape array: pybullet's command holds 16 (MAX_COMPOUND_COLLISION_SHAPES), and more crash it."""


def create_static_bodies(parts: list[Part], cid: int) -> dict[str, int]:
    """One fixed body per part (mass 0), so each keeps its own colour; returns body ids by part name. A long thin
    box is drawn in tiles (`VISUAL_TILE`), on further visual-only bodies where one holds too few."""
    ids: dict[str, int] = {}
    for part in parts:
        col = collision_shape(part, cid) if part.collide else -1
        for k, visual in enumerate(_tiled_visuals(part, cid)):
            body = pb.createMultiBody(
                baseMass=0.0,
                baseCollisionShapeIndex=col if k == 0 else -1,
                baseVisualShapeIndex=visual,
                basePosition=part.position,
                baseOrientation=part.quaternion,
                physicsClientId=cid,
            )
            ids.setdefault(part.name, body)
    return ids


def _tiled_visuals(part: Part, cid: int) -> list[int]:
    """The visual shapes that draw `part`: itself, or tiles of at most `VISUAL_TILE` along its long side."""
    sx, sy, _ = part.size
    if part.shape != "box" or min(sx, sy) >= VISUAL_TILE or max(sx, sy) <= VISUAL_TILE:
        return [visual_shape(part, cid)]
    along = 0 if sx >= sy else 1
    n = math.ceil(part.size[along] / VISUAL_TILE)
    step = part.size[along] / n
    half = tuple(step / 2 if axis == along else part.size[axis] / 2 for axis in range(3))
    centres = [
        tuple(-part.size[along] / 2 + (i + 0.5) * step if axis == along else 0.0 for axis in range(3)) for i in range(n)
    ]
    return [
        pb.createVisualShapeArray(
            shapeTypes=[pb.GEOM_BOX] * len(group),
            halfExtents=[half] * len(group),
            rgbaColors=[(*part.color, 1.0)] * len(group),
            visualFramePositions=group,
            visualFrameOrientations=[IDENTITY] * len(group),
            physicsClientId=cid,
        )
        for group in (centres[i : i + MAX_SHAPES] for i in range(0, n, MAX_SHAPES))
    ]


def visual_shape_array(parts: list[Part], cid: int) -> int:
    """One visual shape holding several box and cylinder parts, each at its pose in the link frame."""
    boxes = [p.shape == "box" for p in parts]
    return pb.createVisualShapeArray(
        shapeTypes=[pb.GEOM_BOX if b else pb.GEOM_CYLINDER for b in boxes],
        halfExtents=[p.half_extents if b else (0, 0, 0) for p, b in zip(parts, boxes, strict=True)],
        radii=[0 if b else p.size[0] for p, b in zip(parts, boxes, strict=True)],
        lengths=[0 if b else p.size[2] for p, b in zip(parts, boxes, strict=True)],
        rgbaColors=[(*p.color, 1.0) for p in parts],
        visualFramePositions=[p.position for p in parts],
        visualFrameOrientations=[p.quaternion for p in parts],
        physicsClientId=cid,
    )


def box_collision_array(parts: list[Part], cid: int) -> int:
    """One collision shape made of several boxes, each at its pose in the link frame."""
    return pb.createCollisionShapeArray(
        shapeTypes=[pb.GEOM_BOX] * len(parts),
        halfExtents=[p.half_extents for p in parts],
        collisionFramePositions=[p.position for p in parts],
        collisionFrameOrientations=[p.quaternion for p in parts],
        physicsClientId=cid,
    )
