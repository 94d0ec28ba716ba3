"""A synthetic world for the coach (S6) with a planted task structure, and a scripted coach for it.

An agent walks on an integer plane among landmarks that are placed anew in every episode. It observes, for each
landmark, the landmark's offset from itself (`<name>_dx`, `<name>_dy`), plus a variable of pure noise. Reaching
a landmark is therefore compact in exactly one pair of variables, that landmark's offsets; in every other pair
the ends of the subtask scatter. A task is a sequence of landmarks to visit in order.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from mlrl_core import Primitive, Variable

MOVES = ((0, 1), (0, -1), (1, 0), (-1, 0), (0, 0))
"""Actions: north, south, east, west, stay."""
STAY = 4


class LandmarksWorld:
    """Landmarks and an agent on a size x size plane; observations are the landmarks' offsets and a noise value."""

    def __init__(
        self, landmarks: Sequence[str] = ("a", "b", "c"), size: int = 10, reveal: dict[str, str] | None = None
    ) -> None:
        self.names = tuple(landmarks)
        self.size = size
        self.reveal = dict(reveal or {})
        """Landmark -> the landmark whose visit reveals it; until then its offsets read NaN (not observed)."""
        self.visited: set[str] = set()
        self.agent = np.zeros(2, dtype=np.int64)
        self.places = {n: np.zeros(2, dtype=np.int64) for n in self.names}
        self.noise = 0.0

    @property
    def variables(self) -> list[Variable]:
        r = float(self.size)
        out = []
        for n in self.names:
            out += [Variable(f"{n}_dx", -r, r, f"landmark {n} east of the agent"), Variable(f"{n}_dy", -r, r)]
        return out + [Variable("noise", 0.0, 1.0, "uniform noise, a distractor")]

    def actions(self) -> Primitive:
        return Primitive("move", ("N", "S", "E", "W", "stay"), rest=STAY)

    def reset(self, rng: np.random.Generator) -> dict[str, float]:
        self.agent = rng.integers(0, self.size + 1, size=2)
        self.places = {n: rng.integers(0, self.size + 1, size=2) for n in self.names}
        self.noise = float(rng.random())
        self.visited = set()
        self._visit()
        return self.observe()

    def _visit(self) -> None:
        self.visited |= {n for n in self.names if self.at(n)}

    def observe(self) -> dict[str, float]:
        obs = {}
        for n, p in self.places.items():
            hidden = n in self.reveal and self.reveal[n] not in self.visited
            obs[f"{n}_dx"] = math.nan if hidden else float(p[0] - self.agent[0])
            obs[f"{n}_dy"] = math.nan if hidden else float(p[1] - self.agent[1])
        obs["noise"] = self.noise
        return obs

    def step(self, action: int, rng: np.random.Generator) -> dict[str, float]:
        self.agent = np.clip(self.agent + MOVES[action], 0, self.size)
        self.noise = float(rng.random())
        self._visit()
        return self.observe()

    def at(self, name: str) -> bool:
        return bool(np.array_equal(self.agent, self.places[name]))


def toward(offset: np.ndarray, rng: np.random.Generator) -> int:
    """The scripted coach's move: along one axis that shortens the offset, chosen at random between the two."""
    useful = []
    if offset[0] > 0:
        useful.append(2)
    if offset[0] < 0:
        useful.append(3)
    if offset[1] > 0:
        useful.append(0)
    if offset[1] < 0:
        useful.append(1)
    return STAY if not useful else useful[int(rng.integers(len(useful)))]


def demonstrate(
    world: LandmarksWorld, visits: Sequence[str], rng: np.random.Generator, *, min_distance: int = 3
) -> list[tuple[dict[str, float], int]]:
    """One coach instruction: visit the landmarks in order; the last step stands at the last one."""
    while True:
        obs = world.reset(rng)
        stops = [world.agent] + [world.places[n] for n in visits]
        if all(np.abs(a - b).sum() >= min_distance for a, b in zip(stops, stops[1:], strict=False)):
            break
    steps = []
    for name in visits:
        while not world.at(name):
            a = toward(world.places[name] - world.agent, rng)
            steps.append((obs, a))
            obs = world.step(a, rng)
    steps.append((obs, STAY))
    return steps


def demonstrations(
    world: LandmarksWorld, visits: Sequence[str], n: int, seed: int
) -> list[list[tuple[dict[str, float], int]]]:
    """n coach instructions of one task, from one seed."""
    rng = np.random.default_rng(seed)
    return [demonstrate(world, visits, rng) for _ in range(n)]
