"""Long thin field marks are drawn in tiles (`bodies.VISUAL_TILE`), which TinyRenderer draws faster; the images
and the physics must not change."""

from __future__ import annotations

import numpy as np
import pybullet as pb
import pytest

import scenarios
from scenarios.world import bodies


def _world(monkeypatch: pytest.MonkeyPatch, tile: float) -> tuple[list[np.ndarray], list[tuple[float, ...]], int]:
    """Images at 30 random poses, the robot's and the ball's path under 200 random actions, and the body count."""
    monkeypatch.setattr(bodies, "VISUAL_TILE", tile)
    env = scenarios.make_env("coach", seed=0)
    env.reset(seed=0)
    rng = np.random.default_rng(5)
    images = []
    for _ in range(30):
        env.set_robot_pose(rng.uniform(-2.5, 2.5), rng.uniform(-1.5, 1.5), rng.uniform(-3.0, 3.0))
        images += [env.render_perspective(), env.render_omni()]
    env.reset(seed=1)
    path = []
    for a in rng.integers(env.action_space.n, size=200).tolist():
        state, *_ = env.step_world(a)
        path.append((*state.robot, *state.ball))
    n_bodies = pb.getNumBodies(physicsClientId=env.world.cid)
    env.close()
    return images, path, n_bodies


def test_tiled_marks_draw_and_move_as_the_whole_boxes_do(monkeypatch: pytest.MonkeyPatch) -> None:
    whole, whole_path, n_whole = _world(monkeypatch, 100.0)  # no part is long enough to be tiled
    tiled, tiled_path, n_tiled = _world(monkeypatch, 0.2)  # a side line needs 30 tiles: two visual arrays, two bodies
    assert n_tiled > n_whole
    assert tiled_path == whole_path  # visual-only bodies take no part in the physics
    # A pixel on a seam between two tiles may fall to the neighbouring tile's triangle or the carpet's.
    differing = [int((a != b).any(axis=2).sum()) for a, b in zip(whole, tiled, strict=True)]
    assert max(differing) <= 3, differing
    assert sum(d > 0 for d in differing) <= len(differing) // 10, differing
