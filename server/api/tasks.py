"""POST /api/tasks, GET /api/tasks and GET /api/tasks/{id}."""

from __future__ import annotations

from fastapi import APIRouter, status

from server.api.deps import LabDep
from server.api.schemas import TaskRequest, TaskRunOut

router = APIRouter(tags=["tasks"])


@router.post("/tasks", status_code=status.HTTP_202_ACCEPTED)
def run_task(body: TaskRequest, lab: LabDep) -> TaskRunOut:
    """Queue a task run on the learned hierarchy; poll GET /api/tasks/{id} for its episodes."""
    return TaskRunOut.of(lab.run_task(body.task, body.episodes, body.seed, body.realtime))


@router.get("/tasks")
def list_tasks(lab: LabDep) -> list[TaskRunOut]:
    """Every task run of this server, oldest first."""
    return [TaskRunOut.of(run) for run in lab.tasks.all()]


@router.get("/tasks/{run_id}")
def get_task(run_id: str, lab: LabDep) -> TaskRunOut:
    """One task run: status, per-episode success and steps, success rate, error."""
    return TaskRunOut.of(lab.tasks.get(run_id))
