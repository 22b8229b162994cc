"""Packed parameters train exactly as the separate tensors they replace."""

from __future__ import annotations

import copy

import torch
from torch import nn

from nudge_dsl.runtime.networks import OptionMLPs, mlp
from nudge_dsl.training.flat import PackedParameters


def two_part_model(seed: int) -> nn.ModuleList:
    torch.manual_seed(seed)
    return nn.ModuleList([mlp(5, (8, 8), 2), OptionMLPs(3, 5, (4, 4), 3)])


def loss_of(model: nn.ModuleList, x: torch.Tensor) -> torch.Tensor:
    return (model[0](x) ** 2).sum() + model[1](x).tanh().sum() * 3


def test_a_packed_step_equals_clip_grad_norm_and_adam_on_separate_tensors() -> None:
    separate, packed = two_part_model(0), two_part_model(0)
    groups = [list(separate[0].parameters()), list(separate[1].parameters())]
    reference = torch.optim.Adam(
        [{"params": groups[0], "lr": 0.01}, {"params": groups[1], "lr": 0.03}], eps=1e-5
    )
    parameters = PackedParameters([list(packed[0].parameters()), list(packed[1].parameters())])
    leaves = parameters.groups
    optimizer = torch.optim.Adam(
        [{"params": [leaves[0]], "lr": 0.01}, {"params": [leaves[1]], "lr": 0.03}],
        eps=1e-5,
        fused=True,
    )
    for step in range(5):
        x = torch.randn(7, 5, generator=torch.Generator().manual_seed(step))
        reference.zero_grad()
        loss_of(separate, x).backward()
        expected_norm = torch.nn.utils.clip_grad_norm_(separate.parameters(), 0.5)
        reference.step()
        parameters.zero_gradients()
        loss_of(packed, x).backward()
        norm = parameters.clip_gradient_norm(0.5)
        optimizer.step()
        torch.testing.assert_close(norm, expected_norm)
        for mine, theirs in zip(packed.parameters(), separate.parameters(), strict=True):
            torch.testing.assert_close(mine, theirs)


def test_the_modules_see_the_packed_values_and_checkpoints_round_trip() -> None:
    model = two_part_model(1)
    parameters = PackedParameters([list(model.parameters())])
    with torch.no_grad():
        parameters.groups[0].add_(1.0)  # what an optimiser step does
    state = copy.deepcopy(model.state_dict())
    assert torch.equal(model[0][0].bias, state["0.0.bias"])
    fresh = two_part_model(2)
    fresh_parameters = PackedParameters([list(fresh.parameters())])
    fresh.load_state_dict(state)  # copies into the views: the packed buffer follows
    torch.testing.assert_close(fresh_parameters.groups[0], parameters.groups[0])


def test_a_group_no_loss_reaches_sits_out_the_step_as_separate_tensors_do() -> None:
    separate, packed = two_part_model(3), two_part_model(3)
    reference = torch.optim.Adam(
        [{"params": list(separate[0].parameters())}, {"params": list(separate[1].parameters())}],
        lr=0.01,
    )
    parameters = PackedParameters([list(packed[0].parameters()), list(packed[1].parameters())])
    optimizer = torch.optim.Adam([{"params": [leaf]} for leaf in parameters.groups], lr=0.01)
    x = torch.randn(7, 5, generator=torch.Generator().manual_seed(0))
    for step in range(3):
        both = step == 0  # afterwards only the first part has a loss
        reference.zero_grad()  # sets gradients to None: the second part sits out
        loss = (separate[0](x) ** 2).sum() + (separate[1](x).sum() if both else 0)
        loss.backward()
        reference.step()
        parameters.zero_gradients()
        loss = (packed[0](x) ** 2).sum() + (packed[1](x).sum() if both else 0)
        loss.backward()
        parameters.step(optimizer, [True, both])
    for mine, theirs in zip(packed.parameters(), separate.parameters(), strict=True):
        torch.testing.assert_close(mine, theirs)
    assert optimizer.state[parameters.groups[1]]["step"] == 1
