"""Drive any environment with Gymnasium's reset/step protocol, given a map from its observation to variables.

The core does not import gymnasium: anything with `reset(seed=..., options=...) -> (obs, info)` and
`step(action) -> (obs, reward, terminated, truncated, info)` will do.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Protocol

from .construction import AutoConstruction
from .control import Commands
from .task import TaskRunner
from .variables import Observation


class Env(Protocol):
    """Gymnasium's environment protocol, as far as the learning system needs it."""

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[Any, dict[str, Any]]: ...

    def step(self, action: Any) -> tuple[Any, float, bool, bool, dict[str, Any]]: ...


@dataclass(frozen=True)
class EpisodeResult:
    """How one task episode ended."""

    success: bool
    steps: int
    reward: float


@dataclass
class EnvDriver:
    """Feeds an environment's observations to the hierarchy and its motor commands back as env actions."""

    env: Env
    to_variables: Callable[[Any], Observation]
    """The observation as named variables (NaN where not observed)."""
    to_action: Callable[[Commands], Any]
    """Motor commands by actuator as the env's action, e.g. `lambda c: c["wheels"]`."""
    success: Callable[[dict[str, Any], float], bool] = lambda info, reward: bool(info.get("success", reward > 0))
    """Whether a finished episode succeeded, from its last info and its total reward."""
    obs: Observation | None = None

    def reset(self, seed: int | None = None, options: dict[str, Any] | None = None) -> Observation:
        raw, _ = self.env.reset(seed=seed, options=options)
        self.obs = self.to_variables(raw)
        return self.obs

    def learn(self, builder: AutoConstruction, max_steps: int) -> int:
        """Advance `builder`'s learning stage by up to `max_steps` control steps; episodes restart as they end."""
        obs = self.obs if self.obs is not None else self.reset()
        step, to_action, to_variables, act = self.env.step, self.to_action, self.to_variables, builder.act
        taken = 0
        while taken < max_steps and not builder.done:
            raw, _, terminated, truncated, _ = step(to_action(act(obs)))
            obs = to_variables(raw)
            taken += 1
            if terminated:
                builder.conclude(obs)  # the transition into a terminal state is experience too; drops held actions
            elif truncated:
                builder.interrupt()
            if terminated or truncated:
                obs = self.reset()
        self.obs = obs
        return taken

    def step(self, runner: TaskRunner) -> tuple[bool, float, dict[str, Any]]:
        """One control step of `runner`: (episode ended, reward, info)."""
        if self.obs is None:
            raise RuntimeError("reset the driver before stepping it")
        raw, reward, terminated, truncated, info = self.env.step(self.to_action(runner.act(self.obs)))
        self.obs = self.to_variables(raw)
        return terminated or truncated, float(reward), info

    def run_episode(
        self, runner: TaskRunner, *, seed: int | None = None, options: dict[str, Any] | None = None, max_steps: int
    ) -> EpisodeResult:
        """A whole task episode: until the env ends it or `max_steps` control steps have passed."""
        self.reset(seed, options)
        runner.reset()
        total, info = 0.0, {}
        for k in range(1, max_steps + 1):
            ended, reward, info = self.step(runner)
            total += reward
            if ended:
                return EpisodeResult(self.success(info, total), k, total)
        return EpisodeResult(self.success(info, total), max_steps, total)
