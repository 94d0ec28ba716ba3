"""The analytic logical sensors agree with the colour centroids of the rendered images (DESIGN §4).

In random poses of the S6 world (robot, ball and opponent anywhere), each object's centroid from the analytic
sensor must fall within one cell of a 9 x 9 grid of its colour centroid in the rendered image, in at least 95%
of the cases where the object is visible: for the perspective camera and for the omni camera.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import pytest

import scenarios
from scenarios.env import SoccerEnv

CELLS = 9
Mask = Callable[[np.ndarray, np.ndarray, np.ndarray], np.ndarray]

MASKS: dict[str, Mask] = {
    "goal": lambda r, g, b: (b > 60) & (b > 2 * r + 20) & (b > g + 30),
    "own_goal": lambda r, g, b: (r > 90) & (g > 0.7 * r) & (b < 0.3 * g),
    "ball": lambda r, g, b: (r > 100) & (g > 0.25 * r) & (g < 0.65 * r) & (b < 0.2 * r),
    "opponent": lambda r, g, b: (r > 40) & (b > 40) & (g < 0.45 * np.minimum(r, b)),
}


def _cell(x: float, y: float) -> tuple[int, int]:
    return (min(int(x * CELLS), CELLS - 1), min(int(y * CELLS), CELLS - 1))


def _random_scene(env: SoccerEnv, rng: np.random.Generator) -> None:
    w = env.world
    bx, by = rng.uniform(-2.6, 2.6), rng.uniform(-1.6, 1.6)
    while True:
        x, y = rng.uniform(-2.6, 2.6), rng.uniform(-1.6, 1.6)
        ox, oy = rng.uniform(-2.5, 2.5), rng.uniform(-1.5, 1.5)
        if min(math.hypot(x - bx, y - by), math.hypot(ox - bx, oy - by)) > 0.5 and math.hypot(x - ox, y - oy) > 0.7:
            break
    target = [(3.0, 0.0), (-3.0, 0.0), (bx, by), (ox, oy)][int(rng.integers(4))]
    aim = math.atan2(target[1] - y, target[0] - x)
    h = aim + rng.uniform(-0.8, 0.8) if rng.random() < 0.7 else rng.uniform(-math.pi, math.pi)
    w.set_ball_position(bx, by)
    w.opponent.set_pose(ox, oy, rng.uniform(-math.pi, math.pi))
    w.opponent_active = True
    env.set_robot_pose(x, y, h)


@pytest.mark.parametrize("camera", ["persp", "omni"])
def test_logical_sensors_agree_with_rendered_colour_centroids(camera: str) -> None:
    env = scenarios.make_env("coach")
    env.reset(seed=0)
    rng = np.random.default_rng(11)
    min_px = env.sensors.perspective.spec.min_area_px if camera == "persp" else 3
    agree = {k: 0 for k in MASKS}
    visible = {k: 0 for k in MASKS}
    for _ in range(70):
        _random_scene(env, rng)
        obs = env.named(env.observation_at(*env.world.robot_pose()))
        img = env.render_perspective() if camera == "persp" else env.render_omni()
        r, g, b = (img[:, :, i].astype(int) for i in range(3))
        hgt, wid = img.shape[:2]
        for name, mask_of in MASKS.items():
            mask = mask_of(r, g, b)
            rendered = int(mask.sum()) >= min_px
            logical = not math.isnan(obs[f"{name}_{camera}_x"])
            # The omni mirror always reflects every object in range; a far one can shrink below a pixel in the
            # rendered image, so there only what the image shows is scored.
            if not rendered and (camera == "omni" or not logical):
                continue
            visible[name] += 1
            if rendered != logical:
                continue
            ys, xs = np.nonzero(mask)
            seen_at = _cell((xs.mean() + 0.5) / wid, (ys.mean() + 0.5) / hgt)
            sensed_at = _cell(obs[f"{name}_{camera}_x"], obs[f"{name}_{camera}_y"])
            if abs(seen_at[0] - sensed_at[0]) <= 1 and abs(seen_at[1] - sensed_at[1]) <= 1:
                agree[name] += 1
    env.close()
    total_visible, total_agree = sum(visible.values()), sum(agree.values())
    print(f"{camera}: agree {agree} of visible {visible}")
    assert all(v >= 15 for v in visible.values()), visible
    assert total_agree / total_visible >= 0.95, (agree, visible)
    assert all(agree[k] / visible[k] >= 0.9 for k in MASKS), (agree, visible)
