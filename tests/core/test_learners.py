"""Both learners behind one interface: off-policy for every module of a layer, batched replanning."""

import numpy as np
import pytest

from mlrl_core import (
    Grid,
    Layer,
    ModelBased,
    ModelBasedOptions,
    Primitive,
    QLearning,
    QLearningOptions,
    Variable,
    make_learner,
)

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
    mb, ql = corridor(ModelBased()), corridor(QLearning(QLearningOptions(alpha=0.5, replay_sweeps=30)))
    walk(mb, 3000)
    walk(ql, 3000)
    mb.plan()
    ql.plan()
    exact = np.array([[0.9 ** abs(s - g) for g in (0, 5)] for s in range(8)])
    np.testing.assert_allclose(mb.values, exact, atol=1e-6)
    np.testing.assert_allclose(ql.values, exact, atol=1e-3)
    assert (mb.q.argmax(axis=1) == ql.q.argmax(axis=1))[[1, 2, 3, 4, 6, 7]].all()


def test_q_learning_updates_every_module_from_each_transition_online() -> None:
    ql = corridor(QLearning(QLearningOptions(alpha=1.0)))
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


def test_learners_by_name_or_by_options() -> None:
    assert make_learner("q_learning").options == QLearningOptions() and make_learner().options == ModelBasedOptions()
    made = make_learner(QLearningOptions(alpha=0.5, replay_sweeps=3))
    assert isinstance(made, QLearning) and made.options.alpha == 0.5 and made.options.replay_sweeps == 3
    with pytest.raises(ValueError, match=r"^unknown learner 'sarsa'; the learners are \['model_based', 'q_learning'\]"):
        make_learner("sarsa")


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda: QLearningOptions(alpha=0.0), "alpha must lie in (0, 1], got 0.0"),
        (lambda: QLearningOptions(alpha=1.5), "alpha must lie in (0, 1], got 1.5"),
        (lambda: QLearningOptions(replay_sweeps=0), "replay_sweeps must be a positive integer, got 0"),
        (lambda: QLearningOptions(replay_sweeps=2.5), "replay_sweeps must be a positive integer, got 2.5"),
        (lambda: ModelBasedOptions(tol=-1e-3), "tol must be a positive number, got -0.001"),
        (lambda: ModelBasedOptions(tol=float("nan")), "tol must be a positive number, got nan"),
    ],
)
def test_bad_learner_options_are_named(make, message) -> None:
    with pytest.raises(ValueError) as e:
        make()
    assert str(e.value) == message


def test_the_options_change_what_is_learned() -> None:
    slow, fast = corridor(QLearning(QLearningOptions(alpha=0.1))), corridor(QLearning(QLearningOptions(alpha=1.0)))
    for layer in (slow, fast):
        layer.plan()
        layer.observe(1, 0, 0)
    assert fast.q[1, 0, 0] == pytest.approx(0.9) and slow.q[1, 0, 0] == pytest.approx(0.09)
    rough = corridor(ModelBased(ModelBasedOptions(tol=0.5)))
    exact = corridor(ModelBased())
    for layer in (rough, exact):
        walk(layer, 500)
        layer.plan()
    assert rough.plan_state.sweeps < exact.plan_state.sweeps


def test_online_q_learning_keeps_the_winner_up_to_date() -> None:
    ql = corridor(QLearning(QLearningOptions(alpha=1.0)), goals=(0, 5))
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
