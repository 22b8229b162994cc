"""Evaluating a trained agent: its success rate over fresh episodes.

Each of `episodes` environments runs its first episode to the end; success means
reaching the goal before truncation. The agent samples its choices as in training, or,
with `greedy`, takes the most probable meta choice and action (terminations are still
sampled, since β is a probability of stopping).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch

from nudge_dsl.runtime.agent import Agent, sampler


@dataclass(frozen=True)
class Evaluation:
    episodes: int
    success_rate: float
    mean_return: float
    mean_length: float

    greedy: bool = False

    def __str__(self) -> str:
        how = "greedy" if self.greedy else "sampled"
        return (
            f"{self.episodes} episodes ({how}): success {self.success_rate:.1%}, "
            f"return {self.mean_return:.3f}, length {self.mean_length:.1f}"
        )


@torch.no_grad()
def evaluate(agent: Agent, env, episodes: int, seed: int, greedy: bool = False) -> Evaluation:
    """`env` is a vector env of `episodes` environments."""
    obs = torch.as_tensor(env.reset(seed=seed)[0])
    n = episodes
    rows = torch.arange(n)
    finished = np.zeros(n, bool)
    success = np.zeros(n, bool)
    returns, lengths = np.zeros(n), np.zeros(n)
    choice = torch.zeros(n, dtype=torch.long)
    needs = torch.ones(n, dtype=torch.bool)
    while not finished.all():
        meta = agent.meta_distribution(obs)
        sampled = meta.logits.argmax(dim=1) if greedy else meta.sample()
        choice = torch.where(needs, sampled, choice)
        if agent.spec.options:
            logits, _, _ = agent.option_outputs(agent.features(obs))
            acting = sampler(torch.log_softmax(logits[rows, choice], dim=1))
            local = acting.logits.argmax(dim=1) if greedy else acting.sample()
            action = agent.option_actions[choice, local]
        else:
            action = agent.choice_actions[choice]
        obs, reward, terminated, truncated, _ = env.step(action.numpy())
        obs = torch.as_tensor(obs)
        live = ~finished
        returns += np.where(live, reward, 0.0)
        lengths += live
        done = terminated | truncated
        success |= live & terminated
        finished |= done
        if agent.spec.options:
            _, _, beta = agent.option_outputs(agent.features(obs))
            needs = (torch.rand(n) < beta[rows, choice]) | torch.as_tensor(done)
    rate, mean_return = float(success.mean()), float(returns.mean())
    return Evaluation(n, rate, mean_return, float(lengths.mean()), greedy)
