"""FastAPI dependencies: the routes get the Lab from here, typed."""

from __future__ import annotations

from typing import Annotated

from fastapi import Depends, Request

from server.lab import Lab


def get_lab(request: Request) -> Lab:
    """The Lab this app was created with."""
    return request.app.state.lab


LabDep = Annotated[Lab, Depends(get_lab)]
