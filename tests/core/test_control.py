"""Macro actions: how long a frame holds its action."""

import numpy as np
import pytest

from mlrl_core import AutoConstruction, ConstructionConfig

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
