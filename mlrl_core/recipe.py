"""A recipe: the declarative description of a hierarchy, from which the S3, S4, S5 and S6 structures are built.

A recipe lists layers. Each names its level, its state space (a grid over observation variables, a union or
product of such, or an `Activation` of lower layers' modules), its action space (motor commands, the modules of
lower layers, or one choice per actuator group at once), its learner with the learner's options, and its modules'
goals. It holds no learned numbers: `persistence.py` stores those beside it. Scenario files and checkpoints carry a
recipe as a plain dict (`recipe_dict.py`); `recipe_build.py` turns a recipe into a `Hierarchy` and a hierarchy back
into its recipe.

A recipe is checked when it is made, and every error names the field: `layers[2] ('L3').space.sources[0]:
unknown layer 'L9'`. Layers are kept in an order where each comes after the layers it depends on (its state's
sources, and the layers whose modules it activates); the order given is kept where it allows this.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace

from .construction import ConstructionConfig
from .hold import Timeouts
from .recipe_specs import (
    ActionSpec,
    ActivationSpec,
    BottomSpec,
    GridSpec,
    GroupSpec,
    LayerSpec,
    ModuleSpec,
    ModulesSpec,
    ParallelSpec,
    PrimitiveSpec,
    ProductSpec,
    RecipeError,
    SpaceSpec,
    UnionSpec,
    VariableSpec,
    join_path,
    module_names,
)


@dataclass(frozen=True)
class HierarchyRecipe:
    """A whole hierarchy: its layers, and optionally how S3's automatic construction grows it."""

    layers: tuple[LayerSpec, ...]
    """The layers; kept in an order where each follows the layers it depends on."""
    auto: ConstructionConfig | None = None
    """S3: grow levels above the declared bottom layer by coverage and stacking (`recipe_build.auto_construction`)."""
    timeouts: Timeouts | None = None
    """How long the layers hold their actions when the hierarchy runs (`Hierarchy.timeouts`); None: the
    controller's defaults. An `auto` recipe holds as its construction explores (`ConstructionConfig.timeouts`):
    left out, they are filled in from auto, and given, they must agree with it."""

    def __post_init__(self) -> None:
        layers = tuple(self.layers)
        if not layers:
            raise RecipeError("layers", "a hierarchy needs at least one layer")
        if self.auto is not None:
            held = self.auto.timeouts()
            if self.timeouts is not None and self.timeouts != held:
                raise RecipeError(
                    "timeouts",
                    f"{self.timeouts} differ from auto's {held} (its hold_timeout, macro_timeout, timeout_growth "
                    "and min_hold): an auto-built hierarchy runs with the holds it was built with; leave them out",
                )
            object.__setattr__(self, "timeouts", held)  # frozen: normalised once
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
                    raise RecipeError(
                        f"layers[{k}] ({la.id!r}).level",
                        f"{la.level} must lie above the level {by_id[d].level} of layer {d!r}, which it depends on",
                    )
        object.__setattr__(self, "layers", _dependency_order(layers, deps))  # frozen: normalised once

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
            raise RecipeError(
                f"{path}.modules", f"module {twice[0]}.{module_names(by_id[twice[0]])[twice[1]]} is listed twice"
            )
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
                raise RecipeError(
                    f"{where}.space.sources[{k}]", f"layer {src!r} has no modules whose activations could make a state"
                )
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
    "canonical_refs",
    "join_path",
    "module_names",
    "resolve",
]
