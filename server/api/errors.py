"""Exception handlers: every refusal becomes a 4xx whose message names the field, and nothing becomes a 500."""

from __future__ import annotations

import logging
import re
from typing import Any

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse

from server.errors import Conflict, LabError, NotFound, Unavailable, UnknownName

log = logging.getLogger(__name__)

_WHERE = ("body", "query", "path", "header")


def field_name(loc: tuple[Any, ...] | list[Any]) -> str | None:
    """`("body", "episodes")` -> "episodes"; None when the error is about the whole body (a model validator)."""
    parts = [str(p) for p in loc if p not in _WHERE]
    return ".".join(parts) or None


_NAMED = re.compile(r"^([A-Za-z_][\w.]*): ")


def _validation_detail(exc: RequestValidationError) -> list[dict[str, Any]]:
    detail = []
    for err in exc.errors():
        loc = list(err.get("loc", ()))
        # pydantic prefixes errors raised in our validators with "Value error, "; those already name the field.
        msg = str(err.get("msg", "invalid")).removeprefix("Value error, ")
        # A broken JSON body is located by character offset, which is no field a person could fix.
        name = "body" if err.get("type") == "json_invalid" else field_name(loc)
        if name is None and (named := _NAMED.match(msg)):
            loc.append(named.group(1))  # a model validator named the field in its message; point loc at it
        elif not msg.startswith(f"{name}:"):
            msg = f"{name or (loc[0] if loc else 'request')}: {msg}"
        detail.append({"loc": loc, "msg": msg, "type": err.get("type", "value_error")})
    return detail


async def _on_validation(_: Request, exc: Exception) -> JSONResponse:
    assert isinstance(exc, RequestValidationError)
    return JSONResponse(status_code=422, content={"detail": _validation_detail(exc)})


async def _on_lab_error(_: Request, exc: Exception) -> JSONResponse:
    if isinstance(exc, UnknownName):
        item = {"loc": ["body", exc.field], "msg": str(exc), "type": "unknown_name", "allowed": list(exc.allowed)}
        return JSONResponse(status_code=422, content={"detail": [item]})
    status = {NotFound: 404, Conflict: 409, Unavailable: 503}.get(type(exc), 409)
    return JSONResponse(status_code=status, content={"detail": str(exc)})


async def _on_unexpected(request: Request, exc: Exception) -> JSONResponse:
    # A bug should not read as "the server broke": say what failed; the traceback goes to the log.
    log.exception("%s %s failed", request.method, request.url.path, exc_info=exc)
    return JSONResponse(status_code=503, content={"detail": f"the lab could not answer: {type(exc).__name__}: {exc}"})


def install_error_handlers(app: FastAPI) -> None:
    """Register the handlers on `app`."""
    app.add_exception_handler(RequestValidationError, _on_validation)
    app.add_exception_handler(LabError, _on_lab_error)
    app.add_exception_handler(Exception, _on_unexpected)
