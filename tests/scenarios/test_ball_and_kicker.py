"""Physical plausibility of the ball and the S5 kicking device: rolling to a stop, a kick, a catch that holds."""

from __future__ import annotations

import math
from collections.abc import Iterator

import pybullet as pb
import pytest

import scenarios
from scenarios.env import SoccerEnv
from scenarios.world.parts import wrap_angle

HOME, CATCH, KICK = 0, 9, 18  # flat kicker actions with the wheels stopped... plus the wheel command
STOP = 4


@pytest.fixture
def kicker() -> Iterator[SoccerEnv]:
    e = scenarios.make_env("kicker", seed=0)
    e.reset(seed=0)
    yield e
    e.close()


def _local(env: SoccerEnv) -> tuple[float, float]:
    x, y, h = env.world.robot_pose()
    bx, by = env.world.ball_xy()
    dx, dy = bx - x, by - y
    return (dx * math.cos(h) + dy * math.sin(h), -dx * math.sin(h) + dy * math.cos(h))


def test_ball_rolls_then_stops_by_friction(kicker: SoccerEnv) -> None:
    w = kicker.world
    kicker.set_robot_pose(0.0, -1.6, 0.0)
    w.set_ball_position(-2.0, 0.5)
    pb.resetBaseVelocity(w.ball.body, (1.0, 0.0, 0.0), (0.0, 1.0 / 0.11, 0.0), physicsClientId=w.cid)
    for _ in range(150):
        kicker.step(STOP)
    bx, by = w.ball_xy()
    assert 0.3 < bx + 2.0 < 1.5  # rolled some way, and was stopped by the carpet, not by a wall
    assert abs(by - 0.5) < 0.01
    assert math.hypot(*w.ball.velocity()[:2]) < 0.01


def test_kick_rolls_the_ball_at_least_three_metres(kicker: SoccerEnv) -> None:
    w = kicker.world
    kicker.set_robot_pose(-2.6, 0.0, 0.0)
    w.set_ball_position(-2.6 + 0.34, 0.0)  # resting against the kick blade
    for _ in range(5):
        kicker.step(HOME + STOP)
    start = w.ball_xy()
    for _ in range(60):
        kicker.step(KICK + STOP)
    end = w.ball_xy()
    assert math.dist(start, end) >= 3.0
    assert abs(math.atan2(end[1] - start[1], end[0] - start[0])) < math.radians(25)  # ahead, a little left
    assert kicker.world.paddle_angle() > 0.5  # the paddle swung out to its kick angle
    for _ in range(30):
        kicker.step(HOME + STOP)
    assert abs(kicker.world.paddle_angle()) < 0.02  # and came back home


def test_catch_holds_the_ball_through_a_quarter_turn_and_a_drive(kicker: SoccerEnv) -> None:
    w = kicker.world
    kicker.set_robot_pose(-1.0, 0.0, 0.0)
    w.set_ball_position(-1.0 + 0.36, 0.0)
    for _ in range(5):
        kicker.step(HOME + STOP)
    obs = None
    for _ in range(15):
        obs, *_ = kicker.step(CATCH + STOP)
    assert obs is not None and kicker.named(obs)["ball_held"] == 1.0
    turned, last = 0.0, w.robot_pose()[2]
    while turned < math.pi / 2:
        obs, *_ = kicker.step(CATCH + 2)  # turn left in place
        h = w.robot_pose()[2]
        turned += wrap_angle(h - last)
        last = h
    for _ in range(10):
        obs, *_ = kicker.step(CATCH + STOP)
    f, left = _local(kicker)
    assert 0.25 < f < 0.42 and abs(left) < 0.12
    assert kicker.named(obs)["ball_held"] == 1.0
    x0 = w.robot_pose()
    for _ in range(45):
        obs, *_ = kicker.step(CATCH + 8)  # and 1.5 s of driving
    assert math.dist(x0[:2], w.robot_pose()[:2]) > 0.8
    f, left = _local(kicker)
    assert 0.25 < f < 0.42 and abs(left) < 0.12
    for _ in range(10):
        obs, *_ = kicker.step(HOME + STOP)
    assert kicker.named(obs)["ball_held"] == 0.0  # the paddle opened: no longer held


def test_kicker_robot_top_speed_and_turn_in_place(kicker: SoccerEnv) -> None:
    kicker.set_robot_pose(-2.0, -1.0, 0.0)
    kicker.world.set_ball_position(2.0, 1.5)
    for _ in range(30):
        kicker.step(8)
    a = kicker.world.robot_pose()
    for _ in range(60):
        kicker.step(8)
    b = kicker.world.robot_pose()
    assert 0.9 <= math.dist(a[:2], b[:2]) / 2.0 <= 1.05
    kicker.set_robot_pose(0.0, -1.0, 0.0)
    poses = [kicker.step(2)[4]["robot"] for _ in range(30)]
    turned = sum(wrap_angle(q[2] - p[2]) for p, q in zip(poses, poses[1:], strict=False))
    assert turned > 3.5
    assert max(math.hypot(p[0], p[1] + 1.0) for p in poses) < 0.1
