"""Render the robot's two camera images in the server process, for the viewer only.

The worker never renders: rendering inside the learning loop would cost it throughput (DESIGN §2, §6). Instead
this thread keeps its own pybullet client built by `scenarios.make_env`, copies the body poses of the latest
snapshot into it and renders the perspective and the omni image with TinyRenderer at 10 Hz, and only while a
viewer client is connected. Over each picture go the bottom layer's state grid on that camera's variables and
the centroids its logical sensor reports (`camera_overlay`).
"""

from __future__ import annotations

import logging
import threading
import time
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np

from server.camera_overlay import centroids, draw_overlay

log = logging.getLogger(__name__)

ImageSink = Callable[[str, np.ndarray], None]
SceneSink = Callable[[list[dict[str, Any]]], None]
DEFAULT_BINS = 9  # the paper's 9x9 grid of image centroids (S3)
CAMERAS = {"perspective": "persp", "omni": "omni"}
"""The images the feed renders (each by `SoccerEnv.render_<image>`), to the tag their variables carry
(`goal_persp_x`, `goal_omni_x`)."""


def grid_bins(scenario: str) -> dict[str, int | None]:
    """Grid cells per axis of the scenario's bottom-layer space over each camera's image; None where it has none."""
    import scenarios

    try:
        spaces = scenarios.load_scenario(scenario).bottom.spaces
    except Exception:  # the pictures are still worth showing with the paper's grid
        log.exception("camera feed: cannot read the grid of scenario %r", scenario)
        return dict.fromkeys(CAMERAS, DEFAULT_BINS)
    return {
        image: next((int(s.bins) for s in spaces if any(v.endswith(f"_{tag}_x") for v in s.variables)), None)
        for image, tag in CAMERAS.items()
    }


class CameraFeed:
    """A background thread that mirrors poses into its own world and renders both cameras."""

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
        self._bins: dict[str, int | None] = dict.fromkeys(CAMERAS, DEFAULT_BINS)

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
        next_at = time.monotonic() + self._period_s
        # Wait out only what is left of the period, so two renders do not stretch it (10 Hz means 10 Hz), but
        # always a little, so that on an overloaded machine the feed still hands the core back between frames.
        while not self._stop.wait(max(next_at - time.monotonic(), 0.1 * self._period_s)):
            next_at = time.monotonic() + self._period_s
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
                self._env.unwrapped.world.set_body_poses(poses)
                rendered_version = version
            except Exception:  # a bad frame must not end the feed for the rest of the session
                log.exception("camera feed: rendering failed")
                continue
            for image in CAMERAS:
                self._render(image, observation)

    def _render(self, image: str, observation: Mapping[str, Any]) -> None:
        """Render one camera at the mirrored poses, draw the learner's view on it and hand it to the sink."""
        try:
            picture = np.asarray(getattr(self._env.unwrapped, f"render_{image}")(), dtype=np.uint8)
            marks = centroids(observation, CAMERAS[image])
            self._sink(image, draw_overlay(picture, self._bins[image], marks))
        except Exception:  # one camera's bad frame must not cost the other camera's, nor end the feed
            log.exception("camera feed: rendering the %s image failed", image)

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
        self._bins = grid_bins(scenario)
        if self._on_scene is not None:
            self._on_scene(env.unwrapped.world.scene())

    def _close_env(self) -> None:
        if self._env is not None:
            self._env.close()
        self._env, self._env_scenario = None, None
