"""Browser fixtures: headless Chromium through Playwright, and a real lab server for the page to talk to.

Without /usr/bin/chromium the browser tests skip and say why; with MLRL_REQUIRE_BROWSER=1 (CI) they fail
instead, so a missing browser can never pass for a working dashboard.
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from pathlib import Path

import pytest

from tests.server.conftest import LabServer, start_server, stop_server

CHROMIUM = Path("/usr/bin/chromium")
# FACTS: software WebGL through SwiftShader, and nothing that phones home.
CHROMIUM_ARGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
]


def _require_browser() -> None:
    """Skip (or fail, when MLRL_REQUIRE_BROWSER=1) unless Chromium and Playwright are usable."""
    required = os.environ.get("MLRL_REQUIRE_BROWSER") == "1"
    problem = None
    if not CHROMIUM.exists():
        problem = f"{CHROMIUM} is missing (apt-get install -y chromium)"
    else:
        try:
            import playwright.sync_api  # noqa: F401
        except ImportError as exc:
            problem = f"the playwright package is missing: {exc}"
    if problem is None:
        return
    if required:
        pytest.fail(f"browser test required by MLRL_REQUIRE_BROWSER=1, but {problem}")
    pytest.skip(f"browser test skipped: {problem}; set MLRL_REQUIRE_BROWSER=1 to make this a failure")


@pytest.fixture(scope="module")
def browser() -> Iterator[object]:
    """A headless Chromium, one per test module."""
    _require_browser()
    from playwright.sync_api import sync_playwright

    with sync_playwright() as playwright:
        chromium = playwright.chromium.launch(executable_path=str(CHROMIUM), args=CHROMIUM_ARGS, headless=True)
        try:
            yield chromium
        finally:
            chromium.close()


@pytest.fixture(scope="module")
def lab_server(browser: object, tmp_path_factory: pytest.TempPathFactory) -> Iterator[LabServer]:
    """A real `mlrl-lab serve` on free loopback ports, learning a tiny budget, stopped by its PID."""
    server = start_server(tmp_path=tmp_path_factory.mktemp("web-server"))
    try:
        yield server
    finally:
        server.client.close()
        stop_server(server.process)
