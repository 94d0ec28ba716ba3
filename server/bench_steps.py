"""`mlrl-lab bench --breakdown`: where the time of a learning step goes, timed inside the physics loop.

A learning step costs more than its physics by the sensors and the learner. Timed on their own, warm, those parts
cost about half of what they cost in the loop, where they run on caches the physics step has just evicted. So each
part is timed here right after a real physics step of the S5 world, on the state that step left: one pass over the
same held random wheel commands per part, the fastest of a few passes, less the timer's own cost.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

import numpy as np

from server.bench import S5, WHEELS, learning_stage

HOLD = 9
"""Control steps each random wheel command is held: about as long as S3's exploration holds one (measured)."""


def run(steps: int = 6000, reps: int = 5, seed: int = 0) -> dict[str, float]:
    """Microseconds per control step of each part of a learning step, and of the physics step they follow:
    `sensors` (the observation, the paddle read included), `paddle_read` alone, `naming` (the variables by name)
    and `learner` (S3's learning stage at the bottom level: state, held command, counts)."""
    env, builder, _ = learning_stage(S5, seed, lambda commands: commands[WHEELS])
    rng = np.random.default_rng(seed)
    actions = np.repeat(rng.integers(9, size=steps // HOLD + 1), HOLD)[:steps].tolist()

    def naming(state: Any) -> Callable[[], object]:
        obs = env.observe(state)
        return lambda: env.named(obs)

    def learner(state: Any) -> Callable[[], object]:
        reading = env.named(env.observe(state))
        return lambda: builder.act(reading)

    parts: dict[str, Callable[[Any], Callable[[], object]]] = {
        "timer": lambda state: lambda: None,
        "sensors": lambda state: lambda: env.observe(state),
        "paddle_read": lambda state: env.world.paddle_angle,
        "naming": naming,
        "learner": learner,
    }
    best = {name: float("inf") for name in parts}
    physics = float("inf")
    for rep in range(reps):
        for name, prepare in parts.items():
            env.reset(seed=rep)
            spent = stepped = 0.0
            for a in actions:
                t = time.perf_counter()
                state, _, terminated, truncated, _ = env.step_world(a)
                stepped += time.perf_counter() - t
                part = prepare(state)  # untimed: what the part reads
                t = time.perf_counter()
                part()
                spent += time.perf_counter() - t
                if terminated or truncated:
                    env.reset()
            best[name] = min(best[name], spent / steps * 1e6)
            physics = min(physics, stepped / steps * 1e6)
    env.close()
    timer = best.pop("timer")
    out = {f"step_us_{name}": max(0.0, us - timer) for name, us in best.items()}
    out["step_us_physics_only"] = physics
    return out
