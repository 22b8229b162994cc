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
RESERVED = frozenset(
    {"env", "type", "valuation", "action", "option", "over", "until", "within", "with", "not",
     "true", "false"}
)  # fmt: skip
_OPTION_HEAD = re.compile(r"^opt\d+(_|$)")
_WORD = re.compile(r"(?<![A-Za-z0-9_*])([a-z0-9_*]+)(?![A-Za-z0-9_*])")
_VARIABLE = re.compile(r"(?<![A-Za-z0-9_])([A-Z][A-Za-z0-9_]*)(?![A-Za-z0-9_])")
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
    notes: tuple[str, ...] = ()  # what the import renamed, grounded or could not map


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
    renamed = _reserved_renames(types, heads, valuations)
    notes = [
        f"renamed `{old}` to `{new}` (a reserved word of the rule language)"
        for old, new in renamed.items()
    ]
    rename = _renamer(renamed)
    types = {rename(t): [rename(c) for c in consts] for t, consts in types.items()}
    heads = [_renamed_signature(h, rename) for h in heads]
    clauses = reader.clauses("clauses.txt", heads, types, rename, notes)
    facts = []
    if (directory / "bk.txt").is_file():
        facts = reader.clauses("bk.txt", heads, types, rename, notes)
    name = environment.name if environment else environment_name
    options = [h for h in heads if _OPTION_HEAD.match(h.name)]
    if options and environment is None:
        reader.report_at_directory(
            f"option heads ({', '.join(h.name for h in options)}) need `--env`: an option "
            "chooses among the environment's actions, and without them it has none",
            "give the environment the rule set is for, e.g. `--env meetingroom`",
        )
        return ImportResult(None, tuple(reader.diagnostics), tuple(notes))
    if heads and environment is None and name is None:
        reader.report_at_directory(
            "the action heads need `--env`: NUDGE maps each head to the environment's action "
            "named inside it",
            "give the environment the rule set is for, e.g. `--env meetingroom`",
        )
    library = environment.valuation_module if environment else None
    lines = [f"% Imported from the NUDGE rule set {directory.name}/."]
    lines += [f"% import-nudge: {note}" for note in notes]
    lines.append("")
    if name:
        lines += [f":- env {name}.", ""]
    lines += [f":- type {name} = [{', '.join(consts)}]." for name, consts in types.items()]
    lines.append("")
    for valuation in valuations:
        new_name = rename(valuation.name)
        module = valuation_module or (library if new_name != valuation.name else None)
        function = f":{valuation.name}" if module and new_name != valuation.name else ""
        binding = f' = "{module}{function}"' if module else ""
        lines.append(f":- valuation {_signature(_renamed_signature(valuation, rename))}{binding}.")
    notes += _unmapped_valuations(valuations, valuation_module, library, name)
    lines.append("")
    actions = environment.actions if environment else ()
    lines += [reader.head_declaration(head, actions) for head in heads]
    lines += ["", *clauses]
    if facts:
        lines += ["", "% Background facts (bk.txt).", *facts]
    text = format_text("\n".join(lines) + "\n")
    if text is None:  # a clause that is not valid syntax: keep the text for the checker
        text = "\n".join(lines) + "\n"
    return ImportResult(text, tuple(reader.diagnostics), tuple(notes))


def _reserved_renames(types, heads, valuations) -> dict[str, str]:
    """Reserved words used as names (NUDGE's `type` predicate and type), each given the
    same new name everywhere: the word and `_`, or more `_` if that is taken."""
    words = {*types, *(c for consts in types.values() for c in consts)}
    words |= {s.name for s in [*heads, *valuations]} | {
        t for s in [*heads, *valuations] for t in s.types
    }
    renames = {}
    for word in sorted(words & RESERVED):
        new = f"{word}_"
        while new in words:
            new += "_"
        renames[word] = new
    return renames


def _renamer(renames: dict[str, str]):
    def rename(text: str) -> str:
        if not renames:
            return text
        return _WORD.sub(lambda m: renames.get(m.group(1), m.group(1)), text)

    return rename


def _renamed_signature(signature: NudgeSignature, rename) -> NudgeSignature:
    return NudgeSignature(
        rename(signature.name), tuple(rename(t) for t in signature.types), signature.line
    )


def _unmapped_valuations(valuations, valuation_module, library, env_name) -> list[str]:
    """The valuations the environment's library has no function for (bound nowhere else)."""
    if valuation_module is not None or library is None:
        return []
    import importlib

    try:
        module = importlib.import_module(library)
    except ImportError:
        return [f"cannot import `{library}` to map the valuations onto it"]
    missing = [v.name for v in valuations if not callable(getattr(module, v.name, None))]
    return [
        f"`{name}` has no function in {env_name}'s valuation library; bind it with "
        f'`= "file.py"` or pass `--valuations MODULE`'
        for name in missing
    ]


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

    def report_at_directory(self, message: str, hint: str) -> None:
        source = SourceFile(str(self.directory / "preds.txt"), "")
        self.diagnostics.append(Diagnostic(source, source.span_at(0, 0), "E006", message, hint))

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
        self, name: str, heads: list[NudgeSignature], types: dict[str, list[str]], rename, notes
    ) -> list[str]:
        _, lines = self.lines(name)
        head_types = {head.name: head.types for head in heads}
        return [_convert_clause(rename(line), head_types, types, notes) for _, line in lines]

    def head_declaration(self, head: NudgeSignature, actions: tuple[str, ...]) -> str:
        signature = _signature(head)
        if _OPTION_HEAD.match(head.name):
            return f":- option {signature} over [{', '.join(actions)}]."
        action = _action_for(head.name, actions)
        if action is None and not actions:  # no env: reported once, for the whole rule set
            return f":- action {signature} = {head.name.split('_')[0]}."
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
    line: str, head_types: dict[str, tuple[str, ...]], types: dict[str, list[str]], notes: list
) -> str:
    """One NUDGE clause as rule-file text. A head variable the body never binds is made
    ground where its type has one constant, as NSFR grounds it (`up_air(X):-oxygen_low(B).`
    becomes `up_air(img) :- oxygen_low(B).`); `h(X):-.` becomes a fact."""
    head, separator, body = line.partition(":-")
    body = body.strip().removesuffix(".").strip() if separator else ""
    if not separator:
        head = head.strip().removesuffix(".")
    match = re.match(r"^([a-z0-9_]+)\((.*)\)$", head.strip())
    if match is None or match.group(1) not in head_types:
        return f"{head.strip()} :- {body}." if body else f"{head.strip()}."
    predicate = match.group(1)
    arguments = [a.strip() for a in match.group(2).split(",")]
    bound = set(_VARIABLE.findall(body))
    grounded = []
    for argument, type_name in zip(arguments, head_types[predicate], strict=False):
        free = _VARIABLE.fullmatch(argument) is not None and argument not in bound
        constants = types.get(type_name, [])
        if free and len(constants) == 1:
            if body:
                notes.append(
                    f"grounded `{argument}` to `{constants[0]}` in `{line}`: no body literal "
                    f"binds it and `{type_name}` has one constant"
                )
            argument = constants[0]
        elif free and body:
            notes.append(
                f"could not ground `{argument}` in `{line}`: `{type_name}` has "
                f"{len(constants)} constants (E104 follows)"
            )
        grounded.append(argument)
    new_head = f"{predicate}({', '.join(grounded)})"
    return f"{new_head} :- {body}." if body else f"{new_head}."
