"""The world's lab-facing API: body poses, mirroring them, the scene description and observation_at."""

from __future__ import annotations

import math

import numpy as np
import pytest

import scenarios
from scenarios.env import SoccerEnv
from scenarios.world.parts import BLUE


def test_body_poses_format(env: SoccerEnv) -> None:
    env.reset(seed=0)
    env.set_robot_pose(1.0, -0.5, math.pi / 2)
    poses = env.world.body_poses()
    assert list(poses) == ["robot"]
    pos, quat = poses["robot"]
    assert pos[:2] == pytest.approx((1.0, -0.5)) and pos[2] == pytest.approx(env.world.spec.robot.base_height)
    assert quat == pytest.approx((0.0, 0.0, math.sin(math.pi / 4), math.cos(math.pi / 4)))


def test_set_body_poses_mirrors_another_world(env: SoccerEnv) -> None:
    env.reset(seed=4)
    for _ in range(45):
        env.step(7)
    mirror = scenarios.make_env("navigation")
    mirror.world.set_body_poses(env.world.body_poses())
    assert mirror.world.body_poses() == env.world.body_poses()
    np.testing.assert_array_equal(mirror.render_perspective(), env.render_perspective())
    with pytest.raises(KeyError, match=r"unknown bodies \['ball'\]; this world has \['robot'\]"):
        mirror.world.set_body_poses({"ball": ((0.0, 0.0, 0.1), (0.0, 0.0, 0.0, 1.0))})
    mirror.close()


def test_scene_describes_field_goal_and_robot(env: SoccerEnv) -> None:
    scene = env.world.scene()
    by_name = {e["name"]: e for e in scene}
    assert len(by_name) == len(scene)
    carpet = by_name["carpet"]
    assert carpet["shape"] == "box" and carpet["size"][0] > 6.0 and carpet["size"][1] > 4.0
    assert carpet["color"][1] > carpet["color"][0] and carpet["body"] is None and carpet["local"] is False
    goal = [e for e in scene if e["name"].startswith("goal_blue_")]
    assert {e["name"].removeprefix("goal_blue_") for e in goal} == {
        "post_left",
        "post_right",
        "bar",
        "side_left",
        "side_right",
        "back",
    }
    assert all(e["color"] == list(BLUE) for e in goal)
    post = by_name["goal_blue_post_left"]
    assert post["position"][0] == pytest.approx(3.025) and post["position"][1] == pytest.approx(0.625)
    robot = [e for e in scene if e["body"] == "robot"]
    assert {e["name"] for e in robot} >= {"robot_body", "robot_wheel_left", "robot_wheel_right", "robot_caster_front"}
    assert all(e["local"] is True for e in robot)
    assert by_name["robot_wheel_left"]["size"] == {"radius": 0.08, "length": 0.04}
    walls = [e for e in scene if e["name"].startswith("wall_")]
    assert len(walls) == 5  # two sides, the far end, and the near end split by the goal mouth
    for e in scene:
        assert e["shape"] in ("box", "cylinder", "sphere") and len(e["quaternion_xyzw"]) == 4


def test_observation_at_leaves_the_world_as_it_was(env: SoccerEnv) -> None:
    env.reset(seed=2)
    for _ in range(20):
        env.step(8)
    before = env.world.body_poses()
    steps = env.world.steps
    target = env.observation_at(2.65, 0.0, 0.0)
    assert env.world.body_poses() == before and env.world.steps == steps
    obs, *_ = env.step(4)
    assert not np.array_equal(obs, target)  # the robot is still where it was, not at the target
    env.set_robot_pose(2.65, 0.0, 0.0)
    np.testing.assert_allclose(env.observation_at(*env.world.robot_pose()), target, atol=1e-6)
    np.testing.assert_array_equal(env.target_observation("reach_goal_front"), target)


def test_set_robot_pose_refuses_off_field(env: SoccerEnv) -> None:
    with pytest.raises(ValueError, match=r"robot pose \(5.0, 0.0\) is off the field"):
        env.set_robot_pose(5.0, 0.0, 0.0)
