"""The worker loop in this process, on the real Experiment: what it reports when things go wrong."""

from __future__ import annotations

import queue
import signal
import threading
import time
from collections.abc import Callable, Iterator
from typing import Any

import pytest

import scenarios
from server.messages import Fatal, LearningCommand, RunTask, SnapshotMessage, Stop, StructureMessage, TaskUpdate
from server.worker import Worker, WorkerConfig, run_worker

CONFIG = WorkerConfig(scenario="navigation", seed=0, learning_scale=0.02, autolearn=False)


def drain(q: queue.Queue[Any]) -> list[Any]:
    out = []
    while not q.empty():
        out.append(q.get_nowait())
    return out


@pytest.fixture(scope="module")
def experiment() -> Any:
    from server.experiment import Experiment

    return Experiment(CONFIG.scenario, CONFIG.seed, learning_scale=CONFIG.learning_scale)


class WorkerThread:
    """A Worker on `experiment` in a thread of this process, fed and read through plain queues."""

    def __init__(self, experiment: Any) -> None:
        self.commands: queue.Queue[Any] = queue.Queue()
        self.out: queue.Queue[Any] = queue.Queue()
        self.sent: list[Any] = []
        self._thread = threading.Thread(target=Worker(CONFIG, experiment, self.commands, self.out).run, daemon=True)
        self._thread.start()

    def until(self, predicate: Callable[[Any], bool], timeout: float = 120.0) -> Any:
        """The first message (from now on) for which `predicate` holds."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            try:
                msg = self.out.get(timeout=0.1)
            except queue.Empty:
                continue
            self.sent.append(msg)
            if predicate(msg):
                return msg
        pytest.fail(f"no such message within {timeout} s; got {self.sent[-5:]!r}")

    def stop(self) -> list[Any]:
        """Stop the worker and return everything it sent."""
        self.commands.put(Stop())
        self._thread.join(timeout=30.0)
        assert not self._thread.is_alive()
        self.sent += drain(self.out)
        return self.sent


def run(experiment: Any, *commands: Any) -> list[Any]:
    """Run a worker on `experiment` through `commands`, then Stop; return everything it sent."""
    worker = WorkerThread(experiment)
    for cmd in commands:
        worker.commands.put(cmd)
    return worker.stop()


def is_task(run_id: str, *statuses: str) -> Callable[[Any], bool]:
    return lambda m: isinstance(m, TaskUpdate) and m.id == run_id and m.status in statuses


def is_phase(phase: str) -> Callable[[Any], bool]:
    return lambda m: isinstance(m, SnapshotMessage) and m.snapshot["phase"] == phase


def test_first_messages_are_structure_then_snapshot(experiment: Any) -> None:
    sent = run(experiment)
    assert isinstance(sent[0], StructureMessage) and sent[0].version == 1
    assert isinstance(sent[1], SnapshotMessage)
    snap = sent[1].snapshot
    assert (snap["phase"], snap["scenario"], snap["seed"], snap["structure_version"]) == ("idle", "navigation", 0, 1)
    assert "robot" in snap["poses"]


def test_task_before_learning_is_done_fails_with_reason(experiment: Any) -> None:
    sent = run(experiment, RunTask("r1", "whatever"))
    updates = [m for m in sent if isinstance(m, TaskUpdate)]
    assert [(u.id, u.status) for u in updates] == [("r1", "failed")]
    assert "learning stage is not complete" in (updates[0].error or "")


def test_step_command_learns_exactly_that_many_steps(experiment: Any) -> None:
    before = experiment.progress["steps_done"]
    worker = WorkerThread(experiment)
    worker.commands.put(LearningCommand("step", 30))
    paused = worker.until(is_phase("paused"))
    worker.stop()
    assert paused.snapshot["learning"]["steps_done"] == before + 30
    assert experiment.progress["steps_done"] == before + 30


def test_failing_task_is_reported_and_the_worker_goes_on(experiment: Any) -> None:
    while not experiment.learning_done:  # tasks need a built hierarchy
        experiment.learn(10_000)
    task = next(iter(scenarios.load_scenario(CONFIG.scenario).tasks))
    worker = WorkerThread(experiment)
    worker.commands.put(RunTask("bad", "no_such_task"))
    worker.commands.put(RunTask("good", task))
    bad = worker.until(is_task("bad", "failed", "done"))
    good = worker.until(is_task("good", "failed", "done"), timeout=300.0)
    worker.stop()
    assert bad.status == "failed"
    assert bad.error.startswith("ValueError: unknown task 'no_such_task'")
    assert good.status == "done", good.error
    assert len(good.episodes) == 1 and good.episodes[0]["steps"] > 0


@pytest.fixture()
def keep_sigint() -> Iterator[None]:
    handler = signal.getsignal(signal.SIGINT)
    yield
    signal.signal(signal.SIGINT, handler)  # run_worker ignores SIGINT, as a worker process should


def test_experiment_that_cannot_start_sends_fatal(keep_sigint: None) -> None:
    commands_q: queue.Queue[Any] = queue.Queue()
    out_q: queue.Queue[Any] = queue.Queue()
    with pytest.raises(SystemExit) as exit_info:
        run_worker(WorkerConfig(scenario="volleyball", seed=0), commands_q, out_q)
    assert exit_info.value.code == 1
    (fatal,) = drain(out_q)
    assert isinstance(fatal, Fatal)
    assert "volleyball" in fatal.error
