"""Distillation check: does the pruned, crisp program still pick what the agent picks?

The pruned program keeps the rules of learned weight ≥ `min_weight`; crisp means its
valuations are thresholded at 0.5 and its rules read as Boolean. At a decision it picks
the choice whose firing kept rule has the largest learned weight (a decision list in
weight order); when no kept rule fires it picks uniformly at random, as the soft policy's
floor would. Agreement is counted at the trained agent's own meta decisions against its
most probable choice; the success rate is measured with the pruned program driving.
"""

from __future__ import annotations

from dataclasses import dataclass

import torch

from nudge_dsl.compiler.crisp import crisp_values, firing_weights
from nudge_dsl.runtime.policies import LogicPolicy
from nudge_dsl.training.evaluate import Evaluation
from nudge_dsl.training.session import Session, SessionError, evaluate_run


@dataclass(frozen=True)
class Distillation:
    min_weight: float
    kept_rules: int
    total_rules: int
    decisions: int
    agreement: float  # share of the trained agent's meta decisions the pruned program matches
    undecided: float  # share of those decisions where no kept rule fires
    trained: Evaluation
    distilled: Evaluation

    def as_dict(self) -> dict:
        return {
            "min_weight": self.min_weight,
            "kept_rules": self.kept_rules,
            "total_rules": self.total_rules,
            "decisions": self.decisions,
            "agreement": self.agreement,
            "undecided": self.undecided,
            "trained_success_rate": self.trained.success_rate,
            "distilled_success_rate": self.distilled.success_rate,
        }

    def __str__(self) -> str:
        return "\n".join(
            [
                f"pruned program: {self.kept_rules} of {self.total_rules} rules "
                f"(weight ≥ {self.min_weight:g}), crisp",
                f"  agreement     {self.agreement:.1%} of {self.decisions:,} meta decisions "
                f"({self.undecided:.1%} with no kept rule firing)",
                f"  success       {self.distilled.success_rate:.1%} with the pruned program "
                f"driving, {self.trained.success_rate:.1%} with the trained policy "
                f"({self.trained.episodes} episodes each)",
            ]
        )


class CrispPolicy:
    """The pruned crisp program as a meta policy over the trained agent's choices."""

    def __init__(self, policy: LogicPolicy, min_weight: float, seed: int) -> None:
        self.policy, self.program = policy, policy.program
        self.kept = self.program.rule_weights.detach() >= min_weight
        self.columns = policy.columns.tolist()
        self.column_choice = policy.head_target[policy.atom_head]
        self.generator = torch.Generator().manual_seed(seed)

    def scores(self, initial: torch.Tensor) -> torch.Tensor:
        """(B, choices): the largest weight of a firing kept rule for each choice, or 0."""
        values = crisp_values(self.program, initial, self.kept)
        per_column = firing_weights(self.program, values, self.kept, self.columns)
        index = self.column_choice.unsqueeze(0).expand(per_column.shape[0], -1)
        empty = per_column.new_zeros(per_column.shape[0], self.policy.choices)
        return empty.scatter_reduce(1, index, per_column, reduce="amax", include_self=True)

    def pick(self, initial: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """The picked choice per row and whether any kept rule fired."""
        scores = self.scores(initial)
        fired = scores.max(dim=1).values > 0
        random = torch.randint(self.policy.choices, (len(scores),), generator=self.generator)
        return torch.where(fired, scores.argmax(dim=1), random), fired


def distill(session: Session, min_weight: float, episodes: int, seed: int = 10_000) -> Distillation:
    policy = session.trainer.agent.meta
    if not isinstance(policy, LogicPolicy):
        raise SessionError(f"{session.directory}: the meta policy is neural; nothing to distill")
    crisp = CrispPolicy(policy, min_weight, seed)
    counts = {"decisions": 0, "agree": 0, "undecided": 0}

    def watch(obs, inputs, log_probs) -> None:
        picked, fired = crisp.pick(inputs)
        counts["decisions"] += len(picked)
        counts["agree"] += int((picked == log_probs.argmax(dim=1)).sum())
        counts["undecided"] += int((~fired).sum())

    trained = evaluate_run(session, episodes, seed, watch=watch)
    distilled = evaluate_run(
        session, episodes, seed, chooser=lambda obs, inputs: crisp.pick(inputs)[0]
    )
    decisions = max(counts["decisions"], 1)
    return Distillation(
        min_weight,
        int(crisp.kept.sum()),
        len(crisp.kept),
        counts["decisions"],
        counts["agree"] / decisions,
        counts["undecided"] / decisions,
        trained,
        distilled,
    )
