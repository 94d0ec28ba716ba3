"""State spaces, variables, action spaces and the transition model."""

import math

import numpy as np
import pytest

from mlrl_core import LOST, Grid, Primitive, TransitionModel, Union, Variable, wheel_labels

X = Variable("goal_persp_x", 0.0, 1.0, "goal centroid x in the perspective image")
Y = Variable("goal_persp_y", 0.0, 1.0)
OX = Variable("goal_omni_x", 0.0, 1.0)
OY = Variable("goal_omni_y", 0.0, 1.0)


def test_grid_bins_clip_and_describe() -> None:
    g = Grid([X, Y], 9, name="goal persp")
    assert g.n == 81
    assert g.index({"goal_persp_x": 0.0, "goal_persp_y": 0.0}) == 0
    assert g.index({"goal_persp_x": 0.5, "goal_persp_y": 0.99}) == 4 * 9 + 8
    assert g.index({"goal_persp_x": 1.0, "goal_persp_y": 1.0}) == 80  # the upper edge belongs to the last cell
    assert g.index({"goal_persp_x": -3.0, "goal_persp_y": 7.0}) == 8  # out of range clips
    assert g.describe(4 * 9 + 8) == "goal persp (4,8)"
    assert g.index({"goal_persp_x": math.nan, "goal_persp_y": 0.5}) == LOST


def test_grid_with_lost_state() -> None:
    g = Grid([X], 4, lost=True, name="ball x")
    assert g.n == 5
    assert g.index({"goal_persp_x": math.nan}) == 4
    assert g.describe(4) == "ball x: not seen"


def test_union_is_the_s3_space() -> None:
    u = Union(Grid([X, Y], 9, name="goal persp"), Grid([OX, OY], 9, name="goal omni"))
    assert u.n == 162
    seen = {"goal_persp_x": 0.5, "goal_persp_y": 0.5, "goal_omni_x": 0.1, "goal_omni_y": 0.9}
    assert u.index(seen) == 40
    behind = dict(seen, goal_persp_x=math.nan, goal_persp_y=math.nan)
    assert u.index(behind) == 81 + 0 * 9 + 8
    assert u.describe(89) == "goal omni (0,8)"
    nowhere = dict(behind, goal_omni_x=math.nan, goal_omni_y=math.nan)
    assert u.index(nowhere) == LOST


def test_bad_definitions_are_named() -> None:
    with pytest.raises(ValueError, match="1 to 3 variables"):
        Grid([X, Y, OX, OY], 3)
    with pytest.raises(ValueError, match="low < high"):
        Variable("v", 1.0, 1.0)
    with pytest.raises(ValueError, match="rest"):
        Primitive("wheels", ("a",), rest=3)


def test_wheel_actions() -> None:
    p = Primitive("wheels", wheel_labels(), rest=4)
    assert p.n == 9
    assert p.describe(4) == "wheels 0,0"
    assert p.describe(8) == "wheels +,+"


def test_model_counts_probabilities_and_merge() -> None:
    m = TransitionModel(3, 2)
    for s_next in (1, 1, 2):
        m.record(0, 1, s_next)
    p = m.probabilities().toarray().reshape(3, 2, 3)
    np.testing.assert_allclose(p[0, 1], [0, 2 / 3, 1 / 3])
    assert p[0, 0].sum() == 0
    assert m.visits.tolist() == [3, 0, 0]
    other = TransitionModel(3, 2)
    other.record(0, 1, 2)
    m.merge(other)
    np.testing.assert_allclose(m.probabilities().toarray().reshape(3, 2, 3)[0, 1], [0, 0.5, 0.5])
    with pytest.raises(ValueError, match="shapes"):
        m.merge(TransitionModel(4, 2))
