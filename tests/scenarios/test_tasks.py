"""The success test of reach_goal_front, on world poses."""

from __future__ import annotations

import math

import pytest

import scenarios
from scenarios.tasks import ScenarioTask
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
    assert task.success(pose) is ok


def test_target_pose_passes_its_own_test(task: ScenarioTask) -> None:
    assert task.target_pose() == (2.65, 0.0, 0.0)
    assert task.success(task.target_pose())
    assert task.max_steps == 1800
