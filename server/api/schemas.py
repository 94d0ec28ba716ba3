"""Request and response models of the REST API: pydantic lives here, at the edge, and nowhere in the Lab."""

from __future__ import annotations

from typing import Any, Literal, Self

from pydantic import BaseModel, ConfigDict, Field, model_validator

from server.task_registry import TaskRun

Phase = Literal["idle", "learning", "paused", "ready", "running_task", "crashed"]
MAX_EPISODES = 1000
MAX_STEP_COMMAND = 10_000_000


class Request(BaseModel):
    """Base of request bodies: unknown fields are refused, so a typo is named instead of ignored."""

    model_config = ConfigDict(extra="forbid")


class Health(BaseModel):
    """The server answers."""

    status: Literal["ok"] = "ok"
    version: str


class TaskInfo(BaseModel):
    """A task of a scenario, as the dashboard lists it."""

    name: str
    title: str
    description: str


class ScenarioInfo(BaseModel):
    """A scenario: what it reproduces from the paper and which tasks it offers."""

    name: str
    title: str
    section: str
    description: str
    tasks: list[TaskInfo]

    @classmethod
    def of(cls, scenario: Any) -> ScenarioInfo:
        """From a `scenarios.Scenario`."""
        tasks = [TaskInfo(name=n, title=t.title, description=t.description) for n, t in scenario.tasks.items()]
        return cls(
            name=scenario.name,
            title=scenario.title,
            section=scenario.section,
            description=scenario.description,
            tasks=tasks,
        )


class LearningProgress(BaseModel):
    """Control steps of the learning stage done and planned, the current rate and the level being built."""

    steps_done: int
    steps_total: int
    steps_per_s: float
    level: int
    levels_built: int


class TaskProgress(BaseModel):
    """The episode a running task is in."""

    id: str
    task: str
    episode: int
    episodes: int
    steps: int


class LabStatusOut(BaseModel):
    """GET /api/lab: what is loaded and what the worker is doing."""

    scenario: str
    seed: int
    phase: Phase
    learning: LearningProgress
    worker_restarts: int
    worker_pid: int | None
    viewer_url: str | None
    error: str | None = Field(description="why the worker is gone, while phase is 'crashed'")
    task: TaskProgress | None


class LoadRequest(Request):
    """POST /api/lab: load a scenario in a fresh worker."""

    scenario: str = Field(description="a scenario name from GET /api/scenarios")
    seed: int = Field(0, ge=0, le=2**32 - 1)


class LearningRequest(Request):
    """POST /api/lab/learning: drive the learning stage."""

    command: Literal["start", "pause", "resume", "step"]
    steps: int | None = Field(None, ge=1, le=MAX_STEP_COMMAND, description="control steps, only with 'step'")

    @model_validator(mode="after")
    def _steps_only_with_step(self) -> Self:
        if self.steps is not None and self.command != "step":
            raise ValueError(f"steps: only allowed with command 'step', not {self.command!r}")
        return self


class TaskRequest(Request):
    """POST /api/tasks: run a task of the loaded scenario on the learned hierarchy."""

    task: str = Field(description="a task name of the loaded scenario")
    episodes: int = Field(1, ge=1, le=MAX_EPISODES)
    seed: int = Field(0, ge=0, le=2**32 - 1, description="episode k starts from seed + k")
    realtime: bool = Field(False, description="pace control steps at 30 Hz so a person can watch")


class EpisodeOut(BaseModel):
    """One finished episode."""

    success: bool
    steps: int
    ended_by: Literal["success", "failure", "time limit"] = Field(
        description="what ended it: the success test, the task's failure test (e.g. touching the opponent), or "
        "its time limit"
    )


class TaskRunOut(BaseModel):
    """A task run: its status, finished episodes and success rate."""

    id: str
    task: str
    scenario: str
    status: Literal["queued", "running", "done", "failed"]
    episodes_requested: int
    seed: int
    realtime: bool
    episodes: list[EpisodeOut]
    success_rate: float | None
    error: str | None

    @classmethod
    def of(cls, run: TaskRun) -> TaskRunOut:
        """From the Lab's TaskRun."""
        return cls(
            id=run.id,
            task=run.task,
            scenario=run.scenario,
            status=run.status,
            episodes_requested=run.episodes_requested,
            seed=run.seed,
            realtime=run.realtime,
            episodes=[EpisodeOut(success=e.success, steps=e.steps, ended_by=e.ended_by) for e in run.episodes],
            success_rate=run.success_rate,
            error=run.error,
        )


class Loose(BaseModel):
    """A part of the hierarchy description: the named fields are promised, further ones pass through."""

    model_config = ConfigDict(extra="allow")


class ModuleOut(Loose):
    """A learning module: its goal and the size of its state space."""

    id: str
    name: str
    layer: str
    goal: str
    n_states: int


class LayerOut(Loose):
    """A layer: its state space, action space and modules."""

    id: str
    level: int
    state_space: str
    n_states: int
    action_space: str
    modules: list[ModuleOut]


class LevelOut(Loose):
    """A level of the hierarchy and its layers."""

    level: int
    name: str | None = None
    layers: list[LayerOut]


class EdgeOut(BaseModel):
    """An upper module can activate a lower one (the lower one is in its action space)."""

    model_config = ConfigDict(populate_by_name=True)

    from_: str = Field(alias="from")
    to: str


class HierarchyOut(BaseModel):
    """GET /api/hierarchy: levels, layers, modules, the edges between modules and how they came about."""

    levels: list[LevelOut]
    edges: list[EdgeOut]
    growth_log: list[str]
    version: int | None = Field(None, description="counts the changes of the structure, when the learner keeps one")


class ActivationsOut(BaseModel):
    """GET /api/activations: goal state activation g of every module, the active chain, states and action."""

    g: dict[str, float]
    chain: list[str]
    states: dict[str, str]
    action: int | None
