"""The logical sensors: where the goal lies in the perspective and omni images, and NaN when unseen."""

from __future__ import annotations

import math

import numpy as np
import pytest

import scenarios
from scenarios.env import SoccerEnv
from scenarios.world.cameras import PerspectiveCamera
from scenarios.world.surfaces import Surfaces, box_surfaces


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
    """The mirror model read off the ball, which the omni camera sees by its centre: straight ahead at distance d it
    sits r(d) = 0.5 d / (d + 1 m) above the image centre."""
    env = scenarios.make_env("shooting", seed=0)
    ball = [v.name for v in env.obs_variables].index("ball_omni_y")
    r = [0.5 - float(env.sensors.observe(0.0, 0.0, 0.0, (d, 0.0))[ball]) for d in (0.5, 1.0, 2.0, 2.8)]
    env.close()
    assert r == sorted(r) and r[-1] < 0.5
    assert r[1] == pytest.approx(0.25, abs=1e-6)  # half the rim radius at the half-radius distance
    assert r[0] == pytest.approx(0.5 / 3, abs=1e-6)
    assert r[3] - r[2] < r[1] - r[0]  # resolution falls with distance


def test_perspective_loses_a_goal_outside_its_field_of_view(env: SoccerEnv) -> None:
    # The goal's near edge is about 17 degrees off the mouth centre from x = -1; 70 degrees away it is out of view.
    assert env.observation_at(-1.0, 0.0, math.radians(30))[2] == 1.0
    assert env.observation_at(-1.0, 0.0, math.radians(70))[2] == 0.0


def _oracle_persp(cam: PerspectiveCamera, samples: Surfaces, x: float, y: float, h: float, ball=None):  # type: ignore[no-untyped-def]
    """The perspective model written out over every sample with numpy: no quick rejects, ball (x, y, radius) as a
    sphere; the region's centroid and area, None when it is too small to be seen."""
    eye, rot = cam.frame(x, y, h)
    p, n, area = samples.points.T, samples.normals.T, samples.areas * cam.kx * cam.ky
    c = rot @ (p - eye[:, None])
    facing = (n * (eye[:, None] - p)).sum(axis=0)
    z = c[2]
    inv = 1.0 / np.maximum(z, cam.spec.near)
    u, v = c[0] * inv, c[1] * inv
    keep = (facing > 0) & (z > cam.spec.near) & (np.abs(u) <= cam.u_max) & (np.abs(v) <= cam.v_max)
    if ball is not None:
        centre, r = rot @ (np.array([ball[0], ball[1], ball[2]]) - eye), ball[2]
        pc, pp = centre @ c, (c * c).sum(axis=0)
        keep &= ~((pc > 0) & (pc < pp) & (centre @ centre * pp - pc * pc < r * r * pp))
    w = area * facing * inv**3 * keep
    if w.sum() < cam.min_area:
        return None
    return (0.5 + cam.kx * (w @ u) / w.sum(), 0.5 + cam.ky * (w @ v) / w.sum(), w.sum())


@pytest.mark.parametrize("variant", ["navigation", "shooting"])
def test_compiled_sensing_matches_the_model_written_out(variant: str) -> None:
    """The kernel measures each flat face exactly from its corners (and takes away, by samples, what the ball may
    hide). The model written out over samples five times denser than the sensors' must agree with it; where it does
    not (a face a few centimetres from the lens, seen from inside the goal), samples five times denser still must."""
    env = scenarios.make_env(variant, seed=0)
    env.reset(seed=0)
    field, cam = env.world.spec.field, env.sensors.perspective
    parts = field.goal_parts(field.goal("blue"))
    spacing = env.sensors.spec.persp_spacing
    dense, denser = box_surfaces(parts, spacing / 5), box_surfaces(parts, spacing / 25)
    ball = env.world.spec.ball
    rng = np.random.default_rng(3)
    errors, refined, shifts = [], 0, []
    for _ in range(1500):
        x, y, h = rng.uniform(-3.0, 3.3), rng.uniform(-2.0, 2.0), rng.uniform(-4.0, 4.0)
        ball_at, occluder = None, None
        if ball is not None:  # half the time on the line to the goal, where it can hide part of it
            t = rng.uniform(0.2, 0.9)
            bx, by = (x + t * (2.8 - x), y - t * y) if rng.random() < 0.5 else (rng.uniform(-2.8, 2.8), 0.0)
            ball_at, occluder = (float(bx), float(by)), (float(bx), float(by), ball.radius)
        obs = env.sensors.observe(x, y, h, ball_at)
        want = _oracle_persp(cam, dense, x, y, h, occluder)
        error = _disagreement(obs, want)
        if error > 0.01:
            refined += 1
            error = _disagreement(obs, _oracle_persp(cam, denser, x, y, h, occluder))
            assert error <= 0.01, (x, y, h)
        if want is None:
            continue
        errors.append(error)
        unhidden = _oracle_persp(cam, dense, x, y, h)
        if occluder is not None and unhidden is not None:
            shift = max(abs(want[k] - unhidden[k]) for k in (0, 1))
            if shift > 5e-4:  # the ball hides part of the goal and moves its centroid
                shifts.append((shift, error))
    env.close()
    assert 300 < len(errors) < 1300  # both branches were exercised
    assert refined < 15 and np.percentile(errors, 99) < 0.01
    # The ball's share is small (a few thousandths of the image), but the kernel follows it.
    assert ball is None or (len(shifts) >= 10 and all(error < shift / 2 for shift, error in shifts))


def _disagreement(obs: np.ndarray, want: tuple[float, float, float] | None) -> float:
    """How far the observed goal centroid lies from the model's (image fractions); 1 when only one sees it."""
    if (want is None) != (obs[2] == 0.0):
        return 1.0
    if want is None:
        return 0.0
    return max(abs(float(obs[k]) - min(1.0, max(0.0, want[k]))) for k in (0, 1))
