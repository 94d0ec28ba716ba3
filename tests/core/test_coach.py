"""Coach task decomposition (S6) on synthetic instructions with a planted structure (tests/core/landmarks.py)."""

import itertools
import math

import numpy as np
import pytest

from mlrl_core import Grid, Hierarchy, Layer, Primitive, Timeouts, Variable
from mlrl_core.activation import Activation
from mlrl_core.coach import (
    Coach,
    CoachConfig,
    SubtaskModule,
    available,
    cells_of,
    macro_transitions,
    score_subspaces,
    unknown_segments,
)
from mlrl_core.coach.availability import Judgement
from mlrl_core.persistence import load, save
from mlrl_core.recipe_build import build, recipe_of, variables_of
from mlrl_core.task import TaskRunner

from .landmarks import LandmarksWorld, demonstrations

WORLD = LandmarksWorld()
PAIRS = list(itertools.combinations([v.name for v in WORLD.variables], 2))


def coach_for(world: LandmarksWorld = WORLD, **kw) -> Coach:
    return Coach(world.variables, world.actions(), CoachConfig(), np.random.default_rng(0), **kw)


def greedy_run(module: SubtaskModule, world: LandmarksWorld, rng: np.random.Generator, steps: int = 60) -> bool:
    """Act greedily on the module's Q from the world's current state; whether its goal is reached."""
    obs = world.observe()
    for _ in range(steps):
        s = module.grid.index(obs)
        if module.module.reached(s):
            return True
        row = module.layer.q[s, :, module.module.index]
        obs = world.step(int(row.argmax()) if row.max() > 0 else int(rng.integers(5)), rng)
    return module.module.reached(module.grid.index(obs))


@pytest.fixture(scope="module")
def taught() -> tuple[Coach, list]:
    coach = coach_for()
    reports = [
        coach.instruct("reach a", demonstrations(WORLD, ["a"], 40, seed=1)),
        coach.instruct("a then b", demonstrations(WORLD, ["a", "b"], 40, seed=2)),
        coach.instruct("b then c", demonstrations(WORLD, ["b", "c"], 40, seed=3)),
    ]
    return coach, reports


def test_first_task_finds_the_planted_pair_with_one_module(taught) -> None:
    coach, (first, _, _) = taught
    assert first.created == ["C1.m0"] and len(first.rounds) == 1
    r = first.rounds[0]
    assert len(r.segments) == 40 and all(s.task_goal for s in r.segments)  # no module yet: whole instructions
    best, second = r.subspaces[0], r.subspaces[1]
    assert best.variables == ("a_dx", "a_dy")
    assert best.gathering == 1.0 and 0.0 < best.background < 0.4
    assert best.score == pytest.approx(best.gathering - best.background)
    assert best.score > second.score + 0.3
    assert best.goal_cells == ((4, 4),) and best.area == ((4, 4), (4, 4))
    assert best.bounds[0] == pytest.approx((-10 / 9, 10 / 9))
    module = coach.module("C1.m0")
    assert module.variables == ("a_dx", "a_dy") and module.module.goal == frozenset({40})
    assert r.covered == tuple(range(40)) and r.transitions > 40
    assert first.stopped.startswith("every segment") and first.uncovered == []
    assert first.task_module.module_id == "C1.m0" and "no upper module" in first.task_module.reason


def test_the_log_lists_every_candidate_subspace_with_its_score(taught) -> None:
    _, reports = taught
    for report in reports:
        for r in report.rounds:
            assert sorted(s.variables for s in r.subspaces) == sorted(PAIRS)  # all 21 pairs of 7 variables
            scores = [s.score for s in r.subspaces]
            assert scores == sorted(scores, reverse=True)
            assert all(-1.0 <= s <= 1.0 for s in scores)
            assert all(s.score == pytest.approx(s.gathering - s.background) for s in r.subspaces)
    lines = reports[0].lines()
    assert sum("subspace " in line and "score" in line for line in lines) == 21
    assert any(line.startswith("    subspace a_dx x a_dy: score 0.7") for line in lines)


def test_a_repeated_subtask_reuses_its_module_and_only_the_new_one_is_created(taught) -> None:
    coach, (_, second, third) = taught
    assert second.created == ["C2.m0"] and [u.module_id for u in second.reused] == ["C1.m0"]
    assert second.rounds[0].chosen.variables == ("b_dx", "b_dy")
    assert second.rounds[0].chosen.goal_cells == ((4, 4),)
    assert second.reused[0].available_steps > 0.3 * second.steps
    assert third.created == ["C3.m0"] and [u.module_id for u in third.reused] == ["C2.m0"]
    assert third.rounds[0].chosen.variables == ("c_dx", "c_dy")
    assert [m.id for m in coach.modules] == ["C1.m0", "C2.m0", "C3.m0"]
    assert [m.task for m in coach.modules] == ["reach a", "a then b", "b then c"]


def test_one_upper_module_per_task_on_the_pattern_of_its_modules(taught) -> None:
    coach, (_, second, third) = taught
    rec = second.task_module
    assert rec.module_id == "T2.m0" and rec.uses == ("C1.m0", "C2.m0")
    assert sum(seq == ("C1.m0", "C2.m0") for seq in rec.sequences) >= 30  # of 40 instructions
    assert set(rec.goal) == {"C1.m0 far, C2.m0 goal", "C1.m0 near, C2.m0 goal"}
    task = coach.tasks["a then b"]
    assert task.layer is not None and task.layer.n_states == 9 and task.layer.level == 2
    assert [m.id for m in task.layer.actions.modules] == ["C1.m0", "C2.m0"]
    assert third.task_module.uses == ("C2.m0", "C3.m0")  # C1, in use by accident in a few, is not part of it
    assert coach.tasks["reach a"].layer is None and coach.tasks["reach a"].top == "C1"
    assert isinstance(task.layer.space, Activation) and task.layer.space.cuts == (CoachConfig().theta_avail, 1.0)
    assert [la.id for la in task.layer.space.sources] == ["C1", "C2"]


def test_the_coach_builds_an_ordinary_hierarchy(taught) -> None:
    coach, _ = taught
    h = coach.hierarchy
    assert isinstance(h, Hierarchy)
    assert [(la.id, la.level) for la in h.layers] == [("C1", 1), ("C2", 1), ("T2", 2), ("C3", 1), ("T3", 2)]
    assert [la.id for la in h.levels[0]] == ["C1", "C2", "C3"] and [la.id for la in h.levels[1]] == ["T2", "T3"]
    assert all(h.layer(m.layer.id) is m.layer for m in coach.modules)
    assert {t.top for t in coach.tasks.values()} == {"C1", "T2", "T3"}


def test_the_coach_hierarchy_round_trips_through_its_recipe(taught) -> None:
    coach, _ = taught
    r = recipe_of(coach.hierarchy)
    assert r.layers[2].space.cuts == (CoachConfig().theta_avail, 1.0) and r.layers[2].space.levels == 3
    assert r.timeouts == CoachConfig().timeouts
    assert recipe_of(build(r, variables_of(coach.hierarchy))) == r
    assert recipe_of(build(r, WORLD.variables)) == r


def test_the_coach_hierarchy_saves_and_loads(taught, tmp_path) -> None:
    coach, _ = taught
    h = coach.hierarchy
    save(h, tmp_path / "coach")
    back, _ = load(tmp_path / "coach")
    assert recipe_of(back) == recipe_of(h) and back.timeouts == h.timeouts == CoachConfig().timeouts
    for la in h.layers:
        other = back.layer(la.id)
        assert np.array_equal(other.values, la.values) and np.array_equal(other.q, la.q)
        assert other.model.total == la.model.total
    obs = WORLD.reset(np.random.default_rng(3))
    assert back.states(obs) == h.states(obs)


def test_two_subtasks_taught_at_once_give_two_modules() -> None:
    coach = coach_for()
    report = coach.instruct("a then b", demonstrations(WORLD, ["a", "b"], 40, seed=2))
    assert len(report.created) == 2
    assert [r.chosen.variables for r in report.rounds] == [("b_dx", "b_dy"), ("a_dx", "a_dy")]
    assert report.rounds[1].unknown_steps < report.rounds[0].unknown_steps
    assert report.uncovered == [] and report.task_module.uses == ("C2.m0", "C1.m0")


def test_learned_modules_reach_their_goals_when_acting_greedily(taught) -> None:
    coach, _ = taught
    rng = np.random.default_rng(7)
    module = coach.module("C1.m0")
    hits = 0
    for _ in range(100):
        WORLD.reset(rng)
        hits += greedy_run(module, WORLD, rng)
    assert hits >= 95


def test_the_upper_module_sequences_its_subtasks_when_the_pattern_tells_them_apart() -> None:
    # b is observed only once a was visited, so "before a" and "after a" differ in the pattern of g.
    world = LandmarksWorld(reveal={"b": "a"})
    coach = coach_for(world)
    coach.instruct("reach a", demonstrations(world, ["a"], 40, seed=1))
    report = coach.instruct("a then b", demonstrations(world, ["a", "b"], 40, seed=2))
    assert report.created == ["C2.m0"] and [u.module_id for u in report.reused] == ["C1.m0"]
    task = coach.tasks["a then b"]
    a, b = coach.module("C1.m0"), coach.module("C2.m0")
    rng = np.random.default_rng(5)
    target = demonstrations(world, ["a", "b"], 1, seed=2)[0][-1][0]  # standing at b, a visited
    # No timeouts given: the runner takes the hierarchy's own, the coach's, which decide on every step.
    assert coach.hierarchy.timeouts == Timeouts(bottom=1, macro=1)
    runner = TaskRunner(coach.hierarchy, target, None, rng, top=task.top)
    assert [t.label for t in runner.targets] == ["T2.m0", "C2.m0"]
    done = 0
    for _ in range(100):
        obs = world.reset(rng)
        runner.reset()
        seen_a = a.module.reached(a.grid.index(obs))
        for _ in range(80):
            obs = world.step(runner.act(obs)["move"], rng)
            seen_a |= a.module.reached(a.grid.index(obs))
            if b.module.reached(b.grid.index(obs)):
                break
        done += seen_a and b.module.reached(b.grid.index(obs))
    assert done >= 95  # 98 of 100 episodes; held macro actions (Timeouts()) manage 11


def test_self_practice_adds_to_the_new_modules_model() -> None:
    calls = []

    def practice(module: SubtaskModule, rng: np.random.Generator) -> list:
        calls.append((module.id, module.variables))
        episodes = []
        for _ in range(20):
            obs = WORLD.reset(rng)
            steps = []
            for _ in range(15):
                a = int(rng.integers(5))
                steps.append((obs, a))
                obs = WORLD.step(a, rng)
            episodes.append(steps)
        return episodes

    coach = coach_for(practice=practice)
    report = coach.instruct("reach a", demonstrations(WORLD, ["a"], 40, seed=1))
    r = report.rounds[0]
    assert calls == [("C1.m0", ("a_dx", "a_dy"))]
    assert r.practice_transitions > 50
    assert coach.module("C1.m0").layer.model.total == r.transitions + r.practice_transitions
    assert f"{r.practice_transitions} from self-practice" in r.reason


def test_same_seed_same_decomposition() -> None:
    def run(seed: int) -> list[str]:
        coach = coach_for()
        coach.instruct("reach a", demonstrations(WORLD, ["a"], 30, seed=seed))
        return coach.instruct("a then b", demonstrations(WORLD, ["a", "b"], 30, seed=seed + 1)).lines()

    first = run(11)
    assert first == run(11)
    assert first != run(12)


def test_score_of_a_hand_made_gathering() -> None:
    x, y, z = Variable("x", 0.0, 9.0), Variable("y", 0.0, 9.0), Variable("z", 0.0, 9.0)  # one unit per cell
    # Four subgoal candidates: three in x-y cell (1, 1), one in (7, 3); z spread over cells 0, 3, 6 and 8.
    cands = np.array([[1.5, 1.5, 0.5], [1.2, 1.8, 3.5], [1.9, 1.1, 6.5], [7.5, 3.5, 8.5]])
    # Eight steps of the unknown segments: one in x-y cell (1, 1) at z cell 2, seven at (6, 6) with z cell 4.
    back = np.array([[1.5, 1.5, 2.0]] + [[6.5, 6.5, 4.5]] * 7)
    scores = score_subspaces(cands, back, [x, y, z], bins=9, max_side=1)
    assert [s.variables for s in scores] == [("x", "y"), ("x", "z"), ("y", "z")]  # x-z and y-z tie: pair order
    best = scores[0]
    assert (best.gathering, best.background, best.score) == (0.75, 0.125, 0.625)
    assert best.goal_cells == ((1, 1),) and best.bounds == ((1.0, 2.0), (1.0, 2.0))
    assert [(s.gathering, s.background, s.score) for s in scores[1:]] == [(0.25, 0.0, 0.25)] * 2
    # With areas up to 3x3: x-y keeps its single cell; y 1..3 x z 6..8 now holds two candidates and no background.
    wide = score_subspaces(cands, back, [x, y, z], bins=9, max_side=3)
    assert [(s.variables, s.score) for s in wide] == [(("x", "y"), 0.625), (("y", "z"), 0.5), (("x", "z"), 0.25)]
    assert wide[0].area == ((1, 1), (1, 1)) and wide[1].area == ((1, 3), (6, 8))
    assert wide[1].goal_cells == ((1, 6), (3, 8))
    # Without the background the constant-free gathering would be read as is: the score subtracts it.
    alone = score_subspaces(cands, cands[:0], [x, y, z], bins=9, max_side=1)[0]
    assert (alone.gathering, alone.background, alone.score) == (0.75, 0.0, 0.75)


def test_a_variable_that_never_changes_does_not_win() -> None:
    x, k = Variable("x", 0.0, 9.0), Variable("k", 0.0, 9.0)
    z = Variable("z", 0.0, 9.0)
    # k reads 4.5 at every step. The candidates end in x-z cell (2, 7); the segments pass through x-z cells
    # (i % 9, 2i % 9): x = 2 and z = 7 each occur there, but never together.
    cands = np.array([[2.5, 4.5, 7.5]] * 5)
    back = np.array([[float(i % 9) + 0.5, 4.5, float((2 * i) % 9) + 0.5] for i in range(30)])
    scores = score_subspaces(cands, back, [x, k, z], bins=9, max_side=1)
    got = [(s.variables, s.gathering, round(s.background, 4)) for s in scores]
    assert got == [(("x", "z"), 1.0, 0.0), (("k", "z"), 1.0, 0.1), (("x", "k"), 1.0, 0.1333)]


def test_cells_agree_with_the_grid() -> None:
    rng = np.random.default_rng(0)
    v, w = Variable("v", -2.0, 3.0), Variable("w", 0.0, 1.0)
    grid = Grid([v, w], 9)
    values = np.concatenate([rng.uniform(-4, 5, 500), [-2.0, 3.0, 0.5, -2.0 + 5 / 9, 7.0]])
    other = rng.uniform(0, 1, len(values))
    ci, cj = cells_of(values, v, 9), cells_of(other, w, 9)
    assert [grid.index({"v": a, "w": b}) for a, b in zip(values, other, strict=True)] == (ci * 9 + cj).tolist()
    assert cells_of(np.array([math.nan]), v, 9).tolist() == [-1]


def test_availability_rule() -> None:
    rising = np.array([0.5, 0.5, 0.6, 0.7, 0.8, 1.0])
    goal = rising == 1.0
    assert available(rising, goal, 0.3, 3, 0.0).tolist() == [True] * 6
    falling = rising[::-1].copy()
    assert available(falling, falling == 1.0, 0.3, 3, 0.0).tolist() == [True] + [False] * 5
    low = np.array([0.1, 0.2, 0.4, 0.5, 1.0])
    assert available(low, low == 1.0, 0.3, 2, 0.0).tolist() == [False, False, True, True, True]
    flat = np.full(5, 0.6)  # not moved by the coach, and never reaching the goal before the end
    assert available(flat, np.zeros(5, bool), 0.3, 2, 0.0).tolist() == [False] * 5
    flat_then_up = np.array([0.6, 0.6, 0.6, 0.7, 1.0])
    assert available(flat_then_up, flat_then_up == 1.0, 0.3, 2, 0.0).tolist() == [False, True, True, True, True]
    assert available(flat_then_up, flat_then_up == 1.0, 0.3, 2, 0.0, rise=False).all()
    unfinished = np.array([0.5, 0.6, 0.7])  # rising, but the instruction ends before the goal
    assert available(unfinished, np.zeros(3, bool), 0.3, 2, 0.0).tolist() == [True, False, False]
    assert available(unfinished, np.zeros(3, bool), 0.3, 2, 0.0, rise=False).tolist() == [True, False, False]
    dip = np.array([0.8, 0.75, 0.9, 1.0])
    assert available(dip, dip == 1.0, 0.3, 2, 0.0).tolist() == [False, True, True, True]
    assert available(dip, dip == 1.0, 0.3, 2, 0.1).tolist() == [True] * 4


def test_unknown_segments_are_maximal_runs() -> None:
    avail = np.array([[1], [0], [0], [0], [1], [0], [1], [0], [0]], dtype=bool)
    j = Judgement(np.zeros((9, 1)), np.zeros((9, 1), bool), avail, np.zeros(9, np.int64))
    segs = unknown_segments([j], min_length=2)
    assert [(s.start, s.end, s.task_goal) for s in segs] == [(1, 3, False), (7, 8, True)]
    assert [s.length for s in segs] == [3, 2]


def test_macro_transitions_hold_until_the_state_changes() -> None:
    states = [0, 0, 0, 1, 1, -1, 2, 2, 2, 2]
    actions = [3, 1, 3, 2, 2, 0, 4, 4, 4, 4]
    # stay in 0 under 3,1,3 -> 1 (mode 3); 1 under 2,2 -> lost breaks it; 2 held 3 steps -> timeout self-loop
    assert macro_transitions(states, actions, hold_timeout=3) == [(0, 3, 1), (2, 4, 2)]
    assert macro_transitions([5, 5, 6], [1, 2, 0], hold_timeout=9) == [(5, 2, 6)]  # tie: the latest


def test_bad_input_is_named() -> None:
    coach = coach_for()
    with pytest.raises(ValueError, match="no demonstrations"):
        coach.instruct("t", [])
    with pytest.raises(ValueError, match="demonstration 1: no steps"):
        coach.instruct("t", [demonstrations(WORLD, ["a"], 1, seed=0)[0], []])
    obs = WORLD.reset(np.random.default_rng(0))
    with pytest.raises(ValueError, match="unknown variable 'speed'"):
        coach.instruct("t", [[(dict(obs, speed=1.0), 0)]])
    with pytest.raises(ValueError, match="lacks variable 'noise'"):
        coach.instruct("t", [[({k: v for k, v in obs.items() if k != "noise"}, 0)]])
    with pytest.raises(ValueError, match="action 9 is not one of the 5 actions"):
        coach.instruct("t", [[(obs, 9)]])
    assert coach.modules == [] and coach.instructions == []  # nothing was learned from bad input
    coach.instruct("reach a", demonstrations(WORLD, ["a"], 10, seed=0))
    with pytest.raises(ValueError, match="already instructed"):
        coach.instruct("reach a", demonstrations(WORLD, ["a"], 10, seed=0))
    with pytest.raises(ValueError, match="max_side"):
        CoachConfig(max_side=10)
    with pytest.raises(ValueError, match="theta_avail"):
        CoachConfig(theta_avail=0.0)


def test_existing_modules_are_checked() -> None:
    moves = Primitive("move", ("N", "S", "E", "W", "stay"))
    layer = Layer("X", 1, Grid([Variable("speed", 0, 1), Variable("a_dx", -10, 10)], 9), moves, gamma=0.9)
    module = SubtaskModule(layer, layer.add_module(frozenset({0})))
    with pytest.raises(ValueError, match="reads unknown variable 'speed'"):
        coach_for(modules=[module])
    with pytest.raises(TypeError, match="Grid over two variables"):
        one = Layer("Y", 1, Grid([Variable("a_dx", -10, 10)], 9), moves, gamma=0.9)
        SubtaskModule(one, one.add_module(frozenset({0})))


def test_a_given_module_is_reused_like_a_learned_one(taught) -> None:
    learned, _ = taught
    c1 = learned.module("C1.m0")
    coach = coach_for(modules=[SubtaskModule(c1.layer, c1.module)])
    report = coach.instruct("a then b", demonstrations(WORLD, ["a", "b"], 40, seed=4))
    assert [u.module_id for u in report.reused] == ["C1.m0"] and report.created == ["C2.m0"]
