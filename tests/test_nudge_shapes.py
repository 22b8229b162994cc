"""Each shape of NUDGE rule set, in inputs of our own (tests/golden/nudge/): `import-nudge`
writes the golden file, and the result checks clean and compiles.

After a deliberate change: `NUDGE_BLESS=1 pytest tests/test_nudge_shapes.py`.
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest
import torch

from nudge_dsl.checks import check_source
from nudge_dsl.compiler import compile_program, lower
from nudge_dsl.environments import EnvironmentInfo, EnvironmentLookup, find_environment
from nudge_dsl.nudge_import import import_nudge
from nudge_dsl.source import SourceFile

GOLDEN = Path(__file__).resolve().parent / "golden" / "nudge"
ATARI = ("noop", "fire", "up", "right", "left", "down")
SHAPES = {  # rule set → the actions of the environment it is for (stand-ins but MeetingRoom)
    "getout_style": ("stay", "jump", "left", "right"),
    "freeway_style": ("noop", "up", "down"),
    "seaquest_style": ATARI,
    "kangaroo_style": ATARI,
    "threefish_style": ("up", "down", "idle"),
    "meetingroom_options": None,
}


def environment(shape: str) -> EnvironmentInfo:
    actions = SHAPES[shape]
    return (
        find_environment("meetingroom").info if actions is None else EnvironmentInfo(shape, actions)
    )


def anything(obs, *arguments):
    """A stand-in valuation: all K groundings false (each argument holds K indices)."""
    return torch.zeros(obs.shape[0], len(arguments[0]) if arguments else 1)


@pytest.mark.parametrize("shape", sorted(SHAPES))
def test_each_nudge_shape_imports_checks_and_compiles(shape: str) -> None:
    info = environment(shape)
    result = import_nudge(GOLDEN / shape, info)
    assert result.text is not None and result.diagnostics == ()
    golden = GOLDEN / f"{shape}.pl"
    if os.environ.get("NUDGE_BLESS"):
        golden.write_text(result.text, encoding="utf-8")
    assert result.text == golden.read_text(encoding="utf-8")
    stand_ins = None
    if SHAPES[shape] is not None:  # Atari-like envs are not installed: stand-in valuations
        valuations = [line.split()[2].split("(")[0] for line in result.text.splitlines()
                      if line.startswith(":- valuation")]  # fmt: skip
        stand_ins = dict.fromkeys(valuations, anything)
    checked = check_source(
        SourceFile(str(golden), result.text),
        environments=lambda name: EnvironmentLookup(info),
        valuations=stand_ins,
    )
    assert [d.headline for d in checked.diagnostics if d.is_error] == []
    program = compile_program(lower(checked))
    assert program(torch.zeros(2, 58)).shape[0] == 2


def test_reserved_words_are_renamed_everywhere_and_reported() -> None:
    result = import_nudge(GOLDEN / "getout_style", environment("getout_style"))
    assert ":- type type_ = [agent, key, door, enemy]." in result.text
    assert ":- valuation type_(object, type_)." in result.text
    assert "type(" not in result.text.replace("type_(", "")
    assert result.notes[0] == "renamed `type` to `type_` (a reserved word of the rule language)"


def test_unbound_head_variables_of_one_constant_types_are_ground() -> None:
    result = import_nudge(GOLDEN / "seaquest_style", environment("seaquest_style"))
    assert "up_air(img) :- oxygen_low(B)." in result.text
    assert "noop(img)." in result.text
    assert any(note.startswith("grounded `X` to `img` in `up_air(X)") for note in result.notes)


def test_option_heads_without_an_env_say_why_not() -> None:
    result = import_nudge(GOLDEN / "meetingroom_options")
    assert result.text is None
    (diagnostic,) = result.diagnostics
    assert (
        "option heads (opt0, opt1_to_elevator, opt2_to_entrance) need `--env`" in diagnostic.message
    )


def test_opt_heads_without_a_suffix_are_options() -> None:
    result = import_nudge(GOLDEN / "meetingroom_options", environment("meetingroom_options"))
    assert ":- option opt0(image) over [north, east, south, west, next, prev]." in result.text


def test_valuations_missing_from_the_library_are_reported(tmp_path: Path) -> None:
    for name in ("consts.txt", "preds.txt", "clauses.txt", "bk.txt"):
        (tmp_path / name).write_text((GOLDEN / "meetingroom_options" / name).read_text())
    (tmp_path / "neural_preds.txt").write_text(
        (GOLDEN / "meetingroom_options" / "neural_preds.txt").read_text() + "near_lift:1:image\n"
    )
    result = import_nudge(tmp_path, environment("meetingroom_options"))
    assert result.notes == (
        "`near_lift` has no function in meetingroom's valuation library; bind it with "
        '`= "file.py"` or pass `--valuations MODULE`',
    )


def rule_set(folder: Path, preds: str, clauses: str, consts="image:img\nplayer:obj1\n") -> Path:
    for name, text in {
        "consts.txt": consts,
        "preds.txt": preds,
        "neural_preds.txt": "on_target_floor:1:image\n",
        "clauses.txt": clauses,
        "bk.txt": "",
    }.items():
        (folder / name).write_text(text, encoding="utf-8")
    return folder


def test_a_repeated_head_variable_is_ground_only_where_its_positions_agree(tmp_path) -> None:
    folder = rule_set(
        tmp_path,
        "north_go:2:image,player\n",
        "north_go(X,X):-on_target_floor(img).\nnorth_go(X,Y):-on_target_floor(Y).\n",
    )
    result = import_nudge(folder, environment("meetingroom_options"))
    assert "north_go(X, X) :- on_target_floor(img)." in result.text  # E103 stays visible
    assert "north_go(img, Y) :- on_target_floor(Y)." in result.text


def test_a_head_of_the_wrong_arity_is_kept_for_the_checker(tmp_path) -> None:
    folder = rule_set(tmp_path, "north_go:1:image\n", "north_go(X,Y):-on_target_floor(Y).\n")
    result = import_nudge(folder, environment("meetingroom_options"))
    assert "north_go(X, Y) :- on_target_floor(Y)." in result.text


def test_reserved_words_used_only_in_clauses_are_renamed_too(tmp_path) -> None:
    folder = rule_set(
        tmp_path, "north_go:1:image\n", "north_go(X):-with(X).\nwith(X):-on_target_floor(X).\n"
    )
    result = import_nudge(folder, environment("meetingroom_options"))
    assert "with_(X) :- on_target_floor(X)." in result.text
    assert result.diagnostics == ()
