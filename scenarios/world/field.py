"""The soccer field: green carpet, lines, low walls and goals, as lists of `Part`s [ours, DESIGN §4].

The field is centred on the origin with +x towards the blue goal. The walls run along the field's edge, with an
opening where a goal's mouth meets the end wall, so the goal box sits behind the end line and the robot can drive
into the mouth but not through the back. Later variants add a yellow goal at -x by listing a second `GoalSpec`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from scenarios.world.parts import BLUE, GREEN, WHITE, Part, Vec3, box_between, yaw_quaternion


@dataclass(frozen=True)
class GoalSpec:
    """A goal at one end of the field: its colour, its side (+1 at +x, -1 at -x) and its mouth's size."""

    name: str
    color: tuple[float, float, float] = BLUE
    side: int = 1
    mouth_width: float = 1.2
    height: float = 0.5
    depth: float = 0.4
    post: float = 0.05
    """Thickness of the posts and the top bar."""
    panel: float = 0.02
    """Thickness of the side and back panels."""


@dataclass(frozen=True)
class FieldSpec:
    """Field size, wall size and the goals on it; every length is in metres."""

    length: float = 6.0
    width: float = 4.0
    wall_height: float = 0.2
    wall_thickness: float = 0.05
    line_width: float = 0.05
    carpet_margin: float = 0.3
    centre_circle_radius: float = 0.0
    """Radius of the painted centre circle (m); 0 paints none (the S3 field has only the halfway line)."""
    goals: tuple[GoalSpec, ...] = field(default_factory=lambda: (GoalSpec("blue"),))

    @property
    def half_length(self) -> float:
        """x of the end lines (the inner face of the end walls)."""
        return self.length / 2

    @property
    def half_width(self) -> float:
        """|y| of the side walls' inner faces."""
        return self.width / 2

    def goal(self, name: str) -> GoalSpec:
        """The goal called `name`; a clear error lists the goals this field has."""
        for g in self.goals:
            if g.name == name:
                return g
        raise KeyError(f"no goal {name!r} on this field; goals: {[g.name for g in self.goals]}")

    def mouth_centre(self, goal: GoalSpec) -> tuple[float, float]:
        """The centre of the goal's mouth on the ground; the mouth faces the field centre."""
        return (goal.side * self.half_length, 0.0)

    def parts(self) -> list[Part]:
        """Every static part of the field: carpet, lines, walls and goals."""
        return [*self._carpet_and_lines(), *self._walls(), *(p for g in self.goals for p in self.goal_parts(g))]

    def goal_parts(self, goal: GoalSpec) -> list[Part]:
        """The coloured boxes of one goal: two posts, a top bar, two side panels and a back panel."""
        x0 = self.half_length
        w, h, d, t, pt = goal.mouth_width / 2, goal.height, goal.depth, goal.post, goal.panel
        # Built for the +x end, then mirrored, so both ends share one definition.
        boxes = {
            "post_left": ((x0, w, 0.0), (x0 + t, w + t, h)),
            "post_right": ((x0, -w - t, 0.0), (x0 + t, -w, h)),
            "bar": ((x0, -w - t, h), (x0 + t, w + t, h + t)),
            "side_left": ((x0 + t, w, 0.0), (x0 + d, w + pt, h)),
            "side_right": ((x0 + t, -w - pt, 0.0), (x0 + d, -w, h)),
            "back": ((x0 + d, -w - pt, 0.0), (x0 + d + pt, w + pt, h)),
        }
        return [
            _mirrored_box(f"goal_{goal.name}_{key}", lo, hi, goal.color, goal.side) for key, (lo, hi) in boxes.items()
        ]

    def _carpet_and_lines(self) -> list[Part]:
        hl, hw, m, lw = self.half_length, self.half_width, self.carpet_margin, self.line_width
        depth = max((g.depth + g.panel for g in self.goals), default=0.0)
        # A visual+collision box, not a GEOM_PLANE: TinyRenderer draws a bare plane as a black slab (FACTS).
        parts = [box_between("carpet", (-hl - m - depth, -hw - m, -0.1), (hl + m + depth, hw + m, 0.0), GREEN)]
        z = (0.0, 0.002)
        inset = 0.1  # the lines sit a little inside the walls, as painted lines do
        lines = {
            "line_centre": ((-lw / 2, -hw + inset), (lw / 2, hw - inset)),
            "line_side_left": ((-hl + inset, hw - inset - lw), (hl - inset, hw - inset)),
            "line_side_right": ((-hl + inset, -hw + inset), (hl - inset, -hw + inset + lw)),
            "line_end_pos": ((hl - inset - lw, -hw + inset), (hl - inset, hw - inset)),
            "line_end_neg": ((-hl + inset, -hw + inset), (-hl + inset + lw, hw - inset)),
        }
        for name, ((x0, y0), (x1, y1)) in lines.items():
            parts.append(box_between(name, (x0, y0, z[0]), (x1, y1, z[1]), WHITE, collide=False))
        r = self.centre_circle_radius
        if r > 0.0:
            n = 32  # segments of the circle, each a short box tangent to it
            chord = 2 * r * math.sin(math.pi / n) + lw / 2
            for i in range(n):
                a = (i + 0.5) * 2 * math.pi / n
                pos = (r * math.cos(a), r * math.sin(a), z[1] / 2)
                size = (lw, chord, z[1])
                parts.append(Part(f"line_circle_{i}", "box", size, WHITE, pos, yaw_quaternion(a), collide=False))
        return parts

    def _walls(self) -> list[Part]:
        hl, hw, h, t = self.half_length, self.half_width, self.wall_height, self.wall_thickness
        walls = [
            box_between("wall_left", (-hl - t, hw, 0.0), (hl + t, hw + t, h), WHITE),
            box_between("wall_right", (-hl - t, -hw - t, 0.0), (hl + t, -hw, h), WHITE),
        ]
        for side, tag in ((1, "pos"), (-1, "neg")):
            goal = next((g for g in self.goals if g.side == side), None)
            if goal is None:
                walls.append(_mirrored_box(f"wall_end_{tag}", (hl, -hw, 0.0), (hl + t, hw, h), WHITE, side))
                continue
            gap = goal.mouth_width / 2 + goal.post  # the wall meets the outside of each post
            walls.append(_mirrored_box(f"wall_end_{tag}_left", (hl, gap, 0.0), (hl + t, hw, h), WHITE, side))
            walls.append(_mirrored_box(f"wall_end_{tag}_right", (hl, -hw, 0.0), (hl + t, -gap, h), WHITE, side))
        return walls


def _mirrored_box(name: str, lo: Vec3, hi: Vec3, color: tuple[float, float, float], side: int) -> Part:
    """The box lo..hi given for the +x end, mirrored in x when `side` is -1."""
    if side == 1:
        return box_between(name, lo, hi, color)
    return box_between(name, (-hi[0], lo[1], lo[2]), (-lo[0], hi[1], hi[2]), color)
