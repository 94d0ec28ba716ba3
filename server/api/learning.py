"""POST /api/lab/learning."""

from __future__ import annotations

from fastapi import APIRouter, status

from server.api.deps import LabDep
from server.api.lab import status_out
from server.api.schemas import LabStatusOut, LearningRequest

router = APIRouter(tags=["learning"])


@router.post("/lab/learning", status_code=status.HTTP_202_ACCEPTED)
def learning(body: LearningRequest, lab: LabDep) -> LabStatusOut:
    """Start, pause, resume or step the learning stage; the worker applies it between two chunks."""
    return status_out(lab.learning(body.command, body.steps))
