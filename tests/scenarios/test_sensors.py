"""The logical sensors: where the goal lies in the perspective and omni images, and NaN when unseen."""

from __future__ import annotations

import math

import numpy as np
import pytest

from scenarios.env import SoccerEnv
from scenarios.world.cameras import OmniCamera, OmniSpec


def _named(env: SoccerEnv, x: float, y: float, heading: float) -> dict[str, float]:
    return env.named(env.observation_at(x, y, heading))


def test_goal_straight_ahead_is_centred(env: SoccerEnv) -> None:
    for x in (-2.0, 0.0, 2.0):
        o = _named(env, x, 0.0, 0.0)
        assert abs(o["goal_persp_x"] - 0.5) < 0.005
        assert abs(o["goal_omni_x"] - 0.5) < 0.005
        assert o["goal_omni_y"] < 0.5  # forward is up in the omni image


def test_approaching_moves_the_goal_down_the_perspective_image(env: SoccerEnv) -> None:
    ys = [_named(env, 3.0 - d, 0.0, 0.0)["goal_persp_y"] for d in (5.5, 4.0, 2.0, 1.0, 0.5)]
    assert all(b > a + 0.005 for a, b in zip(ys, ys[1:], strict=False))
    assert ys[-1] - ys[0] > 0.2  # about three cells of the 9 x 9 grid
    assert ys[-1] > 0.6  # just in front of the goal it sits below the image centre


def test_goal_to_the_right_appears_right(env: SoccerEnv) -> None:
    left_turned = _named(env, 0.0, 0.0, math.radians(25))  # robot turned left: goal to its right
    right_turned = _named(env, 0.0, 0.0, math.radians(-25))
    assert left_turned["goal_persp_x"] > 0.7 and right_turned["goal_persp_x"] < 0.3
    assert left_turned["goal_omni_x"] > 0.5 > right_turned["goal_omni_x"]


def test_behind_persp_unseen_omni_seen(env: SoccerEnv) -> None:
    obs = env.observation_at(0.0, 0.0, math.pi)
    assert obs[:3].tolist() == [0.0, 0.0, 0.0]  # coordinates read 0 in the gym observation when unseen
    assert obs[5] == 1.0
    o = env.named(obs)
    assert math.isnan(o["goal_persp_x"]) and math.isnan(o["goal_persp_y"])
    assert abs(o["goal_omni_x"] - 0.5) < 0.005 and o["goal_omni_y"] > 0.5  # behind is down


def test_named_maps_flags_to_nan(env: SoccerEnv) -> None:
    obs = np.array([0.3, 0.7, 1.0, 0.2, 0.4, 0.0], dtype=np.float32)
    o = env.named(obs)
    assert list(o) == [v.name for v in env.variables]
    assert o["goal_persp_x"] == pytest.approx(0.3) and o["goal_persp_y"] == pytest.approx(0.7)
    assert math.isnan(o["goal_omni_x"]) and math.isnan(o["goal_omni_y"])


def test_omni_sees_the_goal_from_everywhere_on_the_field(env: SoccerEnv) -> None:
    rng = np.random.default_rng(0)
    for _ in range(300):
        x, y, h = rng.uniform(-2.8, 2.8), rng.uniform(-1.8, 1.8), rng.uniform(-math.pi, math.pi)
        obs = env.observation_at(x, y, h)
        assert obs[5] == 1.0
        r = math.hypot(obs[3] - 0.5, obs[4] - 0.5)
        assert 0.05 < r < 0.5


def test_omni_radius_grows_and_saturates() -> None:
    cam = OmniCamera(OmniSpec())
    r = [cam.radius(d) for d in (0.5, 1.0, 2.0, 4.0, 8.0)]
    assert r == sorted(r) and r[-1] < 0.5
    assert r[1] == pytest.approx(0.25)  # half the rim radius at the half-radius distance
    assert r[4] - r[3] < r[1] - r[0]  # resolution falls with distance


def test_perspective_loses_a_goal_outside_its_field_of_view(env: SoccerEnv) -> None:
    # The goal's near edge is about 17 degrees off the mouth centre from x = -1; 70 degrees away it is out of view.
    assert env.observation_at(-1.0, 0.0, math.radians(30))[2] == 1.0
    assert env.observation_at(-1.0, 0.0, math.radians(70))[2] == 0.0


def test_quick_out_of_view_reject_changes_nothing(env: SoccerEnv) -> None:
    cam, target = env.sensors.perspective, env.sensors.persp_target("goal")
    rng = np.random.default_rng(3)
    seen = 0
    for _ in range(3000):
        x, y, h = rng.uniform(-3.0, 3.3), rng.uniform(-2.0, 2.0), rng.uniform(-4.0, 4.0)
        full = cam.project(target, x, y, h)
        assert cam.centroid(target, x, y, h) == full
        seen += full is not None
    assert 500 < seen < 2500  # both branches were exercised
