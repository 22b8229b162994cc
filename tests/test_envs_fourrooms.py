"""FourRooms and the custom-environment example: conformance, valuations, rule files."""

from __future__ import annotations

from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
import torch
from gymnasium.utils.env_checker import check_env

import nudge_dsl.envs.registration  # noqa: F401  (registers the environments)
from nudge_dsl.checks import check_source
from nudge_dsl.compiler import compile_file
from nudge_dsl.envs.fourrooms import valuations as v
from nudge_dsl.envs.fourrooms.env import FourRooms
from nudge_dsl.envs.fourrooms.layout import LAYOUT, ROOMS, WALLS
from nudge_dsl.source import SourceFile

ROOT = Path(__file__).resolve().parent.parent


@pytest.mark.parametrize("render_mode", [None, "ansi", "rgb_array"])
def test_check_env_passes(render_mode) -> None:
    check_env(gym.make("nudge/FourRooms-v0", render_mode=render_mode).unwrapped)


def test_layout_is_suttons_four_rooms() -> None:
    assert WALLS.shape == (13, 13) and (~WALLS).sum() == 104
    env = FourRooms()
    for seed in range(300):
        obs, _ = env.reset(seed=seed)
        assert not (obs[LAYOUT.goal_delta] == 0).all()  # start and goal differ


def observation(agent: tuple[int, int], goal: tuple[int, int]) -> torch.Tensor:
    obs = torch.zeros(1, LAYOUT.size)
    obs[0, LAYOUT.position] = torch.tensor(agent, dtype=torch.float32)
    obs[0, LAYOUT.goal_delta] = torch.tensor(goal, dtype=torch.float32) - obs[0, LAYOUT.position]
    return obs


ROOM = torch.arange(4)
AGENT = torch.zeros(4, dtype=torch.long)


def test_room_valuations_on_crafted_observations() -> None:
    batch = torch.cat([observation((2, 2), (10, 10)), observation((6, 3), (2, 9))])
    assert v.in_room(batch, AGENT, ROOM).tolist() == [[1, 0, 0, 0], [1, 1, 0, 0]]  # a hallway
    assert v.goal_in(batch, ROOM).tolist() == [[0, 0, 1, 0], [0, 0, 0, 1]]
    pairs = torch.tensor([0, 1, 3]), torch.tensor([1, 2, 0])
    assert v.clockwise_of(batch, *pairs).tolist() == [[1, 1, 1], [1, 1, 1]]
    assert v.opposite(batch, torch.tensor([0, 1]), torch.tensor([2, 2])).tolist() == [[1, 0]] * 2


def test_hallway_valuations_on_crafted_observations() -> None:
    hallways = torch.arange(4)
    batch = torch.cat([observation((6, 3), (2, 9)), observation((2, 2), (2, 2))])
    assert v.in_hallway(batch, AGENT, hallways).tolist() == [[1, 0, 0, 0], [0, 0, 0, 0]]
    doors = (
        torch.tensor([0, 0, 1, 3, 0]),
        torch.tensor([0, 1, 1, 0, 2]),
        torch.tensor([1, 0, 2, 3, 3]),
    )
    assert v.door(batch, *doors).tolist() == [[1, 1, 1, 1, 0]] * 2  # hw joins sw and nw
    assert v.at_goal(batch, AGENT).tolist() == [0, 1]


HALLWAY_OPTIONS = ("to_goal", "to_hn", "to_he", "to_hs", "to_hw")


@pytest.mark.parametrize(
    "agent, goal, options",
    [
        ((2, 2), (4, 4), {"to_goal"}),
        ((2, 2), (9, 2), {"to_hn"}),  # nw → ne
        ((2, 2), (2, 9), {"to_hw"}),  # nw → sw
        ((9, 9), (9, 2), {"to_he"}),  # se → ne
        ((2, 2), (9, 9), {"to_hn", "to_hw"}),  # nw → se: either way round
        ((6, 3), (9, 9), {"to_he"}),  # in hallway hn, goal in se: on through ne
        ((6, 3), (9, 2), {"to_goal"}),  # in hallway hn, goal in ne
    ],
)
def test_the_rule_file_picks_the_hallway_option(agent, goal, options) -> None:
    program = compile_file(str(ROOT / "rules" / "fourrooms.pl"), default_weight=1.0)
    values = program(observation(agent, goal))
    heads = {name: program.values_of(values, name).item() for name in HALLWAY_OPTIONS}
    best = max(heads.values())
    assert {name for name, value in heads.items() if value == best} == options, heads
    assert best > 0.45, heads
    assert list(ROOMS) == list(program.program.types["room"])


def test_custom_environment_example_checks_and_runs() -> None:
    path = ROOT / "examples" / "custom_env" / "corridor.pl"
    result = check_source(SourceFile.read(path))
    assert result.diagnostics == ()
    info = result.symbols.environment
    assert info.actions == ("left", "right") and info.factory is not None
    env = info.factory(length=8)
    check_env(env)
    obs, _ = env.reset(seed=0)
    program = compile_file(str(path), default_weight=1.0)
    values = program(torch.from_numpy(np.stack([obs])))
    left = program.values_of(values, "step_left").item()
    right = program.values_of(values, "step_right").item()
    assert (left > 0.5) == (obs[0] < 0) and (right > 0.5) == (obs[0] > 0)


def test_custom_environment_errors_are_located(tmp_path: Path) -> None:
    (tmp_path / "world.py").write_text("class World:\n    def __init__(self, size: int = 3): ...\n")

    def first_error(text: str) -> str:
        (tmp_path / "a.pl").write_text(text)
        diagnostics = check_source(SourceFile.read(tmp_path / "a.pl")).diagnostics
        return diagnostics[0].headline.split(": ", 1)[1]

    assert first_error(':- env "world.py:Wrld".\n') == (
        "error[E111]: environment `world.py:Wrld`: `world.py` has no class `Wrld`; "
        "did you mean `World`?"
    )
    assert "has no `action_names`" in first_error(':- env "world.py:World".\n')
