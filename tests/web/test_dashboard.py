"""The dashboard in headless Chromium against a real lab server: it loads, shows the field, and runs a task."""

from __future__ import annotations

import io
from collections.abc import Iterator
from typing import Any

import numpy as np
import pytest
from PIL import Image

from tests.server.conftest import LabServer, wait_for

pytestmark = pytest.mark.browser

REACH_GOAL = "reach_goal_front"


def green_fraction(png: bytes) -> float:
    """The share of pixels that are carpet green: green clearly above both red and blue."""
    rgb = np.asarray(Image.open(io.BytesIO(png)).convert("RGB"), dtype=np.int16)
    r, g, b = rgb[..., 0], rgb[..., 1], rgb[..., 2]
    return float(np.mean((g > 80) & (g > r + 40) & (g > b + 40)))


@pytest.fixture(scope="module")
def page(browser: Any, lab_server: LabServer) -> Iterator[Any]:
    """The dashboard page, loaded and showing a status from GET /api/lab."""
    context = browser.new_context(viewport={"width": 1400, "height": 900})
    page = context.new_page()
    page.goto(lab_server.url)
    page.wait_for_function("document.getElementById('phase').dataset.phase !== 'unknown'", timeout=20_000)
    try:
        yield page
    finally:
        context.close()


def test_dashboard_shows_status_and_lesson(page: Any, lab_server: LabServer) -> None:
    assert page.title() == "MLRL Lab"
    lab = lab_server.lab()
    assert page.locator("#phase").get_attribute("data-phase") in ("idle", "learning", "paused", "ready")
    scenario = next(s for s in lab_server.get("/api/scenarios").json() if s["name"] == lab["scenario"])
    page.wait_for_function(
        "(title) => document.getElementById('lesson-heading').textContent.includes(title)",
        arg=scenario["title"],
        timeout=10_000,
    )
    assert scenario["description"][:40] in page.locator("#lesson-description").inner_text()
    assert page.locator("a[href='/docs']").count() == 1

    # The page fills its status from its polls of /api/lab; the worker's first snapshot may still be on its way,
    # so compare the page with the API until they agree on a planned step count.
    def shown_total() -> str:
        return page.locator("#steps-total").inner_text().replace(",", "")

    wait_for(  # fails unless the page shows GET /api/lab's planned steps, a positive number
        lambda: (n := lab_server.lab()["learning"]["steps_total"]) and shown_total() == str(n),
        15.0,
        "the page to show the planned steps of GET /api/lab",
        0.25,
    )


def test_viewer_iframe_shows_the_green_field(page: Any, lab_server: LabServer) -> None:
    viewer_url = lab_server.lab()["viewer_url"]
    page.wait_for_function("(url) => document.getElementById('viewer').src === url", arg=viewer_url, timeout=10_000)
    page.frame_locator("#viewer").locator("canvas").first.wait_for(timeout=20_000)
    frame = page.locator("#viewer")
    # Software WebGL needs a few seconds for the first frames; poll the pixels rather than sleep a fixed time.
    share = wait_for(lambda: (f := green_fraction(frame.screenshot())) > 0.10 and f, 40.0, "green carpet pixels", 1.0)
    assert share > 0.10


def test_task_button_starts_a_task_the_api_reports(page: Any, lab_server: LabServer) -> None:
    lab_server.wait_phase("ready", timeout=180.0)
    button = page.locator("#task-button")
    wait_for(button.is_enabled, 10.0, "the task button to be enabled")
    button.click()
    page.wait_for_function("document.getElementById('task-result').dataset.taskId", timeout=10_000)
    task_id = page.locator("#task-result").get_attribute("data-task-id")
    run = lab_server.get(f"/api/tasks/{task_id}").json()
    assert run["id"] == task_id
    assert run["task"] == REACH_GOAL
    assert run["status"] in ("queued", "running", "done")
    # It really started: the worker picks it up (running, or already done for a quick episode) ...
    started = wait_for(
        lambda: (r := lab_server.get(f"/api/tasks/{task_id}").json())["status"] in ("running", "done") and r,
        20.0,
        f"task {task_id} to start",
    )
    assert started["error"] is None
    # ... and the page follows it, naming the run while it goes or saying how it ended.
    wait_for(
        lambda: task_id in (t := page.locator("#task-result").inner_text()) or "the goal" in t,
        10.0,
        "the task status on the page",
    )
