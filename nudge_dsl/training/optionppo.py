"""Option-PPO (thesis Algorithms 1–3), readable top to bottom.

Each update: roll out `rollout_length` steps in `num_envs` environments; compute SMDP
targets for the meta policy and GAEO advantages for the options; then `epochs` passes of
minibatch PPO on the meta policy, every option's intra-option policy (on its own
decisions, and under `option.relabel` on the other options' steps too) and every
terminator, in one optimiser with a parameter group per role.
A flat agent (meta policy over actions) acts as a hierarchy of one level that ends every
step (`runtime.hierarchy.Flat`), so collecting has no special case; it has no options to
learn.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import torch

from nudge_dsl.errors import UserError
from nudge_dsl.runtime.agent import Agent, sample
from nudge_dsl.runtime.hierarchy import Ending, Outputs, Step, levels
from nudge_dsl.runtime.networks import RunningNorm

from . import advantages, losses
from .config import TrainConfig
from .flat import PackedParameters
from .success import successes

NEGLIGIBLE = 1e-6  # a relabelled row's weight below which it is left out


class TrainingError(UserError, RuntimeError):
    """Training cannot go on (a NaN loss, say); the message says where and what was kept."""


class StateMismatch(ValueError):
    """A saved state does not fit this trainer's agent (the rule file changed, say)."""

    @property
    def detail(self) -> str:
        """The line of torch's message that names what differs."""
        lines = [line.strip() for line in str(self.args[0]).splitlines() if line.strip()]
        return lines[1] if len(lines) > 1 else lines[0] if lines else type(self.args[0]).__name__


@dataclass
class Rollout:
    """T steps of N environments; option fields have a last axis of D levels (1 when flat)."""

    obs: torch.Tensor  # (T, N, obs)
    meta_input: torch.Tensor  # (T, N, ·): what the meta policy read (V0 for a logic policy)
    next_obs: torch.Tensor  # (T, N, obs): s_{t+1}, the final observation on episode end
    decision: torch.Tensor  # (T, N) bool: the meta policy chose at t
    choice: torch.Tensor  # (T, N): the meta choice in force at t
    meta_logp: torch.Tensor
    meta_value: torch.Tensor  # (T + 1, N)
    option: torch.Tensor  # (T, N, D): the option running at each level
    decided: torch.Tensor  # (T, N, D) bool: that option picked its child or action at t
    option_action: torch.Tensor  # (T, N, D): the pick's index among the option's choices
    option_logp: torch.Tensor
    option_value: torch.Tensor  # (T, N, D) V_ω(s_t)
    next_option_value: torch.Tensor  # (T, N, D) V_ω(s_{t+1})
    next_beta: torch.Tensor  # (T, N, D) β_ω(s_{t+1})
    option_ended: torch.Tensor  # (T, N, D) bool: the option stopped after t
    goal_reached: torch.Tensor  # (T, N, D) bool: its goal holds on s_{t+1}
    timed_out: torch.Tensor  # (T, N, D) bool: it ran its `within` steps after t
    reward: torch.Tensor  # (T, N), normalised when configured
    terminated: torch.Tensor
    truncated: torch.Tensor
    valid: torch.Tensor  # (T, N) false for the NEXT_STEP autoreset transition
    # every option at the lowest level on each step, for relabelling (K = 0 when it is off)
    all_choice: torch.Tensor  # (T, N, K) k's choice that is the action a_t, −1 if it has none
    all_logp: torch.Tensor  # (T, N, K) log π_k of that choice on s_t (−inf for none)
    all_value: torch.Tensor  # (T, N, K) V_k(s_t)
    all_next_value: torch.Tensor  # (T, N, K) V_k(s_{t+1})
    all_goal: torch.Tensor  # (T, N, K) bool: k's goal holds on s_{t+1}
    all_chosen: torch.Tensor  # (T, N, K) π_meta(k | s_t) for an option the meta policy picks

    @classmethod
    def empty(
        cls,
        steps: int,
        envs: int,
        obs: torch.Tensor,
        meta_input: tuple,
        depth: int,
        relabelled: int = 0,
    ) -> Rollout:
        """Buffers for `steps` steps, each written once at its index; `obs` is one step's
        observations, `meta_input` the (shape, dtype) of one row of the meta policy's input
        and `relabelled` the options of the `all_` fields."""
        shape, input_dtype = meta_input
        t, n, d, k = steps, envs, depth, relabelled
        long, flag = torch.long, torch.bool
        return cls(
            obs=obs.new_empty((t, *obs.shape)),
            meta_input=torch.empty((t, n, *shape), dtype=input_dtype),
            next_obs=obs.new_empty((t, *obs.shape)),
            decision=torch.empty(t, n, dtype=flag),
            choice=torch.empty(t, n, dtype=long),
            meta_logp=torch.empty(t, n),
            meta_value=torch.empty(t + 1, n),
            option=torch.empty(t, n, d, dtype=long),
            decided=torch.empty(t, n, d, dtype=flag),
            option_action=torch.empty(t, n, d, dtype=long),
            option_logp=torch.empty(t, n, d),
            option_value=torch.empty(t, n, d),
            next_option_value=torch.empty(t, n, d),
            next_beta=torch.empty(t, n, d),
            option_ended=torch.empty(t, n, d, dtype=flag),
            goal_reached=torch.empty(t, n, d, dtype=flag),
            timed_out=torch.empty(t, n, d, dtype=flag),
            reward=torch.empty(t, n),
            terminated=torch.empty(t, n, dtype=flag),
            truncated=torch.empty(t, n, dtype=flag),
            valid=torch.empty(t, n, dtype=flag),
            all_choice=torch.empty(t, n, k, dtype=long),
            all_logp=torch.empty(t, n, k),
            all_value=torch.empty(t, n, k),
            all_next_value=torch.empty(t, n, k),
            all_goal=torch.empty(t, n, k, dtype=flag),
            all_chosen=torch.empty(t, n, k),
        )


@dataclass(frozen=True)
class Acted:
    """What the agent did at one step."""

    meta_input: torch.Tensor
    log_probs: torch.Tensor  # (N, choices): the meta policy's, whether or not it chose
    due: torch.Tensor  # (N,) bool: where the meta policy's choice was due
    choice: torch.Tensor  # (N,): the meta choice in force
    taken: Step  # the options' picks and the environment action


@dataclass(frozen=True)
class Transition:
    """What one `env.step` returned, as tensors; a reset step's transition is not valid."""

    next_obs: torch.Tensor
    reward: torch.Tensor  # float64, as the environment gave it
    terminated: torch.Tensor
    truncated: torch.Tensor
    succeeded: torch.Tensor

    @property
    def done(self) -> torch.Tensor:
        return self.terminated | self.truncated


@dataclass
class Statistics:
    """What the rollouts showed, since the last report."""

    returns: list[float] = field(default_factory=list)
    successes: list[bool] = field(default_factory=list)
    lengths: list[int] = field(default_factory=list)
    option_steps: np.ndarray | None = None
    option_arcs: np.ndarray | None = None
    option_arc_steps: np.ndarray | None = None
    option_goals: np.ndarray | None = None  # executions that reached their goal
    option_timeouts: np.ndarray | None = None
    option_learned: np.ndarray | None = None  # executions its terminator ended
    option_beta: np.ndarray | None = None
    meta_entropy: list[float] = field(default_factory=list)


class OptionPPO:
    def __init__(self, agent: Agent, env, config: TrainConfig, success_rule="auto") -> None:
        self.agent, self.env, self.config = agent, env, config
        self.success_rule = success_rule
        self.reward_norm = RunningNorm(())
        self.options = len(agent.spec.options)
        groups = self._parameter_groups()
        self.group_losses = [group.pop("losses") for group in groups]  # the terms reaching it
        self.parameters = PackedParameters([group["params"] for group in groups])
        for group, leaf in zip(groups, self.parameters.groups, strict=True):
            group["params"] = [leaf]
        self.optimizer = torch.optim.Adam(groups, eps=1e-5, fused=True)
        self.base_rates = [group["lr"] for group in self.optimizer.param_groups]
        self.update = 0
        self.steps = 0
        n = config.num_envs
        self.obs = None
        self.levels = levels(agent, n)  # the options, or one level of actions when flat
        self.choice = torch.zeros(n, dtype=torch.long)  # the meta choice in force
        self.resetting = torch.zeros(n, dtype=torch.bool)
        self.discounted = torch.zeros(n, dtype=torch.float64)
        self.episode_return = np.zeros(n)
        self.episode_length = np.zeros(n, dtype=np.int64)
        self.arc_length = np.zeros((n, self.levels.depth), dtype=np.int64)
        role = config.option  # per option: bonus, cost per step, extrinsic share (3, K)
        self.goal_rewards = torch.tensor(
            [
                [o.reward_setting("bonus", role.goal_bonus) for o in agent.spec.options],
                [o.reward_setting("step_cost", role.step_cost) for o in agent.spec.options],
                [o.reward_setting("extrinsic", role.extrinsic) for o in agent.spec.options],
            ]
        ).reshape(3, len(agent.spec.options))
        self.relabelled = self._relabelled_options()
        # every loss this agent can have, so that metrics.csv has a column for each from the start
        learned_ends = self.options and not agent.option_has_goal.all()
        self.loss_names = (
            ["meta"]
            + (["option"] if self.options else [])
            + (["terminator"] if learned_ends else [])
            + (["relabelled"] if self.relabelled.any() else [])
        )
        self.stats = self._fresh_statistics()

    # --- set-up -------------------------------------------------------------------------

    def _parameter_groups(self) -> list[dict]:
        config, agent = self.config, self.agent
        meta_role = config.meta_logic if agent.spec.meta == "logic" else config.meta_neural
        groups = [
            {
                "params": [*agent.meta.parameters(), *agent.meta_critic.parameters()],
                "half_life": meta_role.half_life,
                "lr": meta_role.learning_rate,
                "losses": {"meta"},
            },
        ]
        if self.options:
            groups.append(
                {
                    "params": list(agent.nets.parameters()),
                    "half_life": config.option.half_life,
                    "lr": config.option.learning_rate,
                    "losses": {"option", "terminator", "relabelled"},
                }
            )
        for group in groups:
            group["params"] = [p for p in group["params"] if p.requires_grad]
        return [g for g in groups if g["params"]]

    def _relabelled_options(self) -> torch.Tensor:
        """(K,) bool: the options that learn from the others' steps under `option.relabel`,
        those with a goal (their own reward is defined on any step), in one level of options."""
        spec = self.agent.spec
        if self.config.option.relabel == 0:
            return torch.zeros(self.options, dtype=torch.bool)
        if spec.depth != 1:  # deeper, a child's weight would need its parents' choices too
            raise TrainingError(
                "`option.relabel` needs one level of options, chosen by the meta policy, over "
                f"actions; this agent has {spec.depth}: remove the setting"
            )
        if not self.agent.option_has_goal.any():
            raise TrainingError(
                "`option.relabel` is set but no option has a goal to relabel steps with; "
                "give options `until ...` goals, or remove the setting"
            )
        return self.agent.option_has_goal.clone()

    def _fresh_statistics(self) -> Statistics:
        k = max(self.options, 1)
        return Statistics(
            option_steps=np.zeros(k),
            option_arcs=np.zeros(k),
            option_arc_steps=np.zeros(k),
            option_goals=np.zeros(k),
            option_timeouts=np.zeros(k),
            option_learned=np.zeros(k),
            option_beta=np.zeros(k),
        )

    def start(self, seed: int) -> None:
        obs, _ = self.env.reset(seed=seed)
        self.obs = torch.as_tensor(obs)

    # --- acting -------------------------------------------------------------------------

    def collect(self) -> Rollout:
        """Roll out `rollout_length` steps of every environment: act, step, record."""
        config, agent, levels = self.config, self.agent, self.levels
        steps, n = config.rollout_length, config.num_envs
        layout = agent.meta.input_layout(self.obs)
        relabelled = self.options if self.relabelled.any() else 0
        rollout = Rollout.empty(steps, n, self.obs, layout, levels.depth, relabelled)
        rewards = torch.empty(steps, n, dtype=torch.float64)  # as the environments gave them
        returns = torch.empty(steps, n, dtype=torch.float64)  # discounted, so far
        meta_log_probs = torch.empty(steps, n, len(agent.spec.choices))
        with torch.inference_mode():  # no autograd bookkeeping; the buffers stay plain tensors
            outputs = levels.outputs(self.obs)
            for step in range(steps):
                obs, valid = self.obs, ~self.resetting
                acted = self._act(obs, outputs)
                moved = self._step(acted.taken.action, valid)
                following = levels.outputs(moved.next_obs)  # for the ends now, the picks next
                reached = levels.goals(moved.next_obs)
                ending = levels.stop(following.betas, moved.done, reached)
                self._record(rollout, step, obs, valid, acted, moved, outputs, following, ending)
                if relabelled:
                    self._record_all(rollout, step, acted, outputs, following, reached)
                self.discounted = self.discounted * config.gamma * ~moved.done + moved.reward
                meta_log_probs[step], rewards[step] = acted.log_probs, moved.reward
                returns[step] = self.discounted
                levels.restart(~valid)  # the autoreset step: fresh options next time
                self.choice, self.resetting, self.obs = acted.choice, moved.done, moved.next_obs
                outputs = following
            self.steps += steps * n
            entropy = losses.entropy(meta_log_probs.flatten(0, 1))  # every step and env
            self.stats.meta_entropy.append(float(entropy.mean()))
            seen = torch.cat([rollout.obs, self.obs.unsqueeze(0)])  # s_0 … s_T
            rollout.meta_value.copy_(agent.meta_value(agent.features(seen)))  # the critic, once
            if config.normalize_rewards:  # one scale for the rollout, from all its returns
                self.reward_norm.update(returns[rollout.valid])
                rewards = self.reward_norm.scale(rewards)
            rollout.reward.copy_(rewards)
        return rollout

    def _act(self, obs: torch.Tensor, outputs: Outputs) -> Acted:
        """The meta policy chooses where a choice is due; then every level below it picks."""
        meta_input = self.agent.meta_inputs(obs)
        log_probs = self.agent.meta_log_probs(meta_input)
        due = self.levels.meta_needed
        choice = torch.where(due, sample(log_probs), self.choice)
        return Acted(meta_input, log_probs, due, choice, self.levels.act(choice, outputs.logits))

    def _step(self, action: torch.Tensor, valid: torch.Tensor) -> Transition:
        """Step every environment; ends and rewards of the autoreset step do not count."""
        next_obs, reward, terminated, truncated, info = self.env.step(action.numpy())
        succeeded = successes(self.success_rule, terminated, truncated, reward, info)
        return Transition(
            torch.as_tensor(next_obs),
            torch.as_tensor(reward, dtype=torch.float64),
            torch.as_tensor(terminated) & valid,
            torch.as_tensor(truncated) & valid,
            torch.as_tensor(succeeded) & valid,
        )

    def _record(
        self, rollout: Rollout, step: int, obs, valid, acted: Acted, moved: Transition,
        outputs: Outputs, following: Outputs, ending: Ending,
    ) -> None:  # fmt: skip
        """Write step `step` of the rollout, and keep the books."""
        running = acted.taken.option
        rollout.obs[step] = obs
        rollout.meta_input[step] = acted.meta_input
        rollout.next_obs[step] = moved.next_obs
        rollout.decision[step] = acted.due & valid
        rollout.choice[step] = acted.choice
        rollout.meta_logp[step] = acted.log_probs.gather(1, acted.choice[:, None]).squeeze(1)
        rollout.option[step] = running
        rollout.decided[step] = acted.taken.decided
        rollout.option_action[step] = acted.taken.local
        rollout.option_logp[step] = acted.taken.log_prob
        rollout.option_value[step] = outputs.values.gather(1, running)
        rollout.next_option_value[step] = following.values.gather(1, running)
        rollout.next_beta[step] = following.betas.gather(1, running)
        rollout.option_ended[step] = ending.ended
        rollout.goal_reached[step] = ending.goal
        rollout.timed_out[step] = ending.timed_out
        rollout.terminated[step] = moved.terminated
        rollout.truncated[step] = moved.truncated
        rollout.valid[step] = valid
        self._count(valid, running, ending, moved, rollout.next_beta[step])

    def _record_all(
        self, rollout: Rollout, step: int, acted: Acted, outputs: Outputs, following: Outputs,
        reached: torch.Tensor,
    ) -> None:  # fmt: skip
        """Every option's log-probability of the action taken, values, goal and chance of
        being chosen, for relabelling."""
        agent, taken = self.agent, acted.taken
        matches = (agent.option_actions == taken.action[:, None, None]) & agent.choice_mask
        choice = torch.where(matches.any(dim=2), matches.int().argmax(dim=2), -1)  # the first
        log_probs = torch.log_softmax(outputs.logits, dim=2)  # (N, K, W)
        logp = log_probs.gather(2, choice.clamp(min=0).unsqueeze(2)).squeeze(2)
        logp = logp.masked_fill(choice < 0, -math.inf)
        behaviour = taken.option[:, -1:]  # its own pick and log-probability, as it drew them
        choice.scatter_(1, behaviour, taken.local[:, -1:])
        logp.scatter_(1, behaviour, taken.log_prob[:, -1:])
        rollout.all_choice[step] = choice
        rollout.all_logp[step] = logp
        rollout.all_value[step] = outputs.values
        rollout.all_next_value[step] = following.values
        rollout.all_goal[step] = reached & agent.option_has_goal
        chosen = torch.zeros_like(outputs.values)
        chosen[:, agent.root_options] = acted.log_probs.exp()
        rollout.all_chosen[step] = chosen

    def _count(self, valid, running, ending, moved: Transition, beta) -> None:
        """Keep the books of episodes and of every level's option executions."""
        v, stats = valid.numpy(), self.stats
        running, ended, beta = running.numpy(), ending.ended.numpy(), beta.numpy()
        for counts, why in (
            (stats.option_goals, ending.goal),
            (stats.option_timeouts, ending.timed_out),
            (stats.option_learned, ending.learned),
        ):
            np.add.at(counts, running[why.numpy() & v[:, None]], 1)
        self.episode_return += np.where(v, moved.reward.numpy(), 0.0)
        self.episode_length += v
        for level in range(running.shape[1]):
            c, e = running[:, level], ended[:, level] & v
            np.add.at(stats.option_steps, c[v], 1)
            np.add.at(stats.option_beta, c[v], beta[:, level][v])
            self.arc_length[:, level] += v
            np.add.at(stats.option_arcs, c[e], 1)
            np.add.at(stats.option_arc_steps, c[e], self.arc_length[e, level])
            self.arc_length[e, level] = 0
        finished = moved.done.numpy()
        rows = np.flatnonzero(finished)
        stats.returns.extend(self.episode_return[rows].tolist())
        stats.successes.extend(moved.succeeded.numpy()[rows].tolist())
        stats.lengths.extend(self.episode_length[rows].tolist())
        self.episode_return[finished] = 0
        self.episode_length[finished] = 0

    # --- learning -----------------------------------------------------------------------

    def learn(self, rollout: Rollout) -> dict[str, float]:
        config, agent = self.config, self.agent
        self._decay_learning_rates()
        valid = rollout.valid
        agent.obs_norm.update(rollout.obs[valid])
        with torch.no_grad():
            features = agent.features(rollout.obs)  # with the updated normaliser
            arc_ends = rollout.option_ended[..., 0] | rollout.terminated | rollout.truncated
            targets = advantages.smdp_targets(
                rollout.reward,
                rollout.meta_value,
                arc_ends,
                rollout.terminated,
                rollout.truncated,
                valid,
                config.gamma,
                config.gae_lambda,
            )
            meta = {
                "features": features[rollout.decision],
                "input": rollout.meta_input[rollout.decision],
                "choice": rollout.choice[rollout.decision],
                "logp": rollout.meta_logp[rollout.decision],
                "advantage": (targets - rollout.meta_value[:-1])[rollout.decision],
                "target": targets[rollout.decision],
            }
            batches = [meta]
            if self.options:
                batches += self._option_batches(rollout, features)
        chunks = max(1, config.steps_per_update // config.batch_size)
        totals: dict[str, float] = {}
        for _ in range(config.epochs):
            shuffled = [_shuffled(batch) for batch in batches]  # then minibatches are slices
            for chunk in range(chunks):
                parts = [_chunk(batch, chunk, chunks) for batch in shuffled]
                terms = self._losses(*parts)
                loss = sum(terms.values())
                if not torch.isfinite(loss):
                    bad = [name for name, value in terms.items() if not torch.isfinite(value)]
                    raise TrainingError(
                        f"the {', '.join(bad)} loss became {float(loss.detach())} "
                        f"at update {self.update + 1}"
                    )
                self.parameters.zero_gradients()
                loss.backward()
                self.parameters.clip_gradient_norm(config.max_grad_norm)
                reached = [bool(losses & terms.keys()) for losses in self.group_losses]
                self.parameters.step(self.optimizer, reached)
                for name, value in terms.items():
                    share = float(value.detach()) / (config.epochs * chunks)
                    totals[name] = totals.get(name, 0.0) + share
        self.update += 1
        return {name: math.nan for name in self.loss_names} | totals  # NaN: no rows this time

    def _option_batches(self, rollout: Rollout, features: torch.Tensor) -> list[dict]:
        """Every level's picks (for the actors and critics) and stopping points (for the
        terminators), as one acting batch and one ending batch over all options.

        Level by level from the top: an option with a goal learns from its own reward
        (`_intrinsic`), and its goal ends its task (worth 0 after it); an option without
        one learns from the reward of the level above, and its end is worth that level's
        value W(s') less the deliberation cost η. A time-out ends a learned-terminator
        option for sure; for an option with a goal it is a truncation (bootstrapped)."""
        config, agent = self.config, self.agent
        over = rollout.terminated | rollout.truncated
        valid = rollout.valid
        next_features = agent.features(rollout.next_obs)
        depth = rollout.option.shape[2]
        above = rollout.meta_value[1:]  # W: what the level above is worth on s_{t+1}
        stream = rollout.reward  # what the level above learns from
        eta = config.deliberation_cost
        acting, ending = [], []
        forced_above = torch.zeros_like(rollout.valid)  # an option above ended by goal or time
        for level in range(depth):
            option = rollout.option[..., level]
            value = rollout.option_value[..., level]
            next_value = rollout.next_option_value[..., level]
            ended = rollout.option_ended[..., level]
            reached, timed_out = rollout.goal_reached[..., level], rollout.timed_out[..., level]
            own_goal = agent.option_has_goal[option]
            reward = torch.where(own_goal, self._intrinsic(option, reached, rollout.reward), stream)
            forced = timed_out | forced_above  # ends for sure, and costs no deliberation
            learned_stop = torch.where(forced, 1.0, rollout.next_beta[..., level])
            stop = torch.where(own_goal, reached.float(), learned_stop)  # P(ends on s')
            after = torch.where(own_goal, 0.0, torch.where(forced, above, above - eta))
            arrival = (1 - stop) * next_value + stop * after  # U(s'), on arrival in s'
            if level == depth - 1:  # over actions: a pick every step (GAEO)
                advantage = advantages.option_advantages(
                    reward, value, next_value, after, stop, ~(ended | over),
                    rollout.terminated, valid, config.gamma, config.gae_lambda,
                )  # fmt: skip
                target = advantage + value
                picks, child_ended = valid, torch.ones_like(ended)
            else:  # over options: a pick per child execution (SMDP)
                child_ended = rollout.option_ended[..., level + 1]
                target = advantages.inner_option_targets(
                    reward, arrival, next_value, child_ended, ended,
                    rollout.terminated, rollout.truncated, valid, config.gamma, config.gae_lambda,
                )  # fmt: skip
                advantage = target - value
                picks = valid & rollout.decided[..., level]
            stops = valid & ~over & child_ended & ~own_goal & ~forced  # β decided these
            acting.append(
                {
                    "features": features[picks],
                    "option": option[picks],
                    "action": rollout.option_action[..., level][picks],
                    "logp": rollout.option_logp[..., level][picks],
                    "advantage": advantage[picks],
                    "target": target[picks],
                }
            )
            ending.append(
                {
                    "features": next_features[stops],
                    "option": option[stops],
                    "beta": rollout.next_beta[..., level][stops],
                    "advantage": (next_value - (above - eta))[stops],
                }
            )
            above, stream = arrival, reward
            forced_above = forced_above | reached | timed_out
        batches = [_concatenated(acting), _concatenated(ending)]
        if self.relabelled.any():
            batches.append(self._relabelled_batch(rollout, features))
        return batches

    def _relabelled_batch(self, rollout: Rollout, features: torch.Tensor) -> dict:
        """Every step of every option over actions, as experience for each other option
        with a goal: its own reward on that step, and a one-step V-trace target whose
        truncated importance weight min(1, π_k/μ) corrects for the behaviour μ. Each row
        weighs as much as the meta policy would choose k there (π_meta(k | s)), so an
        option learns most where the rules hand it control. Left out: the behaviour's own
        steps (on-policy already), states where k's goal already holds (k would not run
        there), and rows of weight ~0 (they teach nothing, and a tiny π_k would overflow
        the PPO ratio)."""
        options = torch.arange(self.options)
        steps, envs = rollout.valid.shape
        done_already = self.agent.goals_reached(rollout.obs.flatten(0, 1)).view(steps, envs, -1)
        behaviour = rollout.option[..., -1]  # (T, N): the option that took the action
        reward = self._intrinsic(options, rollout.all_goal, rollout.reward.unsqueeze(-1))
        behaviour_logp = rollout.option_logp[..., -1:]
        weights = advantages.importance_weights(rollout.all_logp, behaviour_logp)
        advantage, target = advantages.relabelled_targets(
            reward, rollout.all_value, rollout.all_next_value, rollout.all_goal,
            rollout.terminated, weights, self.config.gamma,
        )  # fmt: skip
        rows = (
            rollout.valid.unsqueeze(-1)
            & (options != behaviour.unsqueeze(-1))
            & self.relabelled
            & ~done_already
            & (weights > NEGLIGIBLE)  # so k can take the action (all_choice ≥ 0)
            & (rollout.all_chosen > NEGLIGIBLE)
        )
        t, n, k = rows.nonzero(as_tuple=True)
        return {
            "features": features[t, n],
            "option": k,
            "action": rollout.all_choice[t, n, k],
            "logp": rollout.all_logp[t, n, k],
            "advantage": advantage[t, n, k],
            "target": target[t, n, k],
            "weight": rollout.all_chosen[t, n, k],
        }

    def _intrinsic(
        self, option: torch.Tensor, reached: torch.Tensor, reward: torch.Tensor
    ) -> torch.Tensor:
        """An option's own reward (MAXQ's pseudo-reward): its bonus on reaching its goal,
        less its cost per step, plus its share of the environment reward."""
        bonus, cost, share = self.goal_rewards[:, option]
        return torch.where(reached, bonus, 0.0) - cost + share * reward

    def _losses(self, meta, acting=None, ending=None, relabelled=None) -> dict[str, torch.Tensor]:
        config, agent = self.config, self.agent
        role = config.meta_logic if agent.spec.meta == "logic" else config.meta_neural
        terms = {}
        if len(meta["features"]):
            advantage = meta["advantage"]
            if config.normalize_advantages:
                advantage = losses.normalized(advantage)
            terms["meta"] = losses.actor_critic_loss(
                agent.meta_log_probs(meta["input"]),
                agent.meta_value(meta["features"]),
                meta["choice"],
                meta["logp"],
                advantage,
                meta["target"],
                role.clip,
                role.value,
                role.entropy,
            )
        if acting is not None and len(acting["features"]):
            terms["option"] = self._option_loss(acting)
            if len(ending["features"]):
                terms["terminator"] = losses.terminator_loss(
                    agent.own_option_terminations(ending["features"], ending["option"]),
                    ending["beta"],
                    ending["advantage"],
                    config.termination_regularizer,
                    config.option.clip,
                    config.termination_entropy,
                )
        if relabelled is not None and len(relabelled["features"]):
            terms["relabelled"] = config.option.relabel * self._option_loss(relabelled)
        return terms

    def _option_loss(self, batch: dict) -> torch.Tensor:
        """The PPO loss of each row's own option's actor and critic; rows with a weight
        (relabelled ones) are scaled, not centred, so a zero importance weight stays zero."""
        config, opt = self.config, self.config.option
        logits, values = self.agent.own_option_policies(batch["features"], batch["option"])
        advantage, weights = batch["advantage"], batch.get("weight")
        if config.normalize_advantages:
            advantage = (losses.normalized if weights is None else losses.scaled)(advantage)
        return losses.actor_critic_loss(
            torch.log_softmax(logits, dim=1),
            values,
            batch["action"],
            batch["logp"],
            advantage,
            batch["target"],
            opt.clip,
            opt.value,
            opt.entropy,
            weights,
        )

    def _decay_learning_rates(self) -> None:
        progress = self.update / self.config.updates
        for group, base in zip(self.optimizer.param_groups, self.base_rates, strict=True):
            group["lr"] = base * 0.5 ** (progress / group["half_life"])

    # --- state ------------------------------------------------------------------------

    def state_dict(self) -> dict:
        """Everything training needs to go on exactly: weights, optimiser, progress, the
        environments and episodes in flight, the books since the last report, the RNG.
        Tensors, numbers and strings only, so `torch.load(weights_only=True)` reads it; as
        torch's own, the weights and the optimiser's moments are the live tensors."""
        env = getattr(self.env, "unwrapped", self.env)
        return {
            "agent": self.agent.state_dict(),
            "optimizer": self.optimizer.state_dict(),
            "reward_norm": self.reward_norm.state_dict(),
            "progress": {"update": self.update, "steps": self.steps},
            "rollout": {  # copies: the trainer goes on changing its own
                "obs": self.obs.clone(),
                "choice": self.choice.clone(),
                "resetting": self.resetting.clone(),
                "discounted": self.discounted.clone(),
                "episode_return": torch.from_numpy(self.episode_return.copy()),
                "episode_length": torch.from_numpy(self.episode_length.copy()),
                "arc_length": torch.from_numpy(self.arc_length.copy()),
            },
            "levels": self.levels.state_dict(),
            "statistics": {name: _saved(value) for name, value in vars(self.stats).items()},
            "env": env.state_dict() if hasattr(env, "state_dict") else {},
            "rng": torch.get_rng_state(),
        }

    def load_agent_state(self, state: dict) -> None:
        """The agent's weights and its step count only (for reading a run, not training)."""
        try:
            self.agent.load_state_dict(state["agent"])
        except (RuntimeError, ValueError, KeyError) as error:
            raise StateMismatch(error) from error
        self.steps = int(state["progress"]["steps"])

    def load_state_dict(self, state: dict) -> None:
        """Go on from `state_dict()`; an environment that keeps no state of its own starts
        fresh episodes, and the agent with it. StateMismatch where the agent differs."""
        held, wanted = len(state["rollout"]["obs"]), self.config.num_envs
        if held != wanted:
            raise TrainingError(
                f"the checkpoint holds {held} environments and num_envs is {wanted}; "
                f"set num_envs back to {held} in the run's config.toml to resume"
            )
        try:  # the levels first: they check every shape before they change anything
            self.levels.load_state_dict(state["levels"])
            self.agent.load_state_dict(state["agent"])
            self.optimizer.load_state_dict(state["optimizer"])
        except (RuntimeError, ValueError, KeyError) as error:
            raise StateMismatch(error) from error
        self.reward_norm.load_state_dict(state["reward_norm"])
        self.update = int(state["progress"]["update"])
        self.steps = int(state["progress"]["steps"])
        rollout = state["rollout"]
        self.obs, self.choice = rollout["obs"].clone(), rollout["choice"].clone()
        self.resetting = rollout["resetting"].clone()
        self.discounted = rollout["discounted"].clone()
        self.episode_return = rollout["episode_return"].numpy().copy()
        self.episode_length = rollout["episode_length"].numpy().copy()
        self.arc_length = rollout["arc_length"].numpy().copy()
        self.stats = Statistics(
            **{
                name: value.numpy().copy() if isinstance(value, torch.Tensor) else list(value)
                for name, value in state["statistics"].items()
            }
        )
        env = getattr(self.env, "unwrapped", self.env)
        if state["env"] and hasattr(env, "load_state_dict"):
            env.load_state_dict(state["env"])
        else:  # its episodes cannot be restored: start fresh ones, with fresh options
            self.start(self.config.seed + self.update)
            self.resetting = torch.zeros_like(self.resetting)
            self.discounted = torch.zeros_like(self.discounted)
            self.levels.restart(torch.ones(wanted, dtype=torch.bool))
            self.episode_return[:] = 0
            self.episode_length[:] = 0
            self.arc_length[:] = 0
        torch.set_rng_state(state["rng"])

    # --- reporting ----------------------------------------------------------------------

    def report(self) -> dict[str, float]:
        stats, names = self.stats, [o.name for o in self.agent.spec.options]
        row: dict[str, float] = {
            "episodes": len(stats.returns),
            "return": float(np.mean(stats.returns)) if stats.returns else math.nan,
            "success": float(np.mean(stats.successes)) if stats.successes else math.nan,
            "length": float(np.mean(stats.lengths)) if stats.lengths else math.nan,
            "meta_entropy": float(np.mean(stats.meta_entropy)) if stats.meta_entropy else math.nan,
        }
        total = stats.option_steps.sum() / max(self.agent.spec.depth, 1)  # steps per level
        for k, name in enumerate(names):
            row[f"share_{name}"] = float(stats.option_steps[k] / total) if total else 0.0
            arcs = stats.option_arcs[k]
            row[f"length_{name}"] = float(stats.option_arc_steps[k] / arcs) if arcs else math.nan
            steps = stats.option_steps[k]
            row[f"beta_{name}"] = float(stats.option_beta[k] / steps) if steps else math.nan
            option = self.agent.spec.options[k]
            for label, counts, applies in (  # NaN where the option cannot end that way
                ("goal", stats.option_goals, option.has_goal),
                ("timeout", stats.option_timeouts, option.timeout > 0),
                ("learned_end", stats.option_learned, not option.has_goal),
            ):
                shared = float(counts[k] / arcs) if arcs and applies else math.nan
                row[f"{label}_{name}"] = shared
        self.stats = self._fresh_statistics()
        return row


def _saved(value):
    """A copy of one book of `Statistics`, as a tensor or a list."""
    return torch.from_numpy(value.copy()) if isinstance(value, np.ndarray) else list(value)


def _shuffled(batch: dict) -> dict:
    order = torch.randperm(len(batch["features"]))
    return {key: value[order] for key, value in batch.items()}


def _chunk(batch: dict, chunk: int, chunks: int) -> dict:
    """The chunk-th of `chunks` nearly equal slices (views, no copies)."""
    size = len(batch["features"])
    start, stop = chunk * size // chunks, (chunk + 1) * size // chunks
    return {key: value[start:stop] for key, value in batch.items()}


def _concatenated(parts: list[dict]) -> dict:
    if len(parts) == 1:
        return parts[0]
    return {key: torch.cat([part[key] for part in parts]) for key in parts[0]}


def run(trainer: OptionPPO, on_update: Callable[[dict[str, float]], None]) -> float:
    """Alternate rollouts and updates until the step budget is spent; returns the seconds
    they took (`steps_per_s` counts only those: not what `on_update` spends)."""
    training_s, steps_at_start = 0.0, trainer.steps
    while trainer.update < trainer.config.updates:
        started = time.perf_counter()
        rollout = trainer.collect()
        metrics = trainer.learn(rollout)
        training_s += time.perf_counter() - started
        row = {
            "update": trainer.update,
            "steps": trainer.steps,
            "steps_per_s": (trainer.steps - steps_at_start) / max(training_s, 1e-9),
            **trainer.report(),
            **{f"loss_{k}": v for k, v in metrics.items()},
        }
        on_update(row)
    return training_s
