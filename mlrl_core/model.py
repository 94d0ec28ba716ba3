"""The layer's model: sparse counts n(s, a, s') of observed (macro) transitions.

All modules of a layer share it, so one randomly moving robot trains every module at once (off-policy).
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp


class TransitionModel:
    """Counts of transitions between the states of one layer under its actions."""

    def __init__(self, n_states: int, n_actions: int) -> None:
        if n_states < 1 or n_actions < 1:
            raise ValueError(f"TransitionModel needs states and actions, got {n_states} x {n_actions}")
        self.n_states = n_states
        self.n_actions = n_actions
        self._counts: dict[int, int] = {}
        self.visits = np.zeros(n_states, dtype=np.int64)
        """Transitions that started in each state."""
        self.total = 0
        self._matrix: sp.csr_matrix | None = None

    def record(self, s: int, a: int, s_next: int) -> None:
        """Count one transition s --a--> s_next."""
        n = self.n_states
        if not (0 <= s < n and 0 <= s_next < n and 0 <= a < self.n_actions):
            raise ValueError(f"transition ({s}, {a}, {s_next}) lies outside {n} states x {self.n_actions} actions")
        key = (s * self.n_actions + a) * self.n_states + s_next
        self._counts[key] = self._counts.get(key, 0) + 1
        self.visits[s] += 1
        self.total += 1
        self._matrix = None

    def merge(self, other: TransitionModel) -> None:
        """Add another model's counts, e.g. from a second learning process on the same layer."""
        if (other.n_states, other.n_actions) != (self.n_states, self.n_actions):
            raise ValueError("cannot merge models of different shapes")
        for key, c in other._counts.items():
            self._counts[key] = self._counts.get(key, 0) + c
        self.visits += other.visits
        self.total += other.total
        self._matrix = None

    def to_arrays(self) -> tuple[np.ndarray, np.ndarray]:
        """The counts as (keys, values) in the order they were first seen, for saving; see `from_arrays`."""
        keys = np.fromiter(self._counts.keys(), dtype=np.int64, count=len(self._counts))
        values = np.fromiter(self._counts.values(), dtype=np.int64, count=len(self._counts))
        return keys, values

    def restore(self, keys: np.ndarray, values: np.ndarray, visits: np.ndarray, total: int) -> None:
        """Replace all counts with saved ones (keys as `to_arrays` gives them)."""
        self._counts = dict(zip(keys.tolist(), values.tolist(), strict=True))
        self.visits = np.asarray(visits, dtype=np.int64).copy()
        self.total = int(total)
        self._matrix = None

    def counts(self) -> sp.csr_matrix:
        """Counts as a CSR matrix of shape (n_states * n_actions, n_states); row s * A + a."""
        n, a = self.n_states, self.n_actions
        if not self._counts:
            return sp.csr_matrix((n * a, n))
        keys = np.fromiter(self._counts.keys(), dtype=np.int64, count=len(self._counts))
        vals = np.fromiter(self._counts.values(), dtype=np.float64, count=len(self._counts))
        return sp.csr_matrix((vals, (keys // n, keys % n)), shape=(n * a, n))

    def probabilities(self) -> sp.csr_matrix:
        """Maximum-likelihood P(s'|s,a), same layout as `counts`; rows never tried are all zero."""
        if self._matrix is None:
            c = self.counts()
            row_sums = np.asarray(c.sum(axis=1)).ravel()
            inv = np.divide(1.0, row_sums, out=np.zeros_like(row_sums), where=row_sums > 0)
            self._matrix = sp.csr_matrix(sp.diags(inv) @ c)
        return self._matrix
