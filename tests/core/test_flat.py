"""The hierarchy against the flat baseline on the same world and the same budgets of experience (DESIGN 3.9).

Pick and place on a track: the flat learner's state is the product of the raw variables the task needs (mover x
object x gripper), explored at random; the hierarchy learns small mover, object and gripper layers with
designer-given goals (as in S5) and an upper layer that activates one mover and one gripper module at once.
Experience is counted in control steps, and success rates are averaged over several seeds: with random
exploration, whether the flat learner ever sees the long carry it needs is a matter of luck on any one seed.
"""

import numpy as np
import pytest

from mlrl_core import Parallel, Product, TaskRunner, Timeouts
from mlrl_core.flat import FlatBaseline

from .pickplace import GRIPPER, MOVER, TIMEOUTS, PickPlace, learn_hierarchy, success_rate

TRACK = 7
SEEDS = (0, 1, 2, 3)
BUDGETS = (1000, 2000, 3000, 4000, 6000, 8000, 12000, 16000, 24000, 32000, 48000, 64000)
THRESHOLD = 0.9
EPISODES = 30


def flat_success(budget: int, seed: int) -> float:
    world = PickPlace(seed, TRACK)
    sp = world.spaces()
    space = Product(Product(sp["vehicle"], sp["object"]), sp["gripper"])
    flat = FlatBaseline(space, Parallel((MOVER, GRIPPER)), budget, np.random.default_rng(seed), timeouts=Timeouts(7))
    obs = world.reset()
    while not flat.done:
        obs = world.step(flat.act(obs))
        if flat.steps_done % 150 == 0:
            obs = world.reset()
            flat.interrupt()
    return success_rate(world, flat.task(world.target(), np.random.default_rng(1)), EPISODES, 8 * TRACK)


def hierarchy_success(budget: int, seed: int) -> float:
    world = PickPlace(seed, TRACK)
    h = learn_hierarchy(world, np.random.default_rng(seed), budget // 2, budget // 2)
    runner = TaskRunner(h, world.target(), TIMEOUTS, np.random.default_rng(1))
    return success_rate(world, runner, EPISODES, 8 * TRACK)


def experience_needed(success) -> tuple[int, list[float]]:  # type: ignore[no-untyped-def]
    """The smallest budget from which on the mean success over SEEDS stays at THRESHOLD or above."""
    means = [float(np.mean([success(b, seed) for seed in SEEDS])) for b in BUDGETS]
    for k in range(len(BUDGETS)):
        if all(m >= THRESHOLD for m in means[k:]):
            return BUDGETS[k], means
    raise AssertionError(f"the mean success never stays at {THRESHOLD}: {dict(zip(BUDGETS, means, strict=True))}")


def test_flat_space_is_the_product() -> None:
    sp = PickPlace(0, TRACK).spaces()
    assert Product(Product(sp["vehicle"], sp["object"]), sp["gripper"]).n == TRACK * TRACK * 4


@pytest.mark.slow
def test_hierarchy_needs_far_less_experience_than_the_flat_learner(record_property) -> None:  # type: ignore[no-untyped-def]
    hierarchical, h_means = experience_needed(hierarchy_success)
    flat, f_means = experience_needed(flat_success)
    ratio = flat / hierarchical
    record_property("experience_ratio", ratio)
    print(f"\nmean success by budget, hierarchy: {dict(zip(BUDGETS, h_means, strict=True))}")
    print(f"mean success by budget, flat:      {dict(zip(BUDGETS, f_means, strict=True))}")
    print(f"experience to {THRESHOLD:.0%}: hierarchy {hierarchical}, flat {flat}, ratio {ratio:.1f}")
    assert ratio >= 5, (hierarchical, flat)
