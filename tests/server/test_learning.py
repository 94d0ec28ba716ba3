"""Driving the learning stage over REST: start, pause, step, and tasks refused until learning is complete."""

from __future__ import annotations

from tests.server.conftest import LabServer, wait_for
from tests.server.test_api import assert_refused


def test_idle_until_started_and_tasks_refused_meanwhile(fresh_server: LabServer) -> None:
    status = wait_for(lambda: (s := fresh_server.lab())["learning"]["steps_total"] > 0 and s, 60.0, "first snapshot")
    assert status["phase"] == "idle"
    assert status["learning"]["steps_done"] == 0
    task = fresh_server.task_names()[0]
    assert_refused(fresh_server.post("/api/tasks", json={"task": task}), 409, "task", "'ready'")


def test_start_pause_step_resume(fresh_server: LabServer) -> None:
    lab = fresh_server
    wait_for(lambda: lab.lab()["learning"]["steps_total"] > 0, 60.0, "first snapshot")
    assert lab.post("/api/lab/learning", json={"command": "start"}).status_code == 202
    wait_for(lambda: lab.lab()["learning"]["steps_done"] > 0, 30.0, "learning to take steps")

    assert lab.post("/api/lab/learning", json={"command": "pause"}).status_code == 202
    paused = lab.wait_phase("paused", timeout=10.0)
    wait_for(lambda: lab.lab()["learning"]["steps_per_s"] == 0.0, 10.0, "the rate to fall to 0 while paused")
    assert lab.lab()["learning"]["steps_done"] == paused["learning"]["steps_done"]  # paused means no steps

    before = paused["learning"]["steps_done"]
    assert lab.post("/api/lab/learning", json={"command": "step", "steps": 50}).status_code == 202
    stepped = wait_for(
        lambda: (s := lab.lab())["phase"] == "paused" and s["learning"]["steps_done"] != before and s,
        10.0,
        "the step command to finish",
    )
    assert stepped["learning"]["steps_done"] == before + 50

    assert lab.post("/api/lab/learning", json={"command": "resume"}).status_code == 202
    wait_for(lambda: lab.lab()["learning"]["steps_done"] > before + 50, 30.0, "learning to resume")
