"""Settings of one lab server: every knob the CLI exposes, in one documented class."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path


@dataclass(frozen=True)
class Settings:
    """How the lab server is bound and what it loads first."""

    host: str = "127.0.0.1"
    """Address uvicorn and the viewer bind; loopback by default so nothing is exposed."""
    port: int = 8000
    """Port of the REST API and the dashboard page (0 = any free port)."""
    viewer_port: int = 8080
    """Port asked of the viser viewer; viser moves to the next free port when it is busy, 0 = ephemeral."""
    scenario: str = "navigation"
    """Scenario the worker loads at start."""
    seed: int = 0
    """Seed of the first experiment (world and learner)."""
    runs_dir: Path = Path("runs")
    """Folder for runs and checkpoints."""
    autolearn: bool = True
    """Start the learning stage as soon as a scenario is loaded."""
    learning_scale: float = 1.0
    """Factor on the scenario's learning steps; tests use a tiny one to take the real path quickly."""
    chunk_steps: int = 200
    """Control steps the worker learns between two looks at its command queue."""
    publish_hz: float = 30.0
    """Upper bound on the worker's snapshot rate."""

    @property
    def dashboard_url(self) -> str:
        """URL of the dashboard page as a person on this machine would open it."""
        return f"http://{self.host}:{self.port}/"
