"""The REST API under /api: one small module of routes per resource."""

from __future__ import annotations

from fastapi import APIRouter

from server.api import activations, health, hierarchy, lab, learning, scenarios, tasks

api_router = APIRouter(prefix="/api")
for _module in (health, scenarios, lab, learning, hierarchy, activations, tasks):
    api_router.include_router(_module.router)
