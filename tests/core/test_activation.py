"""Higher-layer state spaces built from goal state activations: winner, pattern, multiplicative, complementary."""

import math

import numpy as np
import pytest

from mlrl_core import LOST, Activation, Grid, Layer, Primitive, Product, Variable

MOVE = Primitive("move", ("-", "+"), rest=0)


def corridor_layer(layer_id: str, var: str, goals: list[int], n: int = 5, lost: bool = True) -> Layer:
    """A 1-D corridor layer over variable `var` with one module per goal cell; NaN means 'not seen'."""
    layer = Layer(layer_id, 1, Grid([Variable(var, 0.0, float(n))], n, lost=lost, name=var), MOVE, gamma=0.9)
    for s in range(n):
        layer.observe(s, 0, max(0, s - 1))
        layer.observe(s, 1, min(n - 1, s + 1))
    for g in goals:
        layer.add_module(frozenset({g}))
    layer.plan()
    return layer


def test_winner_is_the_module_with_the_highest_activation() -> None:
    low = corridor_layer("A", "a", [0, 4])
    space = Activation([low], "winner")
    assert space.n == 3
    assert space.index({"A": 1}) == 0 and space.index({"A": 3}) == 1
    assert space.index({"A": 5}) == space.none == 2  # the lost state: no module active
    assert space.describe(1) == "A.m1 wins" and space.is_lost(2)


def test_multiplicative_size_is_the_product() -> None:
    a = corridor_layer("A", "a", [0, 4])
    b = corridor_layer("B", "b", [0, 2, 4])
    space = Activation([a, b], "multiplicative")
    assert space.n == (2 + 1) * (3 + 1)
    s = space.index({"A": 4, "B": 2})
    assert s == 1 * 4 + 1
    assert space.describe(s) == "A.m1 wins x B.m1 wins"
    assert space.index({"A": 5, "B": 0}) == 2 * 4 + 0  # A lost: its part reads 'no module'


def test_complementary_survives_when_one_sensor_loses_the_object() -> None:
    persp = corridor_layer("P", "ball_persp", [1, 3])
    omni = corridor_layer("O", "ball_omni", [0, 4])
    space = Activation([persp, omni], "complementary")
    assert space.n == 2 + 2 + 1
    both = space.index({"P": 3, "O": 2})
    assert space.describe(both) == "P.m1 wins (complementary)"
    only_omni = space.index({"P": 5, "O": 4})  # the perspective camera has lost the ball
    assert only_omni == 3 and not space.is_lost(only_omni)
    assert space.index({"P": 5, "O": 5}) == space.none


def test_complementary_state_from_observations_with_nan() -> None:
    persp = corridor_layer("P", "ball_persp", [1, 3])
    omni = corridor_layer("O", "ball_omni", [0, 4])
    space = Activation([persp, omni], "complementary")
    obs = {"ball_persp": math.nan, "ball_omni": 0.5}
    states = {"P": persp.state_of(obs), "O": omni.state_of(obs)}
    assert states["P"] == 5  # the grid's lost state
    assert space.index(states) == 2  # omni's module 0, offset past P's two modules


def test_pattern_quantises_every_activation() -> None:
    a = corridor_layer("A", "a", [0, 4])
    binary = Activation([a], "pattern", levels=2)
    assert binary.n == 4
    g = a.values[0]  # g = (1, 0.9**4 = 0.66)
    assert binary.index({"A": 0}) == 1 * 2 + 1
    three = Activation([a], "pattern", levels=3)
    assert three.index({"A": 0}) == 2 * 3 + int(g[1] * 3)
    assert three.describe(three.index({"A": 0})) == "pattern A.m0=2 A.m1=1"
    with pytest.raises(ValueError, match="too many"):
        Activation([corridor_layer("Z", "z", list(range(5)), n=5)] * 5, "pattern", levels=4)


def test_a_pattern_level_is_the_number_of_cuts_at_or_below_g() -> None:
    a = corridor_layer("A", "a", [0, 4])  # g of A.m0: 1, .9, .81, .73, .66; of A.m1 the reverse
    s6 = Activation([a], "pattern", cuts=(0.75, 1.0))
    assert s6.n == 9 and s6.levels == 3 and s6.cuts == (0.75, 1.0)
    assert [int(s6.level_of(np.array([g]))[0]) for g in (0.0, 0.74, 0.75, 0.99, 1.0)] == [0, 0, 1, 1, 2]
    assert [s6.index({"A": s}) for s in range(5)] == [2 * 3 + 0, 1 * 3 + 0, 1 * 3 + 1, 0 * 3 + 1, 0 * 3 + 2]
    assert s6.index({"A": 5}) == 0  # not seen: every g counts as 0
    # threshold t is the single cut (t,); equal levels are cuts k/levels: both keep their old readings
    binary, cut = Activation([a], "pattern", threshold=0.8), Activation([a], "pattern", cuts=(0.8,))
    assert [binary.index({"A": s}) for s in range(6)] == [cut.index({"A": s}) for s in range(6)]
    assert binary.cuts is None and binary.describe(3) == cut.describe(3) == "pattern A.m0=1 A.m1=1"
    g = np.concatenate([np.linspace(0, 1, 1001), np.nextafter(np.arange(1, 10) / 10, 0), np.arange(1, 10) / 10])
    for levels in (2, 3, 6, 10):
        space = Activation([a], "pattern", levels=levels)
        assert space.level_of(g).tolist() == np.minimum(levels - 1, (g * levels).astype(int)).tolist()
    for bad in [(), (0.5, 0.5), (0.0,), (0.5, 1.1)]:
        with pytest.raises(ValueError, match="cuts: must be increasing"):
            Activation([a], "pattern", cuts=bad)
    with pytest.raises(ValueError, match="cuts: shape a pattern"):
        Activation([a], "winner", cuts=(0.5,))
    with pytest.raises(ValueError, match="2 cuts make 3 levels"):
        Activation([a], "pattern", cuts=(0.5, 1.0), levels=4)


def test_bad_activation_definitions_are_named() -> None:
    a = corridor_layer("A", "a", [0])
    with pytest.raises(ValueError, match="mode"):
        Activation([a], "mean")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="winner reads one layer"):
        Activation([a, a], "winner")
    # The same checks as the recipe's (one `check_shape`): a threshold makes a binary pattern, whatever levels says.
    with pytest.raises(ValueError, match="levels: a thresholded pattern is binary"):
        Activation([a], "pattern", threshold=0.5, levels=3)
    empty = Layer("E", 1, Grid([Variable("e", 0, 1)], 2), MOVE, gamma=0.9)
    with pytest.raises(ValueError, match="no modules"):
        Activation([empty], "winner")


def test_product_space() -> None:
    x, y = Variable("x", 0, 3), Variable("y", 0, 2)
    p = Product(Grid([x], 3, name="x"), Grid([y], 2, name="y", lost=True))
    assert p.n == 3 * 3
    assert p.index({"x": 2.5, "y": 0.5}) == 2 * 3 + 0
    assert p.describe(7) == "x (2); y (1)"
    assert p.is_lost(p.index({"x": 0.5, "y": math.nan}))
    assert Product(Grid([x], 3), Grid([y], 2)).index({"x": 1.0, "y": math.nan}) == LOST


def test_layer_observes() -> None:
    a = corridor_layer("A", "a", [0])
    assert a.observes(2) and not a.observes(5) and not a.observes(LOST)
    assert np.all(a.values[:5, 0] > 0)


def test_a_source_layer_gets_no_new_modules_once_read() -> None:
    a = corridor_layer("A", "a", [0, 4])
    Activation([a], "winner")
    with pytest.raises(ValueError, match="modules are fixed"):
        a.add_module(frozenset({2}))
    assert a.n_modules == 2


def test_a_task_descends_into_the_lower_layer_that_holds_its_target() -> None:
    import numpy as np

    from mlrl_core import Hierarchy, Modules, TaskRunner, Timeouts

    persp = corridor_layer("P", "ball_persp", [1, 3])
    omni = corridor_layer("O", "ball_omni", [0, 4])
    upper = Layer(
        "U", 2, Activation([persp, omni], "complementary"), Modules(tuple(persp.modules + omni.modules)), gamma=0.9
    )
    h = Hierarchy([persp, omni])
    h.add(upper)
    lost_in_persp = {"ball_persp": math.nan, "ball_omni": 4.5}  # only the omni camera sees the ball
    runner = TaskRunner(h, lost_in_persp, Timeouts(), np.random.default_rng(0))
    assert [t.layer.id for t in runner.targets] == ["U", "O"]
    assert runner.targets[-1].label == "O.m1"
    seen_in_persp = {"ball_persp": 3.5, "ball_omni": 4.5}
    assert [t.layer.id for t in TaskRunner(h, seen_in_persp, Timeouts(), np.random.default_rng(0)).targets] == [
        "U",
        "P",
    ]
    assert [
        t.layer.id for t in TaskRunner(h, seen_in_persp, Timeouts(), np.random.default_rng(0), top="P").targets
    ] == ["P"]
