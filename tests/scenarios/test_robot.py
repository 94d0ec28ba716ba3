"""The PWS robot: 9 wheel actions, top speed about 1 m/s, turning in place, and walls it cannot pass."""

from __future__ import annotations

import math

import pytest

from scenarios.env import SoccerEnv
from scenarios.world.parts import wrap_angle
from scenarios.world.robot import RobotSpec


def _drive(env: SoccerEnv, action: int, steps: int) -> list[tuple[float, float, float]]:
    return [env.step(action)[4]["robot"] for _ in range(steps)]


def test_action_mapping() -> None:
    spec = RobotSpec()
    w = spec.max_wheel_speed
    assert spec.wheel_speeds(4) == (0.0, 0.0)
    assert spec.wheel_speeds(8) == (w, w)
    assert spec.wheel_speeds(0) == (-w, -w)
    assert spec.wheel_speeds(2) == (-w, w)  # left back, right forward: turn left
    assert spec.wheel_speeds(3) == (0.0, -w)
    assert math.isclose(w * spec.wheel_radius, 1.0)
    with pytest.raises(ValueError, match="action must be an int in"):
        spec.wheel_speeds(-1)


def test_top_speed_is_about_one_metre_per_second(env: SoccerEnv) -> None:
    env.reset(seed=0)
    env.set_robot_pose(-2.0, 0.0, 0.0)
    _drive(env, 8, 30)  # 1 s to reach top speed
    poses = _drive(env, 8, 60)  # then 2 s at it
    speed = math.dist(poses[0][:2], poses[-1][:2]) / (59 / 30)
    assert 0.95 <= speed <= 1.05
    assert abs(poses[-1][1]) < 0.02 and abs(poses[-1][2]) < 0.02  # straight on
    back = _drive(env, 0, 45)
    assert back[-1][0] < poses[-1][0] - 0.5  # action 0 drives backwards


def test_turns_in_place(env: SoccerEnv) -> None:
    env.reset(seed=0)
    env.set_robot_pose(0.0, 0.0, 0.0)
    poses = _drive(env, 2, 30)
    turned = sum(wrap_angle(b[2] - a[2]) for a, b in zip([(0.0, 0.0, 0.0), *poses], poses, strict=False))
    ideal = 2 * 1.0 / RobotSpec().wheel_track  # rad/s with both wheels at full speed, opposite ways
    assert 0.85 * ideal <= turned <= 1.05 * ideal  # counter-clockwise, about 5 rad in 1 s
    assert max(math.hypot(x, y) for x, y, _ in poses) < 0.1  # the centre stays put
    poses = _drive(env, 6, 15)
    assert wrap_angle(poses[-1][2] - poses[0][2]) < -1.0  # action 6 turns the other way


def test_stop_stands_still(env: SoccerEnv) -> None:
    env.reset(seed=0)
    env.set_robot_pose(1.0, -1.0, 0.5)
    poses = _drive(env, 4, 60)
    assert math.dist(poses[-1][:2], (1.0, -1.0)) < 0.01
    assert abs(poses[-1][2] - 0.5) < 0.01


@pytest.mark.parametrize(
    ("start", "axis", "wall"),
    [
        ((2.4, 0.0, 0.0), 0, 3.4),  # into the goal: the back panel's face at x = 3.4 stops it
        ((2.0, 1.2, 0.0), 0, 3.0),  # into the end wall beside the goal
        ((0.0, 1.0, math.pi / 2), 1, 2.0),  # into a side wall
        ((-2.0, 0.0, math.pi), 0, -3.0),  # into the far end wall (no goal there yet)
    ],
)
def test_walls_and_goal_back_hold(env: SoccerEnv, start: tuple[float, float, float], axis: int, wall: float) -> None:
    env.reset(seed=0)
    env.set_robot_pose(*start)
    poses = _drive(env, 8, 150)  # 5 s at full speed against it
    reach = RobotSpec().body_size[0] / 2  # the body's front is 0.18 m ahead of its centre
    gap = [abs(wall - p[axis]) for p in poses]
    assert min(gap) > reach - 0.01  # never through, nor into, the obstacle
    assert gap[-1] < reach + 0.05  # and it did drive right up to it
