"""The hierarchy against the flat baseline on the same world and the same budgets of experience (DESIGN 3.9).

Pick and place on a track: the flat learner's state is the product of the raw variables the task needs (mover x
object x gripper), explored at random; the hierarchy learns small mover, object and gripper layers and an upper
layer that activates one mover and one gripper module at once. Experience is counted in control steps.
"""

import numpy as np

from mlrl_core import Parallel, Product, TaskRunner
from mlrl_core.control import Timeouts
from mlrl_core.flat import FlatBaseline

from .pickplace import GRIPPER, MOVER, TIMEOUTS, PickPlace, learn_hierarchy, success_rate

TRACK = 7
BUDGETS = [500 * 2**k for k in range(8)]  # 500 ... 64,000 control steps
THRESHOLD = 0.9


def flat_success(budget: int, seed: int = 0) -> float:
    world = PickPlace(seed, TRACK)
    sp = world.spaces()
    space = Product(Product(sp["vehicle"], sp["object"]), sp["gripper"])
    flat = FlatBaseline(space, Parallel((MOVER, GRIPPER)), budget, np.random.default_rng(seed), timeouts=Timeouts(6))
    obs = world.reset()
    while not flat.done:
        obs = world.step(flat.act(obs))
        if flat.steps_done % 150 == 0:
            obs = world.reset()
            flat.interrupt()
    return success_rate(world, flat.task(world.target(), np.random.default_rng(1)), 20, 8 * TRACK)


def hierarchy_success(budget: int, seed: int = 0) -> float:
    world = PickPlace(seed, TRACK)
    h = learn_hierarchy(world, np.random.default_rng(seed), budget // 2, budget // 2)
    return success_rate(world, TaskRunner(h, world.target(), TIMEOUTS, np.random.default_rng(1)), 20, 8 * TRACK)


def experience_needed(success) -> int:  # type: ignore[no-untyped-def]
    """The smallest budget from which on (this one and the next) the success rate is at least THRESHOLD."""
    rates = [success(b) for b in BUDGETS]
    for k in range(len(BUDGETS) - 1):
        if rates[k] >= THRESHOLD and rates[k + 1] >= THRESHOLD:
            return BUDGETS[k]
    raise AssertionError(f"never reached {THRESHOLD}: {dict(zip(BUDGETS, rates, strict=True))}")


def test_flat_space_is_the_product() -> None:
    sp = PickPlace(0, TRACK).spaces()
    assert Product(Product(sp["vehicle"], sp["object"]), sp["gripper"]).n == TRACK * TRACK * 4


def test_hierarchy_needs_far_less_experience_than_the_flat_learner() -> None:
    hierarchical = experience_needed(hierarchy_success)
    flat = experience_needed(flat_success)
    ratio = flat / hierarchical
    print(f"experience to {THRESHOLD:.0%} success: hierarchy {hierarchical}, flat {flat}, ratio {ratio:.1f}")
    assert ratio >= 5, (hierarchical, flat)
