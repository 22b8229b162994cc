"""The trainer owns its state: `state_dict` round-trips every field it has, found by
introspection, so a field added later cannot be left out of checkpoints unnoticed."""

from __future__ import annotations

import dataclasses
import io
import math
from pathlib import Path

import numpy as np
import pytest
import torch

from nudge_dsl.training import session as sessions
from nudge_dsl.training.config import TrainConfig
from nudge_dsl.training.optionppo import Rollout, StateMismatch, run

ROOT = Path(__file__).resolve().parents[1]

# Fields that are not state, each with why: a new field is state until listed here.
NOT_STATE = {
    "parameters['gradient']": "scratch: zeroed before every backward",
    "parameters['_group_gradients']": "views of `parameters.gradient`",
}


def assert_same(mine, theirs, where: str) -> None:
    """Equal all the way down: tensors, arrays, modules and optimisers by their state."""
    if where in NOT_STATE:
        return
    if isinstance(mine, torch.Tensor):
        assert isinstance(theirs, torch.Tensor) and mine.dtype == theirs.dtype, where
        assert torch.equal(mine, theirs), where
    elif isinstance(mine, np.ndarray):
        np.testing.assert_array_equal(mine, theirs, err_msg=where)
    elif isinstance(mine, float) and math.isnan(mine):
        assert isinstance(theirs, float) and math.isnan(theirs), where
    elif isinstance(mine, (bool, int, float, str, type(None), frozenset, set)):
        assert mine == theirs, where
    elif isinstance(mine, dict):
        assert mine.keys() == theirs.keys(), where
        for key in mine:
            assert_same(mine[key], theirs[key], f"{where}[{key!r}]")
    elif isinstance(mine, (list, tuple)):
        assert len(mine) == len(theirs), where
        for i, (a, b) in enumerate(zip(mine, theirs, strict=True)):
            assert_same(a, b, f"{where}[{i}]")
    elif hasattr(mine, "unwrapped") and mine.unwrapped is not mine:
        assert_same(mine.unwrapped, theirs.unwrapped, f"{where}.unwrapped")
    elif hasattr(mine, "state_dict"):  # the agent, the optimiser, an env that keeps state
        assert_same(mine.state_dict(), theirs.state_dict(), f"{where}.state_dict()")
    elif dataclasses.is_dataclass(mine) or hasattr(mine, "__dict__"):
        assert_same(vars(mine), vars(theirs), where)
    else:
        pytest.fail(f"{where}: cannot compare a {type(mine).__name__}; list it in NOT_STATE")


RULES = ["meetingroom.pl", "meetingroom_flat.pl", "meetingroom_two_levels.pl"]


def through_a_file(state: dict) -> dict:
    """As a checkpoint holds it: no tensor shared with the trainer that gave it."""
    buffer = io.BytesIO()
    torch.save(state, buffer)
    buffer.seek(0)
    return torch.load(buffer, weights_only=True)


def trained(rule: str, tmp: Path, seed: int, updates: int, relabel: float = 0.0):
    option = dataclasses.replace(TrainConfig().option, relabel=relabel)
    config = TrainConfig(total_steps=4096, seed=seed, threads=1, evaluations=0, option=option)
    session = sessions.create(ROOT / "rules" / rule, config, tmp)
    trainer = session.trainer
    while trainer.update < updates:
        trainer.learn(trainer.collect())
    trainer.report()
    trainer.collect()  # books kept since the last report are state too
    return session


@pytest.mark.parametrize(("rule", "relabel"), [(rule, 0.0) for rule in RULES] + [(RULES[0], 1.0)])
def test_state_dict_round_trips_every_field(tmp_path: Path, rule: str, relabel: float) -> None:
    source = trained(rule, tmp_path / "a", seed=1, updates=3, relabel=relabel)
    target = trained(rule, tmp_path / "b", seed=1, updates=1, relabel=relabel)  # differs throughout
    target.trainer.load_state_dict(through_a_file(source.trainer.state_dict()))
    mine, theirs = vars(source.trainer), vars(target.trainer)
    assert mine.keys() == theirs.keys()
    for name in mine:  # an env that keeps no state starts afresh: test_runtime_hierarchy
        assert_same(mine[name], theirs[name], name)
    for session in (source, target):
        session.close()


@pytest.mark.parametrize("relabel", [0.0, 1.0])
def test_a_state_dict_goes_on_exactly(tmp_path: Path, relabel: float) -> None:
    """Training on from a loaded state gives what training on without a break gives."""
    source = trained("meetingroom.pl", tmp_path / "a", seed=1, updates=2, relabel=relabel)
    target = trained("meetingroom.pl", tmp_path / "b", seed=1, updates=1, relabel=relabel)
    state = source.trainer.state_dict()
    for trainer in (target.trainer, source.trainer):  # the source too: they share torch's RNG
        trainer.load_state_dict(through_a_file(state))  # each its own copy, as from a file
        trainer.learn(trainer.collect())
    mine, theirs = source.trainer.agent.parameters(), target.trainer.agent.parameters()
    for a, b in zip(mine, theirs, strict=True):
        assert torch.equal(a, b)


def test_another_agent_is_a_mismatch(tmp_path: Path) -> None:
    options = trained("meetingroom.pl", tmp_path / "a", seed=1, updates=1)
    flat = trained("meetingroom_flat.pl", tmp_path / "b", seed=1, updates=1)
    with pytest.raises(StateMismatch):
        flat.trainer.load_state_dict(options.trainer.state_dict())


def poisoned(flag: bool):
    """`Rollout.empty` with every buffer filled with what no step writes: NaN, -7, `flag`."""
    empty = Rollout.empty.__func__

    def make(cls, *args, **kwargs):
        rollout = empty(cls, *args, **kwargs)
        for field in dataclasses.fields(Rollout):
            value = getattr(rollout, field.name)
            floating, boolean = value.is_floating_point(), value.dtype == torch.bool
            value.fill_(flag if boolean else math.nan if floating else -7)
        return rollout

    return classmethod(make)


@pytest.mark.parametrize(
    ("rule", "relabel"),
    [("meetingroom_two_levels.pl", 0.0), ("meetingroom.pl", 1.0), ("keydoor.pl", 1.0)],
)
def test_the_rollout_is_written_in_place(tmp_path: Path, monkeypatch, rule, relabel) -> None:
    """Every element of every buffer is written: floats lose their NaN, integers their -7,
    and booleans come out the same whether the buffers started True or False."""
    rollouts = []
    for flag in (True, False):
        monkeypatch.setattr(Rollout, "empty", poisoned(flag))
        session = trained(rule, tmp_path / str(flag), seed=0, updates=0, relabel=relabel)
        rollouts.append(session.trainer.collect())
        session.close()
    config = session.trainer.config
    for field in dataclasses.fields(Rollout):
        first, second = (getattr(r, field.name) for r in rollouts)
        steps = config.rollout_length + (field.name == "meta_value")
        assert first.shape[:2] == (steps, config.num_envs), field.name
        none = field.name in ("all_choice", "all_logp")  # −1 and −inf: k cannot take a_t
        if first.is_floating_point():
            assert (~first.isnan() if none else torch.isfinite(first)).all(), field.name
        elif first.dtype != torch.bool:
            assert (first >= (-1 if none else 0)).all(), field.name
        assert torch.equal(first, second), field.name
    depth = 2 if rule == "meetingroom_two_levels.pl" else 1
    relabelled = len(session.trainer.agent.spec.options) if relabel else 0
    assert rollouts[0].option.shape[2] == depth and rollouts[0].all_logp.shape[2] == relabelled
    assert not rollouts[0].obs.is_inference()


def test_run_reports_training_seconds(tmp_path: Path) -> None:
    config = TrainConfig(total_steps=1024, seed=0, threads=1, evaluations=0)
    session = sessions.create(ROOT / "rules" / "meetingroom.pl", config, tmp_path)
    rows: list[dict] = []
    seconds = run(session.trainer, rows.append)
    assert [row["update"] for row in rows] == [1, 2] and seconds > 0
    session.close()
