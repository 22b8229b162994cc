"""Any gymnasium id in a rule file: lookup and its errors, flattening, features, the success
rules, and a CartPole run that every report reads."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from conftest import MINIGRID_SKIP
from nudge_dsl.checks import check_source
from nudge_dsl.cli.app import app
from nudge_dsl.formatter import format_text
from nudge_dsl.runtime import factories
from nudge_dsl.source import SourceFile
from nudge_dsl.training import session as sessions
from nudge_dsl.training.config import load
from nudge_dsl.training.success import successes

runner = CliRunner()

VALUATIONS = """
import torch


def positive(obs, agent, feature):
    return torch.sigmoid(4 * obs[:, feature])
"""

CARTPOLE = """:- env gym("CartPole-v1")
    with actions = [push_left, push_right], success = "survival".
:- type agent = [agent].
:- type feature = [position, velocity, angle, spin].
:- valuation positive(agent, feature) = "values.py".
:- action push_left(agent) = push_left.
:- action push_right(agent) = push_right.
push_left(X) :- positive(X, velocity).
push_right(X) :- positive(X, angle).
"""


def diagnostics(text: str, directory: Path) -> list[str]:
    path = directory / "file.pl"
    path.write_text(text, encoding="utf-8")
    result = check_source(SourceFile.read(str(path)), lints=False)
    return [f"{d.code} {d.span.line}:{d.span.column} {d.message}" for d in result.diagnostics]


@pytest.fixture
def folder(tmp_path: Path) -> Path:
    (tmp_path / "values.py").write_text(VALUATIONS, encoding="utf-8")
    return tmp_path


def test_a_gym_id_round_trips_through_the_formatter() -> None:
    text = ':- env gym("CartPole-v1") with actions = [left, right].\n'
    assert format_text(text) == text


@pytest.mark.parametrize(
    "declaration, message",
    [
        (':- env gym("CartPole-v1").', "its 2 actions have no names; name them in order: "
         "`actions = [a0, a1]`"),
        (':- env gym("CartPol-v1").', "gymnasium has no environment `CartPol-v1`; did you mean "
         "`CartPole-v1`?"),
        (':- env gym("CartPole-v1") with actions = [a].', "`actions` names 1 actions; the env "
         "has 2"),
        (':- env gym("Pendulum-v1").', "its action space is Box"),
        (':- env gym("FrozenLake-v1") with is_slipery = false, actions = [w, s, e, n].',
         "gymnasium.make refused"),
        (':- env gym("CartPole-v1") with actions = [a, b], success = "often".',
         "`success` is one of"),
        (':- env gyn("CartPole-v1").', "`gyn(...)` names no kind of environment"),
        (':- env gym("CartPole-v1") with actions = left.', "`actions` takes a list of names"),
        (':- env gym("CartPole-v1") with actions = [a, a].', "`actions` names `a` twice"),
        (':- env gym("CartPole-v1") with actions = [1, 2].', "`1` is not a name"),
        (':- env gym("FrozenLake-v1") with render_mode = "human", actions = [a, b, c, d].',
         "`render_mode` is nudge's to set"),
        pytest.param(':- env gym("minigrid:MiniGrid-Empty-5x5-v0").', "gymnasium cannot "
                     "flatten the observation space", marks=MINIGRID_SKIP),
        (':- env gym("CartPole-v1") with features = "nowhere.py:f", actions = [a, b].',
         "features `nowhere.py:f`"),
    ],
)  # fmt: skip
def test_a_bad_gym_id_is_a_located_error(declaration: str, message: str, tmp_path: Path) -> None:
    found = diagnostics(declaration + "\n", tmp_path)
    assert len(found) == 1 and found[0].startswith("E1"), found
    assert message in found[0]


@pytest.mark.parametrize(
    "env_id, size, actions",
    [("FrozenLake-v1", 16, 4), ("Blackjack-v1", 32 + 11 + 2, 2)],
)
def test_discrete_and_tuple_observations_are_flattened(env_id, size, actions, folder) -> None:
    names = ", ".join(f"a{i}" for i in range(actions))
    text = f':- env gym("{env_id}") with actions = [{names}].\n'
    (folder / "file.pl").write_text(text, encoding="utf-8")
    from nudge_dsl.compiler import lower_file

    program = lower_file(str(folder / "file.pl"))
    env = factories.make_vector_env(program, 2, factories.environment_keywords(program))
    obs, _ = env.reset(seed=0)
    assert obs.shape == (2, size) and obs.dtype == np.float32
    assert set(np.unique(obs)) <= {0.0, 1.0}


def test_a_features_function_shapes_the_observation(folder: Path) -> None:
    (folder / "feats.py").write_text(
        "import numpy as np\n\ndef row_col(state):\n    return np.array([state // 4, state % 4])\n",
        encoding="utf-8",
    )
    text = (
        ':- env gym("FrozenLake-v1")\n'
        '    with features = "feats.py:row_col", is_slippery = false, actions = [w, s, e, n].\n'
        ":- type agent = [agent].\n:- action east(agent) = e.\n:- action south(agent) = s.\n"
    )
    (folder / "file.pl").write_text(text, encoding="utf-8")
    from nudge_dsl.compiler import lower_file

    program = lower_file(str(folder / "file.pl"))
    assert program.environment.actions == ("w", "s", "e", "n")
    env = factories.make_env(program, factories.environment_keywords(program))
    obs, _ = env.reset(seed=0)
    assert obs.tolist() == [0.0, 0.0]
    obs, *_ = env.step(2)  # east, not slippery
    assert obs.tolist() == [0.0, 1.0]
    config = load(None, None, total_steps=512, num_envs=8, meta="neural")  # no rules here
    run = sessions.create(folder / "file.pl", config, folder / "runs")
    sessions.train(run)
    (folder / "feats.py").unlink()  # the run keeps its own copy
    assert sessions.evaluate_run(sessions.open_run(run.directory), 4).episodes == 4


def test_the_success_rules() -> None:
    terminated = np.array([True, True, False, False, False])
    truncated = np.array([False, False, True, False, False])
    reward = np.array([1.0, 0.0, 1.0, 1.0, 1.0])
    assert successes("goal", terminated, truncated, reward, {}).tolist() == [1, 0, 0, 0, 0]
    assert successes("survival", terminated, truncated, reward, {}).tolist() == [0, 0, 1, 0, 0]
    info = {"is_success": np.array([False, True, False, False, True]),
            "_is_success": np.array([True, True, False, False, True])}  # fmt: skip
    # the last row says is_success mid-episode: nothing has ended there yet
    assert successes("info", terminated, truncated, reward, info).tolist() == [0, 1, 0, 0, 0]
    # auto: what the env reports where it reports it, the goal rule elsewhere
    assert successes("auto", terminated, truncated, reward, info).tolist() == [0, 1, 0, 0, 0]
    assert successes("auto", terminated, truncated, reward, {}).tolist() == [1, 0, 0, 0, 0]


def test_cartpole_trains_and_every_report_reads_the_run(folder: Path) -> None:
    (folder / "cartpole.pl").write_text(CARTPOLE, encoding="utf-8")
    config = load(None, None, total_steps=2048, num_envs=8, seed=0)
    run = sessions.create(folder / "cartpole.pl", config, folder / "runs")
    sessions.train(run)
    evaluation = sessions.evaluate_run(run, 8)
    assert evaluation.success_rate == 0.0  # "survival": none lasts 500 steps this early
    directory = str(run.directory)
    for command in (["eval", directory, "--episodes", "4"], ["graph", directory]):
        result = runner.invoke(app, command)
        assert result.exit_code == 0, result.output
    printed = runner.invoke(app, ["rules", directory])
    assert printed.exit_code == 0 and "push_right(X) :- positive(X, angle)." in printed.output
    elsewhere = folder / "elsewhere"
    elsewhere.mkdir()
    (elsewhere / "learned.pl").write_text(printed.output, encoding="utf-8")
    checked = runner.invoke(app, ["check", str(elsewhere / "learned.pl")])
    assert checked.exit_code == 0, checked.output  # the printed paths resolve from anywhere
    play = runner.invoke(app, ["play", directory, "--explain"])
    assert play.exit_code == 0, play.output
    assert "observation [" in play.output and "positive(agent, angle)" in play.output
