"""Macro actions: how long a frame holds its action."""

import numpy as np
import pytest

from mlrl_core import AutoConstruction, ConstructionConfig
from mlrl_core.control import Greedy

from .worlds import RoomsWorld


def held_lengths(min_hold: int) -> list[int]:
    """Lengths of the runs of equal motor commands while exploring a world whose state changes every step."""
    world = RoomsWorld(9, seed=0)
    config = ConstructionConfig(steps=(10_000,), hold_timeout=8, min_hold=min_hold)
    builder = AutoConstruction(world.space(), world.actions(), config, np.random.default_rng(0))
    obs = world.reset((0, 0))
    frame = builder.controller.root
    runs, last_start = [], None
    for _ in range(400):
        obs = world.step(builder.act(obs))
        if frame.hold.held == 0:
            if last_start is not None:
                runs.append(builder.steps_done - last_start)
            last_start = builder.steps_done
    return runs


def test_min_hold_keeps_a_motor_command_for_at_least_that_many_steps() -> None:
    assert min(held_lengths(1)) == 1
    runs = held_lengths(4)
    assert min(runs) >= 4 and max(runs) <= 8  # the timeout, hold_timeout=8


def test_min_hold_must_fit_the_timeout() -> None:
    with pytest.raises(ValueError, match="min_hold"):
        ConstructionConfig(hold_timeout=5, min_hold=6)


def test_greedy_picks_among_the_near_best_actions_only_when_asked() -> None:
    q = np.array([[0.50, 0.49, 0.30, 0.48, 0.10]])
    values = q.max(axis=1)
    rng = np.random.default_rng(0)
    best = Greedy("m", values, q)
    assert {best.choose(0, rng, None) for _ in range(50)} == {0}  # near = 1: the argmax, always
    near = Greedy("m", values, q, near=0.95)
    picks = [near.choose(0, rng, None) for _ in range(600)]
    assert set(picks) == {0, 1, 3}  # within 5% of the best; 0.30 and 0.10 never
    assert min(picks.count(a) for a in (0, 1, 3)) > 150  # uniformly among them
    allowed = np.array([False, True, True, True, True])
    assert {near.choose(0, rng, allowed) for _ in range(100)} == {1, 3}  # masked actions never, the rest near 0.49
