"""Long thin field marks are drawn in tiles (`bodies.VISUAL_TILE`), which TinyRenderer draws faster; the images
must not change."""

from __future__ import annotations

import numpy as np
import pybullet as pb
import pytest

import scenarios
from scenarios.world import bodies


def _images(monkeypatch: pytest.MonkeyPatch, tile: float) -> tuple[list[np.ndarray], int]:
    monkeypatch.setattr(bodies, "VISUAL_TILE", tile)
    env = scenarios.make_env("coach", seed=0)
    env.reset(seed=0)
    rng = np.random.default_rng(5)
    images = []
    for _ in range(4):
        env.set_robot_pose(rng.uniform(-2.5, 2.5), rng.uniform(-1.5, 1.5), rng.uniform(-3.0, 3.0))
        images += [env.render_perspective(), env.render_omni()]
    n_bodies = pb.getNumBodies(physicsClientId=env.world.cid)
    env.close()
    return images, n_bodies


def test_tiled_marks_draw_the_images_the_whole_boxes_draw(monkeypatch: pytest.MonkeyPatch) -> None:
    whole, n_whole = _images(monkeypatch, 100.0)  # no part is long enough to be tiled
    tiled, n_tiled = _images(monkeypatch, 0.2)  # a side line needs 30 tiles: two visual arrays, one more body
    assert n_tiled > n_whole
    for a, b in zip(whole, tiled, strict=True):
        np.testing.assert_array_equal(a, b)
