"""Valuations that `nudge check-env` must reject, each with its location."""

import torch


def goal_on(obs: torch.Tensor, agent: torch.Tensor, side: torch.Tensor) -> torch.Tensor:
    return (obs[:, 0] < 0).float()  # one column, but the predicate has two groundings


def distance(obs: torch.Tensor, agent: torch.Tensor) -> torch.Tensor:
    return obs[:, 0].abs()  # cells, not a truth value
