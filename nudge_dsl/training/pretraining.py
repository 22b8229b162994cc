"""Pretraining one option alone on its sub-task (thesis §3.1, §4.2).

The option's intra-option actor and critic are trained as a flat PPO agent over the
option's own choices (the options' hyperparameters, with a learning-rate half-life of
half the run). The sub-task is either
- the option's goal from the rule file (`until ...`): the ordinary environment, with the
  goal bonus (less the cost per step) as the only reward, and episodes that end on the
  goal or the option's time-out; this works for any environment, or
- `--goal G`, for an environment with a `goal` keyword (MeetingRoom): the environment's
  own sub-task, by default on a single floor.
The checkpoint holds the option's actor, critic and (still initial) terminator, ready for
`checkpoint = "..."` in the rule file.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import gymnasium as gym
import torch

from nudge_dsl.compiler import CompileOptions, lower_file
from nudge_dsl.compiler.goals import GoalProgram
from nudge_dsl.runtime.agent import Agent, AgentError, AgentSpec, OptionSpec, describe, save_option
from nudge_dsl.runtime.factories import (
    environment_keywords,
    make_env,
    make_vector_env,
    require_environment,
)

from .config import TrainConfig
from .optionppo import OptionPPO, run
from .session import SessionError


class GoalTask(gym.Wrapper):
    """An option's sub-task in the ordinary environment: `bonus` when the option's goal
    holds on the new observation, less `cost` per step; the episode ends there, or as a
    truncation after `timeout` steps (0: none), or when the environment ends it."""

    def __init__(self, env, goals: GoalProgram, option: int, timeout: int, bonus, cost, outcomes):
        super().__init__(env)
        self.goals, self.option, self.timeout = goals, option, timeout
        self.bonus, self.cost, self.steps = bonus, cost, 0
        self.outcomes = outcomes  # one bool per finished episode: did it reach the goal

    def reset(self, **kwargs):
        self.steps = 0
        obs, info = self.env.reset(**kwargs)
        return obs, {**info, "is_success": False}

    def step(self, action):
        obs, _, terminated, truncated, info = self.env.step(action)
        self.steps += 1
        seen = torch.as_tensor(obs, dtype=torch.float32).unsqueeze(0)
        reached = bool(self.goals.reached(seen)[0, self.option])
        reward = self.bonus * reached - self.cost
        timed_out = self.timeout > 0 and self.steps >= self.timeout
        info = {**info, "is_success": reached}
        if reached or terminated or truncated or timed_out:
            self.outcomes.append(reached)
        return obs, reward, terminated or reached, truncated or timed_out, info


def pretrain(
    rule_file: Path,
    option: str,
    goal: str | None,
    steps: int,
    floors: int | None,
    seed: int,
    output: Path,
    threads: int = 1,
) -> str:
    torch.set_num_threads(threads)
    program = lower_file(str(rule_file))
    require_environment(program)
    try:
        config = TrainConfig(total_steps=steps, meta="neural", seed=seed, threads=threads)
    except ValueError as error:
        raise SessionError(str(error)) from None
    # the option's own hyperparameters, but a half-life of half the run: the joint-training
    # 10% would leave a solo run at a 2^-10 learning rate for most of its budget
    config = replace(config, meta_neural=replace(config.option, half_life=0.5))
    probe = make_env(program, environment_keywords(program))
    size = int(gym.spaces.flatdim(probe.observation_space))
    probe.close()
    try:
        full = describe(program, "neural", size)  # only its options matter: rules may come later
    except AgentError as error:
        raise SessionError(str(error)) from None
    names = [o.name for o in full.options]
    if option not in names:
        raise SessionError(
            f"{rule_file}: no option `{option}`; the options are {', '.join(names) or 'none'}"
        )
    index = names.index(option)
    target = full.options[index]
    if target.children:
        raise SessionError(
            f"{rule_file}: option `{option}` chooses among options; pretrain the options "
            "below it (those over actions) instead"
        )
    outcomes: list[bool] = []  # episodes of the goal task, ended on the goal or not
    if goal is None:
        env = _goal_task_env(program, rule_file, target, index, names, config, floors, outcomes)
        task = f"its goal (`until` on line {_line_of(program, option)})"
    else:
        keywords = environment_keywords(program, _sub_task(program, rule_file, goal, floors))
        env = make_vector_env(program, config.num_envs, keywords)
        task = f"goal={goal}"
    flat = AgentSpec(
        "neural",
        (),
        (),
        tuple(str(a) for a in target.actions),
        (),
        size,
        full.action_count,
        target.actions,
        target.hidden,
    )
    torch.manual_seed(seed)
    learner = Agent(flat, program, CompileOptions())
    trainer = OptionPPO(learner, env, config)
    trainer.start(seed)
    rows: list[dict] = []
    try:
        run(trainer, rows.append)
    finally:
        env.close()
    whole = Agent(full, program, CompileOptions(), load_checkpoints=False)
    _copy_into_option(learner, whole, index)
    save_option(whole, index, output)
    if outcomes:  # the goal task's own count: the env ending an episode is no success
        recent = outcomes[-200:]
    else:
        recent = [r["success"] for r in rows[-5:] if r["success"] == r["success"]]
    success = sum(recent) / len(recent) if recent else float("nan")
    return (
        f"pretrained `{option}` on {task} for {trainer.steps:,} steps; "
        f"recent success {success:.0%}; wrote {output}"
    )


def _goal_task_env(program, rule_file, target: OptionSpec, index, names, config, floors, outcomes):
    if not target.has_goal:
        raise SessionError(
            f"{rule_file}:{_line_of(program, target.name)}: option `{target.name}` has no goal "
            "to pretrain on; declare one (`over [...] until done(agent)`), or pass `--goal` "
            "for an environment with a `goal` keyword"
        )
    if floors is not None:
        raise SessionError(
            f"{rule_file}: --floors picks a `goal=` sub-task world; the goal from the rule "
            "file runs in the rule file's environment (set its keywords there)"
        )
    goals = GoalProgram(program, names)
    role = config.option
    bonus = target.reward_setting("bonus", role.goal_bonus)
    cost = target.reward_setting("step_cost", role.step_cost)
    keywords = environment_keywords(program)

    def one():
        env = make_env(program, keywords)
        return GoalTask(env, goals, index, target.timeout, bonus, cost, outcomes)

    try:
        return gym.vector.SyncVectorEnv([one for _ in range(config.num_envs)])
    except (ValueError, TypeError) as error:
        raise SessionError(f"{rule_file}: environment refused {keywords}: {error}") from None


def _line_of(program, option: str) -> int:
    return program.predicates[option].span.line


def _sub_task(program, rule_file: Path, goal: str, floors: int | None) -> dict:
    """The keywords that make the sub-task: `goal`, and `n_floors` where the env has one."""
    info = program.environment
    if info.keyword("goal") is None:
        raise SessionError(
            f"{rule_file}: environment `{info.name}` has no `goal` keyword for --goal; "
            "declare the option's goal in the rule file (`until ...`) and leave --goal out"
        )
    keywords = {"goal": goal}
    if info.keyword("n_floors") is not None:
        keywords["n_floors"] = 1 if floors is None else floors
    elif floors is not None:
        raise SessionError(f"{rule_file}: environment `{info.name}` has no floors; drop --floors")
    return keywords


def _copy_into_option(flat: Agent, whole: Agent, index: int) -> None:
    """The flat learner's actor and critic become option `index`'s actor and critic."""
    with torch.no_grad():
        for source, part in ((flat.meta.actor, "actor"), (flat.meta_critic, "critic")):
            linears = [m for m in source if isinstance(m, torch.nn.Linear)]
            params = whole.nets.slices_of(whole.net_index(part, index))
            weights, biases = params[: len(linears)], params[len(linears) :]
            for linear, weight, bias in zip(linears, weights, biases, strict=True):
                weight.zero_()
                bias.zero_()
                weight[:, : linear.weight.shape[0]] = linear.weight.T  # a critic fills column 0
                bias[: linear.bias.shape[0]] = linear.bias
        whole.obs_norm.load_state_dict(flat.obs_norm.state_dict())
