"""Render the robot's perspective camera in the server process, for the viewer only.

The worker never renders: rendering inside the learning loop would cost it throughput (DESIGN §2, §6). Instead
this thread keeps its own pybullet client built by `scenarios.make_env`, copies the body poses of the latest
snapshot into it and renders with TinyRenderer at 10 Hz, and only while a viewer client is connected. The
bottom layer's state grid and the sensed centroids are drawn over the picture (`camera_overlay`).
"""

from __future__ import annotations

import logging
import threading
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np

from server.camera_overlay import draw_overlay, persp_centroids

log = logging.getLogger(__name__)

ImageSink = Callable[[str, np.ndarray], None]
SceneSink = Callable[[list[dict[str, Any]]], None]
DEFAULT_BINS = 9  # the paper's 9x9 grid of image centroids (S3)


def _persp_bins(scenario: str) -> int:
    """Grid cells per axis of the scenario's bottom-layer space over the perspective image."""
    import scenarios

    try:
        for space in scenarios.load_scenario(scenario).bottom.spaces:
            if any(v.endswith("_persp_x") for v in space.variables):
                return int(space.bins)
    except Exception:  # the picture is still worth showing with the paper's grid
        log.exception("camera feed: cannot read the grid of scenario %r", scenario)
    return DEFAULT_BINS


class CameraFeed:
    """A background thread that mirrors poses into its own world and renders the perspective camera."""

    def __init__(
        self,
        sink: ImageSink,
        wanted: Callable[[], bool],
        on_scene: SceneSink | None = None,
        period_s: float = 0.1,
    ) -> None:
        self._sink = sink
        self._wanted = wanted
        self._on_scene = on_scene
        self._period_s = period_s
        self._lock = threading.Lock()
        self._scenario: str | None = None
        self._poses: Mapping[str, Any] | None = None
        self._observation: Mapping[str, Any] = {}
        self._poses_version = 0
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name="camera-feed", daemon=True)
        self._env: Any = None
        self._env_scenario: str | None = None
        self._failed_scenario: str | None = None
        self._bins = DEFAULT_BINS

    def start(self) -> None:
        """Start the render thread."""
        self._thread.start()

    def stop(self) -> None:
        """Stop the thread and close its pybullet client."""
        self._stop.set()
        if self._thread.is_alive():
            self._thread.join(timeout=5.0)
        self._close_env()

    def set_scenario(self, name: str) -> None:
        """Mirror the world of scenario `name`; the thread rebuilds its client when this changes."""
        with self._lock:
            self._scenario = name

    def set_poses(self, poses: Mapping[str, Any], observation: Mapping[str, Any] | None = None) -> None:
        """Keep the latest body poses and the observation read there; only the newest is ever rendered."""
        with self._lock:
            self._poses = poses
            self._observation = observation or {}
            self._poses_version += 1

    def _run(self) -> None:
        rendered_version = -1
        while not self._stop.wait(self._period_s):
            with self._lock:
                scenario, poses, version = self._scenario, self._poses, self._poses_version
                observation = self._observation
            try:
                if scenario is not None and scenario != self._env_scenario and scenario != self._failed_scenario:
                    self._load(scenario)
                    rendered_version = -1
                # Re-render only for new poses: a paused lab then costs nothing, and viser replays the last
                # frame to clients that join later.
                if self._env is None or poses is None or version == rendered_version or not self._wanted():
                    continue
                world = self._env.unwrapped.world
                world.set_body_poses(poses)
                image = np.asarray(self._env.unwrapped.render_perspective(), dtype=np.uint8)
                self._sink("perspective", draw_overlay(image, self._bins, persp_centroids(observation)))
                rendered_version = version
            except Exception:  # a bad frame must not end the feed for the rest of the session
                log.exception("camera feed: rendering failed")

    def _load(self, scenario: str) -> None:
        # Imported here so the viewer can start (and be tested) before any world is built.
        import scenarios

        self._close_env()
        try:
            env = scenarios.make_env(scenario)
            env.reset(seed=0)
        except Exception:
            self._failed_scenario = scenario
            log.exception("camera feed: cannot build scenario %r", scenario)
            return
        self._env, self._env_scenario = env, scenario
        self._bins = _persp_bins(scenario)
        if self._on_scene is not None:
            self._on_scene(env.unwrapped.world.scene())

    def _close_env(self) -> None:
        if self._env is not None:
            self._env.close()
        self._env, self._env_scenario = None, None
