"""The camera picture: the grid and centroid overlay, and the feed that renders it while someone watches."""

from __future__ import annotations

import io
from collections.abc import Iterator

import numpy as np
import pytest
from PIL import Image

from server.camera_overlay import MARK_RGB, draw_overlay, persp_centroids
from server.viewer import Viewer
from tests.server.test_viewer import Message, ViserProbe


def test_persp_centroids_keep_only_seen_objects() -> None:
    observation = {"goal_persp_x": 0.25, "goal_persp_y": 0.75, "ball_persp_x": None, "ball_persp_y": None}
    observation |= {"goal_omni_x": 0.5, "goal_omni_y": 0.5, "opp_persp_x": float("nan"), "opp_persp_y": 0.1}
    assert persp_centroids(observation) == [("goal", 0.25, 0.75)]


def test_overlay_draws_the_grid_and_marks_the_centroid() -> None:
    image = np.zeros((90, 90, 3), dtype=np.uint8)
    out = draw_overlay(image, 9, [("goal", 0.5, 0.5)])
    assert image.max() == 0, "the input must not be drawn on"
    # Eight grid lines each way, every 10 pixels, blended (not opaque) so the picture stays readable.
    assert 60 < out[5, 10, 0] < 255 and out[5, 11, 0] == 0
    assert 60 < out[20, 5, 0] < 255 and out[21, 5, 0] == 0
    assert tuple(out[44, 44]) == MARK_RGB and tuple(out[44, 40]) == MARK_RGB and tuple(out[40, 44]) == MARK_RGB


@pytest.fixture
def viewer() -> Iterator[Viewer]:
    v = Viewer(host="127.0.0.1", port=0, camera=True)
    try:
        yield v
    finally:
        v.stop()


def test_feed_draws_the_scenario_and_renders_while_a_client_watches(viewer: Viewer) -> None:
    import scenarios

    env = scenarios.make_env("navigation")
    try:
        env.reset(seed=3)
        poses = env.unwrapped.world.body_poses()
    finally:
        env.close()
    probe = ViserProbe(viewer.port)
    try:
        images = {m["uuid"] for m in probe.messages if m["type"] == "GuiImageMessage"}
        assert len(images) == 1
        # viser sends the placeholder picture as an update too; only frames after the snapshot count.
        since = len(probe.messages)
        viewer.update({"scenario": "navigation", "phase": "learning", "poses": poses, "observation": {}})
        # The viewer learns the field from the scenario name alone: the feed's own world describes it.
        probe.wait_for(lambda m: m["type"] == "BoxMessage" and m["name"] == "/field/carpet", "the carpet", 20.0)

        def is_frame(m: Message) -> bool:
            return m["type"] == "GuiUpdateMessage" and m["uuid"] in images and "_data" in m["updates"]

        frame = probe.wait_for(is_frame, "a rendered camera frame", 20.0, since=since)
        picture = np.asarray(Image.open(io.BytesIO(frame["updates"]["_data"])).convert("RGB"), dtype=np.int16)
        assert picture.shape == (240, 320, 3)
        r, g, b = picture[..., 0], picture[..., 1], picture[..., 2]
        assert np.mean((g > r + 30) & (g > b + 30)) > 0.05, "the robot's camera should see green carpet"
    finally:
        probe.close()
