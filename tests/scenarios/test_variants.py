"""Every world variant is a clean Gymnasium env, deterministic for a seed, with its declared spaces."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import scenarios

NAMES = ("navigation", "shooting", "kicker", "coach")


@pytest.mark.parametrize("name", NAMES)
def test_check_env_passes_without_warnings(name: str) -> None:
    env = scenarios.make_env(name, seed=3, render_mode="rgb_array")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env)
    env.close()
    assert [str(w.message) for w in caught] == []


@pytest.mark.parametrize(
    ("name", "n_actions", "n_obs"),
    [("navigation", 9, 6), ("shooting", 9, 18), ("kicker", 27, 20), ("coach", 9, 32)],
)
def test_spaces_and_declared_variables(name: str, n_actions: int, n_obs: int) -> None:
    env = scenarios.make_env(name)
    assert env.action_space.n == n_actions
    assert env.observation_space.shape == (n_obs,)
    assert len(env.obs_variables) == n_obs
    lows = [v.low for v in env.obs_variables]
    np.testing.assert_array_equal(env.observation_space.low, np.array(lows, dtype=np.float32))
    assert all(v.doc and v.low < v.high for v in env.obs_variables)
    env.close()


def _trajectory(name: str, seed: int, steps: int = 200) -> np.ndarray:
    env = scenarios.make_env(name, seed=seed)
    env.action_space.seed(seed)
    obs, info = env.reset(seed=seed)
    rows = []
    for _ in range(steps):
        obs, _, _, _, info = env.step(env.action_space.sample())
        ball = info.get("ball") or (0.0, 0.0)
        rows.append(np.concatenate([obs, info["robot"], ball]))
    env.close()
    return np.array(rows)


@pytest.mark.parametrize("name", NAMES[1:])
def test_same_seed_same_200_step_trajectory(name: str) -> None:
    a, b = _trajectory(name, 5), _trajectory(name, 5)
    np.testing.assert_array_equal(a, b)
    n = a.shape[1]
    assert np.abs(np.diff(a[:, n - 5 : n - 3], axis=0)).sum() > 1.0  # the robot really moved
    c = _trajectory(name, 6)
    assert np.abs(a[:, n - 5 : n - 3] - c[:, n - 5 : n - 3]).max() > 0.1


def test_kicker_action_layout() -> None:
    env = scenarios.make_env("kicker")
    assert env.split_action(4) == (4, 0)
    assert env.split_action(9 * 2 + 8) == (8, 2)
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"action must be in \[0, 27\), got 27"):
        env.step(27)
    env.close()


def test_coach_reports_opponent_contact_and_named_polar_variables() -> None:
    env = scenarios.make_env("coach")
    obs, info = env.reset(seed=0, options={"task": "shoot_past_opponent"})
    assert info["opponent_contact"] is False
    assert env.world.opponent_active
    o = env.named(obs)
    ox, oy, _ = env.world.opponent_pose()
    x, y, _ = info["robot"]
    assert o["opponent_dist"] == pytest.approx(math.hypot(ox - x, oy - y), rel=0.02)
    # Drive the robot into the opponent: the contact is reported and the task fails.
    heading = math.atan2(oy - y, ox - x)
    env.set_robot_pose(ox - 0.6 * math.cos(heading), oy - 0.6 * math.sin(heading), heading)
    for _ in range(60):
        obs, reward, terminated, truncated, info = env.step(8)
        if terminated:
            break
    assert (info["opponent_contact"], info["failure"], terminated, reward) == (True, True, True, 0.0)
    env.close()


def test_person_command_overrides_the_next_wheel_command() -> None:
    env = scenarios.make_env("coach")
    env.reset(seed=0, options={"task": "chase_ball"})
    env.set_robot_pose(-1.0, 0.0, 0.0)
    for _ in range(30):
        env.set_person_command(8)  # a person drives forward while the caller asks for "stop"
        _, _, _, _, info = env.step(4)
    assert info["robot"][0] > -0.3
    with pytest.raises(ValueError, match=r"wheel command must be in \[0, 9\)"):
        env.set_person_command(9)
    env.close()


def test_kicker_world_mirrors_ball_and_paddle_for_the_viewer() -> None:
    a, b = scenarios.make_env("kicker"), scenarios.make_env("kicker")
    a.reset(seed=2)
    for i in range(40):
        a.step(9 + 8 if i < 20 else 18 + 2)  # drive with the paddle closed, then kick while turning
    poses = a.world.body_poses()
    assert sorted(poses) == ["ball", "paddle", "robot"]
    b.world.set_body_poses(poses)
    assert b.world.paddle_angle() == pytest.approx(a.world.paddle_angle(), abs=1e-4)
    assert a.world.paddle_angle() > 0.5
    np.testing.assert_array_equal(b.render_perspective(), a.render_perspective())
    scene = {e["name"]: e for e in a.world.scene()}
    assert scene["ball"]["body"] == "ball" and scene["robot_paddle_kick"]["body"] == "paddle"
    assert len([n for n in scene if n.startswith("line_circle_")]) == 32
    a.close()
    b.close()
