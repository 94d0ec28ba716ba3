"""The opponent robot of S6 [paper §6, Fig. 19]: a purple PWS robot driven by a simple scripted policy.

The policy stands between ball and goal [ours]: it drives to the point `guard_distance` in front of the goal it
defends, on the line from that goal to the ball, and there turns to face the ball. By default the point is fixed
where the episode starts, so the opponent is the obstacle of the paper's task 3; with `track_ball` it follows
the ball like a goalkeeper, slower than the learner. A task without an opponent parks it behind the end wall, off the
field, where it stands still and the sensors do not report it.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

from scenarios.world.parts import PURPLE, wrap_angle
from scenarios.world.robot import STOP, RobotSpec

Pose2D = tuple[float, float, float]


@dataclass(frozen=True)
class OpponentSpec:
    """The opponent's body, which goal it guards and how."""

    robot: RobotSpec = dataclasses.field(default_factory=lambda: RobotSpec(body_color=PURPLE, top_speed=0.3))
    """A plain PWS robot, purple, at 0.3 m/s: well below the learner's 1 m/s."""
    goal: str = "blue"
    """The goal it stands in front of."""
    guard_distance: float = 1.0
    """How far in front of the goal mouth's centre it stands, towards the ball (m)."""
    track_ball: bool = False
    """Move the guard point with the ball (a goalkeeper); otherwise it stays where the episode put it."""
    arrive_radius: float = 0.08
    """Within this distance of its guard point it stops driving and only turns to the ball."""
    parking: Pose2D = (3.4, 1.6, math.pi)
    """Where it waits when a task has no opponent: behind the +x end wall beside the goal."""


class GuardPolicy:
    """Wheel commands that keep the opponent between the ball and the goal it guards."""

    def __init__(self, spec: OpponentSpec, mouth: tuple[float, float]) -> None:
        self.spec = spec
        self.mouth = mouth
        self.post: tuple[float, float] | None = None
        """The point it holds, chosen at its start without `track_ball`; None: it follows the ball."""

    def guard_point(self, ball: tuple[float, float]) -> tuple[float, float]:
        """The point `guard_distance` from the goal mouth towards the ball."""
        mx, my = self.mouth
        dx, dy = ball[0] - mx, ball[1] - my
        d = math.hypot(dx, dy) or 1.0
        k = min(self.spec.guard_distance, 0.9 * d) / d
        return (mx + k * dx, my + k * dy)

    def start_pose(self, ball: tuple[float, float]) -> Pose2D:
        """At the guard point, facing the ball; without `track_ball` that point stays its post."""
        gx, gy = self.guard_point(ball)
        self.post = None if self.spec.track_ball else (gx, gy)
        return (gx, gy, math.atan2(ball[1] - gy, ball[0] - gx))

    def act(self, pose: Pose2D, ball: tuple[float, float]) -> int:
        """The wheel action (`a = 3 * left + right`) for this control step."""
        x, y, heading = pose
        gx, gy = self.post if self.post is not None else self.guard_point(ball)
        if math.hypot(gx - x, gy - y) > self.spec.arrive_radius:
            err = wrap_angle(math.atan2(gy - y, gx - x) - heading)
            if abs(err) > 2.0:  # the point is behind: back up rather than turn round
                err = wrap_angle(err + math.pi)
                return _turn(err) if abs(err) > 0.4 else 0
            return _turn(err) if abs(err) > 0.4 else 8
        err = wrap_angle(math.atan2(ball[1] - y, ball[0] - x) - heading)
        return _turn(err) if abs(err) > 0.3 else STOP


def _turn(err: float) -> int:
    """Turn in place towards a positive (left) or negative (right) bearing error."""
    return 2 if err > 0 else 6
