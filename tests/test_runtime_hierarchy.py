"""Option hierarchies: reading levels from a rule file, call-and-return stepping, and
training a two-level hierarchy end to end."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
import torch

from nudge_dsl.compiler import CompileOptions, lower_file
from nudge_dsl.runtime.agent import Agent, AgentError, describe
from nudge_dsl.runtime.hierarchy import Flat, Hierarchy, levels
from nudge_dsl.training import session as sessions
from nudge_dsl.training.config import load

ROOT = Path(__file__).resolve().parent.parent
TWO_LEVELS = ROOT / "rules" / "meetingroom_two_levels.pl"
LEARNED_ENDS = ROOT / "tests" / "fixtures" / "two_levels_learned_ends.pl"  # no goals
HEADER = """:- env meetingroom with n_buildings = 1, n_floors = 2.
:- type agent = [agent].
:- valuation on_target_floor(agent).
:- valuation not_on_target_floor(agent).
"""


def spec_of(tmp_path: Path, text: str):
    path = tmp_path / "h.pl"
    path.write_text(HEADER + text)
    return describe(lower_file(str(path)), "logic", 58)


def test_levels_roots_and_choices_come_from_the_rule_file() -> None:
    spec = describe(lower_file(str(TWO_LEVELS)), "logic", 58)
    assert spec.depth == 2 and spec.choices == ("reach_target", "change_floor")
    levels = {o.name: (o.level, o.choices) for o in spec.options}
    assert levels["change_floor"] == (0, (1, 2)) and levels["reach_target"] == (0, (0,))
    assert levels["to_elevator"] == (1, (0, 1, 2, 3, 4, 5))


def options(**over: str) -> str:
    return "".join(f":- option {name}(agent) over [{choices}].\n" for name, choices in over.items())


MOVES = "north, east, south, west, next, prev"
RULES = "a(X) :- on_target_floor(X).\nb(X) :- not_on_target_floor(X).\n"


@pytest.mark.parametrize(
    "text, message",
    [
        (options(a="north, c", b="c", c=MOVES) + RULES, "both options and actions"),
        (options(a="c", b="c", c=MOVES) + RULES, "chosen by both `a` and `b`"),
        (options(a="c", b=MOVES, c=MOVES) + RULES, "must pass the same number of options"),
    ],
    ids=["mixed", "two-parents", "uneven"],
)
def test_bad_hierarchies_are_refused_with_the_line(tmp_path: Path, text: str, message: str) -> None:
    with pytest.raises(AgentError, match=message) as error:
        spec_of(tmp_path, text)
    assert str(error.value).startswith(str(tmp_path / "h.pl") + ":")


def two_level_agent() -> Agent:
    program = lower_file(str(LEARNED_ENDS))
    torch.manual_seed(0)
    return Agent(describe(program, "logic", 58), program, CompileOptions())


def test_an_option_over_options_picks_only_when_its_child_stopped() -> None:
    agent = two_level_agent()
    hierarchy = Hierarchy(agent, 3)
    logits = torch.zeros(3, 5, 6)
    first = hierarchy.act(
        torch.tensor([1, 1, 0]), logits
    )  # change_floor, change_floor, reach_target
    assert first.option[:, 0].tolist() == [4, 4, 3] and first.decided.all()
    assert first.option[2, 1] == 0  # reach_target's only child is to_target
    betas = torch.zeros(3, 5)
    betas[0, first.option[0, 1]] = 1.0  # env 0: the child stops, its parent never does
    ended = hierarchy.stop(betas, torch.tensor([False, False, True])).ended  # env 2: over
    assert ended.tolist() == [[False, True], [False, False], [True, True]]
    second = hierarchy.act(torch.tensor([0, 0, 0]), logits)
    assert second.decided[:, 0].tolist() == [
        True,
        False,
        True,
    ]  # a new child only where one stopped
    assert second.option[:2, 0].tolist() == [4, 4]  # no meta decision: parents go on
    assert second.option[2, 0] == 3  # env 2 took the new meta choice


def test_a_parents_stop_ends_its_children() -> None:
    agent = two_level_agent()
    hierarchy = Hierarchy(agent, 2)
    hierarchy.act(torch.tensor([1, 1]), torch.zeros(2, 5, 6))
    ended = hierarchy.stop(torch.ones(2, 5), torch.tensor([False, False])).ended
    assert ended.all()  # leaf stopped and then every parent with β = 1
    never = hierarchy.stop(torch.zeros(2, 5), torch.tensor([False, False])).ended
    assert not never.any()  # a parent cannot stop while its child runs


def test_two_level_hierarchy_trains(tmp_path: Path) -> None:
    config = load(None, None, total_steps=2048, num_envs=16, checkpoint_every=1)
    run = sessions.create(TWO_LEVELS, config, tmp_path)
    rows = sessions.train(run)
    assert len(rows) == 4
    assert all(math.isfinite(v) for k, v in rows[-1].items() if k.startswith("loss_"))
    shares = [rows[-1][f"share_{o}"] for o in ("reach_target", "change_floor")]
    assert abs(sum(shares) - 1) < 1e-9  # each level's shares add up to 1
    resumed = sessions.resume(run.directory, total_steps=3072)
    assert torch.equal(resumed.trainer.levels.option, run.trainer.levels.option)
    assert len(sessions.train(resumed)) == 2


def test_pretraining_an_option_over_options_is_refused() -> None:
    from typer.testing import CliRunner

    from nudge_dsl.cli.app import app

    result = CliRunner().invoke(app, ["pretrain", str(TWO_LEVELS), "--option", "change_floor"])
    assert result.exit_code == 1 and "chooses among options" in result.output


def test_an_option_checkpoint_loads_into_a_wider_bank(tmp_path: Path) -> None:
    from nudge_dsl.runtime.agent import save_option

    narrow = tmp_path / "narrow.pl"
    narrow.write_text(
        HEADER + options(a="north, south, east, west") + "a(X) :- on_target_floor(X).\n"
    )
    program = lower_file(str(narrow))
    source = Agent(describe(program, "logic", 58), program, CompileOptions())
    source.obs_norm.update(torch.randn(100, 58, generator=torch.Generator().manual_seed(0)) + 2)
    save_option(source, 0, tmp_path / "a.pt")
    wide = tmp_path / "wide.pl"
    wide.write_text(
        HEADER
        + ':- option a(agent) over [north, south, east, west] with checkpoint = "a.pt".\n'
        + options(b=MOVES)
        + RULES
    )
    program = lower_file(str(wide))
    target = Agent(describe(program, "logic", 58), program, CompileOptions())
    loaded, saved = target.option_state(0), source.option_state(0)
    assert saved["actor.2"].shape == (16, 4) and target.nets.weights[2].shape[-1] == 6
    for key, tensor in saved.items():
        assert torch.equal(loaded[key], tensor), key
    obs = torch.randn(4, 58)  # the loaded normaliser is in force at once, not after an update
    assert torch.equal(target.features(obs), source.features(obs))


def test_resuming_an_environment_without_state_starts_every_level_afresh(tmp_path: Path) -> None:
    config = load(None, None, total_steps=2048, num_envs=8, checkpoint_every=1)
    run = sessions.create(ROOT / "rules" / "fourrooms.pl", config, tmp_path)
    sessions.train(run)
    resumed = sessions.resume(run.directory, total_steps=3072)
    trainer = resumed.trainer
    assert trainer.levels.needs.all() and not trainer.resetting.any()
    assert not trainer.episode_length.any() and not trainer.arc_length.any()


def test_a_flat_agent_is_one_level_that_ends_every_step() -> None:
    flat = ROOT / "rules" / "meetingroom_flat.pl"
    program = lower_file(str(flat))
    agent = Agent(describe(program, "logic", 58), program, CompileOptions())
    one = levels(agent, 3)
    assert isinstance(one, Flat) and one.depth == 1 and one.meta_needed.all()
    taken = one.act(torch.tensor([0, 2, 1]))
    assert torch.equal(taken.action, agent.choice_actions[torch.tensor([0, 2, 1])])
    assert taken.option.shape == (3, 1) and taken.decided.all()
    outputs = one.outputs(torch.zeros(3, 58))
    ending = one.stop(outputs.betas, torch.zeros(3, dtype=torch.bool), one.goals(None))
    assert ending.ended.all() and not (ending.goal | ending.timed_out | ending.learned).any()
    assert one.state_dict() == {}
    options = lower_file(str(TWO_LEVELS))
    agent = Agent(describe(options, "logic", 58), options, CompileOptions())
    assert isinstance(levels(agent, 3), Hierarchy)


def test_a_hierarchy_refuses_another_agents_state() -> None:
    program = lower_file(str(TWO_LEVELS))
    agent = Agent(describe(program, "logic", 58), program, CompileOptions())
    state = Hierarchy(agent, 4).state_dict()
    with pytest.raises(ValueError, match=r"hierarchy `option` holds \(4, 2\)"):
        Hierarchy(agent, 3).load_state_dict(state)
