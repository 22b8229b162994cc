"""MeetingRoom: gymnasium conformance, determinism, vector/single equivalence, layouts
against breadth-first search, and the reward's reference figures."""

from __future__ import annotations

import collections
import pickle

import gymnasium as gym
import numpy as np
import pytest
import torch
from gymnasium.utils.env_checker import check_env

import nudge_dsl.envs.registration  # noqa: F401  (registers the environments)
from nudge_dsl.envs.meetingroom import valuations as v
from nudge_dsl.envs.meetingroom.env import MeetingRoom
from nudge_dsl.envs.meetingroom.vector import MeetingRoomVector
from nudge_dsl.envs.meetingroom.world import UNREACHABLE, Config, generate

THESIS = {"n_buildings": 1, "n_floors": 4}


@pytest.mark.parametrize("render_mode", [None, "ansi", "rgb_array"])
def test_check_env_passes(render_mode) -> None:
    env = gym.make("nudge/MeetingRoom-v0", render_mode=render_mode, **THESIS)
    check_env(env.unwrapped, skip_render_check=False)
    check_env(MeetingRoom(render_mode=render_mode), skip_render_check=False)


def test_make_and_make_vec() -> None:
    env = gym.make("nudge/MeetingRoom-v0", max_steps=50)
    obs, info = env.reset(seed=3)
    assert obs.shape == (58,) and obs.dtype == np.float32 and info == {"is_success": False}
    vec = gym.make_vec(
        "nudge/MeetingRoom-v0", num_envs=4, vectorization_mode="vector_entry_point", **THESIS
    )
    obs, _ = vec.reset(seed=0)
    assert obs.shape == (4, 58)
    assert vec.single_observation_space.contains(obs[0])
    obs, reward, terminated, truncated, info = vec.step(vec.action_space.sample())
    assert reward.shape == terminated.shape == truncated.shape == (4,)
    assert set(info) == {"is_success", "_is_success"}


def trajectory(env: MeetingRoom, seed: int, steps: int) -> list:
    rng = np.random.default_rng(seed)
    record = [env.reset(seed=seed)[0]]
    for _ in range(steps):
        obs, reward, terminated, truncated, _ = env.step(int(rng.integers(6)))
        record.append((obs, reward, terminated, truncated))
        if terminated or truncated:
            record.append(env.reset()[0])
    return record


def test_seeded_runs_are_identical_and_pickling_keeps_the_state() -> None:
    a, b = trajectory(MeetingRoom(), 11, 500), trajectory(MeetingRoom(), 11, 500)
    assert all(
        np.array_equal(np.asarray(x[0]), np.asarray(y[0])) for x, y in zip(a, b, strict=True)
    )
    assert repr(a) == repr(b)
    env = MeetingRoom(n_buildings=2)
    env.reset(seed=4)
    copy = pickle.loads(pickle.dumps(env))
    for action in [0, 1, 2, 3, 4, 5] * 30:
        assert repr(env.step(action)) == repr(copy.step(action))


@pytest.mark.parametrize(
    "config",
    [THESIS, {"n_buildings": 3, "n_floors": 2, "max_steps": 40}, {"walls_fixed": True, **THESIS}],
    ids=["thesis", "three-buildings", "walls-fixed"],
)
def test_vector_env_equals_single_envs(config) -> None:
    count, steps = 8, 2_500
    vector = MeetingRoomVector(count, **config)
    singles = [MeetingRoom(**config) for _ in range(count)]
    obs = vector.reset(seed=100)[0]
    assert np.array_equal(obs, np.stack([e.reset(seed=100 + i)[0] for i, e in enumerate(singles)]))
    rng = np.random.default_rng(1)
    resetting = [False] * count
    episodes = 0
    for _ in range(steps):
        actions = rng.integers(0, 6, count)
        obs, reward, terminated, truncated, _ = vector.step(actions)
        for i, env in enumerate(singles):
            if resetting[i]:  # NEXT_STEP autoreset: the action is ignored
                expected = (env.reset()[0], 0.0, False, False)
                episodes += 1
            else:
                expected = env.step(int(actions[i]))[:4]
            assert np.array_equal(expected[0], obs[i])
            assert (expected[1], expected[2], expected[3]) == (
                reward[i],
                terminated[i],
                truncated[i],
            )
            resetting[i] = terminated[i] or truncated[i]
    assert episodes > 100


def bfs_distances(config: Config, worlds, i: int) -> np.ndarray:
    """Breadth-first search over (building, floor, x, y), elevator and entrance edges."""
    buildings, floors = config.n_buildings, config.n_floors
    height, width = config.floor_shape
    walls = worlds.walls[i]
    distance = np.full((buildings, floors, height, width), UNREACHABLE)
    tb, tf, tx, ty = worlds.target[i]
    distance[tb, tf, ty, tx] = 0
    queue = collections.deque([(tb, tf, tx, ty)])
    while queue:
        b, f, x, y = queue.popleft()
        neighbours = [
            (b, f, x + dx, y + dy)
            for dx, dy in ((0, -1), (1, 0), (0, 1), (-1, 0))
            if 0 <= x + dx < width and 0 <= y + dy < height and not walls[b, f, y + dy, x + dx]
        ]
        if (x, y) == tuple(worlds.elevator[i, b]):
            neighbours += [(b, g, x, y) for g in (f - 1, f + 1) if 0 <= g < floors]
        if f == 0 and (x, y) == tuple(worlds.entrance[i, b]):
            neighbours += [(c, 0, *worlds.entrance[i, c]) for c in ((b + 1) % buildings, b - 1)]
        for c, g, nx, ny in neighbours:
            if distance[c % buildings, g, ny, nx] > distance[b, f, y, x] + 1:
                distance[c % buildings, g, ny, nx] = distance[b, f, y, x] + 1
                queue.append((c % buildings, g, nx, ny))
    return distance


@pytest.mark.parametrize(
    "config", [Config(1, 4), Config(3, 2), Config(2, 2, (9, 13))], ids=["1x4", "3x2", "9x13"]
)
def test_layouts_over_thousands_of_seeds(config: Config) -> None:
    count = 1_500 if config == Config(1, 4) else 400
    rng = np.random.default_rng(7)
    worlds = generate(config, rng.random((count, config.plan_draws + config.placement_draws)))
    height, width = config.floor_shape
    used_x, used_y = set(), set()
    for i in range(count):
        reference = bfs_distances(config, worlds, i)
        assert np.array_equal(np.where(worlds.walls[i], UNREACHABLE, worlds.distance[i]), reference)
        free = ~worlds.walls[i]
        assert (reference[free] < UNREACHABLE).all()  # everything free is reachable
        for b in range(config.n_buildings):
            ex, ey = worlds.elevator[i, b]
            assert free[b, :, ey, ex].all() and 1 <= ex <= width - 2 and 1 <= ey <= height - 2
            nx, ny = worlds.entrance[i, b]
            assert nx in (0, width - 1) or ny in (0, height - 1)
            assert free[b, 0, ny, nx] and not free[b, 1:, ny, nx].any()
            for f in range(config.n_floors):
                v_, h0, h1 = worlds.plans[i, b, f, :3]
                assert walls_split_into_ring(free[b, f], v_, h0, h1, (f == 0) * 1)
        assert not np.array_equal(worlds.start[i], worlds.target[i])
        used_x.add(int(worlds.start[i, 2]))
        used_y.add(int(worlds.start[i, 3]))
    assert used_x == set(range(1, width - 1)) and used_y == set(range(1, height - 1))


def walls_split_into_ring(free: np.ndarray, v_, h0, h1, extra_openings: int) -> bool:
    """A full wall at x = v and half-walls at y = h0 (west), h1 (east), with one doorway
    in each half-wall and two in the full wall (above and below both half-walls)."""
    height, width = free.shape
    column = free[1:-1, v_]
    upper, lower = np.flatnonzero(column) + 1
    west, east = free[h0, 1:v_], free[h1, v_ + 1 : -1]
    walls = (height - 2) + (v_ - 1) + (width - 2 - v_) - 4
    return (
        column.sum() == 2
        and upper < min(h0, h1) <= max(h0, h1) < lower
        and west.sum() == 1
        and east.sum() == 1
        and free[1:-1, 1:-1].sum() == (height - 2) * (width - 2) - walls
        and free.sum() - free[1:-1, 1:-1].sum() == extra_openings
    )


def run_policy(vector: MeetingRoomVector, steps: int, policy) -> tuple[list[float], int, int]:
    returns, finished, successes = np.zeros(vector.num_envs), [], 0
    episodes = 0
    for _ in range(steps):
        _, reward, terminated, truncated, _ = vector.step(policy())
        returns += reward
        ended = terminated | truncated
        finished += returns[ended].tolist()
        returns[ended] = 0
        successes += int(terminated.sum())
        episodes += int(ended.sum())
    return finished, successes, episodes


def test_optimal_return_and_random_success_match_the_reference() -> None:
    optimal = MeetingRoomVector(256, **THESIS)
    optimal.reset(seed=0)
    returns, _, _ = run_policy(optimal, 600, optimal._batch.shortest_path_actions)
    assert len(returns) > 5_000
    assert 1.33 < np.mean(returns) < 1.45  # the reference: about 1.38
    randomly = MeetingRoomVector(512, **THESIS)
    randomly.reset(seed=1)
    rng = np.random.default_rng(2)
    _, successes, episodes = run_policy(randomly, 1_000, lambda: rng.integers(0, 6, 512))
    assert 0.05 < successes / episodes < 0.11  # the reference: about 8%


def test_valuations_agree_with_the_world_state() -> None:
    vector = MeetingRoomVector(64, n_buildings=2, n_floors=3)
    obs = vector.reset(seed=9)[0]
    rng = np.random.default_rng(3)
    agent = torch.zeros(1, dtype=torch.long)
    for _ in range(300):
        position, worlds = vector.position, vector.worlds
        b = position[:, 0]
        tensor = torch.from_numpy(obs)
        elevator = worlds.elevator[np.arange(64), b]
        in_elevator = (position[:, 2:] == elevator).all(axis=1)
        assert v.in_elevator(tensor, agent).numpy().tolist() == in_elevator.tolist()
        same_floor = (position[:, :2] == worlds.target[:, :2]).all(axis=1)
        assert v.on_target_floor(tensor, agent).numpy().tolist() == same_floor.tolist()
        below = (worlds.target[:, 1] > position[:, 1]).tolist()
        assert v.below_target(tensor, agent).numpy().tolist() == below
        north_wall = worlds.walls[
            np.arange(64), b, position[:, 1], position[:, 3] - 1, position[:, 2]
        ]
        assert v.wall_north(tensor, agent).numpy().tolist() == north_wall.tolist()
        obs = vector.step(rng.integers(0, 6, 64))[0]


def test_ansi_render_is_a_readable_map() -> None:
    env = gym.make("nudge/MeetingRoom-v0", render_mode="ansi", **THESIS)
    env.reset(seed=0)
    text = env.render()
    lines = text.splitlines()
    assert lines[0].startswith("MeetingRoom  building 1/1  floor ")
    assert lines[-1].startswith("A agent")
    grid = lines[2:-1]
    assert len(grid) == 11 and all(len(row.split()) == 11 for row in grid)
    assert sum(row.count("A") for row in grid) == 1 and sum(row.count("E") for row in grid) == 1


def test_rgb_render_and_bad_arguments() -> None:
    env = MeetingRoom(render_mode="rgb_array")
    env.reset(seed=1)
    image = env.render()
    assert image.shape == (176, 176, 3) and image.dtype == np.uint8
    with pytest.raises(ValueError, match="goal must be one of target, elevator, entrance"):
        MeetingRoom(goal="exit")
    with pytest.raises(ValueError, match="render_mode must be one of"):
        MeetingRoom(render_mode="human")


@pytest.mark.parametrize("goal", ["elevator", "entrance"])
def test_sub_task_goals_succeed_at_their_cell(goal: str) -> None:
    vector = MeetingRoomVector(32, n_buildings=2, n_floors=2, goal=goal)
    vector.reset(seed=3)
    _, successes, episodes = run_policy(vector, 200, vector._batch.shortest_path_actions)
    assert successes == episodes > 32
