"""Value iteration against brute force, and the goal state activation's defining properties."""

import itertools

import numpy as np
import pytest
import scipy.sparse as sp

from mlrl_core import TransitionModel, value_iteration


def random_mdp(rng: np.random.Generator, n: int, a: int) -> np.ndarray:
    p = rng.random((n, a, n)) * (rng.random((n, a, n)) < 0.5)
    p[:, :, 0] += 1e-3  # every row reaches somewhere
    return p / p.sum(axis=2, keepdims=True)


def brute_force(p: np.ndarray, goal: int, gamma: float) -> np.ndarray:
    """Best value over every deterministic policy, each evaluated exactly by a linear solve."""
    n, a, _ = p.shape
    best = np.zeros(n)
    others = [s for s in range(n) if s != goal]
    for choice in itertools.product(range(a), repeat=len(others)):
        pp = np.array([p[s, c] for s, c in zip(others, choice, strict=True)])
        # V_o = gamma * (P_oo V_o + P_og * 1)
        m = np.eye(len(others)) - gamma * pp[:, others]
        v = np.linalg.solve(m, gamma * pp[:, goal])
        full = np.ones(n)
        full[others] = v
        best = np.maximum(best, full)
    return best


@pytest.mark.parametrize("seed", range(5))
def test_value_iteration_matches_brute_force(seed: int) -> None:
    rng = np.random.default_rng(seed)
    n, a, gamma = 5, 3, 0.9
    p = random_mdp(rng, n, a)
    goals = np.zeros((n, n), dtype=bool)
    goals[np.arange(n), np.arange(n)] = True  # one module per state, solved in one batch
    plan = value_iteration(sp.csr_matrix(p.reshape(n * a, n)), a, goals, gamma, tol=1e-12)
    for g in range(n):
        np.testing.assert_allclose(plan.values[:, g], brute_force(p, g, gamma), atol=1e-8)


def chain_model(n: int) -> TransitionModel:
    """A deterministic corridor: action 0 steps left, action 1 steps right."""
    model = TransitionModel(n, 2)
    for s in range(n):
        model.record(s, 0, max(0, s - 1))
        model.record(s, 1, min(n - 1, s + 1))
    return model


def test_goal_activation_is_one_on_goal_and_rises_along_the_greedy_path() -> None:
    n, gamma = 12, 0.9
    model = chain_model(n)
    goals = np.zeros((n, 1), dtype=bool)
    goals[7, 0] = True
    plan = value_iteration(model.probabilities(), 2, goals, gamma)
    g = plan.values[:, 0]
    assert g[7] == 1.0
    assert np.all((g >= 0) & (g <= 1))
    np.testing.assert_allclose(g[3], gamma**4)
    for start in (0, 11):
        s, path = start, [g[start]]
        while s != 7:
            s = max(0, s - 1) if plan.q[s, :, 0].argmax() == 0 else min(n - 1, s + 1)
            path.append(g[s])
        assert all(b > a for a, b in zip(path, path[1:], strict=False)), path


def test_unknown_states_have_zero_activation() -> None:
    model = TransitionModel(4, 2)
    model.record(0, 1, 1)
    goals = np.zeros((4, 1), dtype=bool)
    goals[1, 0] = True
    plan = value_iteration(model.probabilities(), 2, goals, 0.9)
    assert plan.values[:, 0].tolist() == [0.9, 1.0, 0.0, 0.0]


def test_warm_start_reaches_the_same_fixed_point_in_fewer_sweeps() -> None:
    model = chain_model(30)
    goals = np.zeros((30, 3), dtype=bool)
    goals[[0, 15, 29], [0, 1, 2]] = True
    cold = value_iteration(model.probabilities(), 2, goals, 0.9)
    model.record(4, 1, 5)
    warm = value_iteration(model.probabilities(), 2, goals, 0.9, start=cold.values)
    again = value_iteration(model.probabilities(), 2, goals, 0.9)
    np.testing.assert_allclose(warm.values, again.values, atol=1e-5)
    assert warm.sweeps < again.sweeps


def test_bad_inputs_are_named() -> None:
    model = chain_model(4)
    with pytest.raises(ValueError, match="gamma"):
        value_iteration(model.probabilities(), 2, np.ones((4, 1), bool), 1.0)
    with pytest.raises(ValueError, match="model shape"):
        value_iteration(model.probabilities(), 3, np.ones((4, 1), bool), 0.9)
