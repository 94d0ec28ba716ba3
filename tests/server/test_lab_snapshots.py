"""What the Lab hands its listeners (the viewer): the worker's snapshots, with the loaded scenario's task titles."""

from __future__ import annotations

import threading
from typing import Any

from server.config import Settings
from server.lab import Lab


def test_snapshots_carry_the_scenario_tasks_by_title() -> None:
    lab = Lab(Settings(autolearn=False, learning_scale=0.02))
    got: list[dict[str, Any]] = []
    arrived = threading.Event()

    def listener(snapshot: dict[str, Any]) -> None:
        got.append(snapshot)
        arrived.set()

    lab.add_snapshot_listener(listener)
    lab.start()
    try:
        assert arrived.wait(60.0), "no snapshot from the worker"
    finally:
        lab.stop()
    assert got[0]["scenario"] == "navigation"
    assert got[0]["tasks"] == {"reach_goal_front": "Reach the goal"}
    assert lab.snapshot() is not None and lab.snapshot()["tasks"] == got[0]["tasks"]
