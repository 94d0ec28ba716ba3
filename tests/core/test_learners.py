"""Both learners behind one interface: off-policy for every module of a layer, batched replanning."""

import numpy as np
import pytest

from mlrl_core import Grid, Layer, ModelBased, Primitive, QLearning, Variable, make_learner

MOVE = Primitive("move", ("-", "+"), rest=0)


def corridor(learner, n: int = 8, goals=(0, 5)) -> Layer:
    layer = Layer("L", 1, Grid([Variable("x", 0, n)], n), MOVE, gamma=0.9, learner=learner)
    for k in goals:
        layer.add_module(frozenset({k}))
    return layer


def walk(layer: Layer, steps: int, seed: int = 0) -> None:
    """A random walk on the deterministic corridor, every transition fed to the layer."""
    rng = np.random.default_rng(seed)
    s, n = 3, layer.n_states
    for _ in range(steps):
        a = int(rng.integers(2))
        s_next = max(0, s - 1) if a == 0 else min(n - 1, s + 1)
        layer.observe(s, a, s_next)
        s = s_next


def test_q_learning_and_model_based_agree_on_a_deterministic_corridor() -> None:
    mb, ql = corridor(ModelBased()), corridor(QLearning(alpha=0.5, replay_sweeps=30))
    walk(mb, 3000)
    walk(ql, 3000)
    mb.plan()
    ql.plan()
    exact = np.array([[0.9 ** abs(s - g) for g in (0, 5)] for s in range(8)])
    np.testing.assert_allclose(mb.values, exact, atol=1e-6)
    np.testing.assert_allclose(ql.values, exact, atol=1e-3)
    assert (mb.q.argmax(axis=1) == ql.q.argmax(axis=1))[[1, 2, 3, 4, 6, 7]].all()


def test_q_learning_updates_every_module_from_each_transition_online() -> None:
    ql = corridor(QLearning(alpha=1.0))
    ql.plan()
    ql.observe(1, 0, 0)  # one step left into module 0's goal
    assert ql.q[1, 0, 0] == 0.9 and ql.values[1, 0] == 0.9
    ql.observe(4, 1, 5)  # one step right into module 1's goal
    assert ql.q[4, 1, 1] == 0.9 and ql.q[4, 1, 0] == 0.0
    assert ql.stale == 0 and ql.replans == 1  # no replan was needed


def test_model_based_replans_once_per_refresh_for_all_modules() -> None:
    mb = corridor(ModelBased(), goals=tuple(range(8)))  # 8 modules
    walk(mb, 500)
    assert mb.stale == 500 and mb.replans == 0
    assert mb.refresh() and mb.replans == 1 and mb.stale == 0
    assert not mb.refresh() and mb.replans == 1
    before = mb.values.copy()
    walk(mb, 50, seed=1)
    mb.refresh()
    assert mb.replans == 2
    np.testing.assert_allclose(mb.values, before, atol=1e-6)  # same world: warm start lands on the same values


def test_learner_names() -> None:
    assert make_learner("q_learning").kind == "q_learning"
    with pytest.raises(ValueError, match="learner must be one of"):
        make_learner("sarsa")


def test_online_q_learning_keeps_the_winner_up_to_date() -> None:
    ql = corridor(QLearning(alpha=1.0), goals=(0, 5))
    ql.plan()
    assert ql.winner[1] == 2  # nothing learned yet: no module active
    ql.observe(1, 0, 0)
    assert ql.winner[1] == 0  # module 0's goal is one step away now
    ql.observe(4, 1, 5)
    assert ql.winner[4] == 1


def test_a_transition_outside_the_layer_is_refused() -> None:
    mb = corridor(ModelBased())
    with pytest.raises(ValueError, match=r"transition \(-1, 0, 1\) lies outside 8 states x 2 actions"):
        mb.observe(-1, 0, 1)
    assert mb.model.total == 0
