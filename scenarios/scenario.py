"""A scenario: one experiment of the paper as a TOML file, validated on load (DESIGN §4, CONTRACT).

A scenario names its world variant, the bottom layer's sensor grids, the hierarchy recipe, the learning budgets
and its tasks with their success tests. A bad file gets a `ScenarioError` that names the field, what it holds and
what is allowed; nothing half-loaded escapes.
"""

from __future__ import annotations

import tomllib
from pathlib import Path
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from scenarios.world.variants import WORLD_VARIANTS

SCENARIO_DIR = Path(__file__).parent

SCENARIO_NAMES: tuple[str, ...] = ("navigation",)
"""Scenarios shipped with the lab, one TOML file each in this package; later shooting, kicker, coach."""


class ScenarioError(ValueError):
    """A scenario that does not exist or does not validate; the message names the field and the allowed values."""


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


Span = tuple[float, float]


def _ordered(v: Span) -> Span:
    if v[0] > v[1]:
        raise ValueError(f"need [low, high] with low <= high, got {list(v)}")
    return v


class Learning(_Strict):
    """Budgets of the learning stage."""

    steps: tuple[int, ...] = Field(min_length=1)
    """Control steps of random exploration per level of the automatic construction, bottom first."""

    @field_validator("steps")
    @classmethod
    def _positive(cls, v: tuple[int, ...]) -> tuple[int, ...]:
        if any(n <= 0 for n in v):
            raise ValueError(f"every budget must be a positive number of control steps, got {list(v)}")
        return v


class HierarchySpec(_Strict):
    """The recipe of the hierarchy: S3's automatic construction and its parameters (DESIGN §3.5)."""

    kind: Literal["auto"] = "auto"
    theta_cover: float = Field(0.6, gt=0.0, le=1.0)
    """A state is covered when some module's goal state activation there reaches this."""
    gamma: float = Field(0.9, gt=0.0, lt=1.0)
    min_visits: int = Field(5, ge=1)
    """States visited fewer times get no module of their own."""
    hold_timeout: int = Field(30, ge=1)
    """Control steps a bottom-layer action is held at most while the state does not change."""
    min_hold: int = Field(1, ge=1)
    """Control steps a bottom-layer action is held at least, so jitter across a cell border is no transition."""
    macro_timeout: int = Field(90, ge=1)
    """Control steps a higher layer's choice of lower module is held at most."""
    max_levels: int = Field(6, ge=1)


class SpaceSpec(_Strict):
    """One grid of the bottom layer over one logical sensor's variables."""

    name: str = Field(min_length=1)
    variables: tuple[str, ...] = Field(min_length=1, max_length=3)
    bins: int = Field(ge=2, le=64)


class BottomSpec(_Strict):
    """The bottom layer's state space: its grids and how they combine."""

    spaces: tuple[SpaceSpec, ...] = Field(min_length=1)
    combine: Literal["union"] = "union"
    """`union`: the first grid whose sensor observes, else the next (S3's 9x9 x 2 = 162 states)."""


class StartSpec(_Strict):
    """Where a task's episodes start: uniform in x and y (m); heading relative to facing the goal, 180 = away."""

    x: Span
    y: Span
    heading_deg: Span

    _check = field_validator("x", "y", "heading_deg")(_ordered)


class TargetSpec(_Strict):
    """The pose at which the target observation is read; heading in degrees in the world frame, 0 = towards +x."""

    x: float
    y: float
    heading_deg: float


class SuccessSpec(_Strict):
    """The success test, on the world state: the robot near the goal mouth on the field side, facing the goal."""

    kind: Literal["robot_in_front_of_goal"]
    radius: float = Field(1.0, gt=0.0)
    angle_deg: float = Field(30.0, gt=0.0, le=180.0)


class TaskSpec(_Strict):
    """A task: its start distribution, target pose, success test and time limit."""

    title: str = Field(min_length=1)
    description: str = ""
    goal: str = "blue"
    """The goal the start heading, target and success test refer to."""
    start: StartSpec
    target: TargetSpec
    success: SuccessSpec
    time_limit_s: float = Field(60.0, gt=0.0)
    """Episodes are truncated after this much simulated time."""


class Scenario(_Strict):
    """One experiment: what `scenarios/<name>.toml` holds."""

    name: str = Field(min_length=1)
    title: str = Field(min_length=1)
    section: Literal["S3", "S4", "S5", "S6"]
    """The paper's work this reproduces (DESIGN's table of refs)."""
    description: str = Field(min_length=1)
    """A paragraph for the dashboard's lesson notes."""
    world: str
    learning: Learning
    hierarchy: HierarchySpec = HierarchySpec()
    bottom: BottomSpec
    tasks: dict[str, TaskSpec] = Field(min_length=1)

    @field_validator("world")
    @classmethod
    def _known_world(cls, v: str) -> str:
        if v not in WORLD_VARIANTS:
            raise ValueError(f"unknown world {v!r}; allowed: {sorted(WORLD_VARIANTS)}")
        return v

    @model_validator(mode="after")
    def _fits_world(self) -> Scenario:
        variant = WORLD_VARIANTS[self.world]
        known = [v.name for v in variant.variables()]
        for i, space in enumerate(self.bottom.spaces):
            for name in space.variables:
                if name not in known:
                    raise ValueError(
                        f"bottom.spaces.{i}.variables: unknown variable {name!r}; world {self.world!r} has {known}"
                    )
        field = variant.world.field
        goals = [g.name for g in field.goals]
        hx, hy = field.half_length, field.half_width
        for tname, task in self.tasks.items():
            if task.goal not in goals:
                raise ValueError(f"tasks.{tname}.goal: unknown goal {task.goal!r}; world {self.world!r} has {goals}")
            for axis, (lo, hi), limit in (("x", task.start.x, hx), ("y", task.start.y, hy)):
                if lo < -limit or hi > limit:
                    raise ValueError(
                        f"tasks.{tname}.start.{axis}: [{lo}, {hi}] leaves the field, allowed within [{-limit}, {limit}]"
                    )
            if abs(task.target.x) > hx or abs(task.target.y) > hy:
                raise ValueError(f"tasks.{tname}.target: ({task.target.x}, {task.target.y}) is off the field")
        return self


def parse_scenario(data: dict[str, Any], source: str) -> Scenario:
    """Validate a scenario's parsed TOML; `source` names it in error messages."""
    try:
        return Scenario.model_validate(data)
    except ValidationError as e:
        problems = []
        for err in e.errors():
            msg = err["msg"].removeprefix("Value error, ")
            if not err["loc"]:
                problems.append(msg)  # whole-file checks name their own fields
                continue
            loc = ".".join(str(p) for p in err["loc"])
            shown = repr(err.get("input"))
            got = f" (got {shown})" if err["type"] != "missing" and len(shown) <= 60 else ""
            problems.append(f"{loc}: {msg}{got}")
        raise ScenarioError(f"scenario {source}: " + "; ".join(problems)) from None


def load_scenario_file(path: Path) -> Scenario:
    """Read and validate one scenario TOML file."""
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except OSError as e:
        raise ScenarioError(f"scenario {path}: cannot read it: {e}") from None
    except tomllib.TOMLDecodeError as e:
        raise ScenarioError(f"scenario {path}: not valid TOML: {e}") from None
    return parse_scenario(data, str(path))


def load_scenario(name: str) -> Scenario:
    """The shipped scenario `name`, validated; an unknown name gets an error listing the allowed ones."""
    if name not in SCENARIO_NAMES:
        raise ScenarioError(f"unknown scenario {name!r}; allowed: {list(SCENARIO_NAMES)}")
    scenario = load_scenario_file(SCENARIO_DIR / f"{name}.toml")
    if scenario.name != name:
        raise ScenarioError(f"scenario file {name}.toml: name: must be {name!r}, got {scenario.name!r}")
    return scenario


def list_scenarios() -> list[Scenario]:
    """Every shipped scenario, in `SCENARIO_NAMES` order."""
    return [load_scenario(n) for n in SCENARIO_NAMES]
