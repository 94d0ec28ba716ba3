"""Task runs the lab was asked for, by id, with their status and finished episodes."""

from __future__ import annotations

import threading
import uuid
from dataclasses import dataclass, field, replace
from typing import Literal

from server.errors import NotFound

TaskStatus = Literal["queued", "running", "done", "failed"]


@dataclass(frozen=True)
class Episode:
    """One finished episode of a task: did the success test hold, after how many control steps, and what ended it."""

    success: bool
    steps: int
    ended_by: str
    """"success", "failure" (the task's failure test, e.g. touching the opponent) or "time limit"."""


@dataclass(frozen=True)
class TaskRun:
    """One request to run a task for some episodes; a new value replaces it on every update."""

    id: str
    task: str
    scenario: str
    episodes_requested: int
    seed: int
    realtime: bool
    status: TaskStatus = "queued"
    episodes: tuple[Episode, ...] = ()
    error: str | None = None

    @property
    def success_rate(self) -> float | None:
        """Fraction of finished episodes that succeeded; None before the first one ends."""
        if not self.episodes:
            return None
        return sum(e.success for e in self.episodes) / len(self.episodes)

    @property
    def active(self) -> bool:
        """Still queued or running."""
        return self.status in ("queued", "running")


@dataclass
class TaskRegistry:
    """Thread-safe id -> TaskRun map; the Lab's reader thread and request threads both touch it."""

    _runs: dict[str, TaskRun] = field(default_factory=dict)
    _lock: threading.Lock = field(default_factory=threading.Lock)

    def create(self, task: str, scenario: str, episodes: int, seed: int, realtime: bool) -> TaskRun:
        """Register a new queued run with a fresh id."""
        run = TaskRun(uuid.uuid4().hex[:12], task, scenario, episodes, seed, realtime)
        with self._lock:
            self._runs[run.id] = run
        return run

    def get(self, run_id: str) -> TaskRun:
        """The run with this id; NotFound names the id otherwise."""
        with self._lock:
            run = self._runs.get(run_id)
        if run is None:
            raise NotFound(f"id: no task run with id {run_id!r}")
        return run

    def all(self) -> list[TaskRun]:
        """Every run, oldest first."""
        with self._lock:
            return list(self._runs.values())

    def update(self, run_id: str, status: TaskStatus, episodes: list[Episode], error: str | None = None) -> None:
        """Apply a worker's report; reports about finished or unknown runs are ignored (they are stale)."""
        with self._lock:
            run = self._runs.get(run_id)
            if run is None or not run.active:
                return
            self._runs[run_id] = replace(run, status=status, episodes=tuple(episodes), error=error)

    def fail_active(self, reason: str) -> None:
        """Mark every queued or running run failed, e.g. when its worker is gone."""
        with self._lock:
            for run_id, run in self._runs.items():
                if run.active:
                    self._runs[run_id] = replace(run, status="failed", error=reason)
