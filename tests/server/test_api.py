"""The REST API over real HTTP against a real server: shapes, refusals that name the field, learning, tasks."""

from __future__ import annotations

import pytest

from server.app import WEB_DIR
from tests.server.conftest import LabServer, wait_for

PHASES = {"idle", "learning", "paused", "ready", "running_task", "crashed"}


def error_messages(response) -> list[str]:  # type: ignore[no-untyped-def]
    """The messages of a 4xx body: a list of {"msg"} for validation errors, or one string."""
    detail = response.json()["detail"]
    return [d["msg"] for d in detail] if isinstance(detail, list) else [detail]


def assert_refused(response, status: int, field: str, *also: str) -> None:  # type: ignore[no-untyped-def]
    """The response has `status`, and one message names `field` (and contains each of `also`)."""
    assert response.status_code == status, response.text
    messages = error_messages(response)
    assert any(m.startswith(f"{field}:") and all(a in m for a in also) for m in messages), messages


def test_health(server: LabServer) -> None:
    body = server.get("/api/health").json()
    assert body["status"] == "ok"
    assert body["version"] == "0.1.0"


def test_scenarios_list_navigation_with_tasks(server: LabServer) -> None:
    infos = {s["name"]: s for s in server.get("/api/scenarios").json()}
    nav = infos["navigation"]
    assert nav["section"] == "S3"
    assert nav["title"] and nav["description"]
    assert nav["tasks"] and all(t["name"] and t["title"] for t in nav["tasks"])


def test_lab_status_shape(server: LabServer) -> None:
    status = server.lab()
    assert set(status) == {
        "scenario", "seed", "phase", "learning", "worker_restarts", "worker_pid", "viewer_url", "error", "task",
    }  # fmt: skip
    assert (status["scenario"], status["seed"], status["worker_restarts"]) == ("navigation", 0, 0)
    assert status["phase"] in PHASES - {"crashed"}
    assert set(status["learning"]) == {"steps_done", "steps_total", "steps_per_s", "level", "levels_built"}
    assert isinstance(status["worker_pid"], int)
    assert status["viewer_url"].startswith("http://127.0.0.1:")


def test_unknown_scenario_names_field_and_allowed(server: LabServer) -> None:
    response = server.post("/api/lab", json={"scenario": "volleyball", "seed": 0})
    assert_refused(response, 422, "scenario", "'volleyball'", "navigation")
    assert server.lab()["worker_restarts"] == 0  # nothing was restarted for a bad request


@pytest.mark.parametrize("body", [{}, {"seed": 3}])
def test_load_without_scenario_names_it(server: LabServer, body: dict) -> None:
    assert_refused(server.post("/api/lab", json=body), 422, "scenario", "required")


def test_negative_seed_is_refused(server: LabServer) -> None:
    assert_refused(server.post("/api/lab", json={"scenario": "navigation", "seed": -1}), 422, "seed")


def test_unknown_task_names_field_and_allowed(server: LabServer) -> None:
    allowed = server.task_names()
    response = server.post("/api/tasks", json={"task": "juggle"})
    assert_refused(response, 422, "task", "'juggle'", *allowed)


@pytest.mark.parametrize("episodes", [0, 1001, "many"])
def test_bad_episodes_names_field(server: LabServer, episodes: object) -> None:
    task = server.task_names()[0]
    assert_refused(server.post("/api/tasks", json={"task": task, "episodes": episodes}), 422, "episodes")


def test_task_without_name_names_field(server: LabServer) -> None:
    assert_refused(server.post("/api/tasks", json={"episodes": 2}), 422, "task", "required")


def test_misspelt_field_is_named(server: LabServer) -> None:
    task = server.task_names()[0]
    assert_refused(server.post("/api/tasks", json={"task": task, "episode": 2}), 422, "episode", "not permitted")


def test_bad_learning_command_names_field_and_allowed(server: LabServer) -> None:
    response = server.post("/api/lab/learning", json={"command": "jump"})
    assert_refused(response, 422, "command", "'start'", "'pause'", "'resume'", "'step'")


def test_learning_without_command_names_it(server: LabServer) -> None:
    assert_refused(server.post("/api/lab/learning", json={}), 422, "command", "required")


def test_steps_only_with_step(server: LabServer) -> None:
    response = server.post("/api/lab/learning", json={"command": "start", "steps": 10})
    assert_refused(response, 422, "steps", "'step'")


def test_step_count_must_be_positive(server: LabServer) -> None:
    assert_refused(server.post("/api/lab/learning", json={"command": "step", "steps": 0}), 422, "steps")


def test_broken_json_is_a_422(server: LabServer) -> None:
    response = server.post("/api/tasks", content=b"{not json", headers={"content-type": "application/json"})
    assert response.status_code == 422, response.text
    assert error_messages(response)[0].startswith("body: JSON decode error")


def test_unknown_task_id_is_404_naming_it(server: LabServer) -> None:
    response = server.get("/api/tasks/nosuchrun")
    assert_refused(response, 404, "id", "'nosuchrun'")


def test_task_runs_to_done_with_episodes_and_success_rate(server: LabServer) -> None:
    server.wait_phase("ready")
    task = server.task_names()[0]
    response = server.post("/api/tasks", json={"task": task, "episodes": 2, "seed": 5})
    assert response.status_code == 202, response.text
    run = response.json()
    assert (run["status"], run["task"], run["episodes_requested"], run["success_rate"]) == ("queued", task, 2, None)

    def finished() -> dict | None:
        body = server.get(f"/api/tasks/{run['id']}").json()
        return body if body["status"] in ("done", "failed") else None

    done = wait_for(finished, 300.0, f"task run {run['id']} to finish")
    assert done["status"] == "done", done
    assert done["error"] is None
    assert len(done["episodes"]) == 2
    assert all(e["steps"] > 0 for e in done["episodes"])
    assert all(
        e["ended_by"] == ("success" if e["success"] else "time limit") for e in done["episodes"]
    )  # no failure test
    assert done["success_rate"] == sum(e["success"] for e in done["episodes"]) / 2
    assert run["id"] in [r["id"] for r in server.get("/api/tasks").json()]
    assert server.wait_phase("ready")["task"] is None


def test_learning_commands_refused_once_learning_is_complete(server: LabServer) -> None:
    server.wait_phase("ready")
    response = server.post("/api/lab/learning", json={"command": "start"})
    assert_refused(response, 409, "command", "complete")


def test_hierarchy_after_learning(server: LabServer) -> None:
    server.wait_phase("ready")
    response = server.get("/api/hierarchy")
    assert response.status_code == 200, response.text
    body = response.json()
    assert body["levels"], body
    assert body["levels"][0]["level"] == 1
    modules = {m["id"] for level in body["levels"] for layer in level["layers"] for m in layer["modules"]}
    assert all(e["from"] in modules and e["to"] in modules for e in body["edges"]), body["edges"]
    assert body["growth_log"] and all(isinstance(line, str) for line in body["growth_log"])


def test_activations_shape(server: LabServer) -> None:
    server.wait_phase("ready")
    body = server.get("/api/activations").json()
    assert set(body) == {"g", "chain", "states", "action"}
    structure = server.get("/api/hierarchy").json()
    modules = {m["id"] for level in structure["levels"] for layer in level["layers"] for m in layer["modules"]}
    assert set(body["g"]) == modules
    assert all(0.0 <= g <= 1.0 for g in body["g"].values())


def test_dashboard_page_and_docs(server: LabServer) -> None:
    response = server.get("/")
    if (WEB_DIR / "index.html").is_file():
        assert response.status_code == 200
        assert response.headers["content-type"].startswith("text/html")
        assert server.get("/web/index.html").status_code == 200
    else:
        assert response.status_code == 404
        assert "index.html" in response.json()["detail"]
    assert server.get("/docs").status_code == 200
    assert "/api/tasks" in server.get("/openapi.json").json()["paths"]


def test_unknown_static_file_is_404(server: LabServer) -> None:
    assert server.get("/web/no-such-file.js").status_code == 404
