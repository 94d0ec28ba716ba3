"""The worker process: owns one `Experiment`, learns in chunks, runs tasks and publishes snapshots.

It runs in its own (spawned) process so that learning at full speed never takes the GIL or the core of the
server's event loop (DESIGN §2). It only ever talks through two queues: commands in, messages out.
"""

from __future__ import annotations

import os
import queue
import signal
import sys
import time
import traceback
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Protocol

from server.messages import (
    Command,
    Fatal,
    LearningCommand,
    RunTask,
    SnapshotMessage,
    Stop,
    StructureMessage,
    TaskUpdate,
    WorkerMessage,
)
from server.step_rate import StepRate

REALTIME_HZ = 30.0
"""Control rate of realtime tasks: the world's own control period, so a person sees it at true speed."""
IDLE_WAIT_S = 0.5
"""How long an idle worker blocks on its command queue; also its heartbeat period."""
STRUCTURE_CHECK_S = 0.5
"""The hierarchy grows slowly, so comparing its structure twice a second is enough."""


class ExperimentLike(Protocol):
    """The part of `server.experiment.Experiment` the worker drives."""

    @property
    def learning_done(self) -> bool: ...
    @property
    def progress(self) -> dict[str, int]: ...
    def learn(self, max_steps: int) -> int: ...
    def start_episode(self, task: str, seed: int) -> None: ...
    def step_episode(self) -> dict[str, Any] | None: ...
    def snapshot(self) -> dict[str, Any]: ...
    def hierarchy_structure(self) -> dict[str, Any]: ...


class QueueLike(Protocol):
    """The two methods of a multiprocessing queue the worker uses."""

    def get(self, block: bool = True, timeout: float | None = None) -> Any: ...
    def put(self, obj: Any) -> None: ...


@dataclass(frozen=True)
class WorkerConfig:
    """What one worker process loads and how it paces itself."""

    scenario: str
    seed: int
    learning_scale: float = 1.0
    autolearn: bool = True
    chunk_steps: int = 200
    publish_hz: float = 30.0


class Worker:
    """The loop inside the worker process; phases idle, learning, paused, ready, running_task."""

    def __init__(
        self,
        config: WorkerConfig,
        experiment: ExperimentLike,
        commands: QueueLike,
        out: QueueLike,
        clock: Callable[[], float] = time.monotonic,
    ) -> None:
        self.config = config
        self.exp = experiment
        self._commands = commands
        self._out = out
        self._clock = clock
        self._mode = "learning" if config.autolearn else "idle"  # what the learning stage does: idle|learning|paused
        self._step_budget: int | None = None  # control steps left of a `step` command
        self._tasks: deque[RunTask] = deque()
        self._task_progress: dict[str, Any] | None = None
        self._stopping = False
        self._rate = StepRate(window_s=2.0)
        self._last_publish = float("-inf")
        self._last_structure_check = float("-inf")
        self._structure: dict[str, Any] | None = None
        self._structure_version = 0
        self._parent_pid = os.getppid()

    @property
    def phase(self) -> str:
        """The phase reported to the server."""
        if self._task_progress is not None:
            return "running_task"
        if self.exp.learning_done:
            return "ready"
        return self._mode

    def run(self) -> None:
        """Serve commands until `Stop` (or the server process is gone)."""
        self._publish(force=True)
        while not self._stopping:
            if self._tasks:
                self._run_task(self._tasks.popleft())
            elif self.phase == "learning":
                self._learn_chunk()
                self._poll()
            else:
                self._poll(timeout=IDLE_WAIT_S)
            self._publish()

    # --- commands ---------------------------------------------------------------------------------------

    def _poll(self, timeout: float = 0.0) -> None:
        """Apply every pending command, waiting up to `timeout` for the first one."""
        if os.getppid() != self._parent_pid:
            self._stopping = True  # orphaned: nobody will ever read what we publish
            return
        try:
            cmd = self._commands.get(timeout=timeout) if timeout > 0 else self._commands.get(block=False)
        except queue.Empty:
            return
        while True:
            self._apply(cmd)
            try:
                cmd = self._commands.get(block=False)
            except queue.Empty:
                break
        self._publish(force=True)  # the phase may have changed; say so at once

    def _apply(self, cmd: Command) -> None:
        match cmd:
            case Stop():
                self._stopping = True
            case RunTask():
                if self.exp.learning_done:
                    self._tasks.append(cmd)
                else:
                    msg = "the learning stage is not complete; tasks run in phase 'ready'"
                    self._send(TaskUpdate(cmd.id, "failed", [], msg))
            case LearningCommand(command="start" | "resume"):
                self._mode, self._step_budget = "learning", None
            case LearningCommand(command="pause"):
                if self._mode == "learning":
                    self._mode, self._step_budget = "paused", None
            case LearningCommand(command="step", steps=steps):
                self._mode, self._step_budget = "learning", max(1, steps or 1)

    # --- learning ---------------------------------------------------------------------------------------

    def _learn_chunk(self) -> None:
        n = self.config.chunk_steps
        if self._step_budget is not None:
            n = min(n, self._step_budget)
        done = self.exp.learn(n)
        if self._step_budget is not None:
            self._step_budget -= done
            if self._step_budget <= 0 or done == 0:
                self._mode, self._step_budget = "paused", None
                self._publish(force=True)
        if self.exp.learning_done:
            self._publish(force=True)

    # --- tasks ------------------------------------------------------------------------------------------

    def _run_task(self, cmd: RunTask) -> None:
        """Run every episode of one task; episode k uses seed `cmd.seed + k`."""
        episodes: list[dict[str, Any]] = []
        self._send(TaskUpdate(cmd.id, "running", []))
        try:
            for k in range(cmd.episodes):
                result = self._run_episode(cmd, k)
                if result is None:
                    return  # stopping; the server marks the run cancelled
                episodes.append(result)
                if k + 1 < cmd.episodes:
                    self._send(TaskUpdate(cmd.id, "running", list(episodes)))
            self._send(TaskUpdate(cmd.id, "done", episodes))
        except Exception as exc:  # a task failing must not take the learned hierarchy with it
            traceback.print_exc(file=sys.stderr)
            self._send(TaskUpdate(cmd.id, "failed", list(episodes), f"{type(exc).__name__}: {exc}"))
            return
        finally:
            self._task_progress = None
            self._publish(force=True)

    def _run_episode(self, cmd: RunTask, k: int) -> dict[str, Any] | None:
        self.exp.start_episode(cmd.task, cmd.seed + k)
        progress = {"id": cmd.id, "task": cmd.task, "episode": k + 1, "episodes": cmd.episodes, "steps": 0}
        self._task_progress = progress
        period = 1.0 / REALTIME_HZ
        next_tick = self._clock()
        while True:
            result = self.exp.step_episode()
            progress["steps"] += 1
            if cmd.realtime:
                next_tick += period
                time.sleep(max(0.0, next_tick - self._clock()))
                self._poll()
            elif progress["steps"] % self.config.chunk_steps == 0:
                self._poll()
            if self._stopping:
                return None
            if result is not None:
                return {
                    "success": bool(result["success"]),
                    "steps": int(result["steps"]),
                    "ended_by": result["ended_by"],
                }
            self._publish()

    # --- publishing -------------------------------------------------------------------------------------

    def _send(self, msg: WorkerMessage) -> None:
        self._out.put(msg)

    def _publish(self, force: bool = False) -> None:
        """Send a snapshot, at most `publish_hz` times a second unless forced."""
        now = self._clock()
        if not force and now - self._last_publish < 1.0 / self.config.publish_hz:
            return
        self._last_publish = now
        self._check_structure(now, force)  # before the snapshot, so its structure_version is already known
        progress = dict(self.exp.progress)
        self._rate.add(now, progress["steps_done"])
        snapshot = dict(self.exp.snapshot())
        snapshot.update(
            phase=self.phase,
            scenario=self.config.scenario,
            seed=self.config.seed,
            learning={**progress, "steps_per_s": self._rate.per_second()},
            task=dict(self._task_progress) if self._task_progress else None,
            structure_version=self._structure_version,
        )
        self._send(SnapshotMessage(snapshot))

    def _check_structure(self, now: float, force: bool) -> None:
        if not force and now - self._last_structure_check < STRUCTURE_CHECK_S:
            return
        self._last_structure_check = now
        structure = self.exp.hierarchy_structure()
        if structure != self._structure:
            self._structure = structure
            self._structure_version += 1
            self._send(StructureMessage(self._structure_version, structure))


def run_worker(config: WorkerConfig, commands: QueueLike, out: QueueLike) -> None:
    """Entry point of the spawned worker process: build the experiment, then serve commands."""
    # Ctrl-C reaches the whole process group; the server decides when the worker stops.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        # Imported here so the server process never loads the learner or a physics client for it.
        from server.experiment import Experiment

        experiment = Experiment(config.scenario, config.seed, learning_scale=config.learning_scale)
        Worker(config, experiment, commands, out).run()
    except Exception as exc:
        traceback.print_exc(file=sys.stderr)
        out.put(Fatal(f"{type(exc).__name__}: {exc}"))
        sys.exit(1)
