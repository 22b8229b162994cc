"""Training end to end: determinism, exact resume, NaN handling, four agents, CLI errors."""

from __future__ import annotations

import csv
import math
from pathlib import Path

import pytest
import torch
from typer.testing import CliRunner

from conftest import cli_held_after
from nudge_dsl.cli.app import app
from nudge_dsl.reports import run_rules
from nudge_dsl.training import session as sessions
from nudge_dsl.training.config import ConfigError, TrainConfig, load
from nudge_dsl.training.metrics import metric_rows
from nudge_dsl.training.optionppo import TrainingError

ROOT = Path(__file__).resolve().parent.parent
META = ROOT / "rules" / "meetingroom.pl"
FLAT = ROOT / "rules" / "meetingroom_flat.pl"
SMALL = {"total_steps": 2048, "num_envs": 16, "checkpoint_every": 1}


def make(path: Path, tmp: Path, **settings) -> sessions.Session:
    config = load(None, None, **{**SMALL, **settings})
    return sessions.create(path, config, tmp)


def parameters(session: sessions.Session) -> list[torch.Tensor]:
    return [p.detach().clone() for p in session.trainer.agent.parameters()]


@pytest.mark.parametrize(
    "path, meta",
    [(META, "logic"), (META, "neural"), (FLAT, "logic"), (FLAT, "neural")],
    ids=["omega-nudge", "neural-hierarchy", "nudge-flat", "neural-flat"],
)
def test_each_of_the_four_agents_trains(tmp_path: Path, path: Path, meta: str) -> None:
    run = make(path, tmp_path, meta=meta)
    rows = sessions.train(run)
    assert len(rows) == 4 and rows[-1]["steps"] == 2048
    assert all(math.isfinite(v) for k, v in rows[-1].items() if k.startswith("loss_"))
    assert (run.directory / "checkpoints" / "latest.pt").is_file()
    with (run.directory / "metrics.csv").open() as handle:
        assert len(list(csv.DictReader(handle))) == 4
    assert (run.directory / path.name).read_text() == path.read_text()
    if meta == "logic":
        printed = run_rules(run)
        assert printed.count("::") == len(run.trainer.agent.meta.program.program.rules)


def test_same_seed_same_metrics(tmp_path: Path) -> None:
    first = sessions.train(make(META, tmp_path / "a"))
    second = sessions.train(make(META, tmp_path / "b"))
    strip = lambda rows: [{k: v for k, v in r.items() if k != "steps_per_s"} for r in rows]  # noqa: E731
    assert repr(strip(first)) == repr(strip(second))


class Killed(Exception):
    pass


def test_resume_continues_exactly(tmp_path: Path) -> None:
    straight = make(META, tmp_path / "straight", total_steps=4096)
    sessions.train(straight)
    interrupted = make(META, tmp_path / "interrupted", total_steps=4096)

    def kill_after_four(row: dict) -> None:
        if row["update"] == 4:  # latest.pt is already written for this update
            raise Killed

    with pytest.raises(Killed):
        sessions.train(interrupted, kill_after_four)
    with (interrupted.directory / "metrics.csv").open("a") as handle:
        handle.write("5,2560,1.0\n")  # a row logged after the checkpoint, before the kill
    resumed = sessions.resume(interrupted.directory)
    assert resumed.trainer.update == 4
    with (interrupted.directory / "metrics.csv").open() as handle:
        assert [row["update"] for row in csv.DictReader(handle)] == ["1", "2", "3", "4"]
    rows = sessions.train(resumed)
    assert [r["update"] for r in rows] == [5, 6, 7, 8]
    for a, b in zip(parameters(straight), parameters(resumed), strict=True):
        assert torch.equal(a, b)


def test_a_nan_loss_stops_with_the_last_good_checkpoint(tmp_path: Path) -> None:
    run = make(FLAT, tmp_path)
    trainer = run.trainer
    sessions.save_checkpoint(run, "latest.pt")
    with torch.no_grad():
        next(trainer.agent.meta_critic.parameters()).fill_(float("nan"))
    with pytest.raises(TrainingError) as raised:
        sessions.train(run)
    message = str(raised.value)
    assert "loss became nan at update 1" in message and "latest.pt" in message
    restored = sessions.resume(run.directory)
    assert all(torch.isfinite(p).all() for p in restored.trainer.agent.parameters())


def test_config_files_and_overrides(tmp_path: Path) -> None:
    path = tmp_path / "c.toml"
    path.write_text("gamma = 0.95\n[option]\nclip = 0.3\n")
    config = load(path, {"epochs": "3"}, num_envs=8)
    assert (config.gamma, config.option.clip, config.epochs, config.num_envs) == (0.95, 0.3, 3, 8)
    assert config.meta_logic == TrainConfig().meta_logic
    with pytest.raises(ConfigError, match="unknown setting `gama`"):
        load(None, {"gama": "1"})
    with pytest.raises(ConfigError, match="`epochs` = 'many'"):
        load(None, {"epochs": "many"})


def test_a_preset_sits_under_the_config_file_and_the_overrides(tmp_path: Path) -> None:
    fast = load(None, None, "fast")
    assert (fast.num_envs, fast.steps_per_update, fast.epochs, fast.batch_size) == (
        256, 2048, 4, 1024,
    )  # fmt: skip
    thesis = load(None, None, "thesis")
    assert (thesis.option.learning_rate, thesis.option.entropy, thesis.option.half_life) == (
        0.002, 0.1, 0.1,
    )  # fmt: skip
    path = tmp_path / "c.toml"
    path.write_text("epochs = 2\n")
    assert load(path, {"batch_size": "512"}, "fast", num_envs=128).num_envs == 128
    assert (load(path, {"batch_size": "512"}, "fast").epochs, load(path, None).epochs) == (2, 2)
    assert load(path, {"batch_size": "512"}, "fast").batch_size == 512
    with pytest.raises(ConfigError, match="unknown preset `quick`: use fast or thesis"):
        load(None, None, "quick")


runner = CliRunner()


def test_train_with_a_preset_records_its_settings(tmp_path: Path) -> None:
    out = tmp_path / "runs"
    result = runner.invoke(
        app, ["train", str(META), "--preset", "fast", "--steps", "4096", "--out", str(out)]
    )
    assert result.exit_code == 0, result.output
    (run,) = out.iterdir()
    recorded = load(run / "config.toml")
    assert (recorded.num_envs, recorded.steps_per_update, recorded.batch_size) == (256, 2048, 1024)
    again = runner.invoke(app, ["train", "--resume", str(run), "--preset", "fast"])
    assert again.exit_code == 2 and "resumes with its own settings" in again.output


def test_cli_errors_are_one_line(tmp_path: Path) -> None:
    broken = ROOT / "tests" / "golden" / "four_mistakes.pl"
    out = tmp_path / "runs"
    result = runner.invoke(app, ["train", str(broken), "--steps", "64", "--out", str(out)])
    assert result.exit_code == 1 and "4 errors" in result.output
    assert not out.exists()  # bad input leaves no half-made run directory
    result = runner.invoke(app, ["pretrain", str(META), "--option", "fly"])
    assert result.exit_code == 1 and "no option `fly`" in result.output
    (tmp_path / "run").mkdir()
    (tmp_path / "run" / "meetingroom.pl").write_text(META.read_text())
    (tmp_path / "run" / "config.toml").write_text("epochs = 6\n")
    (tmp_path / "run" / "checkpoints").mkdir()
    (tmp_path / "run" / "checkpoints" / "latest.pt").write_bytes(b"not a checkpoint")
    result = runner.invoke(app, ["train", "--resume", str(tmp_path / "run")])
    assert result.exit_code == 1 and "is not a readable checkpoint" in result.output
    blocked = tmp_path / "file"
    blocked.write_text("")
    result = runner.invoke(app, ["train", str(META), "--steps", "64", "--out", str(blocked)])
    assert result.exit_code == 1 and "cannot create the run directory" in result.output


def test_pretrained_rule_file_loads_its_options(tmp_path: Path) -> None:
    path = ROOT / "rules" / "meetingroom_pretrained.pl"
    run = make(path, tmp_path)
    agent = run.trainer.agent
    saved = torch.load(ROOT / "rules" / "pretrained" / "to_target.pt", weights_only=True)
    assert torch.equal(agent.option_state(0)["actor.0"], saved["actor.0"])
    assert agent.nets.trainable.tolist() == [0, 0, 1, 1, 1, 1, 1, 1, 1]  # two actors frozen
    before = agent.option_state(0)["actor.0"].clone()
    sessions.train(run)
    assert torch.equal(agent.option_state(0)["actor.0"], before)  # frozen stays frozen
    assert not torch.equal(agent.option_state(0)["critic.0"], saved["critic.0"])


def test_a_mismatched_option_checkpoint_is_named(tmp_path: Path) -> None:
    (tmp_path / "small.pt").write_bytes(b"")
    torch.save({"actor.0": torch.zeros(2, 2)}, tmp_path / "small.pt")
    text = (
        (ROOT / "rules" / "meetingroom.pl")
        .read_text()
        .replace(
            "with hidden = [64, 64], extrinsic = 1.0.\n:- option to_elevator",
            'with hidden = [64, 64], checkpoint = "small.pt".\n:- option to_elevator',
        )
    )
    (tmp_path / "rules.pl").write_text(text)
    result = runner.invoke(
        app, ["train", str(tmp_path / "rules.pl"), "--steps", "64", "--out", str(tmp_path)]
    )
    assert result.exit_code == 1
    assert (
        "option `to_target`: " in result.output
        and "does not match the option's shape" in result.output
    )


def test_an_environment_named_by_its_class_trains(tmp_path: Path) -> None:
    run = make(ROOT / "examples" / "custom_env" / "corridor.pl", tmp_path, total_steps=1024)
    rows = sessions.train(run)
    assert rows[-1]["steps"] == 1024
    assert sessions.evaluate_run(run, 20).episodes == 20


def test_best_is_chosen_by_evaluation_on_fresh_episodes(tmp_path: Path) -> None:
    run = make(META, tmp_path, evaluations=2, eval_episodes=8)  # 4 updates: 1, 3, the end
    rows = sessions.train(run)
    evaluated = [r for r in rows if not math.isnan(r["eval_success"])]
    assert [r["update"] for r in evaluated] == [1, 3, 4]
    scores = [(r["eval_success"], r["eval_return"]) for r in evaluated]
    assert run.best == max(scores)  # success first, then return
    best = torch.load(run.checkpoints / "best.pt", weights_only=True)
    assert best["trainer"]["progress"]["update"] == evaluated[scores.index(max(scores))]["update"]
    again = sessions.evaluate_run(sessions.open_run(run.directory), 8, seed=sessions.EVAL_SEED)
    assert (again.success_rate, again.mean_return) == run.best  # the same episodes, the same agent


def test_every_command_reads_the_same_checkpoint_by_default() -> None:
    import inspect

    from nudge_dsl.cli import run_commands as commands

    for function in (commands.rules, commands.evaluate, commands.graph, commands.play,
                     commands.distill, commands.plot):  # fmt: skip
        default = inspect.signature(function).parameters["checkpoint"].default
        assert default.value == "best", function.__name__


def test_a_resumed_run_knows_the_best_so_far(tmp_path: Path) -> None:
    """The final evaluation's choice reaches latest.pt, so a resume never lets a worse
    evaluation replace best.pt."""
    run = make(META, tmp_path, evaluations=1, eval_episodes=8)  # at update 2 and the end
    sessions.train(run)
    latest = torch.load(run.checkpoints / "latest.pt", weights_only=True)["run"]
    best = torch.load(run.checkpoints / "best.pt", weights_only=True)["run"]
    assert (latest["best"], latest["best_return"]) == run.best
    assert (best["best"], best["best_return"]) == run.best
    resumed = sessions.resume(run.directory, 4096)
    assert resumed.best == run.best


def test_tensorboard_gets_the_metrics_when_installed(tmp_path: Path) -> None:
    pytest.importorskip("tensorboard")
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    run = make(META, tmp_path)
    rows = sessions.train(run)
    events = EventAccumulator(str(run.directory / "tensorboard"))
    events.Reload()
    entropy = events.Scalars("meta_entropy")  # defined every update (return needs an episode)
    assert [e.step for e in entropy] == [r["steps"] for r in rows]
    assert "share_to_target" in events.Tags()["scalars"]


def test_a_run_config_trains_again_with_its_settings(tmp_path: Path) -> None:
    first = make(META, tmp_path / "a", gamma=0.8)
    sessions.train(first)
    config_file = first.directory / "config.toml"
    config_file.write_text(config_file.read_text().replace("n_floors = 4", "n_floors = 2"))
    result = runner.invoke(
        app, ["train", str(META), "--config", str(config_file), "--out", str(tmp_path / "b")]
    )
    assert result.exit_code == 0, result.output
    (again,) = (tmp_path / "b").iterdir()
    text = (again / "config.toml").read_text()
    assert "gamma = 0.8" in text and "n_floors = 2" in text


def test_an_older_checkpoint_still_evaluates_but_does_not_resume(tmp_path: Path) -> None:
    run = make(META, tmp_path, total_steps=1024)
    sessions.train(run)
    latest = run.directory / "checkpoints" / "latest.pt"
    trainer = torch.load(latest, weights_only=True)["trainer"]
    older = {"format": 2, "agent": trainer["agent"], "progress": trainer["progress"]}
    torch.save(older, latest)  # formats 2 and 3 kept the agent at the top, as laid out here
    opened = sessions.open_run(run.directory, checkpoint="latest")
    for mine, saved in zip(parameters(opened), parameters(run), strict=True):
        assert torch.equal(mine, saved)
    with pytest.raises(sessions.SessionError, match=r"older nudge-dsl .*format 2.*start a new"):
        sessions.resume(run.directory)


def test_a_rule_file_with_nothing_to_choose_is_refused(tmp_path: Path) -> None:
    path = tmp_path / "empty.pl"
    path.write_text(":- env meetingroom.\n", encoding="utf-8")
    with pytest.raises(sessions.SessionError, match="nothing to choose among"):
        make(path, tmp_path)


def test_a_logic_policy_with_no_rule_to_read_is_refused(tmp_path: Path) -> None:
    """Heads without a single rule would train a uniform policy and learn nothing."""
    rule_file = ROOT / "benchmarks" / "sweeps" / "campus_actions.pl"
    with pytest.raises(sessions.SessionError, match=r"no rule to read .*`--meta neural`"):
        make(rule_file, tmp_path)
    make(rule_file, tmp_path, meta="neural").close()  # the baseline it is written for


def test_options_of_different_widths_are_refused_with_each_named(tmp_path: Path) -> None:
    path = tmp_path / "widths.pl"
    path.write_text(
        ":- env meetingroom.\n:- type agent = [agent].\n:- valuation in_elevator(agent).\n"
        ":- option up(agent) over [north] within 1.\n"
        ":- option ride(agent) over [next, prev] within 5 with hidden = [64, 64].\n"
        "up(agent) :- in_elevator(agent).\nride(agent) :- in_elevator(agent).\n",
        encoding="utf-8",
    )
    message = r"widths.pl: .*\(up \[16, 16\], ride \[64, 64\]; .*`with hidden = \[...\]`"
    with pytest.raises(sessions.SessionError, match=message):
        make(path, tmp_path)


@pytest.mark.parametrize("preset", [None, "fast"], ids=["default", "fast"])
def test_a_sigkilled_run_resumes_exactly(tmp_path: Path, preset: str | None) -> None:
    """Killed after update 3 with its checkpoint at update 2, resumed to the end: the same
    weights and metrics as a run never broken."""
    import signal
    import subprocess
    import time

    updates = 5
    per_update = load(None, None, preset).steps_per_update
    train = ["train", str(META), "--steps", str(updates * per_update), "--set", "evaluations=0"]
    train += ["--set", "checkpoint_every=2", "--set", "checkpoint_seconds=1e9"]  # by updates only
    train += ["--preset", preset] if preset else []
    event = tmp_path / "update-3"
    command = [*cli_held_after(3), str(event), *train]
    killed = subprocess.Popen([*command, "--out", str(tmp_path / "killed")], text=True,
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT)  # fmt: skip
    deadline = time.monotonic() + 600
    while not event.exists() and killed.poll() is None and time.monotonic() < deadline:
        time.sleep(0.02)
    killed.send_signal(signal.SIGKILL)
    assert event.exists(), killed.communicate(timeout=60)[0]
    killed.wait(timeout=60)
    (directory,) = (tmp_path / "killed").iterdir()
    assert (
        torch.load(directory / "checkpoints" / "latest.pt", weights_only=True)["trainer"][
            "progress"
        ]["update"]
        == 2
    )
    resumed = runner.invoke(app, ["train", "--resume", str(directory)])
    assert resumed.exit_code == 0, resumed.output
    straight = runner.invoke(app, [*train, "--out", str(tmp_path / "straight")])
    assert straight.exit_code == 0, straight.output
    (unbroken,) = (tmp_path / "straight").iterdir()
    steady = lambda rows: [{k: v for k, v in r.items() if k != "steps_per_s"} for r in rows]  # noqa: E731
    assert repr(steady(metric_rows(directory))) == repr(steady(metric_rows(unbroken)))
    assert len(metric_rows(directory)) == updates
    mine = sessions.open_run(directory, "latest").trainer.agent.state_dict()
    theirs = sessions.open_run(unbroken, "latest").trainer.agent.state_dict()
    assert mine.keys() == theirs.keys()
    assert all(torch.equal(mine[key], theirs[key]) for key in mine)
