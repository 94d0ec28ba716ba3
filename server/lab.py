"""The lab: one worker running one experiment, seen and driven from the server process. No HTTP here.

REST routes and the viewer's buttons both call the same methods, so a refusal reads the same in a browser, a
notebook and the 3D view. State answered from here is the worker's latest snapshot: the server never waits on
the worker to answer a question, which keeps it responsive while learning runs at full speed, and keeps it
answering when the worker has died.
"""

from __future__ import annotations

import itertools
import logging
import threading
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import scenarios
from server.config import Settings
from server.errors import Conflict, Unavailable, UnknownName
from server.messages import (
    Fatal,
    LearningCommand,
    RunTask,
    SnapshotMessage,
    StructureMessage,
    TaskUpdate,
    WorkerMessage,
)
from server.task_registry import Episode, TaskRegistry, TaskRun
from server.worker import WorkerConfig
from server.worker_handle import WorkerHandle

log = logging.getLogger(__name__)

Listener = Callable[[dict[str, Any]], None]
LEARNING_COMMANDS = ("start", "pause", "resume", "step")
_LEARNING_DONE_PHASES = ("ready", "running_task")
_NO_LEARNING = {"steps_done": 0, "steps_total": 0, "steps_per_s": 0.0, "level": 0, "levels_built": 0}
_NO_ACTIVATIONS: dict[str, Any] = {"g": {}, "chain": [], "states": {}, "action": None}


def empty_structure() -> dict[str, Any]:
    """The hierarchy before the worker has described one."""
    return {"levels": [], "edges": [], "growth_log": []}


@dataclass(frozen=True)
class LabStatus:
    """What GET /api/lab reports."""

    scenario: str
    seed: int
    phase: str
    learning: dict[str, Any]
    worker_restarts: int
    worker_pid: int | None
    viewer_url: str | None
    error: str | None
    task: dict[str, Any] | None


class Lab:
    """Owns the worker process and keeps its latest snapshot, the hierarchy structure and the task runs."""

    def __init__(self, settings: Settings, viewer_url: str | None = None) -> None:
        self.settings = settings
        self.viewer_url = viewer_url
        self.worker_restarts = 0
        self.tasks = TaskRegistry()
        self._button_seeds = itertools.count(1)
        self._control = threading.Lock()  # one load() or stop() at a time
        self._lock = threading.RLock()  # guards the fields below; never held while waiting for a process
        self._handle: WorkerHandle | None = None
        self._generation = 0  # messages from an older worker are ignored
        self._scenario: scenarios.Scenario | None = None
        self._task_titles: dict[str, str] = {}
        """The loaded scenario's tasks, name -> title: the viewer offers them by title, and only the lab reads the
        scenario file."""
        self._scenario_name = settings.scenario
        self._seed = settings.seed
        self._snapshot: dict[str, Any] | None = None
        self._structure: dict[str, Any] = empty_structure()
        self._fatal: str | None = None
        self._error: str | None = None
        self._crashed = False
        self._snapshot_listeners: list[Listener] = []
        self._structure_listeners: list[Listener] = []

    # --- lifecycle --------------------------------------------------------------------------------------

    def start(self) -> None:
        """Start the worker on the settings' scenario and seed."""
        self.load(self._scenario_name, self._seed, restart=False)

    def stop(self) -> None:
        """Stop the worker; queued and running task runs fail as cancelled."""
        with self._control:
            self._retire_worker()
            self.tasks.fail_active("cancelled: the lab was stopped")

    def load(self, scenario: str, seed: int, restart: bool = True) -> LabStatus:
        """Load `scenario` with `seed` in a fresh worker process (the old one, if any, is stopped first)."""
        if scenario not in scenarios.SCENARIO_NAMES:
            raise UnknownName("scenario", scenario, scenarios.SCENARIO_NAMES)
        with self._control:
            self._retire_worker()
            self.tasks.fail_active(f"cancelled: the lab was reloaded with scenario {scenario!r}")
            self._start_worker(scenario, seed, restart)
        self._notify(self._structure_listeners, self.structure())
        return self.status()

    def _retire_worker(self) -> None:
        with self._lock:
            handle, self._handle = self._handle, None
            self._generation += 1  # from here on, whatever the old worker still says is ignored
        if handle is not None:
            # Outside the state lock: the old worker's reader may be waiting for it to deliver a last message.
            handle.stop()

    def _start_worker(self, scenario: str, seed: int, restart: bool) -> None:
        with self._lock:
            if restart:
                self.worker_restarts += 1
            self._scenario = scenarios.load_scenario(scenario)
            self._task_titles = {name: spec.title for name, spec in self._scenario.tasks.items()}
            self._scenario_name, self._seed = scenario, seed
            self._snapshot, self._structure = None, empty_structure()
            self._fatal = self._error = None
            self._crashed = False
            self._generation += 1
            generation = self._generation
            config = WorkerConfig(
                scenario=scenario,
                seed=seed,
                learning_scale=self.settings.learning_scale,
                autolearn=self.settings.autolearn,
                chunk_steps=self.settings.chunk_steps,
                publish_hz=self.settings.publish_hz,
            )
            self._handle = WorkerHandle(
                config,
                on_message=lambda msg: self._on_message(generation, msg),
                on_exit=lambda code: self._on_exit(generation, code),
            )
            self._handle.start()

    # --- what the lab reports ---------------------------------------------------------------------------

    @property
    def phase(self) -> str:
        """idle, learning, paused, ready, running_task or crashed."""
        with self._lock:
            if self._crashed or (self._handle is not None and not self._handle.alive):
                return "crashed"  # a dead process is a crash even before the reader has noticed it
            if self._snapshot is None:
                return "idle"
            return str(self._snapshot["phase"])

    def status(self) -> LabStatus:
        """Scenario, seed, phase, learning progress, worker restarts and pid, viewer URL, last error."""
        with self._lock:
            phase = self.phase
            snap = self._snapshot or {}
            learning = {**_NO_LEARNING, **snap.get("learning", {})}
            error = self._error
            if phase == "crashed":
                learning["steps_per_s"] = 0.0
                if error is None and self._handle is not None:  # dead, but the reader has not noticed yet
                    error = self._crash_message(self._handle.exitcode)
            return LabStatus(
                scenario=self._scenario_name,
                seed=self._seed,
                phase=phase,
                learning=learning,
                worker_restarts=self.worker_restarts,
                worker_pid=self._handle.pid if self._handle is not None else None,
                viewer_url=self.viewer_url,
                error=error,
                task=snap.get("task") if phase == "running_task" else None,
            )

    def snapshot(self) -> dict[str, Any] | None:
        """The worker's latest snapshot (poses, observation, activations, ...), None before the first."""
        with self._lock:
            return self._snapshot

    def structure(self) -> dict[str, Any]:
        """The latest hierarchy structure: levels, layers, modules, edges, growth log."""
        with self._lock:
            return self._structure

    def activations(self) -> dict[str, Any]:
        """The latest goal state activation of every module, the active chain, layer states and action."""
        with self._lock:
            snap = self._snapshot or {}
            return {**_NO_ACTIVATIONS, **snap.get("activations", {})}

    def scenarios(self) -> list[scenarios.Scenario]:
        """Every scenario the lab can load."""
        return scenarios.list_scenarios()

    def task_names(self) -> list[str]:
        """Names of the loaded scenario's tasks."""
        with self._lock:
            return list(self._scenario.tasks) if self._scenario is not None else []

    # --- what the lab is asked to do --------------------------------------------------------------------

    def learning(self, command: str, steps: int | None = None) -> LabStatus:
        """Drive the learning stage: start, pause, resume, or step `steps` control steps then pause."""
        if command not in LEARNING_COMMANDS:
            raise UnknownName("command", command, LEARNING_COMMANDS)
        handle, phase = self._require_worker()
        if phase in _LEARNING_DONE_PHASES:
            raise Conflict(f"command: the learning stage is complete (phase {phase!r}); POST /api/lab to learn again")
        handle.send(LearningCommand(command, steps if command == "step" else None))  # type: ignore[arg-type]
        return self.status()

    def run_task(self, task: str, episodes: int = 1, seed: int = 0, realtime: bool = False) -> TaskRun:
        """Queue `episodes` episodes of `task` on the learned hierarchy; returns the queued run."""
        allowed = self.task_names()
        if task not in allowed:
            raise UnknownName("task", task, allowed)
        handle, phase = self._require_worker()
        if phase not in _LEARNING_DONE_PHASES:
            learning = self.status().learning
            raise Conflict(
                f"task: {task!r} runs on a learned hierarchy; phase is {phase!r} "
                f"({learning['steps_done']} of {learning['steps_total']} learning steps), wait for 'ready'"
            )
        run = self.tasks.create(task, self._scenario_name, episodes, seed, realtime)
        handle.send(RunTask(run.id, task, episodes, seed, realtime))
        return run

    def handle_command(self, command: tuple[str, str]) -> None:
        """Do what a viewer button asks: ("learning", verb) or ("task", name)."""
        kind, arg = command
        if kind == "learning":
            self.learning(arg)
        elif kind == "task":
            # A person pressed the button: watchable (real time), and a new start each press.
            self.run_task(arg, seed=next(self._button_seeds), realtime=True)
        else:
            raise UnknownName("command", kind, ("learning", "task"))

    # --- listeners --------------------------------------------------------------------------------------

    def add_snapshot_listener(self, listener: Listener) -> None:
        """Call `listener(snapshot)` for every snapshot, from the reader thread; keep it quick."""
        self._snapshot_listeners.append(listener)

    def add_structure_listener(self, listener: Listener) -> None:
        """Call `listener(structure)` now and whenever the hierarchy structure changes."""
        self._structure_listeners.append(listener)
        self._notify([listener], self.structure())

    # --- worker side ------------------------------------------------------------------------------------

    def _require_worker(self) -> tuple[WorkerHandle, str]:
        with self._lock:
            status = self.status()
            phase, error = status.phase, status.error
            if self._handle is None or phase == "crashed":
                reason = f" ({error})" if error else ""
                raise Unavailable(f"the worker is not running{reason}; POST /api/lab to restart it")
            return self._handle, phase

    def _on_message(self, generation: int, msg: WorkerMessage) -> None:
        with self._lock:
            if generation != self._generation:
                return
            match msg:
                case SnapshotMessage(snapshot=snapshot):
                    snapshot = self._snapshot = {**snapshot, "tasks": self._task_titles}
                case StructureMessage(structure=structure):
                    self._structure = structure
                case TaskUpdate():
                    episodes = [Episode(bool(e["success"]), int(e["steps"]), str(e["ended_by"])) for e in msg.episodes]
                    self.tasks.update(msg.id, msg.status, episodes, msg.error)
                case Fatal(error=error):
                    self._fatal = error
        if isinstance(msg, SnapshotMessage):
            self._notify(self._snapshot_listeners, snapshot)
        elif isinstance(msg, StructureMessage):
            self._notify(self._structure_listeners, msg.structure)

    def _on_exit(self, generation: int, exitcode: int | None) -> None:
        with self._lock:
            if generation != self._generation:
                return
            self._crashed = True
            self._error = self._crash_message(exitcode)
            log.error("lab: %s", self._error)
            self.tasks.fail_active(f"worker crashed: {self._error}")
            crashed = {**(self._snapshot or {}), "phase": "crashed", "error": self._error}
            self._snapshot = crashed
        self._notify(self._snapshot_listeners, crashed)

    def _crash_message(self, exitcode: int | None) -> str:
        return f"worker process exited with code {exitcode}" + (f": {self._fatal}" if self._fatal else "")

    @staticmethod
    def _notify(listeners: list[Listener], payload: dict[str, Any]) -> None:
        for listener in list(listeners):
            try:
                listener(payload)
            except Exception:  # a broken viewer must not stop the lab
                log.exception("lab listener %r failed", listener)
