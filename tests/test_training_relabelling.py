"""Relabelling (`option.relabel`): each option with a goal learns from the other options'
steps with its own reward and a truncated importance weight, against hand-computed values."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import torch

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
    """Two steps of one env: `to_target` (0) acts, then `switch_floor` (2), where the
    episode ends; `to_elevator` (1) reaches its goal on the first step."""
    layout = ((obs_size,), torch.float32)
    rollout = Rollout.empty(2, 1, torch.zeros(1, obs_size), layout, depth=1, relabelled=3)
    rollout.valid[:] = True
    rollout.terminated[:] = torch.tensor([[False], [True]])
    rollout.truncated[:] = False
    rollout.reward[:] = torch.tensor([[0.1], [-0.2]])
    rollout.option[:] = torch.tensor([[[0]], [[2]]])
    rollout.option_logp[:] = torch.log(torch.tensor([[[0.5]], [[0.4]]]))
    rollout.all_choice[:] = torch.tensor([[[1, 1, 1]], [[-1, 3, 3]]])  # 0 cannot take it at t=1
    rollout.all_logp[:] = torch.log(torch.tensor([[[0.5, 0.25, 0.8]], [[0.0, 0.1, 0.4]]]))
    rollout.all_value[:] = torch.tensor([[[0.2, 0.3, 0.4]], [[0.5, 0.6, 0.7]]])
    rollout.all_next_value[:] = torch.tensor([[[0.5, 0.6, 0.7]], [[9.0, 9.0, 9.0]]])
    rollout.all_goal[:] = torch.tensor([[[False, True, False]], [[False, False, True]]])
    rollout.all_chosen[:] = torch.tensor([[[0.6, 0.3, 0.1]], [[0.2, 0.7, 0.1]]])
    return rollout


def test_relabelled_rewards_and_targets_equal_their_hand_computed_values(tmp_path: Path):
    session = trainer(tmp_path)
    size = session.trainer.agent.spec.observation_size
    features = torch.arange(2.0).view(2, 1, 1).expand(2, 1, size)  # row t holds t
    batch = session.trainer._relabelled_batch(hand_built(size), features)
    gamma = session.trainer.config.gamma
    # each other option's own reward: bonus 1 on its goal, plus the env reward (extrinsic 1)
    to_elevator_0 = 1.0 + 0.1  # reaches its goal: nothing after it
    switch_floor_0 = 0.1 + gamma * 0.7
    to_elevator_1 = -0.2  # the episode ends: nothing after it either
    expected = [  # (step, option, choice, weight min(1, π/μ), δ)
        (0, 1, 1, 0.25 / 0.5, to_elevator_0 - 0.3),
        (0, 2, 1, 1.0, switch_floor_0 - 0.4),
        (1, 1, 3, 0.1 / 0.4, to_elevator_1 - 0.6),
    ]  # not the behaviour's own rows, nor `to_target` at t=1, which cannot take that action
    assert batch["option"].tolist() == [row[1] for row in expected]
    assert batch["action"].tolist() == [row[2] for row in expected]
    assert batch["features"][:, 0].tolist() == [row[0] for row in expected]
    weights = torch.tensor([row[3] for row in expected])
    delta = torch.tensor([row[4] for row in expected])
    values = torch.tensor([0.3, 0.4, 0.6])
    torch.testing.assert_close(batch["advantage"], weights * delta)
    torch.testing.assert_close(batch["target"], values + weights * delta)
    torch.testing.assert_close(batch["logp"], torch.log(torch.tensor([0.25, 0.8, 0.1])))
    torch.testing.assert_close(batch["weight"], torch.tensor([0.3, 0.1, 0.7]))  # π_meta(k | s)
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
