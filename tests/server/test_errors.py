"""The last-resort handler: an unexpected exception in a route is answered 503 with its message, never 500."""

from __future__ import annotations

import asyncio

import httpx
import pytest

from server.app import create_app
from server.config import Settings
from server.lab import Lab


def request(lab: Lab, method: str, path: str, **kwargs: object) -> httpx.Response:
    """One request to an app for `lab`, in process (the lab's worker is never started)."""

    async def go() -> httpx.Response:
        transport = httpx.ASGITransport(app=create_app(Settings(), lab), raise_app_exceptions=False)
        async with httpx.AsyncClient(transport=transport, base_url="http://lab") as client:
            return await client.request(method, path, **kwargs)  # type: ignore[arg-type]

    return asyncio.run(go())


def test_unexpected_exception_is_503_with_message(monkeypatch: pytest.MonkeyPatch) -> None:
    lab = Lab(Settings())

    def broken() -> dict:
        raise RuntimeError("structure went missing")

    monkeypatch.setattr(lab, "structure", broken)
    response = request(lab, "GET", "/api/hierarchy")
    assert response.status_code == 503
    assert response.json() == {"detail": "the lab could not answer: RuntimeError: structure went missing"}


def test_lab_without_worker_refuses_commands_with_503() -> None:
    response = request(Lab(Settings()), "POST", "/api/lab/learning", json={"command": "start"})
    assert response.status_code == 503
    assert response.json()["detail"] == "the worker is not running; POST /api/lab to restart it"
