"""Fixtures for the scenario tests: real pybullet worlds, one per test that needs a fresh one."""

from __future__ import annotations

from collections.abc import Iterator

import pytest

import scenarios
from scenarios.env import SoccerEnv


@pytest.fixture
def env() -> Iterator[SoccerEnv]:
    """A fresh navigation env, closed afterwards."""
    e = scenarios.make_env("navigation", seed=0)
    yield e
    e.close()
