"""Envs stepping in worker processes (`vector = "async"`): the same steps as in-process
ones under the same seeds, the same training, and a crashed worker is one line."""

from __future__ import annotations

import csv
import os
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from conftest import ATARI_SKIP
from nudge_dsl.compiler import lower_file
from nudge_dsl.runtime import factories
from nudge_dsl.runtime.vector import (
    EnvironmentFailure,
    WorkerFailures,
    merge_infos,
    vector_mode,
    worker_count,
)
from nudge_dsl.training import session as sessions
from nudge_dsl.training.config import load

ROOT = Path(__file__).resolve().parent.parent
FOURROOMS = ROOT / "rules" / "fourrooms.pl"
CORRIDOR = ROOT / "examples" / "custom_env" / "corridor.pl"
FREEWAY = ROOT / "rules" / "freeway.pl"


def stepped(rule_file: Path, vector: str, count: int, steps: int) -> list[tuple]:
    """Every step's (observation, reward, terminated, truncated) under seeded random actions."""
    program = lower_file(str(rule_file))
    keywords = factories.environment_keywords(program, {"vector": vector})
    env = factories.make_vector_env(program, count, keywords)
    assert isinstance(env, WorkerFailures) == (vector == "async")
    rng = np.random.default_rng(7)
    try:
        seen = [(env.reset(seed=3)[0],)]
        for _ in range(steps):
            obs, reward, terminated, truncated, _ = env.step(
                rng.integers(0, env.single_action_space.n, count)
            )
            seen.append((obs.copy(), reward.copy(), terminated.copy(), truncated.copy()))
        return seen
    finally:
        env.close()


def assert_same_steps(first: list[tuple], second: list[tuple]) -> None:
    assert len(first) == len(second)
    for a, b in zip(first, second, strict=True):
        for x, y in zip(a, b, strict=True):
            np.testing.assert_array_equal(x, y)


@pytest.mark.parametrize(
    "rule_file",
    [FOURROOMS, CORRIDOR, ROOT / "rules" / "meetingroom.pl"],
    ids=["gym-id", "env-class", "own-vector-class"],
)
def test_async_steps_equal_sync_steps_under_the_same_seeds(rule_file: Path) -> None:
    assert_same_steps(stepped(rule_file, "sync", 8, 300), stepped(rule_file, "async", 8, 300))


@ATARI_SKIP
def test_async_freeway_equals_sync_freeway_step_for_step() -> None:
    assert_same_steps(stepped(FREEWAY, "sync", 6, 120), stepped(FREEWAY, "async", 6, 120))


def test_training_on_workers_equals_training_in_process(tmp_path: Path) -> None:
    def metrics(vector: str) -> list[dict]:
        config = load(None, {"eval_episodes": "4"}, total_steps=1024, num_envs=8)
        run = sessions.create(FOURROOMS, config, tmp_path / vector, {"vector": vector})
        try:
            sessions.train(run)
        finally:
            run.close()
        with (run.directory / "metrics.csv").open() as handle:
            return [
                {k: v for k, v in row.items() if k != "steps_per_s"}
                for row in csv.DictReader(handle)
            ]

    assert metrics("sync") == metrics("async")


def test_workers_step_equal_groups_two_per_core() -> None:
    assert [worker_count(n, cores=2) for n in (1, 2, 4, 6, 7, 8, 64)] == [1, 2, 4, 3, 7, 4, 4]
    assert worker_count(64, cores=16) == 32 and worker_count(12, cores=1) == 2


def test_a_group_keeps_each_environments_info_in_its_row() -> None:
    first = {"score": np.array([1.0, 2.0]), "_score": np.array([True, True])}
    second = {"lives": np.array([3, 0]), "_lives": np.array([True, False])}
    merged = merge_infos([first, second], 2)
    assert merged.keys() == {"score", "_score", "lives", "_lives"}
    np.testing.assert_array_equal(merged["score"], [1.0, 2.0, 0.0, 0.0])
    np.testing.assert_array_equal(merged["_score"], [True, True, False, False])
    np.testing.assert_array_equal(merged["lives"], [0, 0, 3, 0])
    np.testing.assert_array_equal(merged["_lives"], [False, False, True, False])


def test_atari_ids_default_to_workers_and_the_keyword_decides_otherwise() -> None:
    fourrooms = lower_file(str(FOURROOMS)).environment
    assert vector_mode(fourrooms, {}) == "sync"
    assert vector_mode(fourrooms, {"vector": "async"}) == "async"
    with pytest.raises(EnvironmentFailure, match="one of sync, async"):
        vector_mode(fourrooms, {"vector": "threads"})


def test_the_checker_refuses_a_vector_mode_it_does_not_know(tmp_path: Path) -> None:
    text = FOURROOMS.read_text().replace(
        ":- env fourrooms with max_steps = 100.", ':- env fourrooms with vector = "threads".'
    )
    path = tmp_path / "bad.pl"
    path.write_text(text)
    result = subprocess.run(
        [sys.executable, "-m", "nudge_dsl.cli", "check", str(path)],
        capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert result.returncode == 1
    assert "error[E116]: `vector` is one of 'sync', 'async'" in result.stdout + result.stderr


CRASHING_ENV = """
import os
import gymnasium as gym
import numpy as np


class Crashing(gym.Env):
    action_names = ("stay", "go")

    def __init__(self, how: str = "raise"):
        self.how = how
        self.action_space = gym.spaces.Discrete(2)
        self.observation_space = gym.spaces.Box(0.0, 1.0, (1,), np.float32)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.steps = 0
        return np.zeros(1, np.float32), {}

    def step(self, action):
        self.steps += 1
        if self.steps == 20 and {crash_here}:
            if self.how == "raise":
                raise RuntimeError("the sensor cable came loose\\nsecond line")
            os._exit(3)
        return np.zeros(1, np.float32), 0.0, False, self.steps >= 50, {}
"""

CRASHING_RULES = """\
:- env "crashing.py:Crashing" with how = "{how}", vector = "async".
:- type agent = [agent].
:- valuation ready(agent) = "ready.py".
:- action stay(agent) = stay.
:- action go(agent) = go.
stay(X) :- ready(X).
go(X) :- ready(X).
"""

READY = """
import torch


def ready(obs, agent):
    return torch.ones(obs.shape[0])
"""


@pytest.mark.parametrize("how", ["raise", "exit"])
def test_a_crashing_worker_is_one_line_naming_the_env_and_never_a_hang(
    tmp_path: Path, how: str
) -> None:
    # the crash happens only in worker processes: the checker's own env is made in-process
    (tmp_path / "crashing.py").write_text(
        CRASHING_ENV.replace("{crash_here}", "__import__('multiprocessing').parent_process()")
    )
    (tmp_path / "ready.py").write_text(READY)
    rules = tmp_path / "crashing.pl"
    rules.write_text(CRASHING_RULES.format(how=how))
    result = subprocess.run(
        [sys.executable, "-m", "nudge_dsl.cli", "train", str(rules), "--steps", "1024",
         "--envs", "4", "--out", str(tmp_path / "runs")],
        capture_output=True, text=True, timeout=300, stdin=subprocess.DEVNULL,
    )  # fmt: skip
    assert result.returncode == 1, result.stdout + result.stderr
    assert "Traceback" not in result.stderr and "Worker-" not in result.stderr
    errors = [line for line in result.stderr.splitlines() if line.strip()]
    assert len(errors) == 1, result.stderr
    why = (
        "a worker raised RuntimeError: the sensor cable came loose"
        if how == "raise"
        else ("a worker process died")
    )
    assert errors[0].startswith("error: environment `Crashing`: " + why), errors[0]


def test_ctrl_c_with_workers_and_an_evaluator_ends_cleanly_and_leaves_no_process(
    tmp_path: Path,
) -> None:
    command = [
        sys.executable, "-m", "nudge_dsl.cli", "train", str(FOURROOMS), "--vector", "async",
        "--steps", "1000000", "--envs", "8", "--out", str(tmp_path),
        "--set", "evaluations=400", "--set", "eval_episodes=4",
    ]  # fmt: skip
    process = subprocess.Popen(
        command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        stdin=subprocess.DEVNULL, start_new_session=True,
    )  # fmt: skip
    try:
        for line in process.stdout:  # the progress line after the first evaluation: an event
            if "evaluating" in line or ("steps/s" in line and "/1,000,448 steps" in line):
                break
        (metrics,) = tmp_path.glob("*/metrics.csv")
        while not any(row["eval_success"] for row in csv.DictReader(metrics.open())):
            process.stdout.readline()  # another update's line; the evaluator now exists
        os.killpg(process.pid, signal.SIGINT)  # what a terminal's Ctrl-C sends: every worker too
        _, stderr = process.communicate(timeout=120)
    finally:
        if process.poll() is None:
            os.killpg(process.pid, signal.SIGKILL)
    assert process.returncode != 0
    assert "Traceback" not in stderr and "Error" not in stderr, stderr
    with pytest.raises(ProcessLookupError):  # no worker of the run is left behind
        os.killpg(process.pid, 0)
