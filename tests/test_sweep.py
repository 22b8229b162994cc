"""`nudge sweep`: the sweep file, trials as run directories on both backends, failures that
leave the others going, resume after a killed Ray worker (bit for bit), and the report.

The Ray tests skip, saying why, only where Ray is not installed (the [ray] extra, in dev).
"""

from __future__ import annotations

import csv
import importlib.util
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from typer.testing import CliRunner

from conftest import cli_held_after
from nudge_dsl.cli.app import app
from nudge_dsl.training.config import ConfigError
from nudge_dsl.training.sweep import create_sweep, open_sweep, read_records, run_sweep
from nudge_dsl.training.sweep_spec import read_sweep

ROOT = Path(__file__).resolve().parent.parent
HAS_RAY = importlib.util.find_spec("ray") is not None
RAY = pytest.mark.skipif(not HAS_RAY, reason="Ray is the [ray] extra: pip install -e '.[ray]'")
runner = CliRunner()
TINY = """
rules = ["{root}/rules/meetingroom.pl", "{root}/rules/meetingroom_flat.pl"]
seeds = [0, 1]
steps = {steps}
eval_episodes = 8

[set]
num_envs = 8
eval_episodes = 4
evaluations = 2
checkpoint_every = 1
"""


def sweep_file(tmp_path: Path, steps: int = 1024, text: str = TINY) -> Path:
    path = tmp_path / "tiny.toml"
    path.write_text(text.format(root=ROOT, steps=steps), encoding="utf-8")
    return path


def finals(directory: Path) -> dict[str, list[dict]]:
    """Each trial's metrics.csv rows without the timing column, and its evaluation."""
    found = {}
    for trial in sorted((directory / "trials").iterdir()):
        with (trial / "metrics.csv").open(encoding="utf-8", newline="") as handle:
            rows = [
                {k: v for k, v in r.items() if k != "steps_per_s"} for r in csv.DictReader(handle)
            ]
        evaluation = json.loads((trial / "evaluation.json").read_text())["evaluation"]
        found[trial.name] = [*rows, evaluation]
    return found


def test_the_sweep_file_makes_the_cross_product_and_listed_variants(tmp_path: Path) -> None:
    text = TINY + '\n[grid]\n"option.entropy" = [0.01, 0.03]\n\n[[variant]]\nname = "neural flat"\n'
    text += 'rule = "{root}/rules/meetingroom_flat.pl"\nset = {{ meta = "neural" }}\n'
    spec = read_sweep(sweep_file(tmp_path, text=text))
    names = [v.name for v in spec.variants]
    assert names == [
        "neural flat",
        "meetingroom option.entropy=0.01",
        "meetingroom option.entropy=0.03",
        "meetingroom_flat option.entropy=0.01",
        "meetingroom_flat option.entropy=0.03",
    ]
    assert ("meta", "neural") in spec.variants[0].settings
    assert ("num_envs", 8) in spec.variants[0].settings  # [set] is shared
    trials = spec.trials()
    assert len(trials) == 10 and trials[3].name == "003-meetingroom-option.entropy=0.01-seed1"
    again = tmp_path / "again.toml"
    again.write_text(spec.to_toml(), encoding="utf-8")
    assert read_sweep(again) == spec  # the resolved sweep reads back the same


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ('rules = ["nowhere.pl"]\n', "no rule file"),
        ('rulez = ["x.pl"]\n', "unknown key `rulez`"),
        ('rules = ["{root}/rules/meetingroom.pl"]\n[grid]\nseed = 3\n', "non-empty list"),
        ('rules = ["{root}/rules/meetingroom.pl"]\nseeds = [-1]\n', "whole numbers"),
        ('rules = ["{root}/rules/meetingroom.pl"]\n[set]\nentropyy = 1\n', "unknown setting"),
        ("steps = 10\n", "no trials"),
    ],
)
def test_a_bad_sweep_file_names_what_is_wrong(tmp_path: Path, text: str, message: str) -> None:
    with pytest.raises(ConfigError, match=message):
        read_sweep(sweep_file(tmp_path, text=text))


def test_a_serial_sweep_runs_every_trial_and_reports_it(tmp_path: Path) -> None:
    directory = create_sweep(sweep_file(tmp_path), tmp_path / "out")
    records = run_sweep(directory, backend="serial")
    assert [r.state for r in records] == ["done"] * 4
    assert read_records(directory) == records
    run = directory / "trials" / records[0].trial
    assert (run / "checkpoints" / "best.pt").is_file() and (run / "config.toml").is_file()
    result = runner.invoke(app, ["sweep", "report", str(directory), "--format", "json"])
    assert result.exit_code == 0, result.output
    rows = json.loads(result.output)
    assert [r["variant"] for r in rows] == ["meetingroom", "meetingroom_flat"]
    evaluations = [json.loads((directory / "trials" / r.trial / "evaluation.json").read_text())
                   for r in records[:2]]  # fmt: skip
    successes = [e["evaluation"]["success_rate"] for e in evaluations]
    assert rows[0]["per_seed_success"] == successes
    assert rows[0]["success"] == pytest.approx(sum(successes) / 2)
    markdown = runner.invoke(app, ["sweep", "report", str(directory), "--format", "markdown"])
    assert markdown.output.splitlines()[0].startswith("| variant | done |")
    assert "| meetingroom | 2/2 |" in markdown.output
    again = run_sweep(directory, backend="serial")  # nothing left to do
    assert again == records


def test_a_failing_trial_is_recorded_and_the_others_go_on(tmp_path: Path) -> None:
    rule = tmp_path / "broken.pl"
    rule.write_text((ROOT / "rules" / "meetingroom_flat.pl").read_text(), encoding="utf-8")
    text = TINY.replace('"{root}/rules/meetingroom_flat.pl"', f'"{rule}"')
    directory = create_sweep(sweep_file(tmp_path, text=text), tmp_path / "out")
    rule.write_text(":- env meetingroom.\n:- type agent = [agent].\n", encoding="utf-8")
    result = runner.invoke(app, ["sweep", "--resume", str(directory), "--backend", "serial"])
    assert result.exit_code == 1
    records = read_records(directory)
    assert [r.state for r in records] == ["done", "done", "failed", "failed"]
    assert "SessionError" in records[2].error and "broken.pl" in records[2].error
    rule.write_text((ROOT / "rules" / "meetingroom_flat.pl").read_text(), encoding="utf-8")
    result = runner.invoke(app, ["sweep", "--resume", str(directory), "--backend", "serial"])
    assert result.exit_code == 0, result.output
    assert [r.state for r in read_records(directory)] == ["done"] * 4


@RAY
def test_a_ray_sweep_gives_what_a_serial_one_gives(tmp_path: Path) -> None:
    path = sweep_file(tmp_path)
    on_ray = create_sweep(path, tmp_path / "ray")
    result = runner.invoke(app, ["sweep", "--resume", str(on_ray), "--cpus-per-trial", "1"])
    assert result.exit_code == 0, result.output
    assert result.output.count(" done: success") == 4
    serial = create_sweep(path, tmp_path / "serial")
    run_sweep(serial, backend="serial")
    assert finals(on_ray) == finals(serial)


@RAY
def test_a_killed_ray_worker_is_resumed_bit_for_bit(tmp_path: Path) -> None:
    one_variant = TINY.replace(', "{root}/rules/meetingroom_flat.pl"', "")
    path = sweep_file(tmp_path, steps=6144, text=one_variant)
    directory = create_sweep(path, tmp_path / "killed")
    command = [sys.executable, "-m", "nudge_dsl.cli", "sweep", "--resume", str(directory)]
    driver = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    metrics = directory / "trials" / "000-meetingroom-seed0" / "metrics.csv"
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:  # mid-trial: some updates logged, not all 12
        if metrics.is_file() and 3 <= len(metrics.read_text().splitlines()) <= 8:
            break
        time.sleep(0.05)
    workers = subprocess.run(["pgrep", "-f", "ray::_trial_task"], capture_output=True, text=True)
    pids = [int(p) for p in workers.stdout.split()]
    assert pids, "no Ray worker running a trial was found"
    for pid in pids:
        os.kill(pid, signal.SIGKILL)
    output, _ = driver.communicate(timeout=300)
    assert driver.returncode == 1, output
    states = [r.state for r in read_records(directory)]
    assert "failed" in states, output
    errors = [r.error for r in read_records(directory) if r.state == "failed"]
    assert all(e and "\n" not in e and "\x1b" not in e for e in errors), errors
    result = runner.invoke(app, ["sweep", "--resume", str(directory)])
    assert result.exit_code == 0, result.output
    _, records = open_sweep(directory)
    assert all(r.state == "done" for r in records)
    straight = create_sweep(path, tmp_path / "straight")
    run_sweep(straight, backend="serial")
    assert finals(directory) == finals(straight)


def test_without_ray_the_sweep_says_how_to_install_it(tmp_path: Path, monkeypatch) -> None:
    monkeypatch.setitem(sys.modules, "ray", None)  # `import ray` fails as if not installed
    directory = create_sweep(sweep_file(tmp_path), tmp_path / "out")
    result = runner.invoke(app, ["sweep", "--resume", str(directory)])
    assert result.exit_code == 1
    assert "pip install 'nudge-dsl[ray]', or use --backend serial" in result.output
    assert result.exception is None or isinstance(result.exception, SystemExit)


def test_a_report_of_a_folder_that_is_no_sweep_says_so(tmp_path: Path) -> None:
    result = runner.invoke(app, ["sweep", "report", str(tmp_path)])
    assert result.exit_code == 1 and "not a sweep directory" in result.output
    result = runner.invoke(app, ["sweep", "report"])
    assert result.exit_code == 2 and "give the sweep directory" in result.output


def test_the_report_reproduces_the_equal_budget_table_of_results_md() -> None:
    """tests/golden/sweep/equal_budget holds that sweep's sweep.toml, trials.csv and each
    trial's evaluation.json (not the checkpoints); the report must print the table as
    docs/results.md shows it."""
    directory = ROOT / "tests" / "golden" / "sweep" / "equal_budget"
    result = runner.invoke(app, ["sweep", "report", str(directory), "--format", "markdown"])
    assert result.exit_code == 0, result.output
    results = (ROOT / "docs" / "results.md").read_text(encoding="utf-8")
    assert result.output in results
    assert (
        "| ω-NUDGE, options from scratch | 3/3 | 87.0% / 80.0% / 80.5% | 82.5% ± 4.4% |" in results
    )


def test_a_variant_may_override_a_shared_setting_and_names_may_hold_anything(
    tmp_path: Path,
) -> None:
    text = TINY + '\n[[variant]]\nname = "tab\\there \\"quoted\\""\n'
    text += 'rule = "{root}/rules/meetingroom_flat.pl"\nset = {{ num_envs = 16 }}\n'
    spec = read_sweep(sweep_file(tmp_path, text=text))
    listed = spec.variants[0]
    assert listed.name == 'tab\there "quoted"'
    assert dict(listed.settings)["num_envs"] == 16 and len(dict(listed.settings)) == 4
    directory = create_sweep(sweep_file(tmp_path, text=text), tmp_path / "out")
    assert open_sweep(directory)[0] == spec  # the resolved file reads back


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        ("[grid]\nseed = [1, 2]\n", "the sweep sets `seed` itself; write `seeds"),
        ("total_steps = 5\n", "the sweep sets `total_steps` itself; write `steps = N`"),
    ],
)
def test_settings_the_sweep_owns_are_refused(tmp_path: Path, extra: str, message: str) -> None:
    text = TINY.replace("[set]\n", "[set]\n" + extra) if extra.startswith("total") else TINY + extra
    with pytest.raises(ConfigError, match=message):
        read_sweep(sweep_file(tmp_path, text=text))
    with pytest.raises(ConfigError, match="lists a seed twice"):
        read_sweep(sweep_file(tmp_path, text=TINY.replace("seeds = [0, 1]", "seeds = [0, 0]")))


def test_ctrl_c_marks_the_running_trial_interrupted_and_resume_finishes_it_exactly(
    tmp_path: Path,
) -> None:
    one_trial = TINY.replace(', "{root}/rules/meetingroom_flat.pl"', "").replace("[0, 1]", "[0]")
    path = sweep_file(tmp_path, steps=6144, text=one_trial)
    directory = create_sweep(path, tmp_path / "stopped")
    event = tmp_path / "first-update"
    command = [*cli_held_after(1), str(event)]  # the trial says when update 1 is done
    command += ["sweep", "--resume", str(directory), "--backend", "serial"]
    driver = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    deadline = time.monotonic() + 600
    while not event.exists() and driver.poll() is None and time.monotonic() < deadline:
        time.sleep(0.05)
    if not event.exists():
        driver.kill()
        pytest.fail(driver.communicate(timeout=60)[0])
    driver.send_signal(signal.SIGINT)
    output, _ = driver.communicate(timeout=120)
    assert driver.returncode == 1 and "nudge sweep --resume" in output, output
    assert "Traceback" not in output, output
    assert [r.state for r in read_records(directory)] == ["interrupted"]
    rows = (directory / "trials" / "000-meetingroom-seed0" / "metrics.csv").read_text()
    assert len(rows.splitlines()) == 2  # the header and update 1: interrupted mid-run
    result = runner.invoke(app, ["sweep", "--resume", str(directory), "--backend", "serial"])
    assert result.exit_code == 0, result.output
    straight = create_sweep(path, tmp_path / "straight")
    run_sweep(straight, backend="serial")
    assert finals(directory) == finals(straight)


@pytest.mark.parametrize(
    "path", sorted((ROOT / "benchmarks" / "sweeps").glob("*.toml")), ids=lambda p: p.stem
)
def test_every_shipped_sweep_file_reads_and_its_settings_apply(path: Path) -> None:
    from nudge_dsl.training.config import load

    spec = read_sweep(path)
    assert spec.trials
    for variant in spec.variants:
        assert variant.rule_file.is_file()
        load(None, dict(variant.settings))  # a setting the trainer refuses fails here
