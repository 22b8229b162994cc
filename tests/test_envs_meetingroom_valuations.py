"""The MeetingRoom valuations against hand-computed values on crafted observations."""

from __future__ import annotations

import torch

from nudge_dsl.envs.meetingroom import valuations as v
from nudge_dsl.envs.meetingroom.observation import LAYOUT


def observation(target=(0, 0, 0, 0), elevator=(0, 0), walls=()) -> torch.Tensor:
    obs = torch.zeros(LAYOUT.size)
    obs[LAYOUT.target_delta] = torch.tensor(target, dtype=torch.float32)
    obs[LAYOUT.elevator_delta] = torch.tensor(elevator, dtype=torch.float32)
    view = torch.zeros(LAYOUT.view_size, LAYOUT.view_size)
    for row, col in walls:
        view[3 + row, 3 + col] = 1.0
    obs[LAYOUT.view] = view.flatten()
    return obs


def batch(*observations: torch.Tensor) -> torch.Tensor:
    return torch.stack(observations)


AGENT = torch.zeros(1, dtype=torch.long)


def test_layout_has_58_values() -> None:
    assert LAYOUT.size == 58


def test_target_relations_follow_the_reference_signs() -> None:
    obs = batch(
        observation(target=(0, 0, 3, 2)),  # target south-east of the agent
        observation(target=(0, 1, -1, -2)),  # one floor up, north-west
        observation(target=(1, 0, 0, 0)),  # other building
    )
    assert v.north_of_target(obs, AGENT).tolist() == [1, 0, 0]
    assert v.south_of_target(obs, AGENT).tolist() == [0, 1, 0]
    assert v.west_of_target(obs, AGENT).tolist() == [1, 0, 0]
    assert v.east_of_target(obs, AGENT).tolist() == [0, 1, 0]
    assert v.below_target(obs, AGENT).tolist() == [0, 1, 0]
    assert v.above_target(obs, AGENT).tolist() == [0, 0, 0]
    assert v.on_target_floor(obs, AGENT).tolist() == [1, 0, 0]
    assert v.not_on_target_floor(obs, AGENT).tolist() == [0, 1, 1]
    assert v.in_target_building(obs, AGENT).tolist() == [1, 1, 0]


def test_elevator_relations() -> None:
    obs = batch(observation(elevator=(0, 0)), observation(elevator=(-2, 1)))
    assert v.in_elevator(obs, AGENT).tolist() == [1, 0]
    assert v.north_of_elevator(obs, AGENT).tolist() == [0, 1]
    assert v.east_of_elevator(obs, AGENT).tolist() == [0, 1]
    assert v.west_of_elevator(obs, AGENT).tolist() == [0, 0]


def test_walls_read_the_neighbouring_view_cells() -> None:
    obs = batch(observation(walls=[(-1, 0), (0, 1)]), observation(walls=[(1, 0), (0, -1)]))
    assert v.wall_north(obs, AGENT).tolist() == [1, 0]
    assert v.wall_east(obs, AGENT).tolist() == [1, 0]
    assert v.wall_south(obs, AGENT).tolist() == [0, 1]
    assert v.wall_west(obs, AGENT).tolist() == [0, 1]
    assert v.north_free(obs, AGENT).tolist() == [0, 1]
    assert v.west_free(obs, AGENT).tolist() == [1, 0]


def test_the_reference_library_names_for_buildings_floors_and_entrances() -> None:
    """The names the thesis's multi-building rule sets use, with the reference's signs."""
    obs = batch(
        observation(target=(2, 0, 0, 0)),  # the target's building is two ahead
        observation(target=(-1, 0, 0, 0)),
        observation(target=(0, 0, 0, 0)),
    )
    obs[:, LAYOUT.floor] = torch.tensor([0.0, 2.0, 0.0])
    obs[:, LAYOUT.entrance_delta] = torch.tensor([[0.0, 0.0], [-2.0, 3.0], [1.0, -1.0]])
    assert v.left_of_target_building(obs, AGENT).tolist() == [1, 0, 0]
    assert v.right_of_target_building(obs, AGENT).tolist() == [0, 1, 0]
    assert v.not_in_target_building(obs, AGENT).tolist() == [1, 1, 0]
    assert v.on_ground_floor(obs, AGENT).tolist() == [1, 0, 1]
    assert v.not_on_ground_floor(obs, AGENT).tolist() == [0, 1, 0]
    assert v.at_entrance(obs, AGENT).tolist() == [1, 0, 0]
    assert v.north_of_entrance(obs, AGENT).tolist() == [0, 1, 0]
    assert v.south_of_entrance(obs, AGENT).tolist() == [0, 0, 1]
    assert v.east_of_entrance(obs, AGENT).tolist() == [0, 1, 0]
    assert v.west_of_entrance(obs, AGENT).tolist() == [0, 0, 1]
