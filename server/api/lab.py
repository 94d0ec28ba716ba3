"""GET and POST /api/lab: the lab's status, and loading a scenario."""

from __future__ import annotations

from dataclasses import asdict

from fastapi import APIRouter, status

from server.api.deps import LabDep
from server.api.schemas import LabStatusOut, LoadRequest
from server.lab import LabStatus

router = APIRouter(tags=["lab"])


def status_out(s: LabStatus) -> LabStatusOut:
    """The Lab's status as the API's model."""
    return LabStatusOut.model_validate(asdict(s))


@router.get("/lab")
def get_lab(lab: LabDep) -> LabStatusOut:
    """Scenario, seed, phase, learning progress, worker restarts and pid, viewer URL."""
    return status_out(lab.status())


@router.post("/lab", status_code=status.HTTP_202_ACCEPTED)
def load(body: LoadRequest, lab: LabDep) -> LabStatusOut:
    """Load a scenario in a fresh worker (also how a crashed worker is brought back)."""
    return status_out(lab.load(body.scenario, body.seed))
