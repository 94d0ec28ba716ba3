"""Scripted expert controllers for the coach's three tasks [paper §6; the controllers are ours].

All three are built from two moves on the PWS robot's 9 wheel commands:

- `drive_to`: turn in place until the target lies ahead, then drive forward while steering onto it;
- pushing: get behind the ball on the line from the target through the ball, then drive through the ball
  towards the target, steering so the ball stays at the front; when the ball slips off, get behind it again.

`ShootPastOpponent` pushes the ball first to a point beside the opponent, on the side with more room, and from
there into the goal, so neither the robot nor its path comes near the opponent.
"""

from __future__ import annotations

import math
from typing import Protocol

from scenarios.world.parts import wrap_angle
from scenarios.world.world import SoccerWorld

Point = tuple[float, float]

FORWARD, STOP, SPIN_LEFT, SPIN_RIGHT, VEER_LEFT, VEER_RIGHT = 8, 4, 2, 6, 5, 7

BEHIND = 0.42
"""How far behind the ball's centre (m) the robot's centre lines up before pushing."""

GOAL_AIM: Point = (3.25, 0.0)
"""Where the pushed ball is aimed: inside the blue goal, behind its mouth."""


class Expert(Protocol):
    """A coach controller: the wheel command for the world's current state."""

    name: str

    def act(self, world: SoccerWorld) -> int:
        """The wheel command (0-8) for this control step."""
        ...


def drive_to(pose: tuple[float, float, float], target: Point, turn_first: float = 0.5) -> int:
    """Turn in place while the target is more than `turn_first` rad off the heading, else drive and steer."""
    x, y, h = pose
    err = wrap_angle(math.atan2(target[1] - y, target[0] - x) - h)
    if abs(err) > turn_first:
        return SPIN_LEFT if err > 0 else SPIN_RIGHT
    if abs(err) > 0.12:
        return VEER_LEFT if err > 0 else VEER_RIGHT
    return FORWARD


class ChaseBall:
    """Task 1: drive straight at the ball."""

    name = "chase_ball"

    def act(self, world: SoccerWorld) -> int:
        """Head for the ball."""
        return drive_to(world.robot_pose(), world.ball_xy(), turn_first=0.35)


class Pusher:
    """Push the ball to a point: line up behind it, then drive through it; re-line when the ball slips off."""

    def __init__(self, avoid: Point | None = None) -> None:
        self.pushing = False
        self.avoid = avoid
        """A point to keep away from when going round the ball (the opponent)."""

    def act(self, pose: tuple[float, float, float], ball: Point, target: Point) -> int:
        """The wheel command that brings the ball towards `target`."""
        x, y, h = pose
        ux, uy = target[0] - ball[0], target[1] - ball[1]
        n = math.hypot(ux, uy) or 1.0
        ux, uy = ux / n, uy / n
        behind = (ball[0] - BEHIND * ux, ball[1] - BEHIND * uy)
        to_ball = math.atan2(ball[1] - y, ball[0] - x)
        along = (x - ball[0]) * ux + (y - ball[1]) * uy  # < 0: the robot is on the pushing side
        side = -(x - ball[0]) * uy + (y - ball[1]) * ux
        if self.pushing:
            dist = math.hypot(ball[0] - x, ball[1] - y)
            if dist > 0.75 or abs(wrap_angle(to_ball - h)) > 0.6 or abs(side) > 0.25:
                self.pushing = False
        if not self.pushing:
            if math.hypot(behind[0] - x, behind[1] - y) < 0.12 and abs(wrap_angle(math.atan2(uy, ux) - h)) < 0.25:
                self.pushing = True
            elif along > -0.3:
                # On the wrong side: go round the ball at a safe distance, on the side the robot is already on,
                # or on the side away from the point to avoid.
                ways = [(ball[0] - 0.45 * ux - 0.6 * s * uy, ball[1] - 0.45 * uy + 0.6 * s * ux) for s in (1.0, -1.0)]
                if self.avoid is not None:
                    way = max(ways, key=lambda p: math.dist(p, self.avoid))  # type: ignore[arg-type]
                else:
                    way = ways[0] if side >= 0 else ways[1]
                return drive_to(pose, way)
            elif math.hypot(behind[0] - x, behind[1] - y) >= 0.12:
                return drive_to(pose, behind, turn_first=0.4)
            else:
                err = wrap_angle(math.atan2(uy, ux) - h)
                return SPIN_LEFT if err > 0 else SPIN_RIGHT
        # Steer between "at the ball" and "at the target" so the ball stays on the front and heads for the target.
        aim = (ball[0] + 0.5 * ux, ball[1] + 0.5 * uy)
        return drive_to(pose, aim, turn_first=0.6)


class ShootBall:
    """Task 2: go round the ball until ball and goal line up, then push it into the goal."""

    name = "shoot"

    def __init__(self) -> None:
        self.pusher = Pusher()

    def act(self, world: SoccerWorld) -> int:
        """Push the ball at the goal."""
        return self.pusher.act(world.robot_pose(), world.ball_xy(), GOAL_AIM)


class ShootPastOpponent:
    """Task 3: push the ball to a point beside the opponent, then into the goal, never touching the opponent."""

    name = "shoot_past_opponent"
    CLEARANCE = 0.9
    """How far beside the opponent (m) the ball is taken."""
    SHORT = 0.6
    """How far short of the opponent, towards the ball's start, the via point lies, so the last push is straight."""

    def __init__(self) -> None:
        self.pusher = Pusher()
        self.via: Point | None = None
        self.reached = False

    def act(self, world: SoccerWorld) -> int:
        """Push the ball past the opponent, then at the goal."""
        pose, ball = world.robot_pose(), world.ball_xy()
        if self.via is None:
            ox, oy, _ = world.opponent_pose()
            s = -1.0 if oy > 0 else 1.0  # the side of the opponent with more field
            self.via = (ox - self.SHORT, oy + s * self.CLEARANCE)
            self.pusher.avoid = (ox, oy)
        if not self.reached and math.hypot(ball[0] - self.via[0], ball[1] - self.via[1]) < 0.3:
            self.reached = True
        if not self.reached:
            return self.pusher.act(pose, ball, self.via)
        aim = (GOAL_AIM[0], 0.3 * (1.0 if self.via[1] > 0 else -1.0))
        return self.pusher.act(pose, ball, aim)


EXPERTS = {"chase_ball": ChaseBall, "shoot": ShootBall, "shoot_past_opponent": ShootPastOpponent}
"""The coach's expert for each task of the `coach` scenario, by task name."""
