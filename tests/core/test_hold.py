"""The hold rule of macro actions (DESIGN 3.3): what ends a held action, what `timeout` counts, and that the
controller, the recorder and the coach count the same macro transitions by it."""

import math

import numpy as np
import pytest

from mlrl_core import LOST, Controller, Explorer, Grid, Hierarchy, Layer, MacroHold, Primitive, Timeouts, Variable
from mlrl_core.coach import macro_transitions
from mlrl_core.control import Recorder


def held(hold: MacroHold, states: list[int]) -> list[bool]:
    """Whether the hold ends on each of `states`, holding action 0 from state 0."""
    hold.begin(0, 0)
    return [hold.step(s) for s in states]


def test_a_timeout_of_n_applies_one_action_on_n_steps() -> None:
    assert held(MacroHold(timeout=3), [0, 0, 0]) == [False, False, True]
    assert held(MacroHold(timeout=1), [0]) == [True]  # decides again on every step


def test_a_change_of_state_ends_the_hold_once_min_hold_steps_are_applied() -> None:
    assert held(MacroHold(timeout=9), [1]) == [True]
    assert held(MacroHold(timeout=9, min_hold=3), [1, 1, 1]) == [False, False, True]
    assert held(MacroHold(timeout=9, min_hold=3), [1, 0, 0]) == [False, False, False]  # back where it started


def test_reaching_the_goal_ends_the_hold_and_nothing_held_always_does() -> None:
    hold = MacroHold(timeout=9)
    assert hold.step(0)
    hold.begin(0, 4)
    assert not hold.step(0) and hold.step(0, reached=True)


def test_above_the_bottom_only_progress_ends_the_hold() -> None:
    g = np.array([0.5, 0.8, 0.2])
    assert held(MacroHold(timeout=9, progress=g), [2, 2, 1]) == [False, False, True]
    assert held(MacroHold(timeout=9, progress=g), [LOST]) == [True]


def test_only_a_hold_between_placed_states_is_counted() -> None:
    hold = MacroHold(timeout=9)
    assert not hold.counted(0)
    hold.begin(LOST, 2)
    assert not hold.counted(0)
    hold.begin(0, 2)
    assert hold.counted(1) and not hold.counted(LOST)
    hold.drop()
    assert not hold.counted(1)


def test_timeouts_by_level() -> None:
    assert [Timeouts().for_level(k) for k in (1, 2, 3, 4)] == [31, 91, 181, 361]
    assert [Timeouts(bottom=1, macro=1).for_level(k) for k in (1, 2, 3)] == [1, 1, 1]
    assert Timeouts(min_hold=4).hold(1).min_hold == 4 and Timeouts(min_hold=4).hold(2).min_hold == 1
    with pytest.raises(ValueError, match=r"min_hold must lie in \[1, bottom timeout=5\], got 6"):
        Timeouts(bottom=5, min_hold=6)
    with pytest.raises(ValueError, match="macro timeout must be >= 1"):
        Timeouts(macro=0)


STATES = [0, 0, 0, 0, 0, 1, 1, LOST, 2, 2, 2, 2, 2, 2, 2, 3, 3, 3]
"""A bottom state per step: a long stay in 0 and in 2, a short one in 1, one step not seen."""


def transitions(layer: Layer) -> list[tuple[int, int, int]]:
    c = layer.model.counts().tocoo()
    n = layer.actions.n
    return sorted(
        (int(r) // n, int(r) % n, int(s)) for r, s, k in zip(c.row, c.col, c.data, strict=True) for _ in range(int(k))
    )


def one_action_layer() -> Layer:
    return Layer("L1", 1, Grid([Variable("x", 0.0, 4.0)], 4), Primitive("act", ("go",)), gamma=0.9)


def test_controller_recorder_and_coach_count_the_same_macro_transitions() -> None:
    driven = one_action_layer()
    control = Controller(Hierarchy(driven), Timeouts(bottom=3), np.random.default_rng(0))
    control.take_control(driven, Explorer("explore", 1), record=True)
    recorded = one_action_layer()
    recorder = Recorder(recorded, timeout=3)
    for s in STATES:
        control.act({"x": math.nan if s == LOST else s + 0.5})
        recorder.step(s, {"act": 0})
    read = macro_transitions(STATES, [0] * len(STATES), hold_timeout=3)
    # 0 held 3 steps (timeout), 0 -> 1, 1 -> lost (not counted), 2 held 3 steps twice, 2 -> 3.
    expected = [(0, 0, 0), (0, 0, 1), (2, 0, 2), (2, 0, 2), (2, 0, 3)]
    assert sorted(read) == expected
    assert transitions(driven) == transitions(recorded) == expected
