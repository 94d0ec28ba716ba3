"""The parts of a recipe (`recipe.py`): state spaces, action spaces, modules and layers as frozen dataclasses.

Each checks its own fields when it is made and raises a `RecipeError` naming the field; references between
layers are checked by the `HierarchyRecipe` that holds them. Empty names are filled in as the core names the
object it stands for, so a recipe holds the names its hierarchy will show.
"""

from __future__ import annotations

import operator
import re
from collections.abc import Sequence
from dataclasses import dataclass
from typing import ClassVar

from .activation import ShapeError, check_shape
from .learners import LearnerOptions, learner_options
from .variables import Variable

_DEFAULT_MODULE_ID = re.compile(r"m\d+")


class RecipeError(ValueError):
    """A recipe that cannot be made or built; `field` is the dotted path to what is wrong."""

    def __init__(self, field: str, problem: str) -> None:
        self.field = field
        self.problem = problem
        super().__init__(f"{field}: {problem}" if field else problem)

    def within(self, prefix: str) -> RecipeError:
        """The same error seen from one level further out, e.g. `layers[0].` + `space.bins`."""
        return RecipeError(join_path(prefix, self.field), self.problem)


def join_path(prefix: str, field: str) -> str:
    """`prefix.field`, or `prefix[3]` for an index."""
    if not prefix or not field:
        return prefix or field
    return prefix + field if field.startswith("[") else f"{prefix}.{field}"


def _set(obj: object, name: str, value: object) -> None:
    object.__setattr__(obj, name, value)  # normalising a frozen dataclass in __post_init__


def _names(obj: object, name: str, values: Sequence[str], *, least: int = 1) -> tuple[str, ...]:
    """A tuple of non-empty strings, stored back on `obj`."""
    out = tuple(values)
    if len(out) < least:
        raise RecipeError(name, f"needs at least {least} entries, got {len(out)}")
    for k, v in enumerate(out):
        if not isinstance(v, str) or not v:
            raise RecipeError(f"{name}[{k}]", f"must be a non-empty string, got {v!r}")
    _set(obj, name, out)
    return out


def _numbers(name: str, given: object) -> tuple[float, ...]:
    """A list of numbers as a tuple of floats."""
    if isinstance(given, str | bytes) or not isinstance(given, Sequence):
        raise RecipeError(name, f"must be a list of numbers, got {given!r}")
    if any(isinstance(c, bool) or not isinstance(c, int | float) for c in given):
        raise RecipeError(name, f"must be a list of numbers, got {list(given)!r}")
    return tuple(float(c) for c in given)


@dataclass(frozen=True)
class VariableSpec:
    """An observation variable as plain data, for files: a checkpoint stores the variables its hierarchy reads."""

    name: str
    """The variable's name, the key in every observation."""
    low: float
    """The low end of its range."""
    high: float
    """The high end of its range."""
    doc: str = ""
    """What it measures, for people."""

    def __post_init__(self) -> None:
        try:
            self.build()
        except ValueError as e:
            raise RecipeError("", str(e)) from None

    def build(self) -> Variable:
        """The `Variable` this describes."""
        return Variable(self.name, self.low, self.high, self.doc)

    @classmethod
    def of(cls, variable: Variable) -> VariableSpec:
        """The description of `variable`."""
        return cls(variable.name, variable.low, variable.high, variable.doc)


@dataclass(frozen=True)
class GridSpec:
    """A regular grid over 1 to 3 observation variables (`Grid`), e.g. the 9x9 grid of an image centroid."""

    kind: ClassVar[str] = "grid"
    variables: tuple[str, ...]
    """Names of the observation variables, the first varying slowest."""
    bins: int | tuple[int, ...] = 9
    """Cells per variable: one number for every variable, or one per variable."""
    lost: bool = False
    """Add a last state for "not seen" (a variable reads NaN); without it such an observation is not placed."""
    name: str = ""
    """The space's name in the UI; empty means the variable names joined by " x "."""

    def __post_init__(self) -> None:
        names = _names(self, "variables", self.variables)
        if len(names) > 3:
            raise RecipeError("variables", f"a grid takes 1 to 3 variables, got {len(names)}")
        bins = (self.bins,) * len(names) if isinstance(self.bins, int) else tuple(self.bins)
        if len(bins) != len(names) or any(not isinstance(b, int) or b < 1 for b in bins):
            raise RecipeError("bins", f"needs a positive number of cells per variable {list(names)}, got {self.bins!r}")
        _set(self, "bins", bins)
        _set(self, "name", self.name or " x ".join(names))


@dataclass(frozen=True)
class UnionSpec:
    """The states of `a` where `a` places the observation, else those of `b` (`Union`, the S3 space)."""

    kind: ClassVar[str] = "union"
    a: BottomSpec
    """The space tried first, e.g. the perspective camera's grid."""
    b: BottomSpec
    """The space used where `a` cannot place the observation, e.g. the omni camera's grid."""
    name: str = ""
    """The space's name in the UI; empty means "a | b"."""

    def __post_init__(self) -> None:
        _set(self, "name", self.name or f"{self.a.name} | {self.b.name}")


@dataclass(frozen=True)
class ProductSpec:
    """The direct product of two spaces (`Product`)."""

    kind: ClassVar[str] = "product"
    a: BottomSpec
    """The first factor; its state varies slowest."""
    b: BottomSpec
    """The second factor."""
    name: str = ""
    """The space's name in the UI; empty means "a x b"."""

    def __post_init__(self) -> None:
        _set(self, "name", self.name or f"{self.a.name} x {self.b.name}")


BottomSpec = GridSpec | UnionSpec | ProductSpec
"""A state space read from the observation: the bottom level's."""


@dataclass(frozen=True)
class ActivationSpec:
    """A higher layer's state from lower modules' goal state activations (`Activation`, DESIGN 3.4)."""

    kind: ClassVar[str] = "activation"
    sources: tuple[str, ...]
    """Ids of the lower layers whose modules' activations make the state."""
    mode: str = "winner"
    """One of winner (one source), pattern, multiplicative, complementary."""
    levels: int = 2
    """pattern: each activation quantised into this many equal steps."""
    threshold: float | None = None
    """pattern: instead of equal steps, 1 where g >= threshold and 0 elsewhere (a binary pattern)."""
    cuts: tuple[float, ...] | None = None
    """pattern: instead of equal steps, a module's level is the number of these cuts <= g (increasing, in (0, 1]);
    (theta, 1.0) reads far / near / goal (S6). `levels` becomes len(cuts) + 1."""
    name: str = ""
    """The space's name in the UI; empty means "<mode> of <sources joined by +>"."""

    def __post_init__(self) -> None:
        sources = _names(self, "sources", self.sources)
        twice = next((s for k, s in enumerate(sources) if s in sources[:k]), None)
        if twice is not None:
            raise RecipeError("sources", f"layer {twice!r} is listed twice")
        if not isinstance(self.levels, int) or isinstance(self.levels, bool):
            raise RecipeError("levels", f"must be an integer of at least 2, got {self.levels!r}")
        if self.cuts is not None:
            _set(self, "cuts", _numbers("cuts", self.cuts))
        try:
            levels = check_shape(self.mode, len(sources), self.levels, self.threshold, self.cuts)
        except ShapeError as e:
            raise RecipeError(e.field, e.problem) from None
        _set(self, "levels", levels)
        _set(self, "name", self.name or f"{self.mode} of {'+'.join(sources)}")


SpaceSpec = BottomSpec | ActivationSpec
"""A layer's state space."""


@dataclass(frozen=True)
class PrimitiveSpec:
    """Discrete motor commands of one actuator group (`Primitive`), e.g. the 3x3 wheel commands."""

    kind: ClassVar[str] = "primitive"
    actuator: str
    """The actuator group's name, the key of its command, e.g. "wheels"."""
    labels: tuple[str, ...]
    """One label per command, e.g. "-,+" for left wheel back, right wheel forward."""
    rest: int = 0
    """Index of the command held once a goal is reached (the wheels' stop)."""

    def __post_init__(self) -> None:
        if not isinstance(self.actuator, str) or not self.actuator:
            raise RecipeError("actuator", f"must be a non-empty string, got {self.actuator!r}")
        labels = _names(self, "labels", self.labels)
        if not isinstance(self.rest, int) or not 0 <= self.rest < len(labels):
            raise RecipeError("rest", f"must index one of the {len(labels)} commands, got {self.rest!r}")


@dataclass(frozen=True)
class ModulesSpec:
    """Behaviour activation of one lower module per action (`Modules`)."""

    kind: ClassVar[str] = "modules"
    modules: tuple[str, ...]
    """Ids of lower layers, meaning all their modules in order, or of single modules ("layer.m3", "layer.name")."""

    def __post_init__(self) -> None:
        _names(self, "modules", self.modules)


GroupSpec = PrimitiveSpec | ModulesSpec
"""One actuator group of a parallel action."""


@dataclass(frozen=True)
class ParallelSpec:
    """One choice per actuator group at once (`Parallel`, S5): e.g. one vehicle and one kicker module."""

    kind: ClassVar[str] = "parallel"
    groups: tuple[GroupSpec, ...]
    """The groups, at least two; the action is one choice in each."""

    def __post_init__(self) -> None:
        _set(self, "groups", tuple(self.groups))
        if len(self.groups) < 2:
            raise RecipeError("groups", f"a parallel action needs at least two groups, got {len(self.groups)}")


ActionSpec = PrimitiveSpec | ModulesSpec | ParallelSpec
"""A layer's action space."""


@dataclass(frozen=True)
class ModuleSpec:
    """A learning module: its goal set in its layer's state space, and an optional designer's name."""

    goal: tuple[int, ...]
    """The goal states, as indices of the layer's state space."""
    name: str = ""
    """Gives the module the id "<layer>.<name>" instead of "<layer>.m<k>", e.g. "vehicle.chase_ball"."""

    def __post_init__(self) -> None:
        given = list(self.goal)
        try:  # numpy integers too, but not True/False
            goal = (
                tuple(sorted({operator.index(s) for s in given})) if not any(isinstance(s, bool) for s in given) else ()
            )
        except TypeError:
            goal = ()
        if not goal or goal[0] < 0:
            raise RecipeError("goal", f"needs at least one non-negative state index, got {given!r}")
        _set(self, "goal", goal)
        if not isinstance(self.name, str) or (self.name and not re.fullmatch(r"[A-Za-z_][\w-]*", self.name)):
            raise RecipeError("name", f"must be empty or a word (letters, digits, _ and -), got {self.name!r}")
        if _DEFAULT_MODULE_ID.fullmatch(self.name):
            raise RecipeError("name", f"{self.name!r} looks like an index-made id; leave it empty for that")


@dataclass(frozen=True)
class LayerSpec:
    """A layer: modules sharing one state space, one action space and one model."""

    id: str
    """The layer's id, unique in the hierarchy; module ids start with it."""
    level: int
    """Its rank, 1 at the bottom; a layer depends only on layers of lower levels."""
    space: SpaceSpec
    """Its state space: read from the observation at level 1, an activation of lower modules above."""
    actions: ActionSpec
    """Its action space: motor commands, lower modules, or one choice per group at once."""
    learner: str | LearnerOptions = "model_based"
    """How its modules learn, and with which options: model_based (value iteration on counts) or q_learning. A
    name alone means that learner's default options; the spec holds the options either way."""
    gamma: float = 0.9
    """Discount per (macro) transition."""
    modules: tuple[ModuleSpec, ...] = ()
    """Its modules, in order; a layer that others read or activate needs at least one."""

    def __post_init__(self) -> None:
        if not isinstance(self.id, str) or not re.fullmatch(r"[A-Za-z_][\w-]*", self.id):
            raise RecipeError("id", f"must be a word (letters, digits, _ and -), got {self.id!r}")
        if not isinstance(self.level, int) or self.level < 1:
            raise RecipeError("level", f"must be a positive integer, got {self.level!r}")
        if isinstance(self.space, ActivationSpec) and self.level < 2:
            raise RecipeError("level", "a layer whose state is an activation of lower modules sits at level 2 or up")
        if not isinstance(self.space, ActivationSpec) and self.level != 1:
            raise RecipeError("level", f"a layer that reads the observation belongs to level 1, got {self.level}")
        try:
            _set(self, "learner", learner_options(self.learner))
        except ValueError as e:
            raise RecipeError("learner", str(e)) from None
        if not 0.0 < self.gamma < 1.0:
            raise RecipeError("gamma", f"must lie in (0, 1), got {self.gamma}")
        _set(self, "modules", tuple(self.modules))
        names = module_names(self)
        twice = next((k for k, n in enumerate(names) if n in names[:k]), None)
        if twice is not None:
            raise RecipeError(f"modules[{twice}].name", f"{names[twice]!r} is taken by an earlier module")


def module_names(layer: LayerSpec) -> list[str]:
    """What follows "<layer>." in each module's id: its name, or m<k>."""
    return [m.name or f"m{k}" for k, m in enumerate(layer.modules)]
