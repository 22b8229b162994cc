"""The options' learning signal, hand-computed: intrinsic rewards for options with goals,
the deliberation cost for learned terminators, and reward streams down a hierarchy."""

from __future__ import annotations

from pathlib import Path

import pytest
import torch

from nudge_dsl.compiler import CompileOptions, lower_file
from nudge_dsl.runtime.agent import Agent, describe
from nudge_dsl.training.config import load
from nudge_dsl.training.optionppo import OptionPPO, Rollout

HEADER = """:- env meetingroom with n_buildings = 1, n_floors = 2.
:- type agent = [agent].
:- valuation on_target_floor(agent).
:- valuation in_elevator(agent).
"""
MOVES = "north, east, south, west, next, prev"


def trainer_of(tmp_path: Path, text: str, **settings) -> OptionPPO:
    path = tmp_path / "t.pl"
    path.write_text(HEADER + text)
    program = lower_file(str(path))
    agent = Agent(describe(program, "logic", 58), program, CompileOptions())
    config = load(None, {k.replace("__", "."): str(v) for k, v in settings.items()})
    return OptionPPO(agent, None, config)


def rollout_of(depth: int, **fields) -> Rollout:
    """One environment, T steps; fields given as (T,) or (T, D) lists, the rest neutral."""
    steps = len(fields["reward"])
    zeros = torch.zeros(steps, 1, depth)
    no = torch.zeros(steps, 1, depth, dtype=torch.bool)

    def level_field(name, default):
        if name not in fields:
            return default.clone()
        value = torch.tensor(fields[name])
        return value.reshape(steps, 1, depth).to(default.dtype)

    def step_field(name, default):
        return torch.tensor(fields.get(name, [default] * steps)).reshape(steps, 1)

    return Rollout(
        obs=torch.zeros(steps, 1, 58),
        meta_input=torch.zeros(steps, 1, 1),
        next_obs=torch.zeros(steps, 1, 58),
        decision=step_field("decision", False),
        choice=torch.zeros(steps, 1, dtype=torch.long),
        meta_logp=torch.zeros(steps, 1),
        meta_value=torch.tensor(fields.get("meta_value", [0.0] * (steps + 1))).reshape(-1, 1),
        option=level_field("option", zeros.long()),
        decided=level_field("decided", ~no),
        option_action=zeros.long(),
        option_logp=zeros.clone(),
        option_value=level_field("value", zeros),
        next_option_value=level_field("next_value", zeros),
        next_beta=level_field("beta", zeros),
        option_ended=level_field("ended", no),
        goal_reached=level_field("reached", no),
        timed_out=level_field("timed_out", no),
        reward=step_field("reward", 0.0).float(),
        terminated=step_field("terminated", False),
        truncated=step_field("truncated", False),
        valid=step_field("valid", True),
        **{
            name: torch.zeros(steps, 1, 0, dtype=dtype)  # no relabelling
            for name, dtype in [
                ("all_choice", torch.long),
                ("all_logp", torch.float32),
                ("all_value", torch.float32),
                ("all_next_value", torch.float32),
                ("all_goal", torch.bool),
                ("all_chosen", torch.float32),
            ]
        },
    )


def test_an_option_with_a_goal_learns_its_intrinsic_reward(tmp_path: Path) -> None:
    trainer = trainer_of(
        tmp_path,
        f":- option a(agent) over [{MOVES}] until in_elevator(agent) within 2\n"
        "    with bonus = 1.0, step_cost = 0.1, extrinsic = 0.5.\n"
        "a(X) :- on_target_floor(X).\n",
        gamma=0.5,
    )
    rollout = rollout_of(
        1,
        reward=[1.0, 0.0, 2.0, 0.0],
        value=[0.2, 0.4, 0.6, 0.8],
        next_value=[0.4, 0.6, 0.8, 1.0],
        beta=[0.9, 0.9, 0.9, 0.9],  # a goal option ignores its terminator
        reached=[False, True, False, False],
        timed_out=[False, False, False, True],
        ended=[False, True, False, True],
    )
    acting, ending = trainer._option_batches(rollout, rollout.obs)
    # own reward: 0.5·r − 0.1, plus 1 on the goal; after the goal nothing; the time-out
    # (step 3) bootstraps V(s') = 1.0
    rewards = [0.4, 0.9, 0.9, -0.1]
    arrivals = [0.4, 0.0, 0.8, 1.0]
    expected = [r + 0.5 * a for r, a in zip(rewards, arrivals, strict=True)]
    assert acting["target"].tolist() == pytest.approx(expected)
    assert acting["advantage"].tolist() == pytest.approx([0.4, 0.5, 0.7, -0.4])
    assert len(ending["features"]) == 0  # no terminator to train


def test_the_episode_ending_on_the_goal_step_gives_no_bootstrap(tmp_path: Path) -> None:
    trainer = trainer_of(
        tmp_path,
        f":- option a(agent) over [{MOVES}] until in_elevator(agent).\n"
        "a(X) :- on_target_floor(X).\n",
        gamma=0.5,
    )
    rollout = rollout_of(
        1, reward=[0.0, 0.0], value=[0.1, 0.1], next_value=[0.3, 0.3],
        reached=[False, False], truncated=[False, True], terminated=[True, False],
        ended=[True, True],
    )  # fmt: skip
    acting, _ = trainer._option_batches(rollout, rollout.obs)
    assert acting["target"].tolist() == pytest.approx([0.0, 0.5 * 0.3])  # cut; bootstrapped


def test_a_learned_terminator_pays_the_deliberation_cost(tmp_path: Path) -> None:
    trainer = trainer_of(
        tmp_path,
        f":- option a(agent) over [{MOVES}].\na(X) :- on_target_floor(X).\n",
        gamma=0.5,
        deliberation_cost=0.2,
        option__extrinsic=0.5,  # no effect: the option has no goal
    )
    rollout = rollout_of(
        1,
        reward=[1.0, 2.0],
        value=[0.0, 0.0],
        next_value=[0.6, 0.4],
        beta=[0.25, 0.5],
        meta_value=[0.0, 1.0, 2.0],
        ended=[False, True],
    )
    acting, ending = trainer._option_batches(rollout, rollout.obs)
    # U = (1 − β)·V(s') + β·(W(s') − η)
    expected = [1.0 + 0.5 * (0.75 * 0.6 + 0.25 * 0.8), 2.0 + 0.5 * (0.5 * 0.4 + 0.5 * 1.8)]
    assert acting["target"].tolist() == pytest.approx(expected)
    assert ending["advantage"].tolist() == pytest.approx([0.6 - 0.8, 0.4 - 1.8])  # V' − (W − η)


def test_a_child_without_a_goal_learns_from_its_parents_reward(tmp_path: Path) -> None:
    trainer = trainer_of(
        tmp_path,
        ":- option parent(agent) over [child] until in_elevator(agent) with step_cost = 0.5.\n"
        f":- option child(agent) over [{MOVES}].\nparent(X) :- on_target_floor(X).\n",
        gamma=0.5,
    )
    rollout = rollout_of(
        2,
        reward=[3.0, 3.0],  # the environment's: neither option sees it (extrinsic 0)
        option=[[0, 1], [0, 1]],
        decided=[[True, True], [False, True]],
        value=[[0.0, 0.0], [0.0, 0.0]],
        next_value=[[0.2, 0.4], [0.2, 0.4]],
        beta=[[0.0, 0.5], [0.0, 0.5]],
        reached=[[False, False], [True, False]],
        ended=[[False, True], [True, True]],
        meta_value=[9.0, 9.0, 9.0],
    )
    acting, ending = trainer._option_batches(rollout, rollout.obs)
    parent, child = acting["target"][:1], acting["target"][1:]
    # parent: one pick over the two-step arc −0.5 − 0.5·γ + 1·γ² … then its goal: 0
    # (its child ended after step 0, so the arc is step 0: −0.5 + γ·U_parent(s_1) with
    # U_parent = V_parent(s_1) = 0.2 while the goal does not yet hold)
    assert parent.tolist() == pytest.approx([-0.5 + 0.5 * 0.2])
    # child: the parent's reward (−0.5, then 1 − 0.5) and, on stopping, the parent's U; at
    # the parent's goal the child ends for sure, so U = W = 0 there, whatever its β
    expected = [-0.5 + 0.5 * (0.5 * 0.4 + 0.5 * 0.2), 0.5 + 0.5 * 0.0]
    assert child.tolist() == pytest.approx(expected)
    assert ending["option"].tolist() == [1]  # its terminator trains on step 0 only


def test_pretrain_trains_an_option_on_its_goal_in_a_users_env(tmp_path: Path) -> None:
    from typer.testing import CliRunner

    from nudge_dsl.cli.app import app

    example = Path(__file__).resolve().parent.parent / "examples" / "custom_env"
    for name in ("corridor.py", "valuations.py", "corridor_options.pl"):
        (tmp_path / name).write_text((example / name).read_text())
    rule_file = tmp_path / "corridor_options.pl"
    runner = CliRunner()
    result = runner.invoke(
        app,
        ["pretrain", str(rule_file), "--option", "to_goal", "--steps", "4096", "-o",
         str(tmp_path / "to_goal.pt")],
    )  # fmt: skip
    assert result.exit_code == 0, result.output
    assert "on its goal (`until` on line 12)" in result.output
    text = rule_file.read_text().replace("within 20.", 'within 20 with checkpoint = "to_goal.pt".')
    rule_file.write_text(text)
    program = lower_file(str(rule_file))
    agent = Agent(describe(program, "logic", 2), program, CompileOptions())
    saved = torch.load(tmp_path / "to_goal.pt", weights_only=True)
    assert torch.equal(agent.option_state(0)["actor.0"], saved["actor.0"])  # it loads
    env, reached = program.environment.factory(length=8), 0  # greedy, it walks to the goal
    for seed in range(20):
        obs, _ = env.reset(seed=seed)
        for _ in range(20):
            logits, _, _ = agent.option_outputs(agent.features(torch.as_tensor(obs)[None]))
            obs, _, terminated, _, _ = env.step(int(logits[0, 0, :2].argmax()))
            if terminated:
                reached += 1
                break
    assert reached == 20


def test_pretrain_refuses_an_option_without_a_goal(tmp_path: Path) -> None:
    from typer.testing import CliRunner

    from nudge_dsl.cli.app import app

    path = tmp_path / "plain.pl"
    path.write_text(HEADER + f":- option a(agent) over [{MOVES}].\na(X) :- on_target_floor(X).\n")
    result = CliRunner().invoke(app, ["pretrain", str(path), "--option", "a"])
    assert result.exit_code == 1
    assert "plain.pl:5: option `a` has no goal to pretrain on" in result.output


def test_a_time_out_ends_a_learned_option_for_sure_and_costs_no_deliberation(
    tmp_path: Path,
) -> None:
    trainer = trainer_of(
        tmp_path,
        f":- option a(agent) over [{MOVES}] within 2.\na(X) :- on_target_floor(X).\n",
        gamma=0.5,
        deliberation_cost=0.2,
    )
    rollout = rollout_of(
        1, reward=[0.0, 0.0], value=[0.0, 0.0], next_value=[0.6, 0.4], beta=[0.25, 0.25],
        meta_value=[0.0, 1.0, 2.0], timed_out=[False, True], ended=[False, True],
    )  # fmt: skip
    acting, ending = trainer._option_batches(rollout, rollout.obs)
    expected = [0.5 * (0.75 * 0.6 + 0.25 * 0.8), 0.5 * 2.0]  # the time-out: U = W(s'), no η
    assert acting["target"].tolist() == pytest.approx(expected)
    assert len(ending["features"]) == 1  # the terminator trains on step 0, not the time-out
