"""`mlrl-lab bench`: the performance figures of DESIGN §6, measured side by side in one run.

- `learning_steps_per_s`: the S5 (`kicker`) world with its logical sensors and S3's learner (the automatic
  construction's bottom layer on the goal's perspective and omni centroids) choosing the actions: random wheel
  commands, each held a while, as S3's exploration does.
- `physics_only_steps_per_s`: the same world, rewound, replaying those same actions with no sensing and no learner
  (`SoccerEnv.step_world`: physics, the true state, the task's tests, Gymnasium's info). One world and one
  trajectory for both, so the two differ by exactly the sensors and the learner; they run in alternating
  stretches (`pipeline`), after one stretch of warm-up; both leave out the stretch pairs whose ratio is among the
  lowest or the highest tenth (`TRIM`), where a burst of other work on the shared machine fell.
- `pipeline_ratio`: the first over the second; `pipeline_ratio_all_stretches` the same with no pair left out.
- `render_images_per_s`: viewer images (perspective and omni, alternately); `render_core_share_10hz` is the share
  of one core that both at 10 Hz cost.
- `hierarchy_us_per_step`, `module_replans_per_s`: the learning system's own costs (see `bench_core`).
- `s3_stage_216k_wall_s`: S3's two-hour learning stage (216,000 control steps) on both cores: two processes each
  explore half, then their bottom-layer models are merged (`TransitionModel.merge`) and the modules assigned.
"""

from __future__ import annotations

import gc
import multiprocessing as mp
import statistics
import time
from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

import scenarios
from mlrl_core import AutoConstruction, Commands, TransitionModel, assign_modules, auto_construction
from mlrl_core.adapter import EnvDriver
from scenarios.recipe import hierarchy_recipe, wheel_actions
from server import bench_core

S5 = "kicker"
S3 = "navigation"
S3_STAGE_STEPS = 216_000
NEVER = 10**9  # a level budget that is never spent, so only exploration is measured
WHEELS = wheel_actions().actuator


def _builder(env: scenarios.SoccerEnv, scenario: str, seed: int) -> AutoConstruction:
    s = scenarios.load_scenario(scenario)
    recipe = hierarchy_recipe(s)
    recipe = replace(recipe, auto=replace(recipe.auto, steps=(NEVER,)))
    return auto_construction(recipe, env.variables, np.random.default_rng(seed))


def learning_stage(
    scenario: str, seed: int, to_action: Callable[[Commands], int]
) -> tuple[scenarios.SoccerEnv, AutoConstruction, EnvDriver]:
    """`scenario`'s world, S3's construction on it and the driver between them, reset: the lab's learning stage."""
    env = scenarios.make_env(scenario, seed=seed)
    builder = _builder(env, scenario, seed)
    driver = EnvDriver(env, env.named, to_action)
    driver.reset(seed=seed)
    return env, builder, driver


def explore(scenario: str, steps: int, seed: int) -> tuple[float, AutoConstruction]:
    """Run S3's learning stage for `steps` control steps in `scenario`'s world, as the lab's experiment does."""
    env, builder, driver = learning_stage(scenario, seed, lambda commands: commands[WHEELS])
    t = time.perf_counter()
    driver.learn(builder, steps)
    rate = steps / (time.perf_counter() - t)
    env.close()
    return rate, builder


STRETCHES = 20
"""Stretch pairs the pipeline measures (after one of warm-up)."""

TRIM = 0.1
"""The share of stretch pairs that the pipeline's rates, and so `pipeline_ratio` and its target, leave out at each
end of the pairs' ratios. A burst of other work on the shared machine slows one side of a pair at random (measured:
pair ratios as low as 0.68 and as high as 1.04 in runs where two thirds lay within 0.02 of the median); dropping as
many pairs at the top as at the bottom takes such bursts out without leaning either way."""


@dataclass(frozen=True)
class Pipeline:
    """The learning world against its physics-only replay, stretch by stretch (`pipeline`)."""

    learning_s: list[float]
    """Seconds each stretch of learning took."""
    physics_s: list[float]
    """Seconds the replay of the same stretch took."""
    stretch: int
    """Control steps per stretch."""
    actions: list[int]
    """Every action the learner took, the warm-up stretch's first."""

    @property
    def learning_steps_per_s(self) -> float:
        """Over the stretches `kept`."""
        return self._rate(self.learning_s)

    @property
    def physics_steps_per_s(self) -> float:
        """Over the stretches `kept`."""
        return self._rate(self.physics_s)

    def _rate(self, seconds: list[float]) -> float:
        kept = self.kept()
        return self.stretch * len(kept) / sum(seconds[k] for k in kept)

    @property
    def ratio_all_stretches(self) -> float:
        """Learning over physics with no stretch left out."""
        return sum(self.physics_s) / sum(self.learning_s)

    def paired_ratios(self) -> list[float]:
        """Each stretch's ratio against its own replay, in stretch order."""
        return [p / le for le, p in zip(self.learning_s, self.physics_s, strict=True)]

    def kept(self) -> list[int]:
        """The stretches the rates count: all but the `TRIM` share with the lowest and as many with the highest
        ratios against their replays."""
        ratios = self.paired_ratios()
        order = sorted(range(len(ratios)), key=ratios.__getitem__)
        cut = int(TRIM * len(order))
        return sorted(order[cut : len(order) - cut])


def pipeline(steps: int, seed: int = 0, stretches: int = STRETCHES) -> Pipeline:
    """The S5 world learning for `steps` control steps, in `stretches` stretches each replayed without sensors
    and learner, after one stretch of warm-up.

    Learning: sensing and S3's learner choose the actions, as the lab's experiment does. Physics only: the same
    world, rewound to where the stretch began (`SoccerEnv.save`/`restore`), replays those actions through
    `SoccerEnv.step_world` (no sensors, no learner), then goes forward to where learning stopped. One world for
    both, so the figures differ by the sensors and the learner only, not by where pybullet laid out two worlds
    in memory (a few percent apart, measured); the stretches alternate, so a shared machine's drift falls on both.
    """
    if stretches < 1 or steps < stretches:
        raise ValueError(f"need at least one step per stretch, got {steps} steps in {stretches} stretches")
    n = steps // stretches
    actions: list[int] = []
    record = actions.append

    def taken(commands: Commands) -> int:  # the lab's own map, plus one append: what the replay needs
        a = commands[WHEELS]
        record(a)
        return a

    env, builder, driver = learning_stage(S5, seed, taken)
    # The first full collection of the heap the imports left (50-80 ms, measured) would fall into one side at
    # random, a few percent of its time: collect it now, and keep it out of later collections.
    gc.collect()
    gc.freeze()
    learning: list[float] = []
    physics: list[float] = []
    for _ in range(stretches + 1):
        start = env.save()
        t = time.perf_counter()
        driver.learn(builder, n)
        learning.append(time.perf_counter() - t)
        end = env.save()
        env.restore(start)
        t = time.perf_counter()
        for a in actions[-n:]:
            _, _, terminated, truncated, _ = env.step_world(a)
            if terminated or truncated:  # where the learning world's driver restarts too
                env.reset()
        physics.append(time.perf_counter() - t)
        env.restore(end)
        env.discard(start)
        env.discard(end)
    gc.unfreeze()
    env.close()
    # The first stretch warms both sides up (first touches of memory, the host's clock): it is not counted.
    return Pipeline(learning[1:], physics[1:], n, actions)


def sensing_cost_us(samples: int = 5000, seed: int = 0) -> float:
    """Microseconds per observation of the S5 world's sensors, at random poses with the ball on the field."""
    env = scenarios.make_env(S5, seed=seed)
    env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    poses = np.column_stack([rng.uniform(-2.6, 2.6, samples), rng.uniform(-1.6, 1.6, samples)])
    heads = rng.uniform(-np.pi, np.pi, samples)
    t = time.perf_counter()
    for (x, y), h in zip(poses.tolist(), heads.tolist(), strict=True):
        env.observation_at(x, y, h)
    cost = (time.perf_counter() - t) / samples * 1e6
    env.close()
    return cost


def render_rate(seconds: float = 2.0) -> tuple[float, float]:
    """(images per second rendering perspective and omni alternately, share of a core for both at 10 Hz)."""
    env = scenarios.make_env("coach", seed=0)
    env.reset(seed=0)
    n, spent = 0, 0.0
    t0 = time.perf_counter()
    while time.perf_counter() - t0 < seconds:
        t = time.perf_counter()
        env.render_perspective()
        env.render_omni()
        spent += time.perf_counter() - t
        n += 2
        env.step(int(env.action_space.sample()))
    env.close()
    per_pair = spent / (n / 2)
    return n / spent, 10 * per_pair


def _explore_half(args: tuple[int, int]) -> tuple[TransitionModel, float]:
    steps, seed = args
    rate, builder = explore(S3, steps, seed)
    return builder.hierarchy.layers[0].model, rate


def s3_stage_two_cores(steps: int = S3_STAGE_STEPS, seed: int = 0) -> dict[str, Any]:
    """Wall time of S3's learning stage split over two processes, merged, and covered with modules."""
    t = time.perf_counter()
    with mp.get_context("spawn").Pool(2) as pool:
        (model_a, rate_a), (model_b, rate_b) = pool.map(
            _explore_half, [(steps // 2, seed), (steps - steps // 2, seed + 1)]
        )
    explored = time.perf_counter() - t
    env = scenarios.make_env(S3, seed=seed)
    layer = _builder(env, S3, seed).hierarchy.layers[0]
    env.close()
    layer.model.merge(model_a)
    layer.model.merge(model_b)
    h = scenarios.load_scenario(S3).hierarchy
    log = assign_modules(layer, h.theta_cover, h.min_visits)
    return {
        "s3_stage_216k_wall_s": time.perf_counter() - t,
        "s3_stage_explore_wall_s": explored,
        "s3_stage_steps_per_s_per_process": [round(rate_a, 1), round(rate_b, 1)],
        "s3_stage_transitions": int(layer.model.total),
        "s3_stage_bottom_modules": len(log),
    }


def run(steps: int = 20_000, stage_steps: int = S3_STAGE_STEPS) -> dict[str, Any]:
    """Every figure, physics and learning measured back to back in this process."""
    p = pipeline(steps)
    learn, physics = p.learning_steps_per_s, p.physics_steps_per_s
    images, share = render_rate()
    out: dict[str, Any] = {
        "physics_only_steps_per_s": round(physics, 1),
        "learning_steps_per_s": round(learn, 1),
        "pipeline_ratio": round(learn / physics, 3),
        "pipeline_ratio_all_stretches": round(p.ratio_all_stretches, 3),
        "pipeline_stretch_ratios_min_median_max": [round(x, 3) for x in _min_median_max(p.paired_ratios())],
        "sensing_us_per_step": round(sensing_cost_us(), 1),
        "render_images_per_s": round(images, 1),
        "render_core_share_10hz": round(share, 3),
        "steps_measured": p.stretch * len(p.learning_s),
        "pipeline_stretches_kept": len(p.kept()),
    }
    out.update({k: (round(v, 2) if isinstance(v, float) else v) for k, v in s3_stage_two_cores(stage_steps).items()})
    out.update({k: (round(v, 1) if isinstance(v, float) else v) for k, v in bench_core.run().items()})
    out["targets_met"] = {
        "pipeline_ratio>=0.9": out["pipeline_ratio"] >= 0.9,
        "learning_steps_per_s>=1500": out["learning_steps_per_s"] >= 1500,
        "s3_stage_216k<=60s": out["s3_stage_216k_wall_s"] <= 60.0,
        "render_10hz<=30%_core": out["render_core_share_10hz"] <= 0.30,
        "hierarchy_us_per_step<=50": out["hierarchy_us_per_step"] <= 50.0,
    }
    return out


def _min_median_max(xs: list[float]) -> tuple[float, float, float]:
    return min(xs), statistics.median(xs), max(xs)


def summary(r: dict[str, Any]) -> str:
    """The figures for a person."""
    lines = [
        f"S5 world, physics only:         {r['physics_only_steps_per_s']:>9.0f} steps/s",
        f"S5 world, sensing + S3 learner: {r['learning_steps_per_s']:>9.0f} steps/s  "
        f"(ratio {r['pipeline_ratio']:.3f}; sensing {r['sensing_us_per_step']:.0f} us/step)",
        "  stretch against its replay:    {:.3f} min, {:.3f} median, {:.3f} max; all stretches {:.3f}".format(
            *r["pipeline_stretch_ratios_min_median_max"], r["pipeline_ratio_all_stretches"]
        ),
        f"viewer images:                  {r['render_images_per_s']:>9.1f} images/s  "
        f"(both at 10 Hz: {100 * r['render_core_share_10hz']:.0f}% of a core)",
        f"S3 stage, {S3_STAGE_STEPS} steps, 2 cores:  {r['s3_stage_216k_wall_s']:>6.1f} s wall "
        f"({r['s3_stage_bottom_modules']} bottom modules)",
        f"S3 hierarchy {r['hierarchy_modules_per_level']}: {r['hierarchy_us_per_step']:.1f} us per control step",
        f"replanning, {r['replan_states']} states x {r['replan_modules']} modules: "
        f"{r['module_replans_per_s']:.0f} module replans/s ({r['layer_replans_per_s']:.0f} batched replans/s)",
    ]
    steps = {k.removeprefix("step_us_"): v for k, v in r.items() if k.startswith("step_us_")}
    if steps:
        lines.append("inside the loop, us per step:   " + ", ".join(f"{k} {v:.1f}" for k, v in steps.items()))
    lines += [f"  target {k}: {'met' if ok else 'NOT met'}" for k, ok in r["targets_met"].items()]
    return "\n".join(lines)
