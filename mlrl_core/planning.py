"""Value iteration on a layer's model, batched over all its modules.

Each module's reward is 1 on arriving in its goal set G, which is absorbing, so V = 1 on G and elsewhere
V(s) = gamma * max_a sum_s' P(s'|s,a) V(s'). One sparse product per sweep serves every module of the layer.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp


@dataclass
class Plan:
    """Values and Q of a batch of modules: arrays indexed [state, (action,) module]."""

    values: np.ndarray
    """V, shape (n_states, n_modules)."""
    q: np.ndarray
    """Q, shape (n_states, n_actions, n_modules)."""
    sweeps: int


def value_iteration(
    p: sp.csr_matrix,
    n_actions: int,
    goals: np.ndarray,
    gamma: float,
    *,
    start: np.ndarray | None = None,
    tol: float = 1e-6,
    max_sweeps: int = 1000,
) -> Plan:
    """Solve every module's goal-reaching MDP at once.

    `p` is P(s'|s,a) with row s * n_actions + a; `goals` is a bool mask (n_states, n_modules).
    `start` warm-starts the values, e.g. the previous solution before new data arrived.
    """
    n, m = goals.shape
    if p.shape != (n * n_actions, n):
        raise ValueError(f"model shape {p.shape} does not fit {n} states x {n_actions} actions")
    if not 0.0 < gamma < 1.0:
        raise ValueError(f"gamma must lie in (0, 1), got {gamma}")
    v = np.where(goals, 1.0, 0.0) if start is None else np.array(start, dtype=np.float64)
    v[goals] = 1.0
    q = np.zeros((n, n_actions, m))
    sweeps = 0
    for sweeps in range(1, max_sweeps + 1):  # noqa: B007 - the count is reported
        q = gamma * (p @ v).reshape(n, n_actions, m)
        new = q.max(axis=1)
        new[goals] = 1.0
        delta = float(np.abs(new - v).max()) if new.size else 0.0
        v = new
        if delta < tol:
            break
    return Plan(values=v, q=q, sweeps=sweeps)
