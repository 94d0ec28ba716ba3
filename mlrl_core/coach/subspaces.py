"""Step 3 of S6: search every two-variable subspace for the most compact gathering of the subgoal candidates.

The paper checks all subspaces "and selects one in which the subgoal candidates reach a certain area best". The
score is ours [DESIGN 3.8]. Each pair of variables is gridded (`bins` per variable, as the module's grid will be).
For every rectangle of up to `max_side` x `max_side` cells:

- gathering  = the share of the subgoal candidates (segment ends) that fall inside it;
- background = the share of all steps of the unknown segments that fall inside it;
- score      = gathering - background.

A subspace's score is its best rectangle's. A subgoal is where the unknown subtasks end, not where they dwell.
A variable that hardly changes gathers every candidate, but the segments' steps gather there just as much, so
subtracting the background gives such a variable nothing of its own: paired with another variable, the pair
scores only what that other variable achieves alone, and a pair whose two variables both tell the ends apart
scores higher. The score lies in [-1, 1]; a candidate whose variable is not observed (NaN) lies in no area. Ties go to
the smaller rectangle, then the lower cells, then the earlier pair in variable order.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..variables import Variable

TIE = 1e-12


def cells_of(values: np.ndarray, variable: Variable, bins: int) -> np.ndarray:
    """Grid cell of each value along one variable, as `Grid.index` bins it (clipped); -1 where NaN."""
    f = (values - variable.low) / (variable.high - variable.low)
    seen = ~np.isnan(f)
    out = np.full(values.shape, -1, dtype=np.int64)
    out[seen] = np.clip(np.floor(f[seen] * bins), 0, bins - 1).astype(np.int64)
    return out


@dataclass(frozen=True)
class SubspaceScore:
    """How compactly the subgoal candidates gather in one two-variable subspace, at its best area."""

    variables: tuple[str, str]
    score: float
    gathering: float
    """Share of the subgoal candidates inside the area."""
    background: float
    """Share of the unknown segments' steps inside the area."""
    area: tuple[tuple[int, int], tuple[int, int]]
    """The area's cell range along each variable, inclusive: ((first, last), (first, last))."""
    goal_cells: tuple[tuple[int, int], ...]
    """The area's cells that hold at least one candidate: the new module's goal."""
    bounds: tuple[tuple[float, float], tuple[float, float]]
    """The area in the variables' own units: ((low, high), (low, high))."""

    def describe(self) -> str:
        (a, b), ((la, ha), (lb, hb)) = self.variables, self.bounds
        return f"{a} in [{la:.3g}, {ha:.3g}) and {b} in [{lb:.3g}, {hb:.3g})"


def window_sums(h: np.ndarray, rows: int, cols: int) -> np.ndarray:
    """Sum of `h` over every rows x cols window, indexed by the window's first cell."""
    c = np.zeros((h.shape[0] + 1, h.shape[1] + 1))
    c[1:, 1:] = h.cumsum(axis=0).cumsum(axis=1)
    return c[rows:, cols:] - c[:-rows, cols:] - c[rows:, :-cols] + c[:-rows, :-cols]


def histogram(ci: np.ndarray, cj: np.ndarray, bins: int) -> np.ndarray:
    """Counts per cell of the observed points."""
    h = np.zeros((bins, bins))
    seen = (ci >= 0) & (cj >= 0)
    np.add.at(h, (ci[seen], cj[seen]), 1.0)
    return h


def score_subspaces(
    candidates: np.ndarray,
    background: np.ndarray,
    variables: Sequence[Variable],
    bins: int,
    max_side: int,
) -> list[SubspaceScore]:
    """Score every pair of variables; best first. Rows of `candidates`/`background` are observations."""
    if len(candidates) == 0:
        raise ValueError("no subgoal candidates to gather")
    if not 1 <= max_side <= bins:
        raise ValueError(f"max_side must lie in [1, bins={bins}], got {max_side}")
    cand_cells = np.stack([cells_of(candidates[:, k], v, bins) for k, v in enumerate(variables)], axis=1)
    back_cells = np.stack([cells_of(background[:, k], v, bins) for k, v in enumerate(variables)], axis=1)
    sizes = sorted(itertools.product(range(1, max_side + 1), repeat=2), key=lambda rc: (rc[0] * rc[1], rc))
    scored = []
    for i, j in itertools.combinations(range(len(variables)), 2):
        hc = histogram(cand_cells[:, i], cand_cells[:, j], bins) / len(candidates)
        hb = histogram(back_cells[:, i], back_cells[:, j], bins) / max(len(background), 1)
        best: tuple[float, float, float, int, int, int, int] | None = None
        for rows, cols in sizes:
            gathered, dwelt = window_sums(hc, rows, cols), window_sums(hb, rows, cols)
            score = gathered - dwelt
            r, c = np.unravel_index(int(score.argmax()), score.shape)  # first maximum: lowest cells
            if best is None or score[r, c] > best[0] + TIE:
                best = (float(score[r, c]), float(gathered[r, c]), float(dwelt[r, c]), int(r), int(c), rows, cols)
        assert best is not None
        s, gathered_share, dwelt_share, r, c, rows, cols = best
        goal = tuple((int(a), int(b)) for a, b in zip(*np.nonzero(hc[r : r + rows, c : c + cols]), strict=True))
        goal = tuple((a + r, b + c) for a, b in goal)
        vi, vj = variables[i], variables[j]
        wi, wj = (vi.high - vi.low) / bins, (vj.high - vj.low) / bins
        scored.append(
            SubspaceScore(
                (vi.name, vj.name),
                round(s, 12),
                round(gathered_share, 12),
                round(dwelt_share, 12),
                ((r, r + rows - 1), (c, c + cols - 1)),
                goal,
                ((vi.low + r * wi, vi.low + (r + rows) * wi), (vj.low + c * wj, vj.low + (c + cols) * wj)),
            )
        )
    order = sorted(range(len(scored)), key=lambda k: (-scored[k].score, k))
    return [scored[k] for k in order]
