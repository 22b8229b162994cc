"""SMDP targets, GAEO and the PPO losses against hand-computed values."""

from __future__ import annotations

import pytest
import torch
from hypothesis import given
from hypothesis import strategies as st

from nudge_dsl.training.advantages import (
    importance_weights,
    inner_option_targets,
    option_advantages,
    relabelled_targets,
    smdp_targets,
)


def column(*values, dtype=torch.float32):
    return torch.tensor(values, dtype=dtype).unsqueeze(1)


def flags(*values):
    return torch.tensor(values, dtype=torch.bool).unsqueeze(1)


def targets(values, arc_ends, terminated=(0, 0, 0), truncated=(0, 0, 0), valid=(1, 1, 1), lam=0.0):
    return (
        smdp_targets(
            column(1, 1, 1),
            column(*values),
            flags(*arc_ends),
            flags(*terminated),
            flags(*truncated),
            flags(*valid),
            gamma=0.5,
            lam=lam,
        )
        .squeeze(1)
        .tolist()
    )


def test_an_option_arc_discounts_inside_it() -> None:
    # decision at t0, the option runs t0–t1; a new arc at t2
    assert targets([1, 2, 10, 4], [0, 1, 1]) == [4.0, 6.0, 3.0]  # Z0 = 1 + γ·1 + γ²·10


def test_lambda_mixes_the_next_arcs_target() -> None:
    assert targets([1, 2, 10, 4], [0, 1, 1], lam=1.0) == [2.25, 2.5, 3.0]


def test_termination_cuts_and_truncation_bootstraps() -> None:
    assert targets([1, 2, 10, 4], [0, 1, 1], terminated=[0, 1, 0]) == [1.5, 1.0, 3.0]
    assert targets([1, 2, 10, 4], [0, 1, 1], truncated=[0, 1, 0], lam=1.0) == [4.0, 6.0, 3.0]


def test_the_autoreset_transition_is_masked() -> None:
    assert targets([1, 2, 10, 4], [1, 1, 1], truncated=[1, 0, 0], valid=[1, 0, 1])[1] == 0.0


@pytest.mark.parametrize("lam, expected", [(0.0, [1.125, 3.0]), (1.0, [2.625, 3.0])])
def test_gaeo_uses_the_value_upon_arrival(lam, expected) -> None:
    advantage = option_advantages(
        rewards=column(1, 2),
        option_values=column(0.5, 1.0),
        next_option_values=column(1.0, 3.0),
        next_meta_values=column(2.0, 4.0),
        next_beta=column(0.25, 1.0),
        continues=flags(1, 0),
        terminated=flags(0, 0),
        valid=flags(1, 1),
        gamma=0.5,
        lam=lam,
    )
    assert advantage.squeeze(1).tolist() == expected  # U0 = 0.75·1 + 0.25·2 = 1.25


def inner(
    arrival,
    next_values,
    child_ends,
    option_ends,
    terminated=(0, 0, 0, 0),
    truncated=(0, 0, 0, 0),
    lam=0.0,
):
    return (
        inner_option_targets(
            column(1, 1, 1, 1),
            column(*arrival),
            column(*next_values),
            flags(*child_ends),
            flags(*option_ends),
            flags(*terminated),
            flags(*truncated),
            flags(1, 1, 1, 1),
            gamma=0.5,
            lam=lam,
        )
        .squeeze(1)
        .tolist()
    )


def test_an_option_over_options_discounts_over_its_childs_arc() -> None:
    # the child runs t0–t1 (stops after t1), a second child t2–t3; U after t1 is 8, after t3 is 4
    z = inner([0, 8, 0, 4], [0, 0, 0, 2], [0, 1, 0, 1], [0, 0, 0, 1])
    assert z == [1 + 0.5 * 1 + 0.25 * 8, 1 + 0.5 * 8, 1 + 0.5 * 1 + 0.25 * 4, 1 + 0.5 * 4]


def test_an_option_over_options_bootstraps_mid_arc_with_its_own_value() -> None:
    # the rollout ends while the child still runs: continue with V_ω(s_T) = 6, not U
    z = inner([0, 0, 0, 99], [0, 0, 0, 6], [0, 0, 0, 0], [0, 0, 0, 0])
    assert z == [1 + 0.5 * z[1], 1 + 0.5 * z[2], 1 + 0.5 * z[3], 1 + 0.5 * 6]


def test_an_option_over_options_stops_at_termination_and_mixes_with_lambda() -> None:
    z = inner([0, 8, 0, 4], [0, 0, 0, 2], [0, 1, 0, 1], [0, 0, 0, 0], terminated=(0, 0, 0, 1))
    assert z[3] == 1.0  # terminal: nothing after
    mixed = inner([0, 8, 0, 4], [0, 0, 0, 2], [0, 1, 0, 1], [0, 0, 0, 1], lam=1.0)
    assert mixed[1] == 1 + 0.5 * mixed[2]  # λ = 1: the option runs on, so its next arc counts
    assert mixed[3] == 1 + 0.5 * 4  # it stopped after t3: U only


@given(st.lists(st.floats(-30, 0), min_size=1, max_size=20))
def test_importance_weights_are_exactly_one_for_the_behaviour_itself(logps) -> None:
    logp = torch.tensor(logps)
    assert torch.equal(importance_weights(logp, logp), torch.ones_like(logp))


def test_importance_weights_are_truncated_at_one_and_zero_for_an_impossible_action() -> None:
    target = torch.log(torch.tensor([0.25, 0.8, 0.0]))
    behaviour = torch.log(torch.tensor([0.5, 0.5, 0.5]))
    torch.testing.assert_close(importance_weights(target, behaviour), torch.tensor([0.5, 1, 0]))


def test_relabelled_targets_are_one_step_v_trace_cut_by_goal_and_termination() -> None:
    """Three options on two steps of one env; γ = 0.9."""
    rewards = torch.tensor([[[0.1, 1.1, 0.1]], [[-0.2, -0.2, 0.8]]])
    values = torch.tensor([[[0.2, 0.3, 0.4]], [[0.5, 0.6, 0.7]]])
    next_values = torch.tensor([[[0.5, 0.6, 0.7]], [[9.0, 9.0, 9.0]]])
    goal = torch.tensor([[[False, True, False]], [[False, False, True]]])
    terminated = torch.tensor([[False], [True]])
    weights = torch.tensor([[[1.0, 0.5, 1.0]], [[0.0, 0.25, 1.0]]])
    advantage, target = relabelled_targets(
        rewards, values, next_values, goal, terminated, weights, gamma=0.9
    )
    delta = torch.tensor(
        [
            [[0.1 + 0.9 * 0.5 - 0.2, 1.1 - 0.3, 0.1 + 0.9 * 0.7 - 0.4]],  # option 1's goal
            [[-0.2 - 0.5, -0.2 - 0.6, 0.8 - 0.7]],  # the episode ends: nothing after
        ]
    )
    torch.testing.assert_close(advantage, weights * delta)
    torch.testing.assert_close(target, values + weights * delta)
