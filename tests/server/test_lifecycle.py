"""The worker process's life: a killed worker leaves the server answering, phase 'crashed', and POST /api/lab
brings it back; SIGTERM stops the server and its worker cleanly."""

from __future__ import annotations

import os
import signal
from pathlib import Path

from tests.server.conftest import LabServer, start_server, stop_server, wait_for


def _gone(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return True
    return False


def test_killed_worker_is_reported_and_restarted(fresh_server: LabServer) -> None:
    lab = fresh_server
    pid = wait_for(lambda: lab.lab()["worker_pid"], 30.0, "a worker pid")
    os.kill(pid, signal.SIGKILL)

    crashed = lab.wait_phase("crashed", timeout=10.0)
    assert crashed["worker_pid"] is None
    assert "-9" in crashed["error"]
    assert lab.get("/api/health").status_code == 200  # the server itself is fine
    assert lab.get("/api/hierarchy").status_code == 200
    refused = lab.post("/api/lab/learning", json={"command": "start"})
    assert refused.status_code == 503
    assert refused.json()["detail"] == (
        "the worker is not running (worker process exited with code -9); POST /api/lab to restart it"
    )

    response = lab.post("/api/lab", json={"scenario": "navigation", "seed": 7})
    assert response.status_code == 202, response.text
    assert response.json()["worker_restarts"] == 1
    back = wait_for(lambda: (s := lab.lab())["worker_pid"] and s["phase"] != "crashed" and s, 30.0, "a new worker")
    assert back["worker_pid"] != pid
    assert (back["seed"], back["error"], back["worker_restarts"]) == (7, None, 1)
    assert lab.post("/api/lab/learning", json={"command": "start"}).status_code == 202
    lab.wait_phase("learning", "ready", timeout=30.0)


def test_sigterm_stops_server_and_worker(tmp_path: Path) -> None:
    lab = start_server(tmp_path=tmp_path)
    pid = wait_for(lambda: lab.lab()["worker_pid"], 30.0, "a worker pid")
    lab.client.close()
    assert stop_server(lab.process) == 0
    assert _gone(pid)
