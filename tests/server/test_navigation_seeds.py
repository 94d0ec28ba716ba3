"""S3 beyond its lucky seed (slow): two learning seeds whose hierarchies a deterministic argmax left trapped.

With every module taking its argmax, learning seeds 3 and 4 reach the goal in 1 and 20 of 20 episodes (12 and 0
with the sampled sensors of before): a bottom state of the image grid stands for many poses, its actions' values
differ by the model's noise, and the argmax makes loops the robot never leaves. Choosing at random among the
near-best actions (`task_near_steps`) gives 12 and 19 (17 and 20 before). The test asks for 75% over both; the
argmax makes 53%.
"""

from __future__ import annotations

import pytest

from server.experiment import Experiment

pytestmark = pytest.mark.slow


def test_two_more_learning_seeds_reach_the_goal() -> None:
    reached = 0
    for seed in (3, 4):
        exp = Experiment("navigation", seed)
        while not exp.learning_done:
            exp.learn(20_000)
        reached += sum(exp.run_episode("reach_goal_front", 7 + k)["success"] for k in range(20))
        exp.env.close()
    assert reached >= 30, f"{reached} of 40 episodes reached the goal"
