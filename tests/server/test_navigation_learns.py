"""The S3 experiment end to end at its full learning budget, through the real server and REST (slow).

This is issue #2's acceptance as a test: the full learning stage builds at least three levels with a single top
module, and the robot, started far from the goal and facing away, reaches the front of the goal in at least 80%
of 20 seeded episodes. Success is judged on the world state by the scenario's task.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from .conftest import start_server, stop_server, wait_for

pytestmark = pytest.mark.slow


def test_full_learning_stage_then_reach_goal_front(tmp_path: Path) -> None:
    lab = start_server("--learning-scale", "1.0", "--seed", "0", tmp_path=tmp_path)
    try:
        status = lab.wait_phase("ready", timeout=200.0)
        assert status["learning"]["steps_done"] >= 150_000

        levels = lab.get("/api/hierarchy").json()["levels"]
        counts = [sum(len(layer["modules"]) for layer in level["layers"]) for level in levels]
        assert len(counts) >= 3 and counts[-1] == 1, counts
        assert counts == sorted(counts, reverse=True), counts

        run = lab.post("/api/tasks", json={"task": "reach_goal_front", "episodes": 20, "seed": 7})
        assert run.status_code == 202, run.text
        task_id = run.json()["id"]
        done = wait_for(
            lambda: (r := lab.get(f"/api/tasks/{task_id}").json())["status"] in ("done", "failed") and r,
            300.0,
            "the task run to finish",
            period=1.0,
        )
        assert done["status"] == "done", done["error"]
        assert len(done["episodes"]) == 20
        assert done["success_rate"] >= 0.8, done["episodes"]
    finally:
        lab.client.close()
        stop_server(lab.process)
