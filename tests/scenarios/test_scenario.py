"""Scenario files: the shipped one validates, and bad ones get errors naming the field and allowed values."""

from __future__ import annotations

import copy
import tomllib
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

import scenarios
from scenarios.scenario import SCENARIO_DIR, ScenarioError, load_scenario_file, parse_scenario

Mutation = Callable[[dict[str, Any]], object]


def _raw() -> dict[str, Any]:
    return tomllib.loads((SCENARIO_DIR / "navigation.toml").read_text())


def test_navigation_scenario_fields() -> None:
    s = scenarios.load_scenario("navigation")
    assert (s.name, s.section, s.world) == ("navigation", "S3", "navigation")
    assert s.learning.steps == (120000, 40000, 25000, 15000)
    h = s.hierarchy
    got = (h.kind, h.theta_cover, h.gamma, h.min_visits, h.hold_timeout, h.min_hold, h.macro_timeout, h.max_levels)
    assert got == ("auto", 0.8, 0.9, 5, 31, 6, 91, 6)
    assert [(sp.name, sp.variables, sp.bins) for sp in s.bottom.spaces] == [
        ("goal persp", ("goal_persp_x", "goal_persp_y"), 9),
        ("goal omni", ("goal_omni_x", "goal_omni_y"), 9),
    ]
    assert s.bottom.combine == "union"
    t = s.tasks["reach_goal_front"]
    assert (t.start.x, t.start.y, t.start.heading_deg) == ((-2.6, -1.0), (-1.5, 1.5), (150.0, 210.0))
    assert (t.target.x, t.target.y, t.target.heading_deg) == (2.65, 0.0, 0.0)
    assert (t.success.kind, t.success.radius, t.success.angle_deg, t.time_limit_s) == (
        "robot_in_front_of_goal",
        1.0,
        30.0,
        60.0,
    )
    assert len(s.description) > 200


def test_every_shipped_name_has_a_file() -> None:
    assert sorted(p.stem for p in SCENARIO_DIR.glob("*.toml")) == sorted(scenarios.SCENARIO_NAMES)


def _error(mutate: Mutation) -> str:
    data = copy.deepcopy(_raw())
    mutate(data)
    with pytest.raises(ScenarioError) as e:
        parse_scenario(data, "test.toml")
    return str(e.value)


@pytest.mark.parametrize(
    ("mutate", "expected"),
    [
        (lambda d: d["hierarchy"].update(kind="manual"), "hierarchy.kind: Input should be 'auto' (got 'manual')"),
        (lambda d: d.update(section="S9"), "section: Input should be 'S3', 'S4', 'S5' or 'S6'"),
        (
            lambda d: d.update(world="moon"),
            "world: unknown world 'moon'; allowed: ['coach', 'kicker', 'navigation', 'shooting']",
        ),
        (lambda d: d["bottom"].update(combine="sum"), "bottom.combine: Input should be 'union'"),
        (lambda d: d["hierarchy"].update(gamma=1.5), "hierarchy.gamma: Input should be less than 1"),
        (lambda d: d["learning"].update(steps=[100, -5]), "learning.steps: every budget must be a positive"),
        (lambda d: d.update(colour="red"), "colour: Extra inputs are not permitted"),
        (lambda d: d.pop("bottom"), "bottom: Field required"),
        (
            lambda d: d["bottom"]["spaces"][1].update(variables=["goal_omni_x", "ball_omni_y"]),
            "bottom.spaces.1.variables: unknown variable 'ball_omni_y'; world 'navigation' has ['goal_persp_x'",
        ),
        (
            lambda d: d["tasks"]["reach_goal_front"]["success"].update(kind="score"),
            "tasks.reach_goal_front.success.kind: Input should be 'robot_in_front_of_goal', 'robot_at_ball'",
        ),
        (
            lambda d: d["tasks"]["reach_goal_front"]["start"].update(x=[-1.0, -2.6]),
            "tasks.reach_goal_front.start.x: need [low, high] with low <= high, got [-1.0, -2.6]",
        ),
        (
            lambda d: d["tasks"]["reach_goal_front"]["start"].update(y=[-2.5, 1.5]),
            "tasks.reach_goal_front.start.y: [-2.5, 1.5] leaves the field, allowed within [-2.0, 2.0]",
        ),
        (
            lambda d: d["tasks"]["reach_goal_front"].update(goal="yellow"),
            "tasks.reach_goal_front.goal: unknown goal 'yellow'; world 'navigation' has ['blue']",
        ),
    ],
)
def test_bad_field_is_named(mutate: Mutation, expected: str) -> None:
    message = _error(mutate)
    assert message.startswith("scenario test.toml: ")
    assert expected in message


def test_bad_files(tmp_path: Path) -> None:
    bad = tmp_path / "bad.toml"
    bad.write_text("name = [", encoding="utf-8")
    with pytest.raises(ScenarioError, match=r"bad.toml: not valid TOML"):
        load_scenario_file(bad)
    with pytest.raises(ScenarioError, match=r"cannot read it"):
        load_scenario_file(tmp_path / "missing.toml")


def test_scenario_is_frozen() -> None:
    s = scenarios.load_scenario("navigation")
    with pytest.raises(Exception, match="frozen"):
        s.name = "other"  # type: ignore[misc]


def test_ball_scenarios_load_with_their_worlds_and_tests() -> None:
    got = {s.name: (s.section, s.world, sorted(s.tasks)) for s in scenarios.list_scenarios()[1:]}
    assert got == {
        "shooting": ("S4", "shooting", ["shoot"]),
        "kicker": ("S5", "kicker", ["ball_to_centre", "shoot"]),
        "coach": ("S6", "coach", ["chase_ball", "shoot", "shoot_past_opponent"]),
    }
    past = scenarios.load_scenario("coach").tasks["shoot_past_opponent"]
    assert (past.opponent, past.success.kind, past.failure and past.failure.kind) == (
        True,
        "ball_in_goal",
        "opponent_contact",
    )
    assert scenarios.load_scenario("kicker").tasks["ball_to_centre"].success.kind == "ball_in_centre_circle"


def _coach_raw() -> dict[str, Any]:
    return tomllib.loads((SCENARIO_DIR / "coach.toml").read_text())


@pytest.mark.parametrize(
    ("source", "mutate", "expected"),
    [
        (
            _raw,
            lambda d: d["tasks"]["reach_goal_front"]["success"].update(kind="ball_in_goal"),
            "tasks.reach_goal_front.success.kind: 'ball_in_goal' needs a ball; world 'navigation' has none",
        ),
        (
            _raw,
            lambda d: d["tasks"]["reach_goal_front"].update(opponent=True),
            "tasks.reach_goal_front.opponent: world 'navigation' has no opponent",
        ),
        (
            _coach_raw,
            lambda d: d["tasks"]["shoot"]["start"]["ball"].update(x=[-0.5, 3.5]),
            "tasks.shoot.start.ball.x: [-0.5, 3.5] leaves the field, allowed within [-3.0, 3.0]",
        ),
        (
            _coach_raw,
            lambda d: d.update(sensors={"noise_std": 0.5}),
            "sensors.noise_std: Input should be less than or equal to 0.2",
        ),
        (
            _coach_raw,
            lambda d: d.update(sensors={"dropout": 0.1, "blur": 2}),
            "sensors.blur: Extra inputs are not permitted",
        ),
    ],
)
def test_bad_ball_world_field_is_named(source: Callable[[], dict[str, Any]], mutate: Mutation, expected: str) -> None:
    data = copy.deepcopy(source())
    mutate(data)
    with pytest.raises(ScenarioError) as e:
        parse_scenario(data, "test.toml")
    assert expected in str(e.value)
