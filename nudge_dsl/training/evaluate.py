"""Evaluating a trained agent on fresh episodes.

Each of `episodes` environments runs its first episode to the end; success means
reaching the goal before truncation. The agent samples its choices as in training, or,
with `greedy`, takes the most probable meta choice and action (terminations by β are
still sampled, since β is a probability of stopping; goals and time-outs are not
random). A `chooser` replaces the trained meta policy (a distilled program, say);
`watch` sees every meta decision the trained policy faces, for agreement counts.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import torch

from nudge_dsl.runtime.agent import Agent, sample
from nudge_dsl.runtime.hierarchy import levels

from . import losses
from .success import successes

Z_95 = 1.96

# (observations, meta inputs) of the deciding rows → the choice index of each row
Chooser = Callable[[torch.Tensor, torch.Tensor], torch.Tensor]
# (observations, meta inputs, the trained policy's log-probabilities) of the deciding rows
Watcher = Callable[[torch.Tensor, torch.Tensor, torch.Tensor], None]


@dataclass(frozen=True)
class OptionUsage:
    name: str
    share: float  # of all steps (the options of one level add up to 1)
    mean_length: float  # steps per execution
    termination_rate: float  # executions ended per step run
    goal_rate: float = math.nan  # of its executions: the share that reached its goal
    timeout_rate: float = math.nan  # ... that ran out of time
    learned_rate: float = math.nan  # ... that its learned terminator ended


@dataclass(frozen=True)
class Evaluation:
    episodes: int
    success_rate: float
    mean_return: float
    mean_length: float
    greedy: bool = False
    return_interval: float = math.nan  # half-width of the 95% interval of the mean return
    meta_entropy: float = math.nan  # mean over meta decisions, in nats
    options: tuple[OptionUsage, ...] = field(default=())
    mean_score: float = math.nan  # the env's `info["score"]` at the end, where it gives one

    def __str__(self) -> str:
        how = "greedy" if self.greedy else "sampled"
        score = "" if math.isnan(self.mean_score) else f", score {self.mean_score:g}"
        return (
            f"{self.episodes} episodes ({how}): success {self.success_rate:.1%}, "
            f"return {self.mean_return:.3f}{score}, length {self.mean_length:.1f}"
        )

    def as_dict(self) -> dict:
        """Plain data for JSON: undefined figures (an option never run) become None."""
        return _defined(
            {
                "episodes": self.episodes,
                "greedy": self.greedy,
                "success_rate": self.success_rate,
                "mean_return": self.mean_return,
                "return_interval_95": self.return_interval,
                "mean_length": self.mean_length,
                "mean_score": self.mean_score,
                "meta_entropy": self.meta_entropy,
                "options": [vars(o) for o in self.options],
            }
        )


def _defined(value):
    if isinstance(value, float) and math.isnan(value):
        return None
    if isinstance(value, dict):
        return {k: _defined(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_defined(v) for v in value]
    return value


@torch.inference_mode()  # nothing here is ever differentiated
def evaluate(
    agent: Agent,
    env,
    episodes: int,
    seed: int,
    greedy: bool = False,
    chooser: Chooser | None = None,
    watch: Watcher | None = None,
    success_rule: str = "auto",
) -> Evaluation:
    """`env` is a vector env of `episodes` environments; `seed` seeds them and the sampling."""
    with torch.random.fork_rng(devices=[]):  # the caller's random stream is left as it was
        torch.manual_seed(seed)
        return _evaluate(agent, env, episodes, seed, greedy, chooser, watch, success_rule)


def _ending_shares(counts: np.ndarray, runs: float, option) -> list[float]:
    """Goal, time-out and learned-end shares of an option's executions; NaN where the
    option cannot end that way (no goal, no time-out, or a goal instead of β)."""
    applies = (option.has_goal, option.timeout > 0, not option.has_goal)
    pairs = zip(counts, applies, strict=True)
    return [float(c / runs) if runs and a else math.nan for c, a in pairs]


def _evaluate(agent, env, episodes, seed, greedy, chooser, watch, success_rule) -> Evaluation:
    obs = torch.as_tensor(env.reset(seed=seed)[0])
    n, k = episodes, len(agent.spec.options)
    hierarchy = levels(agent, n)
    finished = np.zeros(n, bool)
    success = np.zeros(n, bool)
    returns, lengths, scores = np.zeros(n), np.zeros(n), np.full(n, math.nan)
    choice = torch.zeros(n, dtype=torch.long)  # the meta choice in force
    option_steps, option_runs = np.zeros(max(k, 1)), np.zeros(max(k, 1))
    endings = np.zeros((3, max(k, 1)))  # goal reached, timed out, learned termination
    entropies: list[torch.Tensor] = []
    outputs = hierarchy.outputs(obs)
    while not finished.all():
        live = ~finished
        needs = hierarchy.meta_needed
        deciding = needs & torch.as_tensor(live)
        inputs = agent.meta_inputs(obs)
        log_probs = agent.meta_log_probs(inputs)
        entropies.append(losses.entropy(log_probs)[deciding])
        if watch is not None and deciding.any():
            watch(obs[deciding], inputs[deciding], log_probs[deciding])
        if chooser is not None:
            picked = choice.clone()
            if deciding.any():
                picked[deciding] = chooser(obs[deciding], inputs[deciding])
        else:
            picked = log_probs.argmax(dim=1) if greedy else sample(log_probs)
        choice = torch.where(needs, picked, choice)
        step = hierarchy.act(choice, outputs.logits, greedy)
        running = step.option.numpy()
        np.add.at(option_steps, running[live].ravel(), 1)
        obs, reward, terminated, truncated, info = env.step(step.action.numpy())
        obs = torch.as_tensor(obs)
        returns += np.where(live, reward, 0.0)
        lengths += live
        done = terminated | truncated
        success |= live & successes(success_rule, terminated, truncated, reward, info)
        if "score" in info:
            scores = np.where(live & done, np.asarray(info["score"], float), scores)
        finished |= done
        outputs = hierarchy.outputs(obs)  # on s_{t+1}: for its ends now, its picks next
        ending = hierarchy.stop(outputs.betas, torch.as_tensor(done), hierarchy.goals(obs))
        ended = ending.ended.numpy()
        counted = live[:, None]
        np.add.at(option_runs, running[counted & ended], 1)  # executions ended
        for row, why in enumerate((ending.goal, ending.timed_out, ending.learned)):
            np.add.at(endings[row], running[counted & why.numpy()], 1)
    steps = lengths.sum()
    usage = tuple(
        OptionUsage(
            option.name,
            float(option_steps[i] / steps) if steps else 0.0,
            float(option_steps[i] / option_runs[i]) if option_runs[i] else math.nan,
            float(option_runs[i] / option_steps[i]) if option_steps[i] else math.nan,
            *_ending_shares(endings[:, i], option_runs[i], option),
        )
        for i, option in enumerate(agent.spec.options)
    )
    decisions = torch.cat(entropies)
    return Evaluation(
        n,
        float(success.mean()),
        float(returns.mean()),
        float(lengths.mean()),
        greedy,
        Z_95 * float(returns.std(ddof=1)) / math.sqrt(n) if n > 1 else math.nan,
        float(decisions.mean()) if len(decisions) else math.nan,
        usage,
        float(scores.mean()),
    )
