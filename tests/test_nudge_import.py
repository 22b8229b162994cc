from __future__ import annotations

from pathlib import Path

from nudge_dsl.checks import check_source
from nudge_dsl.environments import find_environment
from nudge_dsl.nudge_import import import_nudge
from nudge_dsl.source import SourceFile

ROOT = Path(__file__).resolve().parent.parent
THESIS_FLAT = ROOT / "examples" / "nudge_rulesets" / "meetingroom_flat"
TYPO = ROOT / "tests" / "fixtures" / "nudge_typo"
MEETINGROOM = find_environment("meetingroom").info


def imported(directory: Path, tmp_path: Path) -> tuple[str, list[str]]:
    result = import_nudge(directory, MEETINGROOM)
    assert result.text is not None and not result.diagnostics
    path = tmp_path / "imported.pl"
    path.write_text(result.text)
    checked = check_source(SourceFile.read(path))
    return result.text, [d.headline.removeprefix(f"{path}:") for d in checked.diagnostics]


def test_typo_rule_set_reports_dead_clause_and_digit_token(tmp_path: Path) -> None:
    text, diagnostics = imported(TYPO, tmp_path)
    assert "north(img)." in text  # `north(X):-.` grounded with the only `image` constant
    assert ":- option opt0_to_target(image) over [north, east, south, west, next, prev]." in text
    assert diagnostics == [
        "17:7: error[E103]: `X` is an `image` as argument 1 of `north` but a `local_view` as "
        "argument 1 of `north_free`, so the rule can never fire",
        "19:55: error[E105]: unknown constant `01`",
    ]


def test_thesis_flat_rule_set_has_twelve_dead_clauses(tmp_path: Path) -> None:
    text, diagnostics = imported(THESIS_FLAT, tmp_path)
    assert text.count(":- action") == 18
    rules = [line for line in text.splitlines() if line and line[0].islower()]
    assert len(rules) == 22
    assert len(diagnostics) == 12
    assert all("E103" in d and "can never fire" in d for d in diagnostics)
    assert ":- action next_upper_floor_to_target(image) = next." in text


def test_malformed_lines_are_located(tmp_path: Path) -> None:
    for name, text in {
        "consts.txt": "image:img\nbroken line\n",
        "preds.txt": "north:2:image\n",
        "neural_preds.txt": "free:1:image\n",
        "clauses.txt": "north(X):-free(X).\n",
    }.items():
        (tmp_path / name).write_text(text)
    result = import_nudge(tmp_path, MEETINGROOM)
    assert [d.headline.removeprefix(str(tmp_path) + "/") for d in result.diagnostics] == [
        "consts.txt:2:1: error[E006]: expected `type:c1,c2,...`",
        "preds.txt:1:1: error[E006]: expected `name:arity:type1,type2`",
    ]


def test_missing_files_are_reported(tmp_path: Path) -> None:
    result = import_nudge(tmp_path, MEETINGROOM)
    assert result.text is None
    assert (
        "missing consts.txt, preds.txt, neural_preds.txt, clauses.txt"
        in result.diagnostics[0].message
    )


def test_unmappable_action_head_is_reported(tmp_path: Path) -> None:
    (tmp_path / "consts.txt").write_text("image:img")
    (tmp_path / "preds.txt").write_text("jump:1:image")
    (tmp_path / "neural_preds.txt").write_text("")
    (tmp_path / "clauses.txt").write_text("jump(X):-.")
    result = import_nudge(tmp_path, MEETINGROOM)
    assert result.diagnostics[0].message == "no action name is a substring of `jump`"
