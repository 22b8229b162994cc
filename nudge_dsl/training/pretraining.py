"""Pretraining one option alone on its sub-task (thesis §3.1, §4.2).

The option's intra-option actor and critic are trained as a flat PPO agent over the
option's own choices (the options' hyperparameters, with a learning-rate half-life of
half the run), in the environment with `goal` set to the sub-task and (by default) a
single floor; the checkpoint holds the option's actor, critic and (still
initial) terminator, ready for `checkpoint = "..."` in the rule file.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import torch

from nudge_dsl.compiler import CompileOptions, lower_file
from nudge_dsl.runtime.agent import Agent, AgentError, AgentSpec, describe, save_option

from .config import TrainConfig
from .optionppo import OptionPPO, run
from .session import SessionError, environment_keywords, make_vector_env, require_environment


def pretrain(
    rule_file: Path,
    option: str,
    goal: str,
    steps: int,
    floors: int | None,
    seed: int,
    output: Path,
    threads: int = 1,
) -> str:
    torch.set_num_threads(threads)
    program = lower_file(str(rule_file))
    require_environment(program)
    keywords = environment_keywords(program, _sub_task(program, rule_file, goal, floors))
    try:
        config = TrainConfig(total_steps=steps, meta="neural", seed=seed, threads=threads)
    except ValueError as error:
        raise SessionError(str(error)) from None
    # the option's own hyperparameters, but a half-life of half the run: the joint-training
    # 10% would leave a solo run at a 2^-10 learning rate for most of its budget
    config = replace(config, meta_neural=replace(config.option, half_life=0.5))
    env = make_vector_env(program, config.num_envs, keywords)
    size = int(env.single_observation_space.shape[0])
    try:
        full = describe(program, "logic", size)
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
    run(trainer, rows.append)
    whole = Agent(full, program, CompileOptions())
    _copy_into_option(learner, whole, index)
    save_option(whole, index, output)
    recent = [r["success"] for r in rows[-5:] if r["success"] == r["success"]]
    success = sum(recent) / len(recent) if recent else float("nan")
    return (
        f"pretrained `{option}` on goal={goal} for {trainer.steps:,} steps; "
        f"recent success {success:.0%}; wrote {output}"
    )


def _sub_task(program, rule_file: Path, goal: str, floors: int | None) -> dict:
    """The keywords that make the sub-task: `goal`, and `n_floors` where the env has one."""
    info = program.environment
    if info.keyword("goal") is None:
        raise SessionError(
            f"{rule_file}: environment `{info.name}` has no `goal` keyword, so `nudge pretrain` "
            "cannot set up a sub-task in it; train the option inside the whole task instead"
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
