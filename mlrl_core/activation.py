"""A higher layer's state, built from lower modules' goal state activations (S3, S4, S5).

The chapter names the approaches; the concrete maps are ours (DESIGN 3.4):
- `winner`: which module of one lower layer has the highest g. S3's stacking: "the upper module recognises the
  state which corresponds to the lower module as the goal state".
- `pattern`: every g of a few lower modules quantised to a level, the number of `cuts` at or below g: `levels`
  equal steps, a binary threshold (S5), or any increasing cuts, e.g. (theta, 1.0) for far/near/goal (S6).
- `multiplicative`: the product of the winners of independent layers, e.g. ball-perspective x goal-perspective.
- `complementary`: layers that see one object through different sensors; the winner is taken over the modules of
  whichever layers observe it now, so the state survives when one sensor loses the object (S4).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Literal

import numpy as np

from .spaces import LOST

if TYPE_CHECKING:
    from .layer import Layer

Mode = Literal["winner", "pattern", "multiplicative", "complementary"]
MODES: tuple[Mode, ...] = ("winner", "pattern", "multiplicative", "complementary")
MAX_PATTERN_STATES = 1 << 20


class ShapeError(ValueError):
    """An activation state space that cannot be made; `field` names the argument at fault."""

    def __init__(self, field: str, problem: str) -> None:
        self.field = field
        self.problem = problem
        super().__init__(f"{field}: {problem}")


def check_shape(mode: str, n_sources: int, levels: int, threshold: float | None, cuts: tuple[float, ...] | None) -> int:
    """The number of levels an activation space of this shape has, after the checks both `Activation` and its
    recipe (`ActivationSpec`) make; raises `ShapeError` naming the argument at fault."""
    if mode not in MODES:
        raise ShapeError("mode", f"must be one of {list(MODES)}, got {mode!r}")
    if n_sources == 0:
        raise ShapeError("sources", "an activation space needs at least one source layer")
    if mode == "winner" and n_sources != 1:
        raise ShapeError(
            "sources", f"winner reads one layer, got {n_sources}; use multiplicative or complementary for several"
        )
    if levels < 2:
        raise ShapeError("levels", f"must be at least 2, got {levels}")
    if threshold is not None:
        if mode != "pattern" or not 0.0 < threshold <= 1.0:
            raise ShapeError(
                "threshold",
                f"makes a binary pattern: mode must be pattern and the threshold lie in (0, 1], got {threshold} "
                f"with mode {mode}",
            )
        if levels != 2:
            raise ShapeError("levels", f"a thresholded pattern is binary, so levels must be 2, got {levels}")
    if cuts is None:
        return levels
    if mode != "pattern" or threshold is not None:
        raise ShapeError("cuts", f"shape a pattern: mode must be pattern and threshold unset, got mode {mode}")
    if not cuts or any(not 0.0 < c <= 1.0 for c in cuts) or any(a >= b for a, b in zip(cuts, cuts[1:], strict=False)):
        raise ShapeError("cuts", f"must be increasing numbers in (0, 1], got {list(cuts)}")
    if levels not in (2, len(cuts) + 1):
        raise ShapeError("levels", f"{len(cuts)} cuts make {len(cuts) + 1} levels, got {levels}")
    return len(cuts) + 1


def equal_cuts(levels: int) -> np.ndarray:
    """The cuts of `levels` equal steps: for each k, the least float g with g * levels >= k in float arithmetic,
    so that the number of cuts <= g is exactly min(levels - 1, int(g * levels))."""
    out = np.empty(levels - 1)
    for k in range(1, levels):
        c = k / levels
        while c * levels >= k:
            c = float(np.nextafter(c, -np.inf))
        while c * levels < k:
            c = float(np.nextafter(c, np.inf))
        out[k - 1] = c
    return out


class Activation:
    """The state space of a higher layer over the goal state activations of `sources`' modules."""

    def __init__(
        self,
        sources: Sequence[Layer],
        mode: Mode = "winner",
        *,
        levels: int = 2,
        threshold: float | None = None,
        cuts: Sequence[float] | None = None,
        name: str = "",
    ) -> None:
        """`levels`, `threshold` or `cuts` shape a pattern: a module's level is the number of cuts <= its g.

        `levels` equal steps are the cuts k/levels (k = 1 .. levels-1), `threshold` t the single cut (t,), and
        `cuts` gives them directly, increasing and in (0, 1]: (theta, 1.0) reads far / near / goal.
        """
        cuts = tuple(float(c) for c in cuts) if cuts is not None else None
        levels = check_shape(mode, len(sources), levels, threshold, cuts)
        if any(src.n_modules == 0 for src in sources):
            raise ValueError(f"source layers {[s.id for s in sources if s.n_modules == 0]} have no modules yet")
        self.sources = tuple(sources)
        self.mode = mode
        self.levels = levels
        self.threshold = threshold
        self.cuts: tuple[float, ...] | None = cuts
        """The cuts as given; None where `levels` or `threshold` made them."""
        if cuts is not None:
            self._cuts = np.array(cuts)
        elif threshold is not None:
            self._cuts = np.array([threshold])
        else:
            self._cuts = equal_cuts(max(levels, 2))
        counts = [src.n_modules for src in self.sources]
        if mode == "winner":
            self.n = counts[0] + 1
        elif mode == "complementary":
            self.n = sum(counts) + 1
        elif mode == "multiplicative":
            self.n = math.prod(c + 1 for c in counts)
        else:
            if levels < 2:
                raise ValueError(f"pattern needs at least 2 levels, got {levels}")
            self.n = levels ** sum(counts)
            if self.n > MAX_PATTERN_STATES:
                raise ValueError(f"pattern over {sum(counts)} modules at {levels} levels has {self.n} states; too many")
        self.none = self.n - 1 if mode in ("winner", "complementary") else -1
        """The state "no lower module is active" (winner and complementary)."""
        self._radix = [c + 1 for c in counts]
        ids = "+".join(src.id for src in self.sources)
        self.name = name or f"{mode} of {ids}"
        for src in self.sources:  # the sizes above count the sources' modules, so those must not change now
            src.read_by.append(self.name)

    @property
    def modules(self) -> list[str]:
        """Ids of the lower modules this space reads, in order."""
        return [m.id for src in self.sources for m in src.modules]

    def is_lost(self, state: int) -> bool:
        return state == LOST or state == self.none

    def index(self, states: Mapping[str, int]) -> int:
        """The state from the lower layers' current states."""
        if self.mode == "winner":
            src = self.sources[0]
            s = states[src.id]
            return self.none if not src.observes(s) else int(src.winner[s])
        if self.mode == "multiplicative":
            out = 0
            for src, radix in zip(self.sources, self._radix, strict=True):
                s = states[src.id]
                out = out * radix + (int(src.winner[s]) if src.observes(s) else radix - 1)
            return out
        if self.mode == "complementary":
            best, arg, offset = 0.0, self.none, 0
            for src in self.sources:
                s = states[src.id]
                if src.observes(s):
                    row = src.values[s]
                    k = int(row.argmax())
                    if row[k] > best:
                        best, arg = float(row[k]), offset + k
                offset += src.n_modules
            return arg
        out = 0
        for src in self.sources:
            s = states[src.id]
            row = src.values[s] if src.observes(s) else np.zeros(src.n_modules)
            for level in self.level_of(row):
                out = out * self.levels + int(level)
        return out

    def level_of(self, g: np.ndarray) -> np.ndarray:
        """The pattern level of each goal state activation: the number of cuts <= g."""
        return np.searchsorted(self._cuts, g, side="right")

    def describe(self, state: int) -> str:
        if state == LOST:
            return "not placed"
        if state == self.none:
            return f"no module of {'/'.join(s.id for s in self.sources)} active"
        if self.mode == "winner":
            return f"{self.sources[0].modules[state].id} wins"
        if self.mode == "complementary":
            return f"{self.modules[state]} wins (complementary)"
        if self.mode == "multiplicative":
            parts, rest = [], state
            for src, radix in reversed(list(zip(self.sources, self._radix, strict=True))):
                k = rest % radix
                rest //= radix
                parts.append(f"{src.modules[k].id} wins" if k < src.n_modules else f"no module of {src.id}")
            return " x ".join(reversed(parts))
        digits, rest = [], state
        for _ in self.modules:
            digits.append(rest % self.levels)
            rest //= self.levels
        return "pattern " + " ".join(f"{m}={d}" for m, d in zip(self.modules, reversed(digits), strict=True))
