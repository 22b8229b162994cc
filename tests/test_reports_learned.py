"""The learned-rule printer: golden output, pruning, and print → parse → compile round trip."""

from __future__ import annotations

import json
import os
from dataclasses import replace
from pathlib import Path

import torch
from typer.testing import CliRunner

from nudge_dsl import ast
from nudge_dsl.checks import check_source
from nudge_dsl.cli.app import app
from nudge_dsl.compiler import compile_file, compile_program, lower
from nudge_dsl.parser import parse
from nudge_dsl.reports import learned_program, learned_rules, run_rules
from nudge_dsl.source import SourceFile
from nudge_dsl.training import session as sessions

ROOT = Path(__file__).resolve().parent.parent
GOLDEN = ROOT / "tests" / "golden" / "reports"
META = ROOT / "rules" / "meetingroom.pl"
FLAT = ROOT / "rules" / "meetingroom_flat.pl"


def program_of(path: Path) -> ast.Program:
    return parse(SourceFile.read(str(path))).program


def matches_golden(name: str, text: str) -> None:
    path = GOLDEN / name
    if os.environ.get("NUDGE_BLESS"):
        path.write_text(text, encoding="utf-8")
    assert text == path.read_text(encoding="utf-8")


def test_learned_meetingroom_program_matches_golden() -> None:
    text = learned_program(program_of(META), [0.93, 0.12, 0.71, 0.98], title="learned by a test")
    matches_golden("meetingroom_learned.pl", text)


def test_learned_flat_program_pruned_matches_golden() -> None:
    rules = program_of(FLAT).rules
    weights = [(7 * i % 22) / 21 for i in range(len(rules))]
    text = learned_program(program_of(FLAT), weights, min_weight=0.5)
    matches_golden("meetingroom_flat_learned_pruned.pl", text)
    assert text.count("::") == sum(w >= 0.5 for w in weights)


def test_rules_are_grouped_by_head_and_sorted_by_weight() -> None:
    ordered = learned_rules(program_of(META), [0.93, 0.12, 0.71, 0.98])
    assert [r.head for r in ordered] == [
        "to_target/1",
        "to_elevator/1",
        "to_elevator/1",
        "switch_floor/1",
    ]
    assert [r.weight for r in ordered] == [0.93, 0.71, 0.12, 0.98]


def compiled_from_text(text: str, directory: Path):
    path = directory / "learned.pl"
    path.write_text(text, encoding="utf-8")
    return compile_file(str(path))


def buffers(program) -> dict[str, torch.Tensor]:
    return {name: tensor for name, tensor in program.named_buffers() if "valuation" not in name}


def test_printed_program_recompiles_to_the_trained_program(
    trained_run: Path, tmp_path: Path
) -> None:
    run = sessions.open_run(trained_run, "latest")
    trained = run.trainer.agent.meta.program
    original = trained.program.program
    weights = trained.rule_weights.tolist()
    printed = compiled_from_text(run_rules(run), tmp_path)
    # the trained program with its rules in the printed order: identical index buffers
    order = [r.index for r in learned_rules(original, weights)]
    declarations = [c for c in original.clauses if not isinstance(c, ast.Rule)]
    reordered = replace(original, clauses=(*declarations, *(original.rules[i] for i in order)))
    checked = check_source(SourceFile.read(str(META)))
    expected = compile_program(lower(replace(checked, program=reordered)))
    for name, tensor in buffers(expected).items():
        assert torch.equal(tensor, dict(buffers(printed))[name]), name
    torch.testing.assert_close(printed.rule_weights, trained.rule_weights[order], atol=1e-6, rtol=0)
    obs = torch.as_tensor(run.trainer.env.reset(seed=5)[0])
    v0 = trained.initial_values(obs)
    heads = [trained.atoms.atoms_of(p) for p in ("to_target", "to_elevator", "switch_floor")]
    for atoms in heads:
        torch.testing.assert_close(
            printed.reason(v0)[:, list(atoms)],
            trained.reason(v0)[:, list(atoms)],
            atol=1e-5,
            rtol=0,
        )


def test_printed_program_is_a_fixed_point(trained_run: Path, tmp_path: Path) -> None:
    run = sessions.open_run(trained_run, "latest")
    text = run_rules(run)
    printed = compiled_from_text(text, tmp_path)
    again = learned_program(
        printed.program.program, printed.rule_weights.tolist(), title=text.splitlines()[0][2:]
    )
    assert again == text


def test_nudge_rules_output_passes_nudge_check(trained_run: Path, tmp_path: Path) -> None:
    runner = CliRunner()
    result = runner.invoke(app, ["rules", str(trained_run)])
    assert result.exit_code == 0, result.output
    assert "% to_target/1" in result.output and "::" in result.output
    (tmp_path / "learned.pl").write_text(result.output)
    checked = runner.invoke(app, ["check", str(tmp_path / "learned.pl")])
    assert checked.exit_code == 0, checked.output
    data = json.loads(runner.invoke(app, ["rules", str(trained_run), "--format", "json"]).output)
    assert {row["head"] for row in data} == {"to_target/1", "to_elevator/1", "switch_floor/1"}
    pruned = json.loads(
        runner.invoke(
            app, ["rules", str(trained_run), "--format", "json", "--min-weight", "1"]
        ).output
    )
    assert pruned == []


def test_nudge_rules_on_bad_input_is_one_line(tmp_path: Path) -> None:
    result = CliRunner().invoke(app, ["rules", str(tmp_path)])
    assert result.exit_code == 1
    assert "is not a run directory" in result.output and "Traceback" not in result.output
