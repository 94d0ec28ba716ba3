"""From a recipe to a hierarchy and back: `build`, `recipe_of`, and S3's automatic construction from a recipe.

`build` makes the layers in the recipe's dependency order, each with its modules, so that an `Activation` finds
its sources' modules and a `Modules` action the modules it activates. Every module is planned on its layer's
(still empty) model, so g = 1 on its goal from the start; learning, or `persistence.load`, fills in the rest.
`recipe_of` describes a hierarchy, however it was made, so that `recipe_of(build(r)) == r`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from .actions import ActionSpace, Modules, Parallel, Primitive
from .activation import Activation
from .construction import AutoConstruction, ConstructionConfig
from .hierarchy import Hierarchy
from .layer import Layer
from .learners import make_learner
from .module import LearningModule
from .recipe import (
    ActionSpec,
    ActivationSpec,
    BottomSpec,
    GridSpec,
    GroupSpec,
    HierarchyRecipe,
    LayerSpec,
    ModuleSpec,
    ModulesSpec,
    ParallelSpec,
    PrimitiveSpec,
    ProductSpec,
    RecipeError,
    SpaceSpec,
    UnionSpec,
    canonical_refs,
    resolve,
)
from .spaces import Grid, Product, StateSpace, Union
from .variables import Variable

Variables = Sequence[Variable] | Mapping[str, Variable]
"""The world's observation variables, as a list or by name."""


def _by_name(variables: Variables) -> dict[str, Variable]:
    out: dict[str, Variable] = {}
    for v in variables.values() if isinstance(variables, Mapping) else variables:
        if v.name in out and out[v.name] != v:
            raise RecipeError("variables", f"two different variables are named {v.name!r}")
        out[v.name] = v
    return out


def build_space(spec: BottomSpec, variables: Variables, path: str = "space") -> StateSpace:
    """The observation-reading state space that `spec` describes."""
    by_name = _by_name(variables)
    if isinstance(spec, GridSpec):
        for k, name in enumerate(spec.variables):
            if name not in by_name:
                raise RecipeError(
                    f"{path}.variables[{k}]", f"unknown variable {name!r}; the world has {sorted(by_name)}"
                )
        return Grid([by_name[n] for n in spec.variables], spec.bins, lost=spec.lost, name=spec.name)
    a = build_space(spec.a, by_name, f"{path}.a")
    b = build_space(spec.b, by_name, f"{path}.b")
    return Union(a, b, name=spec.name) if isinstance(spec, UnionSpec) else Product(a, b, name=spec.name)


def build(recipe: HierarchyRecipe, variables: Variables) -> Hierarchy:
    """The hierarchy `recipe` describes, over the world's observation variables, every module planned."""
    by_name = _by_name(variables)
    built: dict[str, Layer] = {}
    for i, spec in enumerate(recipe.layers):
        where = f"layers[{i}] ({spec.id!r})"
        space: StateSpace | Activation
        try:
            if isinstance(spec.space, ActivationSpec):
                a = spec.space
                sources = [built[s] for s in a.sources]
                space = Activation(
                    sources,
                    a.mode,  # type: ignore[arg-type]
                    levels=a.levels,
                    threshold=a.threshold,
                    cuts=a.cuts,
                    name=a.name,
                )
            else:
                space = build_space(spec.space, by_name, f"{where}.space")
            layer = Layer(
                spec.id,
                spec.level,
                space,
                _actions(spec.actions, recipe, built),
                gamma=spec.gamma,
                learner=make_learner(spec.learner),
            )
        except RecipeError:
            raise
        except ValueError as e:  # the core's own check, e.g. a pattern with too many states
            raise RecipeError(where, str(e)) from None
        for k, m in enumerate(spec.modules):
            if m.goal[-1] >= layer.n_states:
                raise RecipeError(
                    f"{where}.modules[{k}].goal",
                    f"state {m.goal[-1]} lies outside the layer's {layer.n_states} states (0 to {layer.n_states - 1})",
                )
            layer.add_module(frozenset(m.goal), name=m.name)
        layer.plan()
        built[spec.id] = layer
    return Hierarchy(list(built.values()), timeouts=recipe.timeouts)


def _actions(spec: ActionSpec, recipe: HierarchyRecipe, built: dict[str, Layer]) -> ActionSpace:
    if isinstance(spec, ParallelSpec):
        return Parallel(tuple(_group(g, recipe, built) for g in spec.groups))
    return _group(spec, recipe, built)


def _group(spec: GroupSpec, recipe: HierarchyRecipe, built: dict[str, Layer]) -> Primitive | Modules:
    if isinstance(spec, PrimitiveSpec):
        return Primitive(spec.actuator, spec.labels, spec.rest)
    by_id = {la.id: la for la in recipe.layers}
    pairs = [p for ref in spec.modules for p in resolve(ref, by_id, "modules")]
    return Modules(tuple(built[lid].modules[k] for lid, k in pairs))


def recipe_of(hierarchy: Hierarchy, *, auto: ConstructionConfig | None = None) -> HierarchyRecipe:
    """The recipe that rebuilds `hierarchy`'s structure (its layers, spaces, actions, module goals and timeouts)."""
    layers = []
    for i, layer in enumerate(hierarchy.layers):
        where = f"layers[{i}] ({layer.id!r})"
        modules = tuple(
            ModuleSpec(tuple(sorted(m.goal)), _name_of(m, f"{where}.modules[{k}]")) for k, m in enumerate(layer.modules)
        )
        layers.append(
            LayerSpec(
                layer.id,
                layer.level,
                _space_spec(layer.space, f"{where}.space"),
                _action_spec(layer.actions, hierarchy),
                layer.learner.options,
                layer.gamma,
                modules,
            )
        )
    return HierarchyRecipe(tuple(layers), auto, hierarchy.timeouts)


def _name_of(module: LearningModule, where: str) -> str:
    prefix, _, name = module.id.partition(".")
    if prefix != module.layer_id or not name:
        raise RecipeError(where, f"module id {module.id!r} does not start with its layer's id {module.layer_id!r}")
    return "" if name == f"m{module.index}" else name


def _space_spec(space: StateSpace | Activation, where: str) -> SpaceSpec:
    if isinstance(space, Activation):
        src = tuple(s.id for s in space.sources)
        return ActivationSpec(src, space.mode, space.levels, space.threshold, space.cuts, space.name)
    if isinstance(space, Grid):
        return GridSpec(tuple(v.name for v in space.variables), space.bins, space.lost, space.name)
    if isinstance(space, Union | Product):
        a = _space_spec(space.a, f"{where}.a")
        b = _space_spec(space.b, f"{where}.b")
        assert not isinstance(a, ActivationSpec) and not isinstance(b, ActivationSpec)
        return (UnionSpec if isinstance(space, Union) else ProductSpec)(a, b, space.name)
    raise RecipeError(
        where, f"a {type(space).__name__} space has no recipe; recipes know Grid, Union, Product and Activation"
    )


def _action_spec(actions: ActionSpace, hierarchy: Hierarchy) -> ActionSpec:
    if isinstance(actions, Parallel):
        return ParallelSpec(tuple(_group_spec(g, hierarchy) for g in actions.groups))
    return _group_spec(actions, hierarchy)


def _group_spec(group: Primitive | Modules, hierarchy: Hierarchy) -> GroupSpec:
    if isinstance(group, Primitive):
        return PrimitiveSpec(group.actuator, group.labels, group.rest)
    names = {la.id: [m.id.partition(".")[2] for m in la.modules] for la in hierarchy.layers}
    return ModulesSpec(tuple(canonical_refs([(m.layer_id, m.index) for m in group.modules], names)))


def variables_of(hierarchy: Hierarchy) -> tuple[Variable, ...]:
    """The observation variables the hierarchy's bottom layers read, each once, in order of first use."""
    out: dict[str, Variable] = {}
    for layer in hierarchy.layers:
        if not isinstance(layer.space, Activation):
            for v in layer.space.variables:
                if out.setdefault(v.name, v) != v:
                    raise RecipeError(
                        f"layer {layer.id!r}",
                        f"reads a variable {v.name!r} that differs from another layer's of that name",
                    )
    return tuple(out.values())


def auto_construction(recipe: HierarchyRecipe, variables: Variables, rng: np.random.Generator) -> AutoConstruction:
    """S3's learning stage for a recipe that declares the bottom layer and an `auto` block."""
    if recipe.auto is None:
        raise RecipeError("auto", "missing; the recipe has no automatic construction to run (use build instead)")
    if len(recipe.layers) != 1:
        raise RecipeError(
            "layers",
            f"an auto recipe declares the bottom layer only; the construction grows the "
            f"rest, got {len(recipe.layers)} layers",
        )
    spec = recipe.layers[0]
    where = f"layers[0] ({spec.id!r})"
    checks = [
        (spec.id == "L1", "id", "must be 'L1', the id the construction gives its bottom layer"),
        (not spec.modules, "modules", "must be empty: the construction assigns the modules"),
        (isinstance(spec.actions, PrimitiveSpec), "actions", "must be motor commands (kind primitive)"),
        (
            spec.learner == recipe.auto.learner,
            "learner",
            f"{spec.learner} differs from auto.learner {recipe.auto.learner}",
        ),
        (spec.gamma == recipe.auto.gamma, "gamma", f"{spec.gamma} differs from auto.gamma {recipe.auto.gamma}"),
    ]
    for ok, name, problem in checks:
        if not ok:
            raise RecipeError(f"{where}.{name}", problem)
    assert isinstance(spec.actions, PrimitiveSpec) and not isinstance(spec.space, ActivationSpec)
    acts = Primitive(spec.actions.actuator, spec.actions.labels, spec.actions.rest)
    return AutoConstruction(build_space(spec.space, variables, f"{where}.space"), acts, recipe.auto, rng)


__all__ = ["build", "build_space", "auto_construction", "recipe_of", "variables_of"]
