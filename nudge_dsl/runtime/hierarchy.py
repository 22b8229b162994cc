"""Call-and-return execution of the option levels, batched over environments.

Level 0 holds the option the meta policy chose; an option over options picks a child
(the option one level down) whenever its child has stopped; the option at the lowest
level picks an action every step. After each step, terminations are drawn bottom-up: an
option may stop only when its child stopped (so a stop ends every option below it), and
the end of an episode stops them all. Everything is a tensor over environments; the only
loop is over levels.
"""

from __future__ import annotations

from dataclasses import dataclass

import torch

from .agent import Agent, sample


@dataclass(frozen=True)
class Step:
    """What the hierarchy did at one step, per environment and level."""

    option: torch.Tensor  # (N, D): the option running at each level
    decided: torch.Tensor  # (N, D) bool: it picked its child or action at this step
    local: torch.Tensor  # (N, D): the index of that pick among the option's choices
    log_prob: torch.Tensor  # (N, D): log π of the pick
    action: torch.Tensor  # (N,): the environment action


class Hierarchy:
    def __init__(self, agent: Agent, count: int) -> None:
        self.agent, self.depth = agent, agent.spec.depth
        self.rows = torch.arange(count)
        self.option = torch.zeros(count, self.depth, dtype=torch.long)
        self.local = torch.zeros(count, self.depth, dtype=torch.long)
        self.needs = torch.ones(count, self.depth, dtype=torch.bool)  # level ℓ takes a new option
        self.all_decided = torch.ones(count, dtype=torch.bool)

    @property
    def meta_needed(self) -> torch.Tensor:
        return self.needs[:, 0]

    def act(self, meta_choice: torch.Tensor, logits: torch.Tensor, greedy: bool = False) -> Step:
        """Run the levels top-down from the meta choice (taken where `meta_needed`);
        `logits` (N, K, W) are every option's on s_t."""
        chosen = self.agent.root_options[meta_choice]
        running = torch.where(self.needs[:, 0], chosen, self.option[:, 0])
        options, decisions, picks, log_probs = [], [], [], []
        for level in range(self.depth):
            choice_log_probs = torch.log_softmax(logits[self.rows, running], dim=1)
            pick = choice_log_probs.argmax(dim=1) if greedy else sample(choice_log_probs)
            options.append(running)
            if level + 1 < self.depth:  # an option over options picks when its child stopped
                decided = self.needs[:, level + 1]
                pick = torch.where(decided, pick, self.local[:, level])
                child = self.agent.option_actions[running, pick]
                running = torch.where(decided, child, self.option[:, level + 1])
            else:  # the lowest level picks an action every step
                decided = self.all_decided
            decisions.append(decided)
            picks.append(pick)
            log_probs.append(choice_log_probs.gather(1, pick.unsqueeze(1)))
        self.option, self.local = torch.stack(options, 1), torch.stack(picks, 1)
        action = self.agent.option_actions[running, pick]
        return Step(
            self.option, torch.stack(decisions, 1), self.local, torch.cat(log_probs, 1), action
        )

    def stop(self, betas: torch.Tensor, done: torch.Tensor) -> torch.Tensor:
        """Draw terminations bottom-up from β (N, K) on s_{t+1}; (N, D) bool: who stopped."""
        ended = torch.zeros_like(self.needs)
        below = torch.ones_like(done)
        for level in reversed(range(self.depth)):
            beta = betas[self.rows, self.option[:, level]]
            ended[:, level] = (below & (torch.rand(len(done)) < beta)) | done
            below = ended[:, level]
        self.needs = ended
        return ended

    def restart(self, rows: torch.Tensor) -> None:
        """Every level of `rows` takes a new option at the next step (e.g. after a reset)."""
        self.needs = self.needs | rows[:, None]
