"""Meta policies: the logic policy (a compiled rule program) and the neural one.

The logic policy's probability of a choice is its head value, summed over the head's
ground atoms, plus a floor ε = τ·ln 2 with τ the soft-or temperature (the value NSFR
gives every head at initialisation), normalised over the choices:
p(c) = (v_c + ε) / Σ (v + ε). The floor keeps every choice with a head possible, as
NUDGE's policy does, even when no rule fires; a choice no head maps to has probability 0
(log-probability −inf).
"""

from __future__ import annotations

import math

import torch
from torch import nn

from nudge_dsl.compiler import TensorProgram

from .networks import mlp


class LogicPolicy(nn.Module):
    def __init__(self, program: TensorProgram, heads: list[str], targets: list[int], choices: int):
        """`heads[i]` is a head predicate whose probability mass goes to choice `targets[i]`."""
        super().__init__()
        self.program = program
        self.heads = heads
        self.choices = choices
        self.floor = program.gamma * math.log(2)
        columns = [atom for head in heads for atom in program.atoms.atoms_of(head)]
        owner = [i for i, head in enumerate(heads) for _ in program.atoms.atoms_of(head)]
        self.register_buffer("columns", torch.tensor(columns, dtype=torch.long), False)
        self.register_buffer("atom_head", torch.tensor(owner, dtype=torch.long), False)
        self.register_buffer("head_target", torch.tensor(targets, dtype=torch.long), False)
        # the floor of every head that maps to a choice, summed per choice
        floors = torch.zeros(choices).index_add(
            0, self.head_target, torch.full((len(heads),), self.floor)
        )
        self.register_buffer("choice_floor", floors, False)
        self.register_buffer("column_choice", self.head_target[self.atom_head], False)

    def inputs(self, obs: torch.Tensor) -> torch.Tensor:
        """V0, the valuation atoms: fixed functions of the observation, so rollouts keep them."""
        return self.program.initial_values(obs)

    def input_layout(self, obs: torch.Tensor) -> tuple[tuple[int, ...], torch.dtype]:
        """The shape of one row of `inputs(obs)` and its dtype, without computing it."""
        floating = obs.is_floating_point()
        return (self.program.atoms.size,), obs.dtype if floating else torch.get_default_dtype()

    def head_values(self, initial: torch.Tensor) -> torch.Tensor:
        """(B, heads): each head's value, summed over its ground atoms."""
        values = self.program.reason(initial)[:, self.columns]
        total = values.new_zeros(values.shape[0], len(self.heads))
        return total.index_add(1, self.atom_head, values)

    def log_probs(self, initial: torch.Tensor) -> torch.Tensor:
        """(B, choices) log-probabilities from V0 (see `inputs`)."""
        values = self.program.reason(initial).index_select(1, self.columns)
        mass = self.choice_floor.to(values.dtype).expand(len(values), -1)
        mass = mass.index_add(1, self.column_choice, values)  # Σ over each choice's heads
        return mass.log() - mass.sum(dim=1, keepdim=True).log()


class NeuralPolicy(nn.Module):
    """An MLP actor over the same choices (for the neural baselines)."""

    def __init__(self, inputs: int, choices: int, hidden: tuple[int, ...] = (64, 64)) -> None:
        super().__init__()
        self.actor = mlp(inputs, hidden, choices)

    def inputs(self, obs: torch.Tensor) -> torch.Tensor:
        return obs

    def input_layout(self, obs: torch.Tensor) -> tuple[tuple[int, ...], torch.dtype]:
        return tuple(obs.shape[1:]), obs.dtype

    def log_probs(self, obs: torch.Tensor) -> torch.Tensor:
        return torch.log_softmax(self.actor(obs), dim=1)
