"""KeyDoor: conformance, dynamics, valuations and the shipped rule files."""

from __future__ import annotations

from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
import torch
from gymnasium.utils.env_checker import check_env

import nudge_dsl.envs.registration  # noqa: F401  (registers the environments)
from nudge_dsl.compiler import compile_file
from nudge_dsl.envs.keydoor import valuations as v
from nudge_dsl.envs.keydoor.env import OPEN, PICKUP, KeyDoor
from nudge_dsl.envs.keydoor.layout import LAYOUT

ROOT = Path(__file__).resolve().parent.parent
NORTH, EAST, SOUTH, WEST = range(4)
AGENT = torch.zeros(1, dtype=torch.long)


@pytest.mark.parametrize("render_mode", [None, "ansi"])
def test_check_env_passes(render_mode) -> None:
    check_env(gym.make("nudge/KeyDoor-v0", render_mode=render_mode).unwrapped)


def walk(env: KeyDoor, target: np.ndarray) -> None:
    """Step along x, then y, to `target` (the left room has no inner walls)."""
    while env.agent[0] != target[0]:
        env.step(EAST if target[0] > env.agent[0] else WEST)
    while env.agent[1] != target[1]:
        env.step(SOUTH if target[1] > env.agent[1] else NORTH)


def test_the_three_stages_solve_an_episode_and_nothing_else_does() -> None:
    env = KeyDoor()
    env.reset(seed=5)
    beside_door = env.door - (1, 0)
    walk(env, beside_door)
    assert env.step(OPEN)[0][LAYOUT.door_open] == 0  # no key: the door stays locked
    obs, *_ = env.step(EAST)
    assert (obs[LAYOUT.position] == beside_door).all()  # a locked door is a wall
    walk(env, env.key)
    obs, reward, *_ = env.step(PICKUP)
    assert obs[LAYOUT.has_key] == 1 and (obs[LAYOUT.key_delta] == 0).all() and reward == 0
    walk(env, beside_door)
    obs, *_ = env.step(OPEN)
    assert obs[LAYOUT.door_open] == 1
    env.step(EAST)  # into the open doorway
    env.step(EAST)
    total, terminated = 0.0, False
    while not terminated:
        dx, dy = env.goal - env.agent
        _, reward, terminated, truncated, info = env.step(
            (EAST if dx > 0 else WEST) if dx else (SOUTH if dy > 0 else NORTH)
        )
        total += reward
        assert not truncated
    assert total == 1.0 and info["is_success"]


def test_valuations_read_the_stages() -> None:
    env = KeyDoor()
    obs, _ = env.reset(seed=1)
    batch = torch.as_tensor(obs).unsqueeze(0)
    assert v.has_key(batch, AGENT).item() == 0 and v.door_open(batch, AGENT).item() == 0
    directions = torch.arange(4)
    dx, dy = obs[LAYOUT.key_delta]
    expected = [dy < 0, dx > 0, dy > 0, dx < 0]
    assert v.key_dir(batch, AGENT, directions)[0].tolist() == [float(e) for e in expected]
    walk(env, env.key)
    on_key = torch.as_tensor(env._observe()).unsqueeze(0)
    assert v.on_key(on_key, AGENT).item() == 1
    walk(env, env.door - (1, 0))
    assert v.next_to_door(torch.as_tensor(env._observe()).unsqueeze(0), AGENT).item() == 1


def test_the_rule_file_picks_the_stage() -> None:
    program = compile_file(str(ROOT / "rules" / "keydoor.pl"), default_weight=1.0)
    env = KeyDoor()
    obs, _ = env.reset(seed=2)
    stages = []
    for has_key, door_open in ((0, 0), (1, 0), (1, 1)):
        obs[LAYOUT.has_key], obs[LAYOUT.door_open] = has_key, door_open
        values = program(torch.as_tensor(obs).unsqueeze(0))
        heads = {
            h: program.values_of(values, h).item() for h in ("get_key", "open_door", "to_goal")
        }
        stages.append(max(heads, key=heads.get))
    assert stages == ["get_key", "open_door", "to_goal"]
