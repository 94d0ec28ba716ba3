"""TinyRenderer images, and the analytic perspective sensor agreeing with the rendered colour centroid."""

from __future__ import annotations

import math

import numpy as np

from scenarios.env import SoccerEnv

CELLS = 9


def _blue_mask(rgb: np.ndarray) -> np.ndarray:
    r, g, b = (rgb[:, :, i].astype(int) for i in range(3))
    return (b > 60) & (b > 2 * r + 20) & (b > g + 30)


def _green_fraction(rgb: np.ndarray) -> float:
    r, g, b = (rgb[:, :, i].astype(int) for i in range(3))
    return float(((g > r + 30) & (g > b + 30)).mean())


def test_render_shows_goal_and_carpet(env: SoccerEnv) -> None:
    env.reset(seed=0)
    env.set_robot_pose(1.0, 0.0, 0.0)
    img = env.render_perspective()
    assert img.shape == (240, 320, 3) and img.dtype == np.uint8
    blue = _blue_mask(img)
    assert blue.sum() > 2000
    ys, xs = np.nonzero(blue)
    assert abs((xs.mean() + 0.5) / 320 - 0.5) < 0.02
    assert _green_fraction(img) > 0.3  # the carpet renders green, not as a black plane
    env.set_robot_pose(1.0, 0.0, math.pi)
    assert _blue_mask(env.render_perspective()).sum() == 0


def test_render_mode_rgb_array(env: SoccerEnv) -> None:
    assert env.render() is None  # render_mode None
    from scenarios import make_env

    e = make_env("navigation", render_mode="rgb_array")
    e.reset(seed=0)
    assert e.render().shape == (240, 320, 3)
    e.close()


def test_analytic_centroid_agrees_with_render(env: SoccerEnv) -> None:
    """Within one 9 x 9 cell in at least 95% of the poses where either sees the goal (DESIGN §4)."""
    rng = np.random.default_rng(42)
    cam = env.sensors.perspective
    min_px = cam.spec.min_area_px
    env.reset(seed=0)
    agree = visible = 0
    for i in range(120):
        x, y = rng.uniform(-2.7, 2.7), rng.uniform(-1.7, 1.7)
        if i % 3 == 0:
            x = rng.uniform(1.5, 2.8)  # near the goal, where it fills much of the image
        to_goal = math.atan2(-y, 3.0 - x)
        h = to_goal + rng.uniform(-1.2, 1.2) if i % 2 else rng.uniform(-math.pi, math.pi)
        obs = env.observation_at(x, y, h)
        env.set_robot_pose(x, y, h)
        blue = _blue_mask(env.render_perspective())
        rendered = blue.sum() >= min_px
        if not rendered and obs[2] == 0.0:
            continue
        visible += 1
        if rendered != (obs[2] == 1.0):
            continue
        ys, xs = np.nonzero(blue)
        rx, ry = (xs.mean() + 0.5) / cam.spec.width, (ys.mean() + 0.5) / cam.spec.height
        cells = [(min(int(a * CELLS), CELLS - 1), min(int(b * CELLS), CELLS - 1)) for a, b in ((rx, ry), obs[:2])]
        if abs(cells[0][0] - cells[1][0]) <= 1 and abs(cells[0][1] - cells[1][1]) <= 1:
            agree += 1
    assert visible > 50
    assert agree / visible >= 0.95
