"""What the server process and the worker process say to each other over their two queues.

Plain frozen dataclasses: they pickle across the spawn boundary and name every field once.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Literal

LearningVerb = Literal["start", "pause", "resume", "step"]
PHASES = ("idle", "learning", "paused", "ready", "running_task", "crashed")
TASK_STATUSES = ("queued", "running", "done", "failed")


# --- server -> worker ---------------------------------------------------------------------------------


@dataclass(frozen=True)
class LearningCommand:
    """Drive the learning stage: start, pause, resume, or learn `steps` control steps and pause."""

    command: LearningVerb
    steps: int | None = None


@dataclass(frozen=True)
class RunTask:
    """Run `episodes` episodes of a scenario task; `realtime` paces control steps at 30 Hz."""

    id: str
    task: str
    episodes: int = 1
    seed: int = 0
    realtime: bool = False


@dataclass(frozen=True)
class Stop:
    """Finish the current chunk or step and exit."""


Command = LearningCommand | RunTask | Stop


# --- worker -> server ---------------------------------------------------------------------------------


@dataclass(frozen=True)
class SnapshotMessage:
    """The latest state of the world and learner: phase, progress, poses, observation, activations."""

    snapshot: dict[str, Any]


@dataclass(frozen=True)
class StructureMessage:
    """The hierarchy structure, sent whenever it changed; `version` counts the changes."""

    version: int
    structure: dict[str, Any]


@dataclass(frozen=True)
class TaskUpdate:
    """Progress of one task run: its status and the episodes finished so far."""

    id: str
    status: Literal["queued", "running", "done", "failed"]
    episodes: list[dict[str, Any]] = field(default_factory=list)
    error: str | None = None


@dataclass(frozen=True)
class Fatal:
    """The worker hit an exception it cannot continue from; it exits right after sending this."""

    error: str


WorkerMessage = SnapshotMessage | StructureMessage | TaskUpdate | Fatal
