"""MiniGrid through ObjectView: the object-centric encoding against the grid itself, the
valuation library's object names, and the shipped MiniGrid rule files end to end."""

from __future__ import annotations

from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
import torch
from typer.testing import CliRunner

pytest.importorskip("minigrid")

from nudge_dsl.cli.app import app
from nudge_dsl.envs.minigrid import LAYOUT, ObjectView
from nudge_dsl.envs.minigrid import valuations as v
from nudge_dsl.envs.minigrid.observation import COLOURS, SLOT, SLOTS
from nudge_dsl.training import session as sessions
from nudge_dsl.training.config import load

ROOT = Path(__file__).resolve().parent.parent
DOORKEY = ROOT / "rules" / "minigrid_doorkey.pl"
AGENT = torch.zeros(1, dtype=torch.long)
runner = CliRunner()


def field(obs: np.ndarray, kind: str, index: int, offset) -> np.ndarray:
    start = LAYOUT.slot(kind, index)
    if isinstance(offset, slice):
        return obs[start + offset.start : start + offset.stop]
    return obs[start + offset]


def components(world) -> dict[tuple[int, int], int]:
    """Room labels by union of free neighbours: an oracle apart from ObjectView's search."""
    grid, parent = world.grid, {}

    def root(cell):
        while parent[cell] != cell:
            parent[cell] = parent[parent[cell]]
            cell = parent[cell]
        return cell

    free = [
        (x, y)
        for y in range(grid.height)
        for x in range(grid.width)
        if grid.get(x, y) is None or grid.get(x, y).type not in ("wall", "door")
    ]
    for cell in free:
        parent[cell] = cell
    for x, y in free:
        for other in ((x + 1, y), (x, y + 1)):
            if other in parent:
                parent[root(other)] = root((x, y))
    return {cell: root(cell) for cell in free}


@pytest.mark.parametrize("env_id", ["MiniGrid-DoorKey-6x6-v0", "MiniGrid-UnlockPickup-v0"])
def test_the_encoding_matches_the_grid_over_random_steps(env_id: str) -> None:
    env = ObjectView(gym.make(env_id))
    obs, _ = env.reset(seed=1)
    env.action_space.seed(1)
    for _ in range(300):
        world = env.unwrapped
        ax, ay = (int(c) for c in world.agent_pos)
        rooms = components(world)
        seen = dict.fromkeys(SLOTS, 0)
        for y in range(world.grid.height):
            for x in range(world.grid.width):
                thing = world.grid.get(x, y)
                if thing is None or thing.type not in SLOTS:
                    continue
                i = seen[thing.type]
                seen[thing.type] += 1
                assert field(obs, thing.type, i, SLOT.present) == 1
                assert tuple(field(obs, thing.type, i, SLOT.delta)) == (x - ax, y - ay)
                assert (
                    COLOURS[int(np.argmax(field(obs, thing.type, i, SLOT.colour)))] == thing.color
                )
                if thing.type == "door":
                    assert field(obs, "door", i, SLOT.open) == thing.is_open
                    assert field(obs, "door", i, SLOT.locked) == thing.is_locked
                    beside = [
                        rooms.get(c) for c in ((x + 1, y), (x - 1, y), (x, y + 1), (x, y - 1))
                    ]
                    same = rooms[(ax, ay)] in beside
                else:
                    same = rooms.get((x, y)) == rooms[(ax, ay)]
                assert field(obs, thing.type, i, SLOT.same_room) == same
                front = tuple(int(c) for c in world.front_pos)
                assert field(obs, thing.type, i, SLOT.facing) == ((x, y) == front)
        for kind, count in SLOTS.items():  # the rest of the slots are empty
            for i in range(min(seen[kind], count), count):
                assert field(obs, kind, i, SLOT.present) == 0
        obs, _, terminated, truncated, _ = env.step(env.action_space.sample())
        if terminated or truncated:
            obs, _ = env.reset()


def test_valuations_read_objects_by_name_in_any_order() -> None:
    env = ObjectView(gym.make("MiniGrid-DoorKey-6x6-v0"))
    obs, _ = env.reset(seed=0)  # agent at (1, 3) facing south, yellow key east of it
    batch = torch.as_tensor(obs).unsqueeze(0)
    names = (("agent",), ("goal", "yellow_door", "key", "red_key"))
    things = torch.arange(4)
    assert v.adjacent(batch, AGENT, things, names=names).tolist() == [[0, 0, 1, 0]]
    assert v.same_room(batch, AGENT, things, names=names).tolist() == [[0, 1, 1, 0]]
    assert v.door_locked(batch, things[1:2], names=names[1:]).tolist() == [[1]]
    assert v.holding(batch, AGENT, things, names=names).tolist() == [[0, 0, 0, 0]]
    env.unwrapped.agent_dir = 0  # face the key, pick it up
    obs, *_ = env.step(3)
    held = v.holding(torch.as_tensor(obs).unsqueeze(0), AGENT, things, names=names)
    assert held.tolist() == [[0, 0, 1, 0]]  # a yellow key: `red_key` is not held


@pytest.mark.parametrize("name", ["keyy", "door9", "red_door2", "agent"])
def test_an_unknown_object_name_says_how_to_name_one(name: str) -> None:
    with pytest.raises(ValueError, match=r"MiniGrid object|slot|colour or by its number"):
        v.object_name(name)


def test_doorkey_trains_and_every_report_reads_the_run(tmp_path: Path) -> None:
    config = load(None, None, total_steps=2048, num_envs=8, seed=0)
    run = sessions.create(DOORKEY, config, tmp_path)
    sessions.train(run)
    directory = str(run.directory)
    for command in (["eval", directory, "--episodes", "4"], ["rules", directory]):
        result = runner.invoke(app, command)
        assert result.exit_code == 0, result.output
    graph = runner.invoke(app, ["graph", directory])
    assert graph.exit_code == 0 and "until" in graph.output
    play = runner.invoke(app, ["play", directory, "--explain"])
    assert play.exit_code == 0, play.output
    assert "get_key(agent)" in play.output and "W" in play.output  # rules and the grid's walls
    assert "episode over after" in play.output


def test_pretrain_runs_an_option_on_a_minigrid_id(tmp_path: Path) -> None:
    out = tmp_path / "get_key.pt"
    result = runner.invoke(
        app,
        ["pretrain", str(DOORKEY), "--option", "get_key", "--steps", "2048", "--output", str(out)],
    )
    assert result.exit_code == 0, result.output
    assert out.is_file() and "pretrained `get_key` on its goal" in result.output


def test_every_minigrid_id_encodes_inside_its_observation_space() -> None:
    from gymnasium.error import DependencyNotInstalled

    ids = [i for i in gym.registry if i.startswith("MiniGrid-")]
    assert len(ids) > 50
    for env_id in ids:
        env = ObjectView(gym.make(env_id))
        try:
            obs, _ = env.reset(seed=0)
        except (DependencyNotInstalled, FileNotFoundError):  # WFC: imageio, and pattern files
            assert "WFC" in env_id, env_id  # that some minigrid wheels lack
            continue
        env.action_space.seed(0)
        for _ in range(10):
            assert env.observation_space.contains(obs), env_id
            obs, *_ = env.step(env.action_space.sample())
