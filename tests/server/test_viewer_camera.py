"""The camera pictures: the grid and centroid overlay, and the feed that renders both cameras while someone watches."""

from __future__ import annotations

import io
import logging
import math
import threading
import time
from collections.abc import Iterator
from typing import Any

import numpy as np
import pytest
from PIL import Image

from server.camera_feed import CameraFeed
from server.camera_overlay import GRID_ALPHA, MARK_RGB, centroids, draw_overlay
from server.viewer import Viewer
from tests.server.test_viewer import Message, ViserProbe


def test_centroids_keep_only_the_objects_this_camera_sees() -> None:
    observation = {"goal_persp_x": 0.25, "goal_persp_y": 0.75, "ball_persp_x": None, "ball_persp_y": None}
    observation |= {"goal_omni_x": 0.5, "goal_omni_y": 0.125, "opp_persp_x": float("nan"), "opp_persp_y": 0.1}
    observation |= {"ball_omni_x": float("nan"), "ball_omni_y": float("nan"), "own_goal_omni_x": 0.75}
    observation |= {"own_goal_omni_y": 0.0, "goal_dist": 1.5, "goal_bearing": 0.3}
    assert centroids(observation, "persp") == [("goal", 0.25, 0.75)]
    assert centroids(observation, "omni") == [("goal", 0.5, 0.125), ("own_goal", 0.75, 0.0)]
    assert centroids(observation, "wide") == []


def test_overlay_draws_the_grid_and_marks_the_centroid() -> None:
    image = np.zeros((90, 90, 3), dtype=np.uint8)
    out = draw_overlay(image, 9, [("goal", 0.5, 0.5)])
    assert image.max() == 0, "the input must not be drawn on"
    # Eight grid lines each way, every 10 pixels, blended (not opaque) so the picture stays readable.
    assert 60 < out[5, 10, 0] < 255 and out[5, 11, 0] == 0
    assert 60 < out[20, 5, 0] < 255 and out[21, 5, 0] == 0
    assert tuple(out[44, 44]) == MARK_RGB and tuple(out[44, 40]) == MARK_RGB and tuple(out[40, 44]) == MARK_RGB


def test_overlay_marks_the_omni_centroid_at_its_pixel_over_a_square_grid() -> None:
    # The omni image is 240 x 240; its centroid (0.25, 0.75) is pixel (column 60, row 179) of 0..239.
    out = draw_overlay(np.zeros((240, 240, 3), dtype=np.uint8), 9, [("goal", 0.25, 0.75)])
    assert tuple(out[179, 60]) == MARK_RGB and tuple(out[180, 61]) == MARK_RGB
    assert tuple(out[179, 54]) == MARK_RGB and tuple(out[173, 60]) == MARK_RGB  # the cross's arms: 6 pixels
    assert tuple(out[179, 53]) != MARK_RGB and tuple(out[172, 60]) != MARK_RGB
    assert not np.any(np.all(out == MARK_RGB, axis=-1)[:, 100:]), "no mark away from the centroid"
    # The grid is square, not polar: lines at round(240 i / 9) = 27, 53, ... in both directions.
    gray = int(GRID_ALPHA * 255)
    assert out[5, 27, 0] == gray and out[5, 26, 0] == 0 and out[5, 28, 0] == 0
    assert out[213, 5, 0] == gray and out[212, 5, 0] == 0


def test_overlay_without_a_grid_draws_only_the_marks() -> None:
    out = draw_overlay(np.zeros((240, 240, 3), dtype=np.uint8), None, [("ball", 0.5, 0.5)])
    marked = np.all(out == MARK_RGB, axis=-1)
    assert marked[120, 120] and marked.sum() == 2 * 2 * 13 - 4  # two 2-pixel-thick arms of 13, sharing 4
    assert out[~marked].max() == 0


def _blue_goal(r: np.ndarray, g: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Pixels of the blue goal (the colour test of tests/scenarios/test_render_agreement.py)."""
    return (b > 60) & (b > 2 * r + 20) & (b > g + 30)


def _facing_away_from_the_goal() -> tuple[dict[str, Any], dict[str, float | None]]:
    """Body poses and the observation (as the worker publishes it) of the robot with the blue goal behind it."""
    import scenarios

    env = scenarios.make_env("navigation")
    try:
        env.reset(seed=3)
        world = env.unwrapped
        world.set_robot_pose(0.5, 0.6, math.pi)
        named = world.named(world.observation_at(0.5, 0.6, math.pi))
        return world.world.body_poses(), {k: (None if v != v else float(v)) for k, v in named.items()}
    finally:
        env.close()


class _Frames:
    """The images a CameraFeed hands its sink, by camera."""

    def __init__(self) -> None:
        self.images: dict[str, list[np.ndarray]] = {}
        self._cond = threading.Condition()

    def __call__(self, name: str, image: np.ndarray) -> None:
        with self._cond:
            self.images.setdefault(name, []).append(image)
            self._cond.notify_all()

    def wait(self, name: str, count: int, timeout: float = 30.0) -> np.ndarray:
        with self._cond:
            if not self._cond.wait_for(lambda: len(self.images.get(name, [])) >= count, timeout):
                raise AssertionError(f"the feed sent {len(self.images.get(name, []))} {name} images, not {count}")
            return self.images[name][count - 1]


def test_feed_renders_the_omni_image_with_the_sensed_goal_marked() -> None:
    poses, observation = _facing_away_from_the_goal()
    assert observation["goal_persp_x"] is None, "the goal is behind the robot: only the omni camera sees it"
    gx, gy = observation["goal_omni_x"], observation["goal_omni_y"]
    assert gx is not None and gy is not None and gy > 0.6, "behind the robot is down in the omni image"
    frames = _Frames()
    feed = CameraFeed(frames, lambda: True, period_s=0.05)
    feed.start()
    try:
        feed.set_scenario("navigation")
        feed.set_poses(poses, observation)
        omni = frames.wait("omni", 1)
        frames.wait("perspective", 1)
    finally:
        feed.stop()
    assert omni.shape == (240, 240, 3) and omni.dtype == np.uint8
    assert omni[:4, :4].max() == 0, "outside the mirror the omni image is black"
    r, g, b = (omni[..., i].astype(np.int16) for i in range(3))
    inside = np.hypot(*np.meshgrid(np.arange(240) - 119.5, np.arange(240) - 119.5)) < 100
    assert np.mean(((g > r + 30) & (g > b + 30))[inside]) > 0.2, "the omni camera should see green carpet"
    # The cross sits on the sensed centroid, and the blue goal in the picture is around it (within a 9x9 cell).
    col, row = round(gx * 239), round(gy * 239)
    assert tuple(omni[row, col]) == MARK_RGB and tuple(omni[row - 6, col]) == MARK_RGB
    rows, cols = np.nonzero(_blue_goal(r, g, b))
    assert rows.size > 20, "the blue goal should show in the omni image"
    assert abs(rows.mean() - row) < 240 / 9 and abs(cols.mean() - col) < 240 / 9
    # navigation's bottom layer has a 9x9 grid over the omni variables: its first column line is at x = 27.
    gray = int(GRID_ALPHA * 255)
    assert tuple(omni[1, 27]) == (gray,) * 3 and omni[1, 26].max() == 0


def test_a_failing_omni_render_costs_neither_the_perspective_image_nor_the_feed(
    monkeypatch: pytest.MonkeyPatch, caplog: pytest.LogCaptureFixture
) -> None:
    from scenarios.env import SoccerEnv

    def broken(self: SoccerEnv) -> np.ndarray:
        raise RuntimeError("omni renderer broke")

    monkeypatch.setattr(SoccerEnv, "render_omni", broken)
    poses, observation = _facing_away_from_the_goal()
    frames = _Frames()
    feed = CameraFeed(frames, lambda: True, period_s=0.05)
    feed.start()
    try:
        with caplog.at_level(logging.ERROR, logger="server.camera_feed"):
            feed.set_scenario("navigation")
            feed.set_poses(poses, observation)
            frames.wait("perspective", 1)
            time.sleep(0.2)  # the feed renders only new poses: give it the next ones
            feed.set_poses(dict(poses), observation)
            frames.wait("perspective", 2)
    finally:
        feed.stop()
    assert "omni" not in frames.images
    assert "camera feed: rendering the omni image failed" in caplog.text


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
        folders = {m["uuid"]: m["props"]["label"] for m in probe.messages if m["type"] == "GuiFolderMessage"}
        images = {folders[m["container_uuid"]]: m["uuid"] for m in probe.messages if m["type"] == "GuiImageMessage"}
        assert set(images) == {"Robot's perspective camera", "Robot's omni camera"}
        # viser sends the placeholder picture as an update too; only frames after the snapshot count.
        since = len(probe.messages)
        viewer.update({"scenario": "navigation", "phase": "learning", "poses": poses, "observation": {}})
        # The viewer learns the field from the scenario name alone: the feed's own world describes it.
        probe.wait_for(lambda m: m["type"] == "BoxMessage" and m["name"] == "/field/carpet", "the carpet", 20.0)

        def picture(folder: str) -> np.ndarray:
            def is_frame(m: Message) -> bool:
                return m["type"] == "GuiUpdateMessage" and m["uuid"] == images[folder] and "_data" in m["updates"]

            frame = probe.wait_for(is_frame, f"a frame of {folder}", 20.0, since=since)
            return np.asarray(Image.open(io.BytesIO(frame["updates"]["_data"])).convert("RGB"), dtype=np.int16)

        for folder, shape in (("Robot's perspective camera", (240, 320, 3)), ("Robot's omni camera", (240, 240, 3))):
            image = picture(folder)
            assert image.shape == shape, folder
            r, g, b = image[..., 0], image[..., 1], image[..., 2]
            assert np.mean((g > r + 30) & (g > b + 30)) > 0.05, f"{folder} should see green carpet"
    finally:
        probe.close()
