"""The FastAPI application: REST under /api, the dashboard page at /, its static files under /web."""

from __future__ import annotations

from pathlib import Path

from fastapi import FastAPI
from fastapi.responses import FileResponse, JSONResponse, Response
from fastapi.staticfiles import StaticFiles

from server.api import api_router
from server.api.errors import install_error_handlers
from server.api.health import package_version
from server.config import Settings
from server.lab import Lab

WEB_DIR = Path(__file__).resolve().parent.parent / "web"
"""The dashboard's files: web/ at the repository root, beside this package."""


def create_app(settings: Settings, lab: Lab) -> FastAPI:
    """The app answering for `lab`; the caller starts and stops the lab."""
    app = FastAPI(
        title="MLRL Lab",
        version=package_version(),
        description="Drive the multi-layered learning system of Takahashi & Asada in a simulated soccer world.",
    )
    app.state.settings = settings
    app.state.lab = lab
    install_error_handlers(app)
    app.include_router(api_router)
    app.mount("/web", StaticFiles(directory=WEB_DIR, check_dir=False), name="web")

    @app.get("/", include_in_schema=False)
    def dashboard() -> Response:
        index = WEB_DIR / "index.html"
        if not index.is_file():
            return JSONResponse(status_code=404, content={"detail": f"dashboard page {index} is missing"})
        return FileResponse(index)

    return app
