"""`nudge search` end to end: a trained teacher's states, the written file, determinism
under `--seed`, and one-line errors for a file that does not fit the teacher."""

from __future__ import annotations

from pathlib import Path

import torch
from typer.testing import CliRunner

from nudge_dsl.checks import check_source
from nudge_dsl.cli.app import app
from nudge_dsl.search.teacher import load_states
from nudge_dsl.source import SourceFile

ROOT = Path(__file__).resolve().parent.parent
SEARCH_FILE = ROOT / "rules" / "search" / "meetingroom.pl"
runner = CliRunner()


def search(*args) -> object:
    return runner.invoke(app, ["search", *map(str, args)])


def test_search_writes_a_checked_file_and_its_states(flat_neural_run, tmp_path) -> None:
    out = tmp_path / "searched.pl"
    result = search(
        SEARCH_FILE,
        "--teacher",
        flat_neural_run,
        "-o",
        out,
        "--states",
        500,
        "--depth",
        2,
        "--negation",
    )
    assert result.exit_code == 0, result.output
    assert "depth 1: " in result.output and "depth 2: " in result.output
    assert result.output.rstrip().endswith(f"next: nudge train {out}")
    text = out.read_text()
    assert check_source(SourceFile(str(out), text)).ok
    heads = ["north", "east", "south", "west", "next", "prev"]
    assert all(f"% {head} ({head}): the teacher's choice on" in text for head in heads)
    states = load_states(tmp_path / "searched.states.pt")
    assert states.observations.shape[0] == 500 and states.seed == 0
    assert states.choices == ("north", "east", "south", "west", "next", "prev")
    assert torch.allclose(states.probabilities.sum(dim=1), torch.ones(500, dtype=torch.float64))


def test_the_search_is_deterministic_under_its_seed(flat_neural_run, tmp_path) -> None:
    outputs = {}
    for name, seed in (("one", 4), ("two", 4), ("other", 5)):
        out = tmp_path / f"{name}.pl"
        result = search(
            SEARCH_FILE,
            "--teacher",
            flat_neural_run,
            "-o",
            out,
            "--states",
            300,
            "--depth",
            2,
            "--seed",
            seed,
        )
        assert result.exit_code == 0, result.output
        outputs[name] = (out.read_text(), load_states(tmp_path / f"{name}.states.pt"))
    assert outputs["one"][0] == outputs["two"][0]
    assert torch.equal(outputs["one"][1].observations, outputs["two"][1].observations)
    assert not torch.equal(outputs["one"][1].observations, outputs["other"][1].observations)


def test_saved_states_give_the_same_search(flat_neural_run, tmp_path) -> None:
    first, second = tmp_path / "first.pl", tmp_path / "second.pl"
    assert (
        search(
            SEARCH_FILE, "--teacher", flat_neural_run, "-o", first, "--states", 300, "--depth", 2
        ).exit_code
        == 0
    )
    result = search(
        SEARCH_FILE,
        "--teacher",
        flat_neural_run,
        "-o",
        second,
        "--depth",
        2,
        "--states-file",
        tmp_path / "first.states.pt",
    )
    assert result.exit_code == 0, result.output
    assert first.read_text() == second.read_text()


def test_kept_rules_are_said_and_written_or_left_out_with_a_note(flat_neural_run, tmp_path):
    given = ROOT / "rules" / "search" / "meetingroom_free_moves.pl"
    common = ["--teacher", flat_neural_run, "--states", 300, "--depth", 2]
    kept, left = tmp_path / "kept.pl", tmp_path / "left.pl"
    result = search(given, *common, "-o", kept, "--keep-rules")
    assert result.exit_code == 0, result.output
    assert "beside the file's 4 kept)" in result.output and "note:" not in result.output
    assert kept.read_text().count("north(X) :- north_free(X).") == 1
    assert check_source(SourceFile(str(kept), kept.read_text())).ok
    result = search(given, *common, "-o", left, "--states-file", tmp_path / "kept.states.pt")
    assert result.exit_code == 0, result.output
    note = "note: the file's 4 rules of the searched heads are left out; --keep-rules keeps them"
    assert note in result.output
    assert "north(X) :- north_free(X)." not in left.read_text()


def test_option_heads_search_against_a_teacher_over_the_options(trained_run, tmp_path) -> None:
    out = tmp_path / "options.pl"
    result = search(
        ROOT / "rules" / "meetingroom.pl",
        "--teacher",
        trained_run,
        "-o",
        out,
        "--states",
        300,
        "--depth",
        2,
        "--negation",
    )
    assert result.exit_code == 0, result.output
    assert "to_target: " in result.output and "to_elevator: " in result.output
    assert check_source(SourceFile(str(out), out.read_text())).ok


def test_a_file_that_does_not_fit_the_teacher_gets_one_line(flat_neural_run, tmp_path) -> None:
    options = search(
        ROOT / "rules" / "meetingroom.pl",
        "--teacher",
        flat_neural_run,
        "-o",
        tmp_path / "x.pl",
        "--states",
        50,
    )
    assert options.exit_code == 1
    assert "option head `to_target` goes to `to_target`, which the teacher" in options.output
    assert "Traceback" not in options.output
    floors = tmp_path / "floors.pl"
    floors.write_text(SEARCH_FILE.read_text().replace("n_floors = 4", "n_floors = 2"))
    result = search(floors, "--teacher", flat_neural_run, "-o", tmp_path / "y.pl", "--states", 50)
    assert result.exit_code == 1
    assert "n_floors = 2 here, 4 in the teacher's" in result.output
    other = search(
        ROOT / "rules" / "fourrooms_flat.pl",
        "--teacher",
        flat_neural_run,
        "-o",
        tmp_path / "z.pl",
        "--states",
        50,
    )
    assert other.exit_code == 1
    assert "but the teacher" in other.output and "trained on `meetingroom`" in other.output
    assert not (tmp_path / "x.pl").exists()


def test_a_file_that_is_no_states_file_gets_one_line(flat_neural_run, tmp_path) -> None:
    bogus = tmp_path / "bogus.states.pt"
    bogus.write_bytes(b"not a torch file")
    result = search(
        SEARCH_FILE, "--teacher", flat_neural_run, "-o", tmp_path / "x.pl", "--states-file", bogus
    )
    assert result.exit_code == 1
    assert f"{bogus}: not a states file of `nudge search` (not a torch.save file)" in result.output
    assert "Traceback" not in result.output
