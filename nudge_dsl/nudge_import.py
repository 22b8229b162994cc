"""Converting a NUDGE five-file rule set into one `.pl` file.

NUDGE splits a rule set into `consts.txt`, `preds.txt`, `neural_preds.txt`,
`clauses.txt` and `bk.txt`. The conversion keeps every clause as written, so the
checks can then report what NUDGE hid (type-dead clauses, digit tokens, ...).
Blank lines and a last line without a newline are read correctly, unlike NUDGE.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

from .diagnostics import Diagnostic
from .environments import EnvironmentInfo
from .formatter import format_text
from .source import SourceFile

RULE_SET_FILES = ("consts.txt", "preds.txt", "neural_preds.txt", "clauses.txt", "bk.txt")
_OPTION_HEAD = re.compile(r"^opt\d+_")
_SIGNATURE_LINE = re.compile(r"^([a-z0-9_]+):(\d+):([a-z0-9_]*(?:,[a-z0-9_]+)*)$")
_CONSTS_LINE = re.compile(r"^([a-z0-9_]+):([a-z0-9*_]+(?:,[a-z0-9*_]+)*)$")
_IDENTIFIER = re.compile(r"^[a-z0-9][A-Za-z0-9_]*$")


@dataclass(frozen=True)
class NudgeSignature:
    name: str
    types: tuple[str, ...]
    line: int


@dataclass(frozen=True)
class ImportResult:
    text: str | None
    diagnostics: tuple[Diagnostic, ...]


def import_nudge(
    directory: Path,
    environment: EnvironmentInfo | None = None,
    environment_name: str | None = None,
    valuation_module: str | None = None,
) -> ImportResult:
    """Read the rule set in `directory` and write it as one rule file's text."""
    reader = _RuleSetReader(directory)
    missing = [name for name in RULE_SET_FILES[:4] if not (directory / name).is_file()]
    if missing:
        source = SourceFile(str(directory), "")
        message = f"not a NUDGE rule set: missing {', '.join(missing)}"
        hint = "a rule set holds consts.txt, preds.txt, neural_preds.txt and clauses.txt"
        diagnostic = Diagnostic(source, source.span_at(0, 0), "E006", message, hint)
        return ImportResult(None, (diagnostic,))
    types = reader.constants()
    heads = reader.signatures("preds.txt")
    valuations = reader.signatures("neural_preds.txt")
    clauses = reader.clauses("clauses.txt", heads, types)
    facts = reader.clauses("bk.txt", heads, types) if (directory / "bk.txt").is_file() else []
    name = environment.name if environment else environment_name
    lines = [f"% Imported from the NUDGE rule set {directory.name}/.", ""]
    if name:
        lines += [f":- env {name}.", ""]
    lines += [f":- type {name} = [{', '.join(consts)}]." for name, consts in types.items()]
    lines.append("")
    binding = f' = "{valuation_module}"' if valuation_module else ""
    lines += [f":- valuation {_signature(v)}{binding}." for v in valuations]
    lines.append("")
    actions = environment.actions if environment else ()
    lines += [reader.head_declaration(head, actions) for head in heads]
    lines += ["", *clauses]
    if facts:
        lines += ["", "% Background facts (bk.txt).", *facts]
    text = format_text("\n".join(lines) + "\n")
    if text is None:  # a clause that is not valid syntax: keep the text for the checker
        text = "\n".join(lines) + "\n"
    return ImportResult(text, tuple(reader.diagnostics))


def _signature(signature: NudgeSignature) -> str:
    if not signature.types:
        return signature.name
    return f"{signature.name}({', '.join(signature.types)})"


class _RuleSetReader:
    def __init__(self, directory: Path) -> None:
        self.directory = directory
        self.diagnostics: list[Diagnostic] = []

    def lines(self, name: str) -> tuple[SourceFile, list[tuple[int, str]]]:
        source = SourceFile.read(self.directory / name)
        numbered = [
            (number, line.strip())
            for number, line in enumerate(source.text.split("\n"), start=1)
            if line.strip()
        ]
        return source, numbered

    def report(self, source: SourceFile, line: int, message: str, hint: str) -> None:
        offset = sum(len(text) + 1 for text in source.text.split("\n")[: line - 1])
        length = len(source.line_text(line))
        self.diagnostics.append(
            Diagnostic(source, source.span_at(offset, max(length, 1)), "E006", message, hint)
        )

    def constants(self) -> dict[str, list[str]]:
        source, lines = self.lines("consts.txt")
        types: dict[str, list[str]] = {}
        for number, line in lines:
            match = _CONSTS_LINE.match(line)
            if match is None:
                self.report(source, number, "expected `type:c1,c2,...`", "e.g. `oenemy:obj6,obj7`")
                continue
            constants = match.group(2).split(",")
            for constant in constants:
                if not _IDENTIFIER.match(constant):
                    self.report(
                        source,
                        number,
                        f"constant `{constant}` is not a valid identifier",
                        "constants are lowercase letters, digits and `_`; rename it",
                    )
            types[match.group(1)] = [c for c in constants if _IDENTIFIER.match(c)]
        return types

    def signatures(self, name: str) -> list[NudgeSignature]:
        source, lines = self.lines(name)
        found = []
        for number, line in lines:
            match = _SIGNATURE_LINE.match(line)
            types = tuple(t for t in match.group(3).split(",") if t) if match else ()
            if match is None or int(match.group(2)) != len(types):
                self.report(
                    source,
                    number,
                    "expected `name:arity:type1,type2`",
                    "the arity must equal the number of types, e.g. `close:2:oplayer,oenemy`",
                )
                continue
            found.append(NudgeSignature(match.group(1), types, number))
        return found

    def clauses(
        self, name: str, heads: list[NudgeSignature], types: dict[str, list[str]]
    ) -> list[str]:
        _, lines = self.lines(name)
        head_types = {head.name: head.types for head in heads}
        return [_convert_clause(line, head_types, types) for _, line in lines]

    def head_declaration(self, head: NudgeSignature, actions: tuple[str, ...]) -> str:
        signature = _signature(head)
        if _OPTION_HEAD.match(head.name):
            return f":- option {signature} over [{', '.join(actions)}]."
        action = _action_for(head.name, actions)
        if action is None:
            source, _ = self.lines("preds.txt")
            known = ", ".join(actions) if actions else "unknown without `--env`"
            self.report(
                source,
                head.line,
                f"no action name is a substring of `{head.name}`",
                f"rename the predicate after one of the actions ({known})",
            )
            action = head.name.split("_")[0]
        return f":- action {signature} = {action}."


def _action_for(head: str, actions: tuple[str, ...]) -> str | None:
    """NUDGE's rule: the action whose name occurs in the head; the earliest, longest wins."""
    matches = [(head.find(action), -len(action), action) for action in actions if action in head]
    return min(matches)[2] if matches else None


def _convert_clause(
    line: str, head_types: dict[str, tuple[str, ...]], types: dict[str, list[str]]
) -> str:
    """One NUDGE clause as rule-file text; `h(X):-.` becomes a fact with X made ground."""
    if not line.endswith(":-."):
        return line
    head = line[: -len(":-.")]
    match = re.match(r"^([a-z0-9_]+)\((.*)\)$", head)
    if match is None or match.group(1) not in head_types:
        return head + "."
    arguments = [a.strip() for a in match.group(2).split(",")]
    grounded = [
        types[type_name][0]
        if argument[:1].isupper() and len(types.get(type_name, [])) == 1
        else argument
        for argument, type_name in zip(arguments, head_types[match.group(1)], strict=False)
    ]
    return f"{match.group(1)}({', '.join(grounded)})."
