"""Recipes: the S3, S4, S5 and S6 structures built from declarative descriptions, and described back."""

import json
import math
import tomllib
from dataclasses import replace

import numpy as np
import pytest

from mlrl_core import (
    LOST,
    Controller,
    Explorer,
    Hierarchy,
    Layer,
    ModelBasedOptions,
    Primitive,
    QLearningOptions,
    StateSpace,
    Timeouts,
    Variable,
)
from mlrl_core import wheel_labels as wheels
from mlrl_core.recipe import (
    ActivationSpec,
    GridSpec,
    HierarchyRecipe,
    LayerSpec,
    ModuleSpec,
    ModulesSpec,
    ParallelSpec,
    PrimitiveSpec,
    RecipeError,
    UnionSpec,
)
from mlrl_core.recipe_build import auto_construction, build, recipe_of
from mlrl_core.recipe_dict import from_dict, to_dict

from .test_construction import CONFIG
from .worlds import RoomsWorld

WHEELS = PrimitiveSpec("wheels", wheels(), rest=4)
UNIT = ("ball_persp", "ball_omni", "goal_persp", "goal_omni", "ball", "paddle", "contact")
VARS = [Variable(f"{n}_{a}", 0.0, 1.0) for n in UNIT for a in "xy"] + [Variable("a_dx", -9, 9), Variable("a_dy", -9, 9)]
VARS += [Variable(f"{n}_d{a}", -9, 9) for n in "bc" for a in "xy"]


def layer(id, level, space, actions, goals=(), names=(), **kw) -> LayerSpec:
    """A layer whose modules each have one goal state; `names` gives them designer names."""
    names = tuple(names) or ("",) * len(goals)
    return LayerSpec(id, level, space, actions, modules=tuple(map(ModuleSpec, ((g,) for g in goals), names)), **kw)


def upper(id, level, sources, mode, activates, goals, **kw) -> LayerSpec:
    """A layer on an activation of `sources` that activates the modules of `activates`."""
    return layer(id, level, ActivationSpec(tuple(sources), mode, **kw), ModulesSpec(tuple(activates)), goals)


def grid(name: str, bins=9, lost=False) -> GridSpec:
    return GridSpec((f"{name}_x", f"{name}_y"), bins, lost, name)


def s3_recipe() -> HierarchyRecipe:
    bottom = layer("L1", 1, UnionSpec(grid("goal_persp"), grid("goal_omni")), WHEELS, range(0, 160, 4))
    stacked = [
        upper(f"L{k}", k, [f"L{k - 1}"], "winner", [f"L{k - 1}"], range(n)) for k, n in ((2, 15), (3, 4), (4, 1))
    ]
    return HierarchyRecipe((bottom, *stacked))


def s4_recipe() -> HierarchyRecipe:
    bottoms = [layer(n, 1, grid(n, lost=True), WHEELS, (0, 40, 80)) for n in UNIT[:4]]
    persp, omni = UNIT[:4:2], UNIT[1:4:2]
    return HierarchyRecipe(
        (
            *bottoms,
            upper("BG", 2, persp, "multiplicative", persp, [5]),
            upper("ball", 2, (persp[0], omni[0]), "complementary", (persp[0], omni[0]), (0, 3)),
            upper("goal", 2, (persp[1], omni[1]), "complementary", (persp[1], omni[1]), [1]),
            upper("shoot", 3, ("ball", "goal"), "multiplicative", ("BG", "ball", "goal"), [0]),
        )
    )


def s5_recipe() -> HierarchyRecipe:
    vehicle = ("chase_ball", "goal_front", "centre_circle", "reach_goal")
    paddle = PrimitiveSpec("paddle", ("back", "hold", "kick"), 1)
    both = ParallelSpec((ModulesSpec(("vehicle",)), ModulesSpec(("kicker",))))
    return HierarchyRecipe(
        (
            layer("vehicle", 1, grid("ball", lost=True), WHEELS, (4, 13, 22, 31), vehicle),
            layer(
                "kicker", 1, GridSpec(("paddle_x", "contact_x"), (3, 2)), paddle, (0, 1, 2), ("catch", "kick", "home")
            ),
            layer("coordinator", 2, ActivationSpec(("vehicle", "kicker"), "pattern"), both, [127]),
        )
    )


def s6_recipe(threshold: float | None = None, cuts: tuple[float, ...] | None = None) -> HierarchyRecipe:
    move = PrimitiveSpec("move", tuple("NSEW."))
    subtasks = [
        layer(f"C{k}", 1, GridSpec((f"{n}_dx", f"{n}_dy")), move, [40], [f"reach_{n}"])
        for k, n in enumerate("abc", start=1)
    ]
    pattern = {"levels": 3} if threshold is None else {"threshold": threshold}
    if cuts is not None:
        pattern = {"cuts": cuts}
    goal = [8 if threshold is None else 3]
    tasks = [
        upper(f"T{k}", 2, uses, "pattern", uses, goal, **pattern) for k, uses in ((2, ("C1", "C2")), (3, ("C2", "C3")))
    ]
    return HierarchyRecipe((*subtasks, *tasks))


def s5_tuned() -> HierarchyRecipe:
    """S5 with learners away from their defaults: the options are part of each layer's description."""
    vehicle, kicker, coordinator = s5_recipe().layers
    return HierarchyRecipe(
        (
            replace(vehicle, learner=QLearningOptions(alpha=0.5, replay_sweeps=3)),
            replace(kicker, learner="q_learning"),
            replace(coordinator, learner=ModelBasedOptions(tol=1e-3)),
        )
    )


def s6_stepwise() -> HierarchyRecipe:
    """S6 as the coach makes it: a hierarchy that decides on every step."""
    return HierarchyRecipe(s6_recipe().layers, timeouts=Timeouts(bottom=1, macro=1))


ALL = [
    s3_recipe,
    s4_recipe,
    s5_recipe,
    s5_tuned,
    s6_recipe,
    lambda: s6_recipe(0.5),
    lambda: s6_recipe(cuts=(0.3, 1.0)),
    s6_stepwise,
]


@pytest.mark.parametrize("make", ALL, ids=["S3", "S4", "S5", "S5-tuned", "S6", "S6-binary", "S6-cuts", "S6-timeouts"])
def test_round_trips_through_hierarchy_dict_and_json(make) -> None:
    r = make()
    assert recipe_of(build(r, VARS)) == r
    assert from_dict(to_dict(r)) == r
    assert from_dict(json.loads(json.dumps(to_dict(r)))) == r


def test_a_layer_is_built_with_its_learners_options_and_a_name_means_the_defaults() -> None:
    r = s5_tuned()
    assert r.layer("kicker").learner == QLearningOptions()  # given by name
    h = build(r, VARS)
    assert h.layer("vehicle").learner.options == QLearningOptions(alpha=0.5, replay_sweeps=3)
    assert h.layer("kicker").learner.options == QLearningOptions(alpha=0.2, replay_sweeps=20)
    assert h.layer("coordinator").learner.options == ModelBasedOptions(tol=1e-3)
    layers = to_dict(r)["layers"]
    assert layers[0]["learner"] == {"kind": "q_learning", "alpha": 0.5, "replay_sweeps": 3}
    assert layers[2]["learner"] == {"kind": "model_based", "tol": 1e-3}
    layers[0]["learner"] = "q_learning"  # as older files give it: the name alone
    assert from_dict({"layers": layers}).layer("vehicle").learner == QLearningOptions()


def test_s3_stacked_structure() -> None:
    h = build(s3_recipe(), VARS)
    assert [la.n_states for la in h.layers] == [162, 41, 16, 5]
    assert [la.actions.n for la in h.layers] == [9, 40, 15, 4]
    assert [la.n_modules for la in h.layers] == [40, 15, 4, 1]
    assert h.layer("L1").modules[1].goal == frozenset({4}) and h.top.id == "L4"
    # Planned on an empty model, each module knows only its goal: g = 1 there, 0 elsewhere.
    obs = {"goal_persp_x": 4.5 / 9, "goal_persp_y": 0.5 / 9, "goal_omni_x": 0.5, "goal_omni_y": 0.5}
    states = h.states(obs)
    assert states["L1"] == 4 * 9 and states["L2"] == 9  # cell (4,0) = state 36 is module 9's goal; L2 reads it
    g = h.activations(states)
    assert g["L1.m9"] == 1.0 and g["L1.m8"] == 0.0 and g["L2.m9"] == 1.0


def test_s4_decomposed_structure_survives_losing_the_perspective_view() -> None:
    h = build(s4_recipe(), VARS)
    assert [[la.id for la in lv] for lv in h.levels] == [list(UNIT[:4]), ["BG", "ball", "goal"], ["shoot"]]
    assert [h.layer(i).n_states for i in ("BG", "ball", "goal", "shoot")] == [4 * 4, 3 + 3 + 1, 7, 3 * 2]
    obs = {v.name: 4.5 / 9 for v in VARS}  # every object at cell (4,4) = state 40, module m1's goal
    assert h.states(obs)["ball"] == 1  # ball_persp.m1 wins
    lost = dict(obs, ball_persp_x=math.nan, ball_persp_y=math.nan)
    states = h.states(lost)
    assert states["ball_persp"] == 81  # the grid's "not seen" state
    assert states["ball"] == 3 + 1 and h.layer("ball").describe(4) == "ball_omni.m1 wins (complementary)"
    assert states["BG"] == 3 * 4 + 1  # ball_persp reads "no module" x goal_persp.m1
    assert h.layer("shoot").actions.n == 1 + 2 + 1


def test_s5_parallel_action_drives_both_actuator_groups() -> None:
    h = build(s5_recipe(), VARS)
    up = h.layer("coordinator")
    assert up.n_states == 2**7 and up.actions.n == 4 * 3
    assert [m.id for m in h.layer("vehicle").modules][:2] == ["vehicle.chase_ball", "vehicle.goal_front"]
    assert up.actions.describe(up.actions.join((1, 2))) == "activate vehicle.goal_front + activate kicker.home"
    control = Controller(h, Timeouts(6, 11), np.random.default_rng(3))
    control.take_control(up, Explorer("explore", up.actions.n))
    obs = {v.name: 0.1 for v in VARS}
    commands = control.act(obs)
    assert sorted(commands) == ["paddle", "wheels"]
    chain = control.chain
    assert len(chain) == 3 and chain[1].startswith("vehicle.") and chain[2].startswith("kicker.")


def test_s6_task_layers_on_patterns_of_subtask_modules() -> None:
    h = build(s6_recipe(), VARS)
    assert [la.id for la in h.levels[1]] == ["T2", "T3"] and h.top.id == "T3"
    t2 = h.layer("T2")
    assert t2.n_states == 3**2 and t2.actions.describe(1) == "activate C2.reach_b"
    at_both = {v.name: 0.0 for v in VARS}  # every landmark reached: offsets 0, cell (4,4) = state 40
    assert h.states(at_both)["T2"] == 2 * 3 + 2
    binary = build(s6_recipe(0.5), VARS)
    assert binary.layer("T3").n_states == 4 and binary.states(at_both)["T3"] == 3


def test_modules_references_are_kept_in_one_canonical_form() -> None:
    base = s6_recipe().layers[:3]
    spelled = HierarchyRecipe(base + (layer("T", 2, ActivationSpec(("C1",)), ModulesSpec(("C1.reach_a", "C2")), [0]),))
    assert spelled.layer("T").actions == ModulesSpec(("C1", "C2"))
    two = layer("L1", 1, grid("ball"), WHEELS, (0, 1))
    part = HierarchyRecipe((two, layer("U", 2, ActivationSpec(("L1",)), ModulesSpec(("L1.m1",)), [0])))
    h = build(part, VARS)
    assert [m.id for m in h.layer("U").actions.modules] == ["L1.m1"]
    assert recipe_of(h) == part


def test_goals_are_sorted_sets_of_state_indices() -> None:
    assert ModuleSpec(np.array([3, 1, 3])) == ModuleSpec((1, 3)) and ModuleSpec((1, 3)).goal == (1, 3)
    for bad in ([], [True], [-1], [1.5]):
        with pytest.raises(
            RecipeError, match=rf"^goal: needs at least one non-negative state index, got \[{bad[0] if bad else ''}"
        ):
            ModuleSpec(bad)


def test_layers_are_put_in_dependency_order() -> None:
    r = s3_recipe()
    shuffled = HierarchyRecipe(tuple(reversed(r.layers)))
    assert [la.id for la in shuffled.layers] == ["L1", "L2", "L3", "L4"] and shuffled == r


def test_auto_recipe_runs_the_s3_construction_and_describes_its_result() -> None:
    world = RoomsWorld(9, seed=1)
    bottom = LayerSpec(
        "L1", 1, GridSpec(("x", "y"), 9, name="cell"), PrimitiveSpec("move", ("N", "S", "E", "W", "stay"), 4)
    )
    recipe = HierarchyRecipe((bottom,), auto=CONFIG)
    builder = auto_construction(recipe, world.variables, np.random.default_rng(0))
    obs = world.reset()
    while not builder.done:
        obs = world.step(builder.act(obs))
    assert recipe.timeouts == builder.hierarchy.timeouts == CONFIG.timeouts() != Timeouts()
    described = recipe_of(builder.hierarchy, auto=CONFIG)
    assert described.auto == CONFIG and len(described.layers) == len(builder.hierarchy.layers) >= 2
    assert described.timeouts == CONFIG.timeouts()
    assert from_dict(json.loads(json.dumps(to_dict(described)))) == described
    rebuilt = build(described, world.variables)
    assert rebuilt.timeouts == CONFIG.timeouts()
    for a, b in zip(builder.hierarchy.layers, rebuilt.layers, strict=True):
        assert (a.id, a.n_states, a.actions.n) == (b.id, b.n_states, b.actions.n)
        assert [m.goal for m in a.modules] == [m.goal for m in b.modules]
    with pytest.raises(RecipeError, match=r"layers: an auto recipe declares the bottom layer only; .* got \d+ layers"):
        auto_construction(described, world.variables, np.random.default_rng(0))
    with pytest.raises(RecipeError, match=r"^layers\[0\] \('L1'\)\.gamma: 0.5 differs from auto.gamma 0.9"):
        auto_construction(
            HierarchyRecipe((LayerSpec("L1", 1, bottom.space, bottom.actions, gamma=0.5),), CONFIG),
            world.variables,
            None,
        )
    tuned = replace(bottom, learner=ModelBasedOptions(tol=1e-3))
    with pytest.raises(
        RecipeError,
        match=r"^layers\[0\] \('L1'\)\.learner: ModelBasedOptions\(tol=0.001\) differs from auto.learner "
        r"ModelBasedOptions\(tol=1e-06\)",
    ):
        auto_construction(HierarchyRecipe((tuned,), CONFIG), world.variables, None)


SCENARIO_TOML = """
[[layers]]
id = "L1"
level = 1
modules = [{ goal = [0] }, { goal = [81, 80], name = "far_corner" }]

[layers.space]
kind = "union"
a = { kind = "grid", variables = ["goal_persp_x", "goal_persp_y"], bins = 9 }
b = { kind = "grid", variables = ["goal_omni_x", "goal_omni_y"], bins = [9, 9], lost = true }

[layers.actions]
kind = "primitive"
actuator = "wheels"
labels = ["-,-", "-,0", "-,+", "0,-", "0,0", "0,+", "+,-", "+,0", "+,+"]
rest = 4

[[layers]]
id = "L2"
level = 2
space = { kind = "activation", sources = ["L1"] }
actions = { kind = "modules", modules = ["L1"] }
learner = "q_learning"
gamma = 0.8

[auto]
steps = [100, 50]
theta_cover = 0.7
"""


def test_a_scenario_file_maps_onto_a_recipe() -> None:
    r = from_dict(tomllib.loads(SCENARIO_TOML))
    assert r.layers[0].space.b.lost and r.layers[0].space.a.bins == (9, 9)
    assert r.layers[0].modules[1] == ModuleSpec((80, 81), "far_corner")
    assert r.auto.steps == (100, 50) and r.auto.theta_cover == 0.7 and r.auto.gamma == 0.9
    h = build(r, VARS)
    assert h.layer("L1").n_states == 81 + 82 and h.layer("L2").learner.options == QLearningOptions()
    assert [m.id for m in h.layer("L1").modules] == ["L1.m0", "L1.far_corner"] and h.layer("L2").gamma == 0.8
    assert "auto" not in to_dict(s3_recipe()) and "threshold" not in to_dict(s3_recipe())["layers"][1]["space"]


def broken(path: list, value) -> dict:
    d = tomllib.loads(SCENARIO_TOML)
    target = d
    for key in path[:-1]:
        target = target[key]
    if value is KeyError:
        del target[path[-1]]
    else:
        target[path[-1]] = value
    return d


@pytest.mark.parametrize(
    ("path", "value", "message"),
    [
        (["colour"], 1, "colour: unknown field; HierarchyRecipe has ['layers', 'auto', 'timeouts']"),
        (["layers", 0, "space"], KeyError, "layers[0].space: missing; LayerSpec needs it"),
        (["layers", 0, "level"], "1", "layers[0].level: must be an integer, got str '1'"),
        (
            ["layers", 0, "space", "kind"],
            "hex",
            "layers[0].space.kind: must be one of ['grid', 'union', 'product', 'activation'], got 'hex'",
        ),
        (
            ["layers", 1, "space", "mode"],
            "mean",
            "layers[1].space.mode: must be one of ['winner', 'pattern', 'multiplicative', 'complementary'], got 'mean'",
        ),
        (
            ["layers", 1, "learner"],
            "sarsa",
            "layers[1].learner: unknown learner 'sarsa'; the learners are ['model_based', 'q_learning']",
        ),
        (
            ["layers", 1, "learner"],
            {"kind": "sarsa"},
            "layers[1].learner.kind: must be one of ['model_based', 'q_learning'], got 'sarsa'",
        ),
        (
            ["layers", 1, "learner"],
            {"kind": "q_learning", "beta": 0.5},
            "layers[1].learner.beta: unknown field; QLearningOptions has ['alpha', 'replay_sweeps', 'kind']",
        ),
        (
            ["layers", 1, "learner"],
            {"kind": "q_learning", "alpha": 0},
            "layers[1].learner: alpha must lie in (0, 1], got 0.0",
        ),
        (
            ["layers", 1, "learner"],
            {"kind": "q_learning", "replay_sweeps": 2.5},
            "layers[1].learner.replay_sweeps: must be an integer, got float 2.5",
        ),
        (
            ["layers", 1, "learner"],
            {"kind": "model_based", "alpha": 0.5},
            "layers[1].learner.alpha: unknown field; ModelBasedOptions has ['tol', 'kind']",
        ),
        (
            ["auto", "learner"],
            {"kind": "model_based", "tol": 0},
            "auto.learner: tol must be a positive number, got 0.0",
        ),
        (
            ["layers", 0, "space", "a", "bins"],
            [9],
            "layers[0].space.a.bins: needs a positive number of cells per "
            "variable ['goal_persp_x', 'goal_persp_y'], got (9,)",
        ),
        (["layers", 0, "modules"], {"goal": 0}, "layers[0].modules: must be a list, got dict"),
        (["layers", 0, "modules", 0, "goal"], [], "layers[0].modules[0].goal: needs at least one non-negative state"),
        (
            ["layers", 1, "space", "sources"],
            ["L9"],
            "layers[1] ('L2').space.sources[0]: unknown layer 'L9'; the recipe has ['L1', 'L2']",
        ),
        (
            ["layers", 1, "actions", "modules"],
            ["L1.m7"],
            "layers[1] ('L2').actions.modules[0]: layer 'L1' has no module 'm7'; its modules are ['m0', 'far_corner']",
        ),
        (
            ["layers", 1, "level"],
            1,
            "layers[1].level: a layer whose state is an activation of lower modules sits at level 2 or up",
        ),
        (["auto", "theta_cover"], 0, "auto: theta_cover must lie in (0, 1], got 0.0"),
        (["timeouts"], {"bottom": 0}, "timeouts: min_hold must lie in [1, bottom timeout=0], got 1"),
        (
            ["timeouts"],
            {"bottom": 5},
            "timeouts: Timeouts(bottom=5, macro=91, growth=2.0, min_hold=1) differ from auto's Timeouts(bottom=31,",
        ),
        (["layers", 1, "gamma"], True, "layers[1].gamma: must be a number, got bool True"),
    ],
)
def test_a_bad_dict_gets_an_error_naming_the_field(path, value, message) -> None:
    with pytest.raises(RecipeError) as e:
        from_dict(broken(path, value))
    assert str(e.value).startswith(message), str(e.value)


def test_cross_reference_errors_name_the_layer() -> None:
    l1 = layer("L1", 1, grid("ball"), WHEELS, [0])
    act = ActivationSpec(("L1",))
    cases = [
        (
            (
                l1,
                layer("A", 2, ActivationSpec(("B",)), ModulesSpec(("L1",)), [0]),
                layer("B", 2, ActivationSpec(("A",)), ModulesSpec(("L1",)), [0]),
            ),
            "layers: cycle of dependencies: A -> B -> A",
        ),
        (
            (l1, layer("A", 2, act, ModulesSpec(("Z",)), [0])),
            "layers[1] ('A').actions.modules[0]: unknown layer 'Z'; the recipe has ['L1', 'A']",
        ),
        ((l1, layer("A", 2, act, ModulesSpec(("A",)), [0])), "layers: cycle of dependencies: A -> A"),
        (
            (
                l1,
                layer("L2", 2, act, ModulesSpec(("L3",)), [0]),
                layer("L3", 3, ActivationSpec(("L1",)), ModulesSpec(("L1",)), [0]),
            ),
            "layers[1] ('L2').level: 2 must lie above the level 3 of layer 'L3', which it depends on",
        ),
        ((l1, l1), "layers[1].id: 'L1' is taken by an earlier layer"),
        (
            (layer("L1", 1, grid("ball"), WHEELS), layer("L2", 2, act, WHEELS)),
            "layers[1] ('L2').space.sources[0]: layer 'L1' has no modules whose activations could make a state",
        ),
        (
            (l1, layer("L2", 2, act, ModulesSpec(("L1", "L1.m0")), [0])),
            "layers[1] ('L2').actions.modules: module L1.m0 is listed twice",
        ),
    ]
    for layers, message in cases:
        with pytest.raises(RecipeError) as e:
            HierarchyRecipe(layers)
        assert str(e.value).startswith(message), str(e.value)


def test_spec_errors_name_the_field() -> None:
    cases = [
        (lambda: ActivationSpec(("A", "B")), "sources: winner reads one layer, got 2"),
        (lambda: ActivationSpec(("A",), "winner", threshold=0.5), "threshold: makes a binary pattern"),
        (lambda: ActivationSpec(("A", "A"), "pattern"), "sources: layer 'A' is listed twice"),
        (lambda: ActivationSpec(("A",), "pattern", cuts=(0.5, 0.4)), "cuts: must be increasing numbers in (0, 1]"),
        (lambda: ActivationSpec(("A",), "winner", cuts=(0.5,)), "cuts: shape a pattern"),
        (lambda: ActivationSpec(("A",), "pattern", levels=4, cuts=(0.5,)), "levels: 1 cuts make 2 levels, got 4"),
        (lambda: GridSpec(("a", "b", "c", "d")), "variables: a grid takes 1 to 3 variables, got 4"),
        (lambda: PrimitiveSpec("w", ("a", "b"), rest=2), "rest: must index one of the 2 commands, got 2"),
        (lambda: ParallelSpec((WHEELS,)), "groups: a parallel action needs at least two groups, got 1"),
        (lambda: ModuleSpec((1,), "m3"), "name: 'm3' looks like an index-made id"),
        (lambda: LayerSpec("L.1", 1, grid("ball"), WHEELS), "id: must be a word"),
        (
            lambda: LayerSpec("L1", 2, grid("ball"), WHEELS),
            "level: a layer that reads the observation belongs to level 1",
        ),
        (
            lambda: LayerSpec("L1", 1, grid("ball"), WHEELS, modules=(ModuleSpec((1,), "x"), ModuleSpec((2,), "x"))),
            "modules[1].name: 'x' is taken by an earlier module",
        ),
    ]
    for make, message in cases:
        with pytest.raises(RecipeError) as e:
            make()
        assert str(e.value).startswith(message), str(e.value)


def test_build_errors_name_the_field() -> None:
    bad_var = HierarchyRecipe((layer("L1", 1, UnionSpec(grid("ball"), GridSpec(("ball_x", "zz"))), WHEELS),))
    with pytest.raises(RecipeError, match=r"^layers\[0\] \('L1'\)\.space\.b\.variables\[1\]: unknown variable 'zz'"):
        build(bad_var, VARS)
    far = HierarchyRecipe((layer("L1", 1, grid("ball"), WHEELS, [81]),))
    with pytest.raises(
        RecipeError, match=r"modules\[0\]\.goal: state 81 lies outside the layer's 81 states \(0 to 80\)"
    ):
        build(far, VARS)
    l1 = layer("L1", 1, grid("ball"), WHEELS, range(25))
    huge = HierarchyRecipe((l1, layer("P", 2, ActivationSpec(("L1",), "pattern", levels=2), ModulesSpec(("L1",)))))
    with pytest.raises(RecipeError, match=r"^layers\[1\] \('P'\): pattern over 25 modules at 2 levels .* too many"):
        build(huge, VARS)


class Ring(StateSpace):
    """A space no recipe knows."""

    name, n = "ring", 4
    variables = ()

    def index(self, obs) -> int:
        return LOST

    def describe(self, state: int) -> str:
        return f"ring {state}"


def test_a_hierarchy_with_a_space_no_recipe_knows_is_refused() -> None:
    h = Hierarchy(Layer("X", 1, Ring(), Primitive("m", ("a",)), gamma=0.9))
    with pytest.raises(RecipeError, match=r"^layers\[0\] \('X'\)\.space: a Ring space has no recipe"):
        recipe_of(h)
