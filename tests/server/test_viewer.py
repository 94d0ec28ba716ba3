"""The viewer seen through viser's own websocket, with no browser (FACTS, "Testing a viser UI").

A probe connects like the viser client does: it offers the `viser-v<version>` subprotocol, sends a first
ViewerCameraMessage (the server counts a client only after that) and decodes server frames with the same
zstandard and msgspec modules viser uses.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Iterator
from typing import Any

import msgspec.msgpack
import pytest
import viser
import websockets.sync.client
import zstandard

from server.poses import xyzw_to_wxyz
from server.viewer import Viewer

Message = dict[str, Any]


class ViserProbe:
    """A minimal viser client: collects every message the server sends."""

    def __init__(self, port: int) -> None:
        self._ws = websockets.sync.client.connect(
            f"ws://127.0.0.1:{port}", subprotocols=[f"viser-v{viser.__version__}"], max_size=None
        )
        self._zstd = zstandard.ZstdDecompressor()
        self.messages: list[Message] = []
        camera = {
            "type": "ViewerCameraMessage",
            "wxyz": (1.0, 0.0, 0.0, 0.0),
            "position": (0.0, -4.0, 4.0),
            "fov": 1.0,
            "near": 0.01,
            "far": 100.0,
            "image_height": 480,
            "image_width": 640,
            "look_at": (0.0, 0.0, 0.0),
            "up_direction": (0.0, 0.0, 1.0),
        }
        self._ws.send(msgspec.msgpack.encode(camera))
        self.wait_for(lambda m: m["type"] == "ReplayDoneMessage", what="the end of the initial replay")

    def _decode(self, frame: bytes) -> list[Message]:
        raw_len = int.from_bytes(frame[0:8], "little")
        compressed_len = int.from_bytes(frame[8:16], "little")
        inner = self._zstd.decompress(frame[16 : 16 + compressed_len], max_output_size=raw_len)
        return list(msgspec.msgpack.decode(inner)["messages"])

    def wait_for(
        self, predicate: Callable[[Message], bool], what: str, timeout: float = 10.0, since: int = 0
    ) -> Message:
        """Read frames until a message satisfies `predicate`; messages seen already count from index `since`."""
        for message in self.messages[since:]:
            if predicate(message):
                return message
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            try:
                frame = self._ws.recv(timeout=max(0.01, deadline - time.monotonic()))
            except TimeoutError:
                break
            assert isinstance(frame, bytes)
            # Keep the whole frame before matching: a later message of the same frame may be waited for next.
            batch = self._decode(frame)
            self.messages.extend(batch)
            for message in batch:
                if predicate(message):
                    return message
        raise AssertionError(f"viser never sent {what} within {timeout} s")

    def send(self, message: Message) -> None:
        """Send one client message, encoded as viser's client does (plain msgpack)."""
        self._ws.send(msgspec.msgpack.encode(message))

    def close(self) -> None:
        """Close the websocket."""
        self._ws.close()


def _navigation_scene() -> list[dict[str, Any]]:
    import scenarios

    env = scenarios.make_env("navigation")
    try:
        env.reset(seed=0)
        return env.unwrapped.world.scene()
    finally:
        env.close()


# A two-level hierarchy in the contract's structure schema: the smallest input that exercises grouping by
# layer, edges and the active chain.
STRUCTURE = {
    "levels": [
        {
            "level": 1,
            "name": "bottom",
            "layers": [
                {
                    "id": "L1",
                    "level": 1,
                    "state_space": "Union(goal persp 9x9, goal omni 9x9)",
                    "n_states": 162,
                    "action_space": "wheels (9)",
                    "modules": [
                        {"id": f"L1.m{i}", "name": f"m{i}", "layer": "L1", "goal": f"cell {i}", "n_states": 162}
                        for i in range(3)
                    ],
                }
            ],
        },
        {
            "level": 2,
            "name": "top",
            "layers": [
                {
                    "id": "L2",
                    "level": 2,
                    "state_space": "winner(L1)",
                    "n_states": 3,
                    "action_space": "L1 modules (3)",
                    "modules": [{"id": "L2.m0", "name": "m0", "layer": "L2", "goal": "task", "n_states": 3}],
                }
            ],
        },
    ],
    "edges": [{"from": "L2.m0", "to": f"L1.m{i}"} for i in range(3)],
    "growth_log": [],
}


@pytest.fixture
def viewer() -> Iterator[Viewer]:
    v = Viewer(host="127.0.0.1", port=0, camera=False)
    try:
        yield v
    finally:
        v.stop()


@pytest.fixture
def probe(viewer: Viewer) -> Iterator[ViserProbe]:
    p = ViserProbe(viewer.port)
    try:
        yield p
    finally:
        p.close()


def test_xyzw_to_wxyz_moves_w_first() -> None:
    assert xyzw_to_wxyz((0.0, 0.0, 0.0, 1.0)) == (1.0, 0.0, 0.0, 0.0)
    s, c = math.sin(math.pi / 4), math.cos(math.pi / 4)  # 90 degrees about +z
    assert xyzw_to_wxyz((0.0, 0.0, s, c)) == pytest.approx((c, 0.0, 0.0, s))
    assert xyzw_to_wxyz((0.1, -0.2, 0.3, 0.9)) == pytest.approx(
        tuple(v / math.sqrt(0.95) for v in (0.9, 0.1, -0.2, 0.3))
    )


def test_xyzw_to_wxyz_normalises_and_rejects_non_rotations() -> None:
    assert xyzw_to_wxyz((0.0, 0.0, 0.0, 2.0)) == (1.0, 0.0, 0.0, 0.0)
    with pytest.raises(ValueError, match="4 components, got 3"):
        xyzw_to_wxyz((0.0, 0.0, 1.0))
    with pytest.raises(ValueError, match="zero quaternion"):
        xyzw_to_wxyz((0.0, 0.0, 0.0, 0.0))


def test_viewer_binds_loopback_and_reports_its_port(viewer: Viewer) -> None:
    assert viewer.port > 0
    assert viewer.server.get_host() == "127.0.0.1"


def test_scene_holds_field_goal_and_robot(viewer: Viewer, probe: ViserProbe) -> None:
    viewer.set_scene(_navigation_scene())
    shapes = ("BoxMessage", "CylinderMessage", "IcosphereMessage")
    probe.wait_for(lambda m: m["type"] in shapes and m["name"].startswith("/bodies/robot/"), "a robot part")
    probe.wait_for(lambda m: m["type"] in shapes and "goal" in m["name"], "a goal node")
    boxes = [m for m in probe.messages if m["type"] == "BoxMessage" and m["name"].startswith("/field/")]
    assert boxes, "no field boxes were drawn"
    # The carpet is the largest field box, and it is green.
    carpet = max(boxes, key=lambda m: m["props"]["dimensions"][0] * m["props"]["dimensions"][1])
    r, g, b = carpet["props"]["color"]
    assert g > r and g > b, f"largest field box {carpet['name']} is not green: {(r, g, b)}"
    assert carpet["props"]["dimensions"][0] >= 4.0


def test_poses_move_the_body_frame_in_wxyz(viewer: Viewer, probe: ViserProbe) -> None:
    viewer.set_scene(_navigation_scene())
    s, c = math.sin(0.25), math.cos(0.25)  # heading 0.5 rad
    viewer.update({"phase": "learning", "poses": {"robot": ((1.25, -0.5, 0.0), (0.0, 0.0, s, c))}})
    position = probe.wait_for(
        lambda m: m["type"] == "SetPositionMessage" and m["name"] == "/bodies/robot", "the robot's position"
    )
    assert position["position"] == pytest.approx((1.25, -0.5, 0.0))
    orientation = probe.wait_for(
        lambda m: m["type"] == "SetOrientationMessage" and m["name"] == "/bodies/robot", "the robot's orientation"
    )
    assert orientation["wxyz"] == pytest.approx((c, 0.0, 0.0, s))


def test_activation_widgets_show_every_module(viewer: Viewer, probe: ViserProbe) -> None:
    html_created = [m for m in probe.messages if m["type"] == "GuiHtmlMessage"]
    assert any("mlrl-bars" in m["props"]["content"] for m in html_created), "no activation bars widget"
    viewer.set_structure(STRUCTURE)
    viewer.update(
        {
            "phase": "running_task",
            "learning": {"steps_done": 50, "steps_total": 100, "steps_per_s": 1234.0, "level": 2},
            "activations": {"g": {"L1.m0": 0.9, "L1.m1": 0.2, "L1.m2": 0.0, "L2.m0": 0.5}, "chain": ["L2.m0", "L1.m0"]},
        }
    )

    def content(m: Message) -> str:
        return str(m.get("updates", {}).get("content", "")) if m["type"] == "GuiUpdateMessage" else ""

    bars = probe.wait_for(lambda m: "mlrl-bars" in content(m) and 'data-module="L1.m2"' in content(m), "bars")
    for module_id in ("L1.m0", "L1.m1", "L1.m2", "L2.m0"):
        assert f'data-module="{module_id}"' in content(bars)
    graph = probe.wait_for(lambda m: "mlrl-graph" in content(m), "the layer graph")
    assert "L2.m0" in content(graph) and "Active chain" in content(graph)
    progress = probe.wait_for(lambda m: 'data-phase="running_task"' in content(m), "the progress line")
    assert "1,234" in content(progress) and "50" in content(progress)


def test_buttons_send_commands(viewer: Viewer, probe: ViserProbe) -> None:
    received: list[tuple[str, str]] = []
    viewer.on_command(received.append)
    viewer.update({"scenario": "navigation", "tasks": {"reach_goal_front": "Reach the goal"}, "phase": "idle"})
    probe.wait_for(
        lambda m: m["type"] == "GuiUpdateMessage" and "Reach the goal" in str(m.get("updates", {}).get("options")),
        "the scenario's tasks in the dropdown",
    )
    buttons = {m["props"]["label"]: m["uuid"] for m in probe.messages if m["type"] == "GuiButtonMessage"}
    assert set(buttons) >= {"Start learning", "Run the task"}
    probe.send({"type": "GuiUpdateMessage", "uuid": buttons["Run the task"], "updates": {"value": True}})
    probe.send({"type": "GuiUpdateMessage", "uuid": buttons["Start learning"], "updates": {"value": True}})
    deadline = time.monotonic() + 5.0
    while len(received) < 2 and time.monotonic() < deadline:
        time.sleep(0.02)
    assert sorted(received) == [("learning", "start"), ("task", "reach_goal_front")]
