"""GET /api/activations."""

from __future__ import annotations

from fastapi import APIRouter

from server.api.deps import LabDep
from server.api.schemas import ActivationsOut

router = APIRouter(tags=["activations"])


@router.get("/activations")
def activations(lab: LabDep) -> ActivationsOut:
    """The goal state activation g of every module, the active chain, each layer's state and the action."""
    return ActivationsOut.model_validate(lab.activations())
