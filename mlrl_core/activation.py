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
        if mode not in MODES:
            raise ValueError(f"Activation mode must be one of {MODES}, got {mode!r}")
        if not sources:
            raise ValueError("Activation needs at least one source layer")
        if mode == "winner" and len(sources) != 1:
            raise ValueError(f"winner reads one layer; use multiplicative or complementary for {len(sources)}")
        if any(src.n_modules == 0 for src in sources):
            raise ValueError(f"source layers {[s.id for s in sources if s.n_modules == 0]} have no modules yet")
        if threshold is not None:
            if mode != "pattern" or not 0.0 < threshold <= 1.0:
                raise ValueError(f"threshold makes a binary pattern and must lie in (0, 1], got {threshold} ({mode})")
            levels = 2
        if cuts is not None:
            cuts = tuple(float(c) for c in cuts)
            if mode != "pattern" or threshold is not None:
                raise ValueError(f"cuts shape a pattern and replace threshold ({mode}, threshold {threshold})")
            if (
                not cuts
                or any(not 0.0 < c <= 1.0 for c in cuts)
                or any(a >= b for a, b in zip(cuts, cuts[1:], strict=False))
            ):
                raise ValueError(f"cuts must be increasing values in (0, 1], got {cuts}")
            if levels not in (2, len(cuts) + 1):
                raise ValueError(f"{len(cuts)} cuts make {len(cuts) + 1} levels, got levels={levels}")
            levels = len(cuts) + 1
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
