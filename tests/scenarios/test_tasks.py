"""The success test of reach_goal_front, on world poses."""

from __future__ import annotations

import math

import numpy as np
import pytest

import scenarios
from scenarios.tasks import ScenarioTask, WorldState
from scenarios.world.field import FieldSpec


@pytest.fixture(scope="module")
def task() -> ScenarioTask:
    s = scenarios.load_scenario("navigation")
    return ScenarioTask("reach_goal_front", s.tasks["reach_goal_front"], FieldSpec())


@pytest.mark.parametrize(
    ("pose", "ok"),
    [
        ((2.5, 0.0, 0.0), True),  # the target pose: 0.5 m in front, facing the mouth
        ((2.1, 0.3, math.atan2(-0.3, 0.9)), True),  # 0.95 m away, off-centre, looking at the mouth centre
        ((2.5, 0.0, math.radians(29)), True),
        ((2.5, 0.0, math.radians(31)), False),  # facing 31 degrees off
        ((2.5, 0.0, math.pi), False),  # facing away
        ((1.9, 0.0, 0.0), False),  # 1.1 m away: too far
        ((2.4, 0.9, math.atan2(-0.9, 0.6)), False),  # 1.08 m away to the side
        ((3.2, 0.0, math.pi), False),  # inside the goal, behind the mouth, facing out
        ((3.2, 0.0, 0.0), False),  # inside the goal facing the back
    ],
)
def test_robot_in_front_of_goal(task: ScenarioTask, pose: tuple[float, float, float], ok: bool) -> None:
    assert task.success(WorldState(pose)) is ok


def test_target_pose_passes_its_own_test(task: ScenarioTask) -> None:
    assert task.target_pose() == (2.65, 0.0, 0.0)
    assert task.success(WorldState(task.target_pose()))
    assert task.max_steps == 1800


def _task(scenario: str, name: str) -> ScenarioTask:
    from scenarios.world.variants import WORLD_VARIANTS

    s = scenarios.load_scenario(scenario)
    return ScenarioTask(name, s.tasks[name], WORLD_VARIANTS[s.world].world.field, has_ball=True)


@pytest.mark.parametrize(
    ("ball", "ok"),
    [((3.2, 0.0), True), ((3.05, 0.55), True), ((2.95, 0.0), False), ((3.2, 0.7), False), ((-3.2, 0.0), False)],
)
def test_ball_in_goal(ball: tuple[float, float], ok: bool) -> None:
    assert _task("coach", "shoot").success(WorldState((0.0, 0.0, 0.0), ball)) is ok


@pytest.mark.parametrize(("ball", "ok"), [((0.0, 0.0), True), ((0.3, -0.35), True), ((0.4, 0.35), False)])
def test_ball_in_centre_circle(ball: tuple[float, float], ok: bool) -> None:
    assert _task("kicker", "ball_to_centre").success(WorldState((2.0, 0.0, 0.0), ball)) is ok


@pytest.mark.parametrize(
    ("robot", "ok"),
    [((0.0, 0.0, 0.0), True), ((0.0, 0.0, 0.6), False), ((-0.2, 0.0, 0.0), False), ((0.0, 0.0, 0.4), True)],
)
def test_robot_at_ball(robot: tuple[float, float, float], ok: bool) -> None:
    assert _task("coach", "chase_ball").success(WorldState(robot, (0.3, 0.0))) is ok


def test_opponent_contact_fails_the_task_and_ball_starts_clear_of_the_robot() -> None:
    task = _task("coach", "shoot_past_opponent")
    assert task.failure(WorldState((0.0, 0.0, 0.0), (1.0, 0.0), contact=True))
    assert not task.failure(WorldState((0.0, 0.0, 0.0), (1.0, 0.0), contact=False))
    rng = np.random.default_rng(0)
    for _ in range(50):
        start = task.start(rng)
        assert start.opponent and start.ball is not None
        assert math.dist(start.robot[:2], start.ball) >= 0.5
        assert -0.5 <= start.ball[0] <= 0.5


def test_the_opponent_starts_clear_of_the_ball_and_the_robot() -> None:
    # A ball drawn near the guarded goal pulls the guard point onto it (47 of 400 learning-stage starts did so, and
    # 19 put the opponent on the robot); such starts are drawn again.
    env = scenarios.make_env("coach", seed=0)
    for k in range(200):
        for options in (None, {"task": "shoot_past_opponent"}):
            env.reset(seed=k, options=options)
            w = env.world
            assert w.opponent_active
            ox, oy, _ = w.opponent_pose()
            assert math.dist((ox, oy), w.ball_xy()) > 0.35
            assert math.dist((ox, oy), w.robot_pose()[:2]) > 0.5
    env.close()
