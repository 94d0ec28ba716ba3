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

SCENARIO_NAMES: tuple[str, ...] = ("navigation", "shooting", "kicker", "coach")
"""Scenarios shipped with the lab, one TOML file each in this package, in the paper's order (S3-S6)."""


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
    hold_timeout: int = Field(31, ge=1)
    """Control steps a bottom-layer action is held at most while the state does not change (mlrl_core.hold)."""
    min_hold: int = Field(1, ge=1)
    """Control steps a bottom-layer action is held at least, so jitter across a cell border is no transition."""
    macro_timeout: int = Field(91, ge=1)
    """Control steps a higher layer's choice of lower module is held at most."""
    max_levels: int = Field(6, ge=1)
    task_near_steps: float = Field(0.0, ge=0.0)
    """In a task, each module picks at random among its actions within this many discounted transitions of the
    best (mlrl_core.control.Greedy.near); 0 takes the best only."""
    learner: Literal["model_based", "q_learning"] = "model_based"
    """How the modules learn: value iteration on the layer's counts, or the paper's Q-learning."""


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


class BallStartSpec(_Strict):
    """Where the ball starts: uniform in x and y (m), at rest."""

    x: Span
    y: Span

    _check = field_validator("x", "y")(_ordered)


class StartSpec(_Strict):
    """Where a task's episodes start: uniform in x and y (m); heading relative to facing the goal, 180 = away."""

    x: Span
    y: Span
    heading_deg: Span
    ball: BallStartSpec | None = None
    """The ball's start, in worlds with a ball; without it the ball starts anywhere on the field."""

    _check = field_validator("x", "y", "heading_deg")(_ordered)


class TargetSpec(_Strict):
    """The pose at which the target observation is read; heading in degrees in the world frame, 0 = towards +x."""

    x: float
    y: float
    heading_deg: float
    ball: tuple[float, float] | None = None
    """Where the ball is when the target observation is read, in worlds with a ball."""


SuccessKind = Literal[
    "robot_in_front_of_goal", "robot_at_ball", "ball_in_goal", "ball_in_centre_circle", "opponent_contact"
]
BALL_KINDS = ("robot_at_ball", "ball_in_goal", "ball_in_centre_circle")


class SuccessSpec(_Strict):
    """A test on the world state (never on the sensors).

    - `robot_in_front_of_goal`: the robot within `radius` of the goal mouth on the field side, facing it within
      `angle_deg`;
    - `robot_at_ball`: the ball's centre within `radius` (default 0.4 m) of the robot's, within `angle_deg` of
      its heading: the ball is at the robot's front (chasing the ball, S6);
    - `ball_in_goal`: the ball's centre past the goal line, between the posts;
    - `ball_in_centre_circle`: the ball's centre inside the centre circle (`radius`, default the painted one);
    - `opponent_contact`: the robot touched the opponent during the last step (a failure test, in S6).
    """

    kind: SuccessKind
    radius: float | None = Field(None, gt=0.0)
    """robot_in_front_of_goal: default 1.0 m; robot_at_ball: 0.4 m; ball_in_centre_circle: the painted circle."""
    angle_deg: float = Field(30.0, gt=0.0, le=180.0)


class SensorNoiseSpec(_Strict):
    """Degraded sensing, to study robustness: applies to every seen centroid, each step."""

    noise_std: float = Field(0.0, ge=0.0, le=0.2)
    """Standard deviation of Gaussian noise added to each centroid coordinate (image fractions)."""
    dropout: float = Field(0.0, ge=0.0, lt=1.0)
    """Probability that an object in view reads as unseen in one camera at one step."""


class TaskSpec(_Strict):
    """A task: its start distribution, target pose, success test and time limit."""

    title: str = Field(min_length=1)
    description: str = ""
    goal: str = "blue"
    """The goal the start heading, target and success test refer to."""
    start: StartSpec
    target: TargetSpec
    success: SuccessSpec
    failure: SuccessSpec | None = None
    """A test that ends the episode unsuccessfully when it holds, e.g. touching the opponent (S6)."""
    opponent: bool = False
    """Whether the opponent plays in this task (worlds with one); otherwise it waits off the field."""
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
    sensors: SensorNoiseSpec = SensorNoiseSpec()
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
            self._fits_bodies(tname, task, variant.world.ball is not None, variant.world.opponent is not None)
            if task.start.ball is not None:
                for axis, (lo, hi), limit in (("x", task.start.ball.x, hx), ("y", task.start.ball.y, hy)):
                    if lo < -limit or hi > limit:
                        raise ValueError(
                            f"tasks.{tname}.start.ball.{axis}: [{lo}, {hi}] leaves the field, "
                            f"allowed within [{-limit}, {limit}]"
                        )
        return self

    def _fits_bodies(self, tname: str, task: TaskSpec, has_ball: bool, has_opponent: bool) -> None:
        tests = [("success", task.success)] + ([("failure", task.failure)] if task.failure is not None else [])
        for key, test in tests:
            if test.kind in BALL_KINDS and not has_ball:
                raise ValueError(f"tasks.{tname}.{key}.kind: {test.kind!r} needs a ball; world {self.world!r} has none")
            if test.kind == "opponent_contact" and not has_opponent:
                raise ValueError(f"tasks.{tname}.{key}.kind: 'opponent_contact' needs a world with an opponent")
        if not has_ball and (task.start.ball is not None or task.target.ball is not None):
            raise ValueError(f"tasks.{tname}: start.ball and target.ball need a ball; world {self.world!r} has none")
        if task.opponent and not has_opponent:
            raise ValueError(f"tasks.{tname}.opponent: world {self.world!r} has no opponent")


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
