"""The lab's 3D viewer: a viser server that shows the field, the robot, its cameras and the hierarchy's state.

The viewer only pushes state to viser handles; it never decides. The Lab calls `update(snapshot)` for every
worker snapshot and `set_structure` when the hierarchy grows. A pacing thread pushes the newest snapshot at most
30 times a second (scene) and 10 times a second (HTML panels), inside a short `atomic()` block, so a fast worker
cannot flood the websocket and a slow browser never sees half a frame.
"""

from __future__ import annotations

import logging
import threading
import time
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import viser

from server.camera_feed import CameraFeed
from server.viewer_panels import Command, CommandHandler, ViewerPanels
from server.viewer_scene import SceneBuilder

log = logging.getLogger(__name__)

SCENE_HZ = 30.0
PANEL_HZ = 10.0


class Viewer:
    """A viser server bound to `host` (127.0.0.1 by default); `port` is the port actually bound."""

    def __init__(self, host: str = "127.0.0.1", port: int = 8080, *, camera: bool = True) -> None:
        # host is explicit: viser's own default is 0.0.0.0, and the lab binds only loopback unless told.
        self._server = viser.ViserServer(host=host, port=port, verbose=False)
        self._configure_look()
        self._handlers: list[CommandHandler] = []
        self._panels = ViewerPanels(self._server.gui, self._dispatch)
        self._builder = SceneBuilder(self._server.scene)
        self._lock = threading.Lock()
        self._snapshot: Mapping[str, Any] | None = None
        self._snapshot_version = 0
        self._structure: Mapping[str, Any] | None = None
        self._structure_version = 0
        self._wake = threading.Event()
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._push_loop, name="viewer-push", daemon=True)
        self._thread.start()
        self._feed: CameraFeed | None = None
        if camera:
            self._feed = CameraFeed(self.set_image, self.has_clients, on_scene=self.set_scene)
            self._feed.start()

    def _configure_look(self) -> None:
        # The default environment map froze a software-rendered browser for ~9 s (FACTS); an ambient plus one
        # directional light gives readable shading at no cost. The share button would contact an outside host.
        scene, gui = self._server.scene, self._server.gui
        scene.configure_environment_map(None)
        scene.configure_default_lights(enabled=False, cast_shadow=False)
        scene.add_light_ambient("/lights/ambient", intensity=1.6)
        scene.add_light_directional("/lights/sun", intensity=1.8, position=(1.0, -2.0, 6.0), cast_shadow=False)
        gui.configure_theme(show_share_button=False, show_logo=False, control_width="large", brand_color=(22, 128, 61))
        # A soft sky gradient instead of blank white, so the white walls and lines stand out.
        sky = np.linspace((214, 228, 240), (246, 248, 250), 64).astype(np.uint8)[:, None, :].repeat(4, axis=1)
        scene.set_background_image(sky, format="png")
        # Docked, the panel takes its own strip and the field stays whole in the canvas beside it.
        gui.main_panel.dock_right()
        gui.main_panel.set_width(360)
        camera = self._server.initial_camera
        camera.position = (-5.6, -0.8, 4.4)
        camera.look_at = (0.3, 0.0, 0.0)
        camera.up = (0.0, 0.0, 1.0)

    @property
    def port(self) -> int:
        """The port viser actually bound (a busy port is silently replaced by the next free one)."""
        return self._server.get_port()

    @property
    def server(self) -> viser.ViserServer:
        """The underlying viser server, for tests and for per-client additions."""
        return self._server

    def has_clients(self) -> bool:
        """True while at least one browser is connected."""
        return len(self._server.get_clients()) > 0

    def set_scene(self, scene: Sequence[Mapping[str, Any]]) -> None:
        """Draw the field and bodies from the world's static scene description, replacing any earlier one."""
        with self._lock:
            self._builder.build(scene)
            self._snapshot_version += 1  # re-place the new body frames from the latest poses
        self._wake.set()

    def set_structure(self, structure: Mapping[str, Any]) -> None:
        """Adopt a new hierarchy structure (levels, layers, modules, edges) for the bars and the graph."""
        with self._lock:
            self._structure = structure
            self._structure_version += 1
        self._wake.set()

    def update(self, snapshot: Mapping[str, Any]) -> None:
        """Take the newest worker snapshot; the pacing thread pushes it. Cheap, so the Lab's reader never waits."""
        with self._lock:
            self._snapshot = snapshot
            self._snapshot_version += 1
            if "structure" in snapshot and snapshot["structure"] is not self._structure:
                self._structure = snapshot["structure"]
                self._structure_version += 1
        if self._feed is not None:
            if snapshot.get("scenario"):
                self._feed.set_scenario(str(snapshot["scenario"]))
            if snapshot.get("poses"):
                self._feed.set_poses(snapshot["poses"], snapshot.get("observation"))
        self._wake.set()

    def set_image(self, name: str, img: np.ndarray) -> None:
        """Show a camera image (uint8 H×W×3); `name` is the camera, "perspective" or "omni"."""
        if not self._panels.show_image(name, img):
            log.debug("viewer: no panel for camera %r", name)

    def on_command(self, callback: CommandHandler) -> None:
        """Call `callback(("learning", "start"|"pause"|"resume"))` or `(("task", name))` when a button is pressed."""
        self._handlers.append(callback)

    def _dispatch(self, command: Command) -> None:
        if not self._handlers:
            raise RuntimeError("no lab is attached to this viewer")
        for handler in self._handlers:
            handler(command)

    def stop(self) -> None:
        """Stop the camera feed and the pacing thread, then viser (our threads first, as viser's stop is quick)."""
        if self._feed is not None:
            self._feed.stop()
        self._stop.set()
        self._wake.set()
        self._thread.join(timeout=5.0)
        self._server.stop()

    def _push_loop(self) -> None:
        pushed_scene = pushed_panels = -1
        pushed_structure = -1
        last_panels = 0.0
        while not self._stop.is_set():
            self._wake.wait(timeout=0.5)
            self._wake.clear()
            if self._stop.is_set():
                return
            start = time.monotonic()
            try:
                with self._lock:
                    snapshot, version = self._snapshot, self._snapshot_version
                    structure, structure_version = self._structure, self._structure_version
                    if snapshot is not None and version != pushed_scene and snapshot.get("poses"):
                        with self._server.atomic():  # only pose assignments inside: keep atomic() short
                            self._builder.move(snapshot["poses"])
                    pushed_scene = version
                due = start - last_panels >= 1.0 / PANEL_HZ
                if due and (version != pushed_panels or structure_version != pushed_structure):
                    self._push_panels(snapshot, structure)
                    pushed_panels, pushed_structure, last_panels = version, structure_version, start
                elif version != pushed_panels or structure_version != pushed_structure:
                    self._wake.set()  # panels still owe this snapshot; come back when they are due
            except Exception:  # one malformed snapshot must not stop the view for good
                log.exception("viewer: push failed")
            time.sleep(max(0.0, 1.0 / SCENE_HZ - (time.monotonic() - start)))

    def _push_panels(self, snapshot: Mapping[str, Any] | None, structure: Mapping[str, Any] | None) -> None:
        snapshot = snapshot or {}
        if snapshot.get("tasks") is not None:
            self._panels.show_tasks(snapshot["tasks"])
        self._panels.show_progress(str(snapshot.get("phase", "idle")), snapshot.get("learning") or {})
        self._panels.show_hierarchy(structure, snapshot.get("activations"))
