"""GET /api/hierarchy."""

from __future__ import annotations

from fastapi import APIRouter

from server.api.deps import LabDep
from server.api.schemas import HierarchyOut

router = APIRouter(tags=["hierarchy"])


@router.get("/hierarchy")
def hierarchy(lab: LabDep) -> HierarchyOut:
    """Levels, layers and modules, the edges from upper to lower modules, and the growth log."""
    return HierarchyOut.model_validate(lab.structure())
