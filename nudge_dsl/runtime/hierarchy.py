"""Call-and-return execution of the option levels, batched over environments.

Level 0 holds the option the meta policy chose; an option over options picks a child
(the option one level down) whenever its child has stopped; the option at the lowest
level picks an action every step. After each step, on s_{t+1}, each level's option ends
- when it has a goal (`until ...`) and the goal holds;
- when it has a time-out (`within N`) and has run N steps;
- otherwise by its learned terminator β, drawn only when its child stopped;
- when the option above it ends (a stop ends every option below), or the episode ends.
Everything is a tensor over environments; the only loop is over levels.

A flat agent runs as `Flat`, the same interface with one level that ends every step:
the meta policy's choice is the action, so the trainer has no special case for it.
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


@dataclass(frozen=True)
class Outputs:
    """Every option's nets on a batch of observations."""

    logits: torch.Tensor | None  # (N, K, W): the actors' (None for `Flat`)
    values: torch.Tensor  # (N, K)
    betas: torch.Tensor  # (N, K): the terminators' probabilities of stopping


@dataclass(frozen=True)
class Ending:
    """Why each level's option ended after a step, per environment and level (N, D)."""

    ended: torch.Tensor  # bool: it ended, for any reason
    goal: torch.Tensor  # bool: its goal holds on s_{t+1}
    timed_out: torch.Tensor  # bool: it ran its `within` steps (and missed its goal)
    learned: torch.Tensor  # bool: its terminator stopped it (no goal, no time-out)


STATE = ("option", "local", "needs", "elapsed")  # what a checkpoint keeps of a hierarchy


class Hierarchy:
    def __init__(self, agent: Agent, count: int) -> None:
        self.agent, self.depth = agent, agent.spec.depth
        self.rows = torch.arange(count)
        self.option = torch.zeros(count, self.depth, dtype=torch.long)
        self.local = torch.zeros(count, self.depth, dtype=torch.long)
        self.needs = torch.ones(count, self.depth, dtype=torch.bool)  # level ℓ takes a new option
        self.elapsed = torch.zeros(count, self.depth, dtype=torch.long)  # steps run, this one too
        self.all_decided = torch.ones(count, dtype=torch.bool)

    @property
    def meta_needed(self) -> torch.Tensor:
        return self.needs[:, 0]

    def outputs(self, obs: torch.Tensor) -> Outputs:
        return Outputs(*self.agent.option_outputs(self.agent.features(obs)))

    def goals(self, obs: torch.Tensor) -> torch.Tensor | None:
        """(N, K) bool: the options' goals that hold on `obs`; None without goals."""
        return self.agent.goals_reached(obs)

    def state_dict(self) -> dict[str, torch.Tensor]:
        return {name: getattr(self, name).clone() for name in STATE}

    def load_state_dict(self, state: dict[str, torch.Tensor]) -> None:
        """All or nothing: ValueError, before any change, for a state of another shape."""
        for name in STATE:
            held, value = getattr(self, name), state[name]
            if value.shape != held.shape or value.dtype != held.dtype:
                raise ValueError(
                    f"hierarchy `{name}` holds {tuple(value.shape)} {value.dtype}, "
                    f"this agent needs {tuple(held.shape)} {held.dtype}"
                )
        for name in STATE:
            setattr(self, name, state[name].clone())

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
        self.elapsed = torch.where(self.needs, 1, self.elapsed + 1)
        action = self.agent.option_actions[running, pick]
        return Step(
            self.option, torch.stack(decisions, 1), self.local, torch.cat(log_probs, 1), action
        )

    def stop(
        self, betas: torch.Tensor, done: torch.Tensor, reached: torch.Tensor | None = None
    ) -> Ending:
        """End options on s_{t+1}: β (N, K) for learned terminators, `reached` (N, K) the
        goals that hold; terminations are drawn bottom-up, then forced ends pass down."""
        agent, shape = self.agent, self.needs.shape
        goal, timed_out, learned = (torch.zeros(shape, dtype=torch.bool) for _ in range(3))
        below = torch.ones_like(done)
        for level in reversed(range(self.depth)):
            option = self.option[:, level]
            draw = torch.rand(len(done)) < betas[self.rows, option]  # drawn for every level
            has_goal = agent.option_has_goal[option]
            if reached is not None:
                goal[:, level] = has_goal & reached[self.rows, option]
            limit = agent.option_timeout[option]
            timed_out[:, level] = (limit > 0) & (self.elapsed[:, level] >= limit) & ~goal[:, level]
            learned[:, level] = below & draw & ~has_goal & ~timed_out[:, level]
            below = goal[:, level] | timed_out[:, level] | learned[:, level] | done
        ended = goal | timed_out | learned | done[:, None]
        ended = ended.to(torch.uint8).cummax(dim=1).values.bool()  # an end ends all below it
        self.needs = ended
        return Ending(ended, goal, timed_out, learned)

    def restart(self, rows: torch.Tensor) -> None:
        """Every level of `rows` takes a new option at the next step (e.g. after a reset)."""
        self.needs = self.needs | rows[:, None]


class Flat:
    """A flat agent as a hierarchy of one level: the meta policy's choice is the action,
    and the level ends every step, so the meta policy chooses at every step."""

    def __init__(self, agent: Agent, count: int) -> None:
        self.agent, self.depth = agent, 1
        self.meta_needed = torch.ones(count, dtype=torch.bool)
        self.zeros = torch.zeros(count, 1, dtype=torch.long)
        self.ended = torch.ones(count, 1, dtype=torch.bool)
        self.never = torch.zeros(count, 1, dtype=torch.bool)
        self.constant = Outputs(None, torch.zeros(count, 1), torch.ones(count, 1))

    def outputs(self, obs: torch.Tensor) -> Outputs:
        """No nets: value 0 and β 1, the same tensors every step (nothing writes them)."""
        return self.constant

    def goals(self, obs: torch.Tensor) -> None:
        return None

    def act(self, meta_choice: torch.Tensor, logits=None, greedy: bool = False) -> Step:
        action = self.agent.choice_actions[meta_choice]
        return Step(self.zeros, self.ended, self.zeros, self.constant.values, action)

    def stop(self, betas, done: torch.Tensor, reached=None) -> Ending:
        return Ending(self.ended, self.never, self.never, self.never)

    def restart(self, rows: torch.Tensor) -> None:
        """Nothing to restart: every step is a new choice."""

    def state_dict(self) -> dict[str, torch.Tensor]:
        return {}

    def load_state_dict(self, state: dict[str, torch.Tensor]) -> None:
        if state:
            raise ValueError(f"a flat agent keeps no hierarchy, found {sorted(state)}")


def levels(agent: Agent, count: int) -> Hierarchy | Flat:
    """How the agent's choices reach the environment, for `count` environments."""
    return Hierarchy(agent, count) if agent.spec.options else Flat(agent, count)
