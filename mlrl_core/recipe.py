"""A recipe: the declarative description of a hierarchy, from which the S3, S4, S5 and S6 structures are built.

A recipe lists layers. Each names its level, its state space (a grid over observation variables, a union or
product of such, or an `Activation` of lower layers' modules), its action space (motor commands, the modules of
lower layers, or one choice per actuator group at once), its learner and its modules' goals. It holds no learned
numbers: `persistence.py` stores those beside it. Scenario files and checkpoints carry a recipe as a plain dict
(`recipe_dict.py`); `recipe_build.py` turns a recipe into a `Hierarchy` and a hierarchy back into its recipe.

A recipe is checked when it is made, and every error names the field: `layers[2] ('L3').space.sources[0]:
unknown layer 'L9'`. Layers are kept in an order where each comes after the layers it depends on (its state's
sources, and the layers whose modules it activates); the order given is kept where it allows this.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import ClassVar

from .activation import MODES
from .construction import ConstructionConfig
from .learners import LEARNERS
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
    name: str = ""
    """The space's name in the UI; empty means "<mode> of <sources joined by +>"."""

    def __post_init__(self) -> None:
        sources = _names(self, "sources", self.sources)
        twice = next((s for k, s in enumerate(sources) if s in sources[:k]), None)
        if twice is not None:
            raise RecipeError("sources", f"layer {twice!r} is listed twice")
        if self.mode not in MODES:
            raise RecipeError("mode", f"must be one of {list(MODES)}, got {self.mode!r}")
        if self.mode == "winner" and len(sources) != 1:
            raise RecipeError("sources", f"winner reads one layer, got {len(sources)}; use multiplicative or "
                              "complementary for several")  # fmt: skip
        if not isinstance(self.levels, int) or self.levels < 2:
            raise RecipeError("levels", f"must be an integer of at least 2, got {self.levels!r}")
        if self.threshold is not None:
            if self.mode != "pattern" or not 0.0 < self.threshold <= 1.0:
                raise RecipeError("threshold", f"makes a binary pattern: mode must be pattern and the threshold lie "
                                  f"in (0, 1], got {self.threshold} with mode {self.mode}")  # fmt: skip
            if self.levels != 2:
                raise RecipeError("levels", f"a thresholded pattern is binary, so levels must be 2, got {self.levels}")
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
        goal = tuple(sorted(set(self.goal)))
        if not goal or any(not isinstance(s, int) or s < 0 for s in goal):
            raise RecipeError("goal", f"needs at least one non-negative state index, got {list(self.goal)!r}")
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
    learner: str = "model_based"
    """How its modules learn: model_based (value iteration on counts) or q_learning."""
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
        if self.learner not in LEARNERS:
            raise RecipeError("learner", f"must be one of {sorted(LEARNERS)}, got {self.learner!r}")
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


@dataclass(frozen=True)
class HierarchyRecipe:
    """A whole hierarchy: its layers, and optionally how S3's automatic construction grows it."""

    layers: tuple[LayerSpec, ...]
    """The layers; kept in an order where each follows the layers it depends on."""
    auto: ConstructionConfig | None = None
    """S3: grow levels above the declared bottom layer by coverage and stacking (`recipe_build.construction`)."""

    def __post_init__(self) -> None:
        layers = tuple(self.layers)
        if not layers:
            raise RecipeError("layers", "a hierarchy needs at least one layer")
        ids = [la.id for la in layers]
        twice = next((k for k, i in enumerate(ids) if i in ids[:k]), None)
        if twice is not None:
            raise RecipeError(f"layers[{twice}].id", f"{ids[twice]!r} is taken by an earlier layer")
        by_id = dict(zip(ids, layers, strict=True))
        layers = tuple(_canonical_actions(la, by_id, f"layers[{k}] ({la.id!r})") for k, la in enumerate(layers))
        by_id = dict(zip(ids, layers, strict=True))
        deps = {la.id: _dependencies(la, by_id, f"layers[{k}] ({la.id!r})") for k, la in enumerate(layers)}
        _check_acyclic(ids, deps)
        for k, la in enumerate(layers):
            for d in deps[la.id]:
                if by_id[d].level >= la.level:
                    raise RecipeError(f"layers[{k}] ({la.id!r}).level", f"{la.level} must lie above the level "
                                      f"{by_id[d].level} of layer {d!r}, which it depends on")  # fmt: skip
        _set(self, "layers", _dependency_order(layers, deps))

    def layer(self, layer_id: str) -> LayerSpec:
        """The layer with this id."""
        for la in self.layers:
            if la.id == layer_id:
                return la
        raise KeyError(f"no layer {layer_id!r}; the recipe has {[la.id for la in self.layers]}")


def _groups(actions: ActionSpec) -> tuple[GroupSpec, ...]:
    return actions.groups if isinstance(actions, ParallelSpec) else (actions,)


def resolve(ref: str, by_id: dict[str, LayerSpec], where: str) -> list[tuple[str, int]]:
    """The (layer id, module index) pairs that a reference in `ModulesSpec.modules` stands for."""
    if ref in by_id:
        layer = by_id[ref]
        if not layer.modules:
            raise RecipeError(where, f"layer {ref!r} has no modules to activate")
        return [(ref, k) for k in range(len(layer.modules))]
    layer_id, _, name = ref.partition(".")
    if layer_id not in by_id:
        raise RecipeError(where, f"unknown layer {layer_id!r}; the recipe has {list(by_id)}")
    names = module_names(by_id[layer_id])
    if name not in names:
        raise RecipeError(where, f"layer {layer_id!r} has no module {name!r}; its modules are {names}")
    return [(layer_id, names.index(name))]


def _canonical_actions(layer: LayerSpec, by_id: dict[str, LayerSpec], where: str) -> LayerSpec:
    """The layer with every `ModulesSpec` written the one way `recipe_of` writes it: whole layers by layer id."""
    groups = []
    for g, group in enumerate(_groups(layer.actions)):
        if not isinstance(group, ModulesSpec):
            groups.append(group)
            continue
        path = f"{where}.actions" + (f".groups[{g}]" if isinstance(layer.actions, ParallelSpec) else "")
        pairs = [p for k, ref in enumerate(group.modules) for p in resolve(ref, by_id, f"{path}.modules[{k}]")]
        twice = next((p for k, p in enumerate(pairs) if p in pairs[:k]), None)
        if twice is not None:
            raise RecipeError(f"{path}.modules", f"module {twice[0]}.{module_names(by_id[twice[0]])[twice[1]]} is "
                              "listed twice")  # fmt: skip
        groups.append(ModulesSpec(tuple(canonical_refs(pairs, {i: module_names(la) for i, la in by_id.items()}))))
    actions = ParallelSpec(tuple(groups)) if isinstance(layer.actions, ParallelSpec) else groups[0]
    return layer if actions == layer.actions else replace(layer, actions=actions)


def canonical_refs(pairs: Sequence[tuple[str, int]], names: dict[str, list[str]]) -> list[str]:
    """References for (layer id, module index) pairs: a layer id where all its modules follow in order."""
    out, p = [], 0
    while p < len(pairs):
        layer_id, k = pairs[p]
        n = len(names[layer_id])
        if k == 0 and list(pairs[p : p + n]) == [(layer_id, j) for j in range(n)]:
            out.append(layer_id)
            p += n
        else:
            out.append(f"{layer_id}.{names[layer_id][k]}")
            p += 1
    return out


def _dependencies(layer: LayerSpec, by_id: dict[str, LayerSpec], where: str) -> list[str]:
    """Ids of the layers `layer` reads or activates, each once."""
    out: list[str] = []
    if isinstance(layer.space, ActivationSpec):
        for k, src in enumerate(layer.space.sources):
            if src not in by_id:
                raise RecipeError(f"{where}.space.sources[{k}]", f"unknown layer {src!r}; the recipe has {list(by_id)}")
            if not by_id[src].modules:
                raise RecipeError(f"{where}.space.sources[{k}]", f"layer {src!r} has no modules whose activations "
                                  "could make a state")  # fmt: skip
            out.append(src)
    for group in _groups(layer.actions):
        if isinstance(group, ModulesSpec):
            out += [ref.partition(".")[0] for ref in group.modules]
    return list(dict.fromkeys(out))


def _check_acyclic(ids: Sequence[str], deps: dict[str, list[str]]) -> None:
    state: dict[str, int] = {}  # 1: on the current path, 2: done

    def visit(node: str, path: list[str]) -> None:
        state[node] = 1
        for d in deps[node]:
            if state.get(d) == 1:
                cycle = path[path.index(d) :] + [node, d] if d in path else [node, d]
                raise RecipeError("layers", f"cycle of dependencies: {' -> '.join(cycle)}")
            if d not in state:
                visit(d, path + [node])
        state[node] = 2

    for i in ids:
        if i not in state:
            visit(i, [])


def _dependency_order(layers: Sequence[LayerSpec], deps: dict[str, list[str]]) -> tuple[LayerSpec, ...]:
    """Each layer after its dependencies; otherwise the given order."""
    placed: list[LayerSpec] = []
    done: set[str] = set()
    rest = list(layers)
    while rest:
        k = next(k for k, la in enumerate(rest) if all(d in done for d in deps[la.id]))
        done.add(rest[k].id)
        placed.append(rest.pop(k))
    return tuple(placed)


__all__ = [
    "ActionSpec",
    "ActivationSpec",
    "BottomSpec",
    "GridSpec",
    "GroupSpec",
    "HierarchyRecipe",
    "LayerSpec",
    "ModuleSpec",
    "ModulesSpec",
    "ParallelSpec",
    "PrimitiveSpec",
    "ProductSpec",
    "RecipeError",
    "SpaceSpec",
    "UnionSpec",
    "VariableSpec",
]
