"""Fixtures that start a real lab server (`python -m server.cli serve`) on a free loopback port.

Each server is its own process, found and stopped by its PID; it learns with a tiny `--learning-scale` so the
real code path finishes its learning stage in seconds.
"""

from __future__ import annotations

import os
import re
import signal
import subprocess
import sys
import threading
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import httpx
import pytest

REPO = Path(__file__).resolve().parents[2]
LEARNING_SCALE = "0.02"
START_TIMEOUT_S = 60.0
_URL = re.compile(r"MLRL Lab dashboard: (http://127\.0\.0\.1:\d+/)")


@dataclass
class LabServer:
    """A running `mlrl-lab serve` process and an HTTP client on its base URL."""

    process: subprocess.Popen[str]
    url: str
    client: httpx.Client
    stdout: list[str] = field(default_factory=list)

    def get(self, path: str) -> httpx.Response:
        return self.client.get(path)

    def post(self, path: str, **kwargs: Any) -> httpx.Response:
        return self.client.post(path, **kwargs)

    def lab(self) -> dict[str, Any]:
        """GET /api/lab as a dict."""
        response = self.get("/api/lab")
        assert response.status_code == 200, response.text
        return response.json()

    def wait_phase(self, *phases: str, timeout: float = 120.0) -> dict[str, Any]:
        """Poll GET /api/lab until its phase is one of `phases`; the last status otherwise fails the test."""
        return wait_for(lambda: (s := self.lab())["phase"] in phases and s, timeout, f"phase in {phases}")

    def task_names(self) -> list[str]:
        """Task names of the loaded scenario, from GET /api/scenarios."""
        scenario = self.lab()["scenario"]
        infos = {s["name"]: s for s in self.get("/api/scenarios").json()}
        return [t["name"] for t in infos[scenario]["tasks"]]


def wait_for(predicate: Callable[[], Any], timeout: float, what: str, period: float = 0.1) -> Any:
    """Call `predicate` until it returns something truthy (returned) or `timeout` seconds pass (fail)."""
    deadline = time.monotonic() + timeout
    last: Any = None
    while time.monotonic() < deadline:
        last = predicate()
        if last:
            return last
        time.sleep(period)
    pytest.fail(f"timed out after {timeout:.0f} s waiting for {what}; last value {last!r}")


def _read_stdout(process: subprocess.Popen[str], lines: list[str], found: threading.Event) -> None:
    assert process.stdout is not None
    for line in process.stdout:  # keep draining so the server never blocks on a full pipe
        lines.append(line)
        if _URL.search(line):
            found.set()
    found.set()  # EOF: the process ended; the caller sees no URL


def start_server(*args: str, tmp_path: Path) -> LabServer:
    """Start a server with `args` after the defaults and wait until /api/health answers."""
    cmd = [sys.executable, "-m", "server.cli", "serve", "--port", "0", "--viewer-port", "0"]
    cmd += ["--learning-scale", LEARNING_SCALE, "--runs-dir", str(tmp_path / "runs"), *args]
    stderr = open(tmp_path / "server.stderr", "w")  # noqa: SIM115 - kept open for the server's lifetime
    process = subprocess.Popen(cmd, cwd=REPO, stdout=subprocess.PIPE, stderr=stderr, text=True)
    lines: list[str] = []
    found = threading.Event()
    threading.Thread(target=_read_stdout, args=(process, lines, found), daemon=True).start()
    found.wait(START_TIMEOUT_S)
    match = next((m for line in lines if (m := _URL.search(line))), None)
    if match is None:
        stop_server(process)
        pytest.fail(f"server printed no dashboard URL; stdout {lines!r}; stderr in {tmp_path / 'server.stderr'}")
    server = LabServer(process, match.group(1), httpx.Client(base_url=match.group(1), timeout=10.0), lines)
    wait_for(lambda: _healthy(server), START_TIMEOUT_S, "GET /api/health")
    return server


def _healthy(server: LabServer) -> bool:
    try:
        return server.get("/api/health").status_code == 200
    except httpx.TransportError:
        return False


def stop_server(process: subprocess.Popen[str], timeout: float = 15.0) -> int:
    """SIGTERM the server by its PID, then SIGKILL it if it has not exited; returns its exit code."""
    if process.poll() is None:
        os.kill(process.pid, signal.SIGTERM)
        try:
            return process.wait(timeout)
        except subprocess.TimeoutExpired:
            os.kill(process.pid, signal.SIGKILL)
    return process.wait(timeout)


@pytest.fixture(scope="module")
def server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[LabServer]:
    """A lab server that learns on start (autolearn), shared by one test module."""
    lab = start_server(tmp_path=tmp_path_factory.mktemp("server"))
    yield lab
    lab.client.close()
    stop_server(lab.process)


@pytest.fixture()
def fresh_server(tmp_path: Path) -> Iterator[LabServer]:
    """A lab server of its own for one test, waiting for a start command (--no-autolearn)."""
    lab = start_server("--no-autolearn", tmp_path=tmp_path)
    yield lab
    lab.client.close()
    stop_server(lab.process)
