"""GET /api/health."""

from __future__ import annotations

from importlib.metadata import PackageNotFoundError, version

from fastapi import APIRouter

from server.api.schemas import Health

router = APIRouter(tags=["health"])


def package_version() -> str:
    """The installed version of mlrl-lab."""
    try:
        return version("mlrl-lab")
    except PackageNotFoundError:  # running from a source tree that was never installed
        return "0+unknown"


@router.get("/health")
def health() -> Health:
    """The server is up."""
    return Health(version=package_version())
