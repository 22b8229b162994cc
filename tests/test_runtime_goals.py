"""Options with goals and time-outs: where they end, and why (compiled goals, crisp)."""

from __future__ import annotations

from pathlib import Path

import torch

from nudge_dsl.compiler import CompileOptions, lower_file
from nudge_dsl.compiler.goals import GoalProgram
from nudge_dsl.envs.meetingroom.observation import LAYOUT
from nudge_dsl.runtime.agent import Agent, describe
from nudge_dsl.runtime.hierarchy import Hierarchy

HEADER = """:- env meetingroom with n_buildings = 1, n_floors = 2.
:- type agent = [agent].
:- valuation on_target_floor(agent).
:- valuation in_elevator(agent).
"""
MOVES = "north, east, south, west, next, prev"


def agent_of(tmp_path: Path, text: str) -> Agent:
    path = tmp_path / "g.pl"
    path.write_text(HEADER + text)
    program = lower_file(str(path))
    torch.manual_seed(0)
    return Agent(describe(program, "logic", 58), program, CompileOptions())


def observations(in_elevator: list[bool]) -> torch.Tensor:
    """(T, 1, 58) MeetingRoom observations, in the elevator where asked."""
    obs = torch.zeros(len(in_elevator), 1, 58)
    obs[:, 0, LAYOUT.elevator_delta.start] = torch.tensor([0.0 if e else 3.0 for e in in_elevator])
    obs[:, 0, LAYOUT.target_delta.start + 1] = 1.0  # another floor: not on the target floor
    return obs


def run(agent: Agent, obs: torch.Tensor, beta: float = 0.0) -> list[list[str]]:
    """Steps one environment through `obs` (s_1 … s_T); each step's ending, per level."""
    hierarchy = Hierarchy(agent, 1)
    width = agent.option_actions.shape[1]
    logits = torch.zeros(1, len(agent.spec.options), width)
    logits = logits.masked_fill(~agent.choice_mask, -1e9)  # padded choices are never picked
    betas = torch.full((1, len(agent.spec.options)), beta)
    why = []
    for seen in obs:
        hierarchy.act(torch.tensor([0]), logits)
        ending = hierarchy.stop(betas, torch.tensor([False]), agent.goals_reached(seen))
        why.append(
            [
                "goal" if ending.goal[0, d] else
                "timeout" if ending.timed_out[0, d] else
                "learned" if ending.learned[0, d] else
                "ended" if ending.ended[0, d] else "-"
                for d in range(hierarchy.depth)
            ]
        )  # fmt: skip
    return why


def test_a_goal_ends_its_option_on_the_step_it_first_holds(tmp_path: Path) -> None:
    agent = agent_of(
        tmp_path, f":- option a(agent) over [{MOVES}] until in_elevator(agent).\n"
        "a(X) :- on_target_floor(X).\n",
    )  # fmt: skip
    ends = run(agent, observations([False, False, False, True, False]), beta=1.0)
    assert ends == [["-"], ["-"], ["-"], ["goal"], ["-"]]  # β = 1 is ignored: it has a goal


def test_a_time_out_ends_an_option_after_exactly_n_steps(tmp_path: Path) -> None:
    agent = agent_of(
        tmp_path, f":- option a(agent) over [{MOVES}] until in_elevator(agent) within 3.\n"
        "a(X) :- on_target_floor(X).\n",
    )  # fmt: skip
    ends = run(agent, observations([False] * 7))
    assert ends == [["-"], ["-"], ["timeout"]] * 2 + [["-"]]
    goal_first = run(agent, observations([False, False, True, False]))
    assert goal_first == [["-"], ["-"], ["goal"], ["-"]]  # the goal, not the time-out, on step 3


def test_an_option_without_a_goal_keeps_its_learned_terminator(tmp_path: Path) -> None:
    agent = agent_of(
        tmp_path, f":- option a(agent) over [{MOVES}] within 2.\na(X) :- on_target_floor(X).\n"
    )
    assert run(agent, observations([True, True]), beta=1.0) == [["learned"], ["learned"]]
    assert run(agent, observations([True, True, True]), beta=0.0) == [["-"], ["timeout"], ["-"]]


def test_a_parents_goal_ends_its_child_mid_execution(tmp_path: Path) -> None:
    agent = agent_of(
        tmp_path,
        f":- option parent(agent) over [child] until in_elevator(agent).\n"
        f":- option child(agent) over [{MOVES}].\n"
        "parent(X) :- on_target_floor(X).\n",
    )
    ends = run(agent, observations([False, True]))
    assert ends == [["-", "-"], ["goal", "ended"]]


def test_goal_variables_are_existential_and_negation_reads_crisply(tmp_path: Path) -> None:
    path = tmp_path / "e.pl"
    path.write_text(
        ":- env meetingroom with n_buildings = 1, n_floors = 2.\n"
        ":- type agent = [agent].\n:- type side = [left, right].\n"
        ':- valuation free(agent, side) = "vals.py".\n'
        ":- valuation in_elevator(agent).\n"
        f":- option a(agent) over [{MOVES}] until free(agent, S), not in_elevator(agent).\n"
        "a(X) :- in_elevator(X).\n"
    )
    (tmp_path / "vals.py").write_text(
        "def free(obs, agent, side):\n    return obs[:, 10 + side].clamp(0, 1)\n"
    )
    program = lower_file(str(path))
    goals = GoalProgram(program, ["a"])
    obs = torch.zeros(4, 58)
    obs[:, LAYOUT.elevator_delta.start] = 1.0  # not in the elevator
    obs[1, 10] = 0.6  # left free (above the 0.5 threshold)
    obs[2, 11] = 0.4  # right only weakly free: below the threshold
    obs[3, 11], obs[3, LAYOUT.elevator_delta.start] = 1.0, 0.0  # free, but in the elevator
    assert goals.reached(obs)[:, 0].tolist() == [False, True, False, False]
