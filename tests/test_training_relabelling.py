"""Relabelling (`option.relabel`): each option with a goal learns from the other options'
steps with its own reward and a truncated importance weight, against hand-computed values."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import pytest
import torch

from nudge_dsl.errors import UserError
from nudge_dsl.training import session as sessions
from nudge_dsl.training.advantages import importance_weights
from nudge_dsl.training.config import TrainConfig
from nudge_dsl.training.optionppo import Rollout

ROOT = Path(__file__).resolve().parents[1]


def trainer(tmp: Path, relabel: float = 1.0):
    """rules/meetingroom.pl: three options over the same six actions, each with a goal,
    goal bonus 1, no step cost, and the whole environment reward (`extrinsic = 1.0`)."""
    option = dataclasses.replace(TrainConfig().option, relabel=relabel)
    config = TrainConfig(total_steps=2048, seed=0, threads=1, evaluations=0, option=option)
    return sessions.create(ROOT / "rules" / "meetingroom.pl", config, tmp)


def hand_built(obs_size: int) -> Rollout:
    """Three steps of one env: `to_target` (0) acts, then `switch_floor` (2) until the
    time limit truncates the episode, then the autoreset step. `to_elevator` (1) reaches
    its goal on the first step, so on the second it is already in the elevator."""
    layout = ((obs_size,), torch.float32)
    rollout = Rollout.empty(3, 1, torch.zeros(1, obs_size), layout, depth=1, relabelled=3)
    rollout.obs[:] = 5.0  # every delta 5: no goal holds
    rollout.obs[1, 0, 4:6] = 0.0  # the elevator's delta: `in_elevator` holds on s_1
    rollout.valid[:] = torch.tensor([[True], [True], [False]])
    rollout.terminated[:] = False
    rollout.truncated[:] = torch.tensor([[False], [True], [False]])
    rollout.reward[:] = torch.tensor([[0.1], [-0.2], [7.0]])
    rollout.option[:] = torch.tensor([[[0]], [[2]], [[0]]])
    rollout.option_logp[:] = torch.log(torch.tensor([[[0.5]], [[0.4]], [[0.5]]]))
    rollout.all_choice[:] = torch.tensor([[[1, 1, 1]], [[3, 3, 3]], [[0, 0, 0]]])
    probabilities = torch.tensor([[[0.5, 0.25, 0.8]], [[0.2, 0.1, 0.4]], [[0.5, 0.5, 0.5]]])
    rollout.all_logp[:] = torch.log(probabilities)
    rollout.all_value[:] = torch.tensor([[[0.2, 0.3, 0.4]], [[0.5, 0.6, 0.7]], [[1.0] * 3]])
    rollout.all_next_value[:] = torch.tensor([[[0.5, 0.6, 0.7]], [[0.8, 0.9, 1.0]], [[1.0] * 3]])
    rollout.all_goal[:] = torch.tensor([[[False, True, False]], [[False] * 3], [[True] * 3]])
    rollout.all_chosen[:] = torch.tensor([[[0.6, 0.3, 0.1]], [[0.2, 0.7, 0.1]], [[0.5] * 3]])
    return rollout


def test_relabelled_rewards_and_targets_equal_their_hand_computed_values(tmp_path: Path):
    session = trainer(tmp_path)
    size = session.trainer.agent.spec.observation_size
    features = torch.arange(3.0).view(3, 1, 1).expand(3, 1, size)  # row t holds t
    batch = session.trainer._relabelled_batch(hand_built(size), features)
    gamma = session.trainer.config.gamma
    # each other option's own reward: bonus 1 on its goal, plus the env reward (extrinsic 1)
    expected = [  # (step, option, choice, weight min(1, π/μ), δ, V(s), π_meta(k | s))
        (0, 1, 1, 0.25 / 0.5, 1.0 + 0.1 - 0.3, 0.3, 0.3),  # its goal: nothing after it
        (0, 2, 1, 1.0, 0.1 + gamma * 0.7 - 0.4, 0.4, 0.1),
        (1, 0, 3, 0.2 / 0.4, -0.2 + gamma * 0.8 - 0.5, 0.5, 0.2),  # truncated: bootstrapped
    ]  # not the behaviour's own rows, nor `to_elevator` at t=1 (its goal already holds),
    # nor the autoreset step
    assert batch["option"].tolist() == [row[1] for row in expected]
    assert batch["action"].tolist() == [row[2] for row in expected]
    assert batch["features"][:, 0].tolist() == [row[0] for row in expected]
    weights, delta, values, chosen = (torch.tensor([r[i] for r in expected]) for i in (3, 4, 5, 6))
    torch.testing.assert_close(batch["advantage"], weights * delta)
    torch.testing.assert_close(batch["target"], values + weights * delta)
    torch.testing.assert_close(batch["logp"], torch.log(torch.tensor([0.25, 0.8, 0.2])))
    torch.testing.assert_close(batch["weight"], chosen)
    session.close()


def test_rows_of_negligible_weight_are_left_out(tmp_path: Path):
    session = trainer(tmp_path)
    size = session.trainer.agent.spec.observation_size
    rollout = hand_built(size)
    rollout.all_logp[0, 0, 2] = -40.0  # π_k ≈ 0: ρ̄ ≈ 0, and its PPO ratio could overflow
    rollout.all_chosen[1, 0, 0] = 0.0  # the rules never hand `to_target` control there
    batch = session.trainer._relabelled_batch(rollout, torch.zeros(3, 1, size))
    assert batch["option"].tolist() == [1]
    session.close()


def test_the_behaviour_is_recorded_as_it_drew_so_its_weight_is_exactly_one(tmp_path: Path):
    session = trainer(tmp_path)
    rollout = session.trainer.collect()
    behaviour = rollout.option[..., -1:]
    own_logp = rollout.all_logp.gather(2, behaviour)
    assert torch.equal(own_logp, rollout.option_logp[..., -1:])
    assert torch.equal(rollout.all_choice.gather(2, behaviour), rollout.option_action[..., -1:])
    assert torch.equal(
        importance_weights(own_logp, rollout.option_logp[..., -1:]).unique(), torch.ones(1)
    )
    # the others' log-probabilities are their own policies' on the action taken
    logits, _, _ = session.trainer.agent.option_outputs(
        session.trainer.agent.features(rollout.obs[0])
    )
    log_probs = torch.log_softmax(logits, dim=2)
    choice = rollout.all_choice[0]
    torch.testing.assert_close(
        rollout.all_logp[0], log_probs.gather(2, choice[..., None]).squeeze(2)
    )
    session.close()


def test_relabelling_adds_its_own_loss_and_is_off_by_default(tmp_path: Path):
    on = trainer(tmp_path / "on")
    terms = on.trainer.learn(on.trainer.collect())
    assert math.isfinite(terms["relabelled"]) and terms["relabelled"] != 0
    off = trainer(tmp_path / "off", relabel=0.0)
    rollout = off.trainer.collect()
    assert rollout.all_logp.shape[2] == 0 and "relabelled" not in off.trainer.learn(rollout)
    for session in (on, off):
        session.close()


@pytest.mark.parametrize(
    ("rule", "levels"), [("meetingroom_two_levels.pl", 2), ("meetingroom_flat.pl", 0)]
)
def test_relabelling_is_refused_where_it_is_not_defined(tmp_path: Path, rule, levels):
    option = dataclasses.replace(TrainConfig().option, relabel=1.0)
    config = TrainConfig(total_steps=1024, threads=1, evaluations=0, option=option)
    with pytest.raises(UserError, match=rf"`option.relabel` needs one level .* has {levels}:"):
        sessions.create(ROOT / "rules" / rule, config, tmp_path)
