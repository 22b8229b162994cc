"""The evaluations that choose best.pt: within 5% of the training steps by default, what
the user set when they set it (with a warning past the budget), and the run that follows."""

from __future__ import annotations

import math
from pathlib import Path

import gymnasium
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from typer.testing import CliRunner

from conftest import ATARI_SKIP, MINIGRID_SKIP
from nudge_dsl.cli.app import app
from nudge_dsl.compiler import lower_file
from nudge_dsl.runtime import factories
from nudge_dsl.training import session as sessions
from nudge_dsl.training.config import load
from nudge_dsl.training.evaluation_plan import (
    MOST_EPISODES,
    MOST_POINTS,
    plan_evaluations,
    spread,
)

ROOT = Path(__file__).resolve().parent.parent
META = ROOT / "rules" / "meetingroom.pl"


def test_meetingroom_at_its_default_budget_gets_full_evaluations_within_5_percent() -> None:
    plan = plan_evaluations(299_520, 585, 100, 0.05)
    assert (plan.at, plan.episodes) == ((146, 292, 439), 32)
    assert plan.cost_bound == 12_800 <= plan.budget == 14_976
    assert plan.warning is None
    assert plan.note == (
        "evaluations: 3 during training and 1 at the end, 32 episodes each: at most 12,800 "
        "steps, within 14,976 (5% of 299,520; episodes end by step 100)"
    )


def test_freeway_at_a_million_steps_halves_the_episodes_before_dropping_points() -> None:
    plan = plan_evaluations(1_000_000, 1953, 2048, 0.05)
    assert (plan.points, plan.episodes) == (2, 8)
    assert plan.cost_bound == 49_152 <= 50_000


def test_a_budget_below_one_episode_means_no_evaluation_and_says_so() -> None:
    plan = plan_evaluations(19_968, 39, 2048, 0.05)
    assert not plan.evaluates and plan.cost_bound == 0 and not plan.due(39)
    assert plan.note == (
        "evaluations: none (one episode can last 2,048 steps, more than the 998 steps they may "
        "cost (5% of 19,968 training steps)); best.pt is the last weights; "
        "`--set eval_episodes=N` evaluates anyway"
    )


def test_an_env_without_an_episode_limit_is_not_evaluated_unless_asked() -> None:
    assert not plan_evaluations(10_000, 10, None, 0.05).evaluates
    asked = plan_evaluations(10_000, 100, None, 0.05, episodes=4)
    assert (asked.points, asked.episodes, asked.cost_bound, asked.warning) == (10, 4, None, None)
    assert "declares no episode limit" in asked.note


def test_what_the_user_sets_is_kept_and_warned_about_past_the_budget() -> None:
    both = plan_evaluations(19_968, 39, 2048, 0.05, evaluations=10, episodes=32)
    assert (both.at, both.episodes) == ((4, 7, 11, 14, 18, 21, 25, 28, 32, 35), 32)
    assert both.warning == (
        "warning: these evaluations can cost 720,896 environment steps, 3610% of the 19,968 "
        "training steps (the default keeps them within 5%); fewer `evaluations` or "
        "`eval_episodes` cost less"
    )
    assert both.note.endswith(
        "32 episodes each, as set: at most 720,896 steps (episodes end by step 2,048)"
    )
    episodes_only = plan_evaluations(299_520, 585, 100, 0.05, episodes=4)
    assert (episodes_only.points, episodes_only.episodes, episodes_only.warning) == (10, 4, None)
    points_only = plan_evaluations(299_520, 585, 100, 0.05, evaluations=1)
    assert (points_only.points, points_only.episodes, points_only.warning) == (1, 32, None)
    over = plan_evaluations(19_968, 39, 2048, 0.05, evaluations=0)
    assert (over.points, over.episodes) == (0, 1) and over.warning is not None
    assert plan_evaluations(299_520, 585, 100, 0.05, evaluations=0, episodes=8).warning is None


@given(
    steps=st.integers(1, 10**8),
    limit=st.integers(1, 10**5),
    share=st.floats(0, 1),
    updates=st.integers(1, 10**4),
)
def test_the_default_plan_never_costs_more_than_its_budget(steps, limit, share, updates) -> None:
    plan = plan_evaluations(steps, updates, limit, share)
    assert plan.cost_bound <= plan.budget <= share * steps
    assert 0 <= plan.points <= MOST_POINTS and 0 <= plan.episodes <= MOST_EPISODES
    assert plan.evaluates == (plan.budget >= limit)
    due = [update for update in range(1, updates + 1) if plan.due(update)]
    assert due == list(plan.at) and all(0 < u < updates for u in due)  # the end is one more


@given(points=st.integers(0, 50), updates=st.integers(1, 10**4))
def test_evaluations_spread_evenly_and_never_twice(points, updates) -> None:
    at = spread(points, updates)
    assert len(at) == min(points, updates - 1) and len(set(at)) == len(at)
    if len(at) > 1:
        gaps = [b - a for a, b in zip((0, *at), (*at, updates), strict=True)]
        assert max(gaps) - min(gaps) <= 2


def test_a_run_evaluates_as_planned_and_times_its_evaluations(tmp_path: Path) -> None:
    config = load(None, {"eval_budget": "1.0"}, total_steps=4096, num_envs=16)
    run = sessions.create(META, config, tmp_path)  # 8 updates, 4,096 steps: 40 episodes of 100
    plan = sessions.evaluation_plan(run)
    assert (plan.at, plan.episodes, plan.episode_limit) == ((2, 3, 5, 6), 8, 100)
    rows = sessions.train(run)
    evaluated = [row["update"] for row in rows if not math.isnan(row["eval_success"])]
    assert evaluated == [2, 3, 5, 6, 8]  # spread, then the end
    timing = run.timing
    assert timing.steps == 4096 and 0 < timing.evaluation_s < timing.wall_s
    assert timing.training_s + timing.evaluation_s <= timing.wall_s
    assert math.isclose(rows[-1]["steps_per_s"], timing.steps_per_s, rel_tol=1e-6)
    assert (run.directory / "checkpoints" / "best.pt").is_file()


def test_a_run_with_no_evaluation_keeps_its_last_weights_as_best(tmp_path: Path) -> None:
    config = load(None, {"eval_budget": "0"}, total_steps=2048, num_envs=16)
    run = sessions.create(META, config, tmp_path)
    rows = sessions.train(run)
    assert all(math.isnan(row["eval_success"]) for row in rows)
    best = sessions.open_run(run.directory, "best")
    assert best.trainer.steps == 2048
    for mine, kept in zip(
        run.trainer.agent.parameters(), best.trainer.agent.parameters(), strict=True
    ):
        assert (mine == kept).all()


def test_unset_settings_stay_unset_in_config_toml_and_auto_unsets(tmp_path: Path) -> None:
    config = load(None, {"eval_episodes": "4"}, total_steps=2048, num_envs=16)
    run = sessions.create(META, config, tmp_path)
    text = (run.directory / "config.toml").read_text()
    assert "eval_episodes = 4" in text and "evaluations" not in text.replace("eval_episodes", "")
    resumed = sessions.resume(run.directory)
    assert (resumed.config.evaluations, resumed.config.eval_episodes) == (None, 4)
    assert load(None, {"eval_episodes": "4"}, eval_episodes=None).eval_episodes == 4
    assert load(None, {"eval_episodes": "auto"}).eval_episodes is None


def test_train_prints_the_plan_the_warning_and_the_evaluations_share(tmp_path: Path) -> None:
    result = CliRunner().invoke(
        app,
        ["train", str(META), "--steps", "2048", "--envs", "16", "--out", str(tmp_path),
         "--set", "evaluations=1", "--set", "eval_episodes=16"],
    )  # fmt: skip
    assert result.exit_code == 0, result.output
    lines = result.output.splitlines()
    assert "evaluations: 1 during training and 1 at the end, 16 episodes each, as set" in lines[1]
    assert any(line.startswith("warning: these evaluations can cost 3,200") for line in lines)
    summary = next(line for line in lines if line.startswith("trained 2,048 steps in "))
    assert "training steps/s; evaluations took" in summary and summary.endswith("of the wall time")


@pytest.mark.parametrize(
    "rule_file, limit",
    [
        ("rules/meetingroom.pl", 100),  # its `episode_limit`
        ("rules/fourrooms.pl", 100),  # its `max_steps`
        ("examples/custom_env/corridor.pl", 50),  # an env class's `max_steps`
        pytest.param("rules/minigrid_doorkey.pl", 360, marks=MINIGRID_SKIP),  # MiniGrid's own
        pytest.param("rules/freeway.pl", 2048, marks=ATARI_SKIP),  # the game's clock
        pytest.param("rules/seaquest.pl", 27_000, marks=ATARI_SKIP),  # ALE's 108,000 frames
    ],
)
def test_each_shipped_env_declares_its_episode_limit(rule_file: str, limit: int) -> None:
    program = lower_file(str(ROOT / rule_file))
    env = factories.make_env(program, factories.environment_keywords(program))
    try:
        assert factories.episode_limit(env) == limit
    finally:
        env.close()


def test_a_gymnasium_time_limit_is_an_episode_limit() -> None:
    env = gymnasium.make("CartPole-v1")
    assert factories.episode_limit(env) == 500
    env.close()


def test_zero_evaluation_episodes_is_one_line_before_any_run_directory(tmp_path: Path) -> None:
    result = CliRunner().invoke(
        app, ["train", str(META), "--out", str(tmp_path), "--set", "eval_episodes=0"]
    )
    assert result.exit_code == 1 and "Traceback" not in result.output
    assert "eval_episodes at least 1" in result.output
    assert not list(tmp_path.iterdir())


def test_a_resumed_run_keeps_the_episode_count_its_best_was_chosen_by(tmp_path: Path) -> None:
    config = load(None, {"eval_budget": "1.0"}, total_steps=2048, num_envs=16)
    run = sessions.create(META, config, tmp_path)
    assert sessions.evaluation_plan(run).episodes == 4  # 20 episodes of budget: 3 + 1 × 4
    sessions.train(run)
    resumed = sessions.resume(run.directory, total_steps=20_480)  # a budget for 32 episodes
    assert sessions.evaluation_plan(resumed).episodes == 4
    fresh = sessions.create(
        META, load(None, {"eval_budget": "1.0"}, total_steps=20_480, num_envs=16), tmp_path / "b"
    )
    assert sessions.evaluation_plan(fresh).episodes == 32


def test_resume_keeps_the_runs_vector_mode(tmp_path: Path) -> None:
    run = sessions.create(META, load(None, None, total_steps=1024, num_envs=16), tmp_path)
    result = CliRunner().invoke(app, ["train", "--resume", str(run.directory), "--vector", "async"])
    assert result.exit_code == 2 and "resumes in its own vector mode" in result.output


class Limited(gymnasium.Wrapper):
    episode_limit = 900


def test_the_least_of_the_declared_limits_counts() -> None:
    env = Limited(gymnasium.make("CartPole-v1", max_episode_steps=300))
    assert factories.episode_limit(env) == 300
    env.close()
    env = Limited(gymnasium.make("CartPole-v1"))
    env.unwrapped.max_steps = np.int64(200)  # numpy integers count; floats do not
    assert factories.episode_limit(env) == 200
    env.unwrapped.max_steps = 50.0
    assert factories.episode_limit(env) == 500
    env.close()
