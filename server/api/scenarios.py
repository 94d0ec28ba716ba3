"""GET /api/scenarios."""

from __future__ import annotations

from fastapi import APIRouter

from server.api.deps import LabDep
from server.api.schemas import ScenarioInfo

router = APIRouter(tags=["scenarios"])


@router.get("/scenarios")
def list_scenarios(lab: LabDep) -> list[ScenarioInfo]:
    """Every scenario with its title, paper section, description and tasks."""
    return [ScenarioInfo.of(s) for s in lab.scenarios()]
