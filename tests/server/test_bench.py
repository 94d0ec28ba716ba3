"""`mlrl-lab bench` compares like with like: the physics-only world replays the learning world's own actions."""

from __future__ import annotations

import pytest

import scenarios
from server import bench


def test_physics_only_replays_the_learners_actions_on_the_same_trajectory() -> None:
    run = bench.pipeline(600, stretches=3)
    actions = run.actions
    assert len(run.learning_s) == len(run.physics_s) == 3 and run.stretch == 200
    assert len(actions) == 800  # a stretch of warm-up, then the three measured
    assert run.learning_steps_per_s > 0 and run.physics_steps_per_s > 0
    assert len(run.paired_ratios()) == 3 and all(r > 0 for r in run.paired_ratios())
    min_hold = scenarios.load_scenario(bench.S5).hierarchy.min_hold
    changes = sum(1 for a, b in zip(actions, actions[1:], strict=False) if a != b)
    assert changes < len(actions) / min_hold  # S3's exploration holds each command a while
    assert len(set(actions)) > 3  # and its commands are random
    # `step_world` is `step` without the sensors: the same actions walk the robot along the same path.
    poses = []
    for step in ("step_world", "step"):
        env = scenarios.make_env(bench.S5, seed=0)
        env.reset(seed=0)
        for a in actions:
            getattr(env, step)(a)
        poses.append(env.world.robot_pose())
        env.close()
    assert poses[0] == poses[1]


def test_the_rates_leave_out_as_many_stretch_pairs_at_the_top_as_at_the_bottom() -> None:
    learning, physics = [1.1] * 10, [1.0] * 10
    learning[3] = 2.0  # a burst of other work slowed this stretch's learning
    physics[7] = 1.5  # and that stretch's replay
    run = bench.Pipeline(learning, physics, stretch=100, actions=[])
    assert run.kept() == [0, 1, 2, 4, 5, 6, 8, 9]
    assert run.learning_steps_per_s / run.physics_steps_per_s == pytest.approx(1.0 / 1.1)
    assert run.ratio_all_stretches == pytest.approx(10.5 / 11.9)


def test_the_breakdown_times_each_part_of_a_learning_step_apart_from_the_physics() -> None:
    from server import bench_steps

    costs = bench_steps.run(steps=300, reps=1)
    parts = ("sensors", "paddle_read", "naming", "learner")
    assert set(costs) == {f"step_us_{p}" for p in parts} | {"step_us_physics_only"}
    assert costs["step_us_sensors"] > 0 and costs["step_us_learner"] > 0
    assert all(costs[f"step_us_{p}"] < costs["step_us_physics_only"] for p in parts)  # no part times a physics step
