"""Beam search for rules, guided by a teacher: `nudge search`.

For each head the search starts from its most general rule (empty body) and refines it
one body literal at a time (`refinement`). Each depth scores the children of every head's
beam in one compiled program over the teacher's states (`scoring`), drops the children
whose new literal changes nothing on the states (always true there) or that never fire,
keeps the B best per head, and goes on to depth D. Of all the rules found that bind
their head, each head keeps up to K, chosen one at a time for what they add to those
chosen before (`_best`), and the result is written as a rule file. With `keep`, the
search file's own rules of the searched heads are written too, before the found ones; the
search runs as if they were not there, and leaves out a found rule whose truth equals one
of them on every state.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path

import torch

from nudge_dsl import ast
from nudge_dsl.checks import check_source
from nudge_dsl.compiler import TypedProgram, lower
from nudge_dsl.errors import UserError
from nudge_dsl.formatter import format_text
from nudge_dsl.source import SourceFile

from .refinement import (
    Clause,
    Literal,
    Vocabulary,
    as_written,
    canonical,
    complete,
    head_clause,
    is_variable,
    refine,
)
from .scoring import CandidateScorer, SearchError, scores
from .teacher import TeacherStates

UNCHANGED = 1e-9  # a child whose truth moves less than this on every state adds nothing
IMPROVES = 1e-4  # a rule written beside others must raise their score by more than this


class SearchInputError(UserError, ValueError):
    """The search file and the teacher do not fit together; the message says how."""


@dataclass(frozen=True)
class SearchSettings:
    beam: int = 5
    depth: int = 3
    top: int = 3
    negation: bool = False
    keep: bool = False  # write the search file's own rules of the searched heads too


@dataclass(frozen=True)
class Head:
    name: str
    arg_types: tuple[str, ...]
    choice: str  # the teacher's choice the head's mass goes to
    column: int  # that choice's index among the teacher's


@dataclass(frozen=True)
class FoundRule:
    clause: Clause
    depth: int
    score: float
    precision: float
    coverage: float
    support: float


@dataclass(frozen=True)
class HeadResult:
    head: Head
    teacher_share: float  # the teacher's mean probability of the head's choice
    rules: tuple[FoundRule, ...]
    together: float = 0.0  # the score of the rules together: the truth of any of them


@dataclass(frozen=True)
class DepthProgress:
    depth: int
    candidates: int
    seconds: float


@dataclass(frozen=True)
class SearchResult:
    heads: tuple[HeadResult, ...]
    candidates: int  # scored in all
    seconds: float
    depths: tuple[DepthProgress, ...] = field(default=())
    given: int = 0  # the search file's own rules of the searched heads
    kept: bool = False  # written too, above the found ones (`keep`)

    @property
    def rule_count(self) -> int:
        return sum(len(h.rules) for h in self.heads)


@dataclass(frozen=True)
class SearchFile:
    """A search file, checked: its heads, its vocabulary, and its text without the heads'
    own rules (the background every candidate is compiled with)."""

    program: TypedProgram
    heads: tuple[Head, ...]
    vocabulary: Vocabulary
    background: str
    valuations: Mapping | None = None
    given: Mapping[str, tuple[tuple[Literal, ...], ...]] = field(default_factory=dict)
    with_given: str = ""  # the background with the searched heads' own rules in place


def read_search_file(
    path: Path, teacher: TeacherStates, negation: bool, valuations: Mapping | None = None
) -> SearchFile:
    """`valuations` supplies functions by name in place of the file's bindings (tests)."""
    source = SourceFile.read(path)
    result = check_source(source, valuations=valuations, lints=False)
    program = lower(result)  # CompileError, with the file's diagnostics, on errors
    heads = _heads(path, result.program, program, teacher)
    searched = {h.name for h in heads}
    vocabulary = Vocabulary(
        dict(program.types),
        {
            p.name: p.arg_types
            for p in program.predicates.values()
            if p.kind in ("valuation", "derived") and p.name not in searched
        },
        negation,
    )
    if not vocabulary.predicates:
        raise SearchInputError(f"{path}: no valuation or derived predicate for a rule body")
    background = _without_rules_of(source, result.program, searched)
    given = {
        h: tuple(_body(r) for r in result.program.rules if r.head.predicate == h) for h in searched
    }
    with_given = _without_rules_of(source, result.program, set())
    return SearchFile(program, heads, vocabulary, background, valuations, given, with_given)


def _body(rule: ast.Rule) -> tuple[Literal, ...]:
    return tuple(
        Literal(lit.atom.predicate, tuple(a.name for a in lit.atom.args), lit.negated)
        for lit in rule.body
    )


def _heads(path: Path, parsed: ast.Program, program: TypedProgram, teacher: TeacherStates):
    options = parsed.of_kind(ast.OptionDecl)
    if options:
        pairs = [(o.signature.name, o.signature.name) for o in options]
        kind = "option"
    else:
        pairs = [(a.signature.name, a.action.value) for a in parsed.of_kind(ast.ActionDecl)]
        kind = "action"
    if not pairs:
        raise SearchInputError(f"{path}: declares no action or option heads to search rules for")
    heads = []
    for name, choice in pairs:
        if choice not in teacher.choices:
            raise SearchInputError(
                f"{path}: {kind} head `{name}` goes to `{choice}`, which the teacher "
                f"({teacher.run}) never chooses; its choices are {', '.join(teacher.choices)}. "
                f"Use a teacher over the same {'options' if kind == 'option' else 'actions'}"
            )
        arg_types = program.predicates[name].arg_types
        heads.append(Head(name, arg_types, choice, teacher.choices.index(choice)))
    return tuple(heads)


def _without_rules_of(source: SourceFile, parsed: ast.Program, heads: set[str]) -> str:
    """The file's text less the rules of `heads` and the comment lines just above them,
    and less its opening comments, which describe the search file, not what it finds."""
    text = source.text
    first = parsed.clauses[0].span.start_offset if parsed.clauses else len(text)
    cuts = [(0, first)]
    comment_lines = {c.span.line: c for c in parsed.comments if c.span.line == c.span.end_line}
    for rule in parsed.rules:
        if rule.head.predicate not in heads:
            continue
        start, line = rule.span.start_offset, rule.span.line - 1
        while line in comment_lines:
            start, line = comment_lines[line].span.start_offset, line - 1
        cuts.append((start, rule.span.end_offset))
    for start, end in sorted(cuts, reverse=True):
        text = text[:start] + text[end:]
    return text


def search(
    file: SearchFile,
    teacher: TeacherStates,
    settings: SearchSettings,
    on_depth: Callable[[DepthProgress], None] | None = None,
) -> SearchResult:
    started = time.perf_counter()
    types = file.vocabulary.types
    head_types = {h.name: h.arg_types for h in file.heads}
    name = str(file.program.source.name)
    scorer = CandidateScorer(file.background, name, teacher.observations, file.valuations)
    wanted = {h.name: teacher.chose(h.column) for h in file.heads}
    everywhere = torch.ones(len(teacher.observations), dtype=torch.float64)
    beams = {h.name: [(head_clause(h.name, h.arg_types), everywhere)] for h in file.heads}
    seen = {h.name: {canonical(beams[h.name][0][0])} for h in file.heads}
    pool: dict[str, list[tuple[FoundRule, torch.Tensor]]] = {h.name: [] for h in file.heads}
    progress, scored = [], 0
    for depth in range(1, settings.depth + 1):
        children, parents = [], []
        for head in file.heads:
            for clause, truth in beams[head.name]:
                for child in refine(clause, head.arg_types, file.vocabulary):
                    key = canonical(child)
                    if key not in seen[head.name]:
                        seen[head.name].add(key)
                        children.append(child)
                        parents.append(truth)
        single = [_single_constants(c, head_types[c.head], file.vocabulary) for c in children]
        truth = scorer.truth([c.body for c in children], single)
        scored += len(children)
        beams = {h.name: [] for h in file.heads}
        ranked = {h.name: [] for h in file.heads}
        if children:
            parent = torch.stack(parents)
            useful = ((truth - parent).abs().amax(dim=1) > UNCHANGED) & (truth.amax(dim=1) > 0)
            teacher_side = torch.stack([wanted[c.head] for c in children])
            measured = scores(truth, teacher_side)
            for k, child in enumerate(children):
                if not useful[k]:
                    continue
                found = FoundRule(
                    as_written(child, head_types[child.head], types),
                    depth,
                    float(measured.score[k]),
                    float(measured.precision[k]),
                    float(measured.coverage[k]),
                    float(measured.support[k]),
                )
                ranked[child.head].append((found, truth[k], child))
        for name, entries in ranked.items():
            entries.sort(key=lambda entry: -entry[0].score)  # stable: enumeration order on ties
            beams[name] = [(child, row) for _, row, child in entries[: settings.beam]]
            pool[name] += [
                (found, row)
                for found, row, child in entries
                if complete(child, head_types[name], types)
            ]
        step = DepthProgress(depth, len(children), time.perf_counter() - started)
        progress.append(step)
        if on_depth is not None:
            on_depth(step)
        if not any(beams.values()):
            break
    given = _given_truths(file, scorer) if settings.keep else {h.name: [] for h in file.heads}
    results = []
    for h in file.heads:
        ordered = sorted(pool[h.name], key=lambda e: (-e[0].score, e[0].depth))
        rules, together = _best(ordered, wanted[h.name], settings.top)
        truth = {id(found): row for found, row in ordered}
        new = tuple(r for r in rules if all(_differ(truth[id(r)], g) for g in given[h.name]))
        results.append(HeadResult(h, float(wanted[h.name].mean()), new, together))
    results = tuple(results)
    count = sum(len(file.given[h.name]) for h in file.heads)
    elapsed = time.perf_counter() - started
    return SearchResult(results, scored, elapsed, tuple(progress), count, settings.keep)


def _given_truths(file: SearchFile, scorer: CandidateScorer) -> dict[str, list[torch.Tensor]]:
    """Each head's given rules' truths on the states (a fact holds everywhere)."""
    bodies = [body for h in file.heads for body in file.given[h.name] if body]
    rows = iter(scorer.truth(bodies, [{}] * len(bodies)))
    everywhere = torch.ones(len(scorer.observations), dtype=torch.float64)
    return {
        h.name: [next(rows) if body else everywhere for body in file.given[h.name]]
        for h in file.heads
    }


def _differ(truth: torch.Tensor, given: torch.Tensor) -> bool:
    return bool((truth - given).abs().amax() > UNCHANGED)


def _single_constants(clause: Clause, head_types, vocabulary: Vocabulary) -> dict[str, str]:
    variables = clause.variables(head_types, vocabulary.predicates)
    return {
        name: vocabulary.types[t][0]
        for name, t in variables.items()
        if is_variable(name) and len(vocabulary.types[t]) == 1
    }


def _best(
    entries: list[tuple[FoundRule, torch.Tensor]], wanted: torch.Tensor, top: int
) -> tuple[tuple[FoundRule, ...], float]:
    """Up to `top` rules chosen one at a time, each the one that most raises the score of
    the head's rules together (the truth of any of them), and the score they reach. A rule
    that adds nothing to those before it is never written, so the K rules complement
    each other rather than repeat the best one's states."""
    if not entries:
        return (), 0.0
    truths = torch.stack([row for _, row in entries])
    together = torch.zeros_like(wanted)
    kept, reached = [], 0.0
    for _ in range(top):
        union = torch.maximum(truths, together)
        gains = scores(union, wanted.expand_as(union)).score
        best = int(gains.argmax())  # the first of equals: candidates are in score order
        if float(gains[best]) <= reached + IMPROVES:
            break
        kept.append(entries[best][0])
        together, reached = union[best], float(gains[best])
    return tuple(kept), reached


def write_rule_file(
    file: SearchFile, result: SearchResult, teacher: TeacherStates, settings: SearchSettings
) -> str:
    """The searched program: a header, the search file less its opening comments and
    (unless they are kept) its heads' rules, then the found rules."""
    count = len(teacher.observations)
    negation = ", with negation" if settings.negation else ""
    lines = [
        "% Found by `nudge search` from the teacher run",
        f"%   {teacher.run}",
        f"% on {count:,} of its states (seed {teacher.seed}), beam {settings.beam}, depth "
        f"{settings.depth}, top {settings.top} per head{negation}.",
        "% Each rule's score is its soft F1 against the teacher's choice of its head.",
    ]
    keeping = settings.keep and result.given > 0
    if keeping:
        lines.append("% The search file's own rules of these heads are kept, above the found ones.")
    header = len(lines)
    together = "the search's rules, with any equal to a kept one," if keeping else "these rules"
    for head in result.heads:
        lines.append("")
        lines.append(
            f"% {head.head.name} ({head.head.choice}): the teacher's choice on "
            f"{head.teacher_share:.1%} of the states; {together} together score "
            f"{head.together:.3f}"
        )
        if not head.rules:
            beside = " beside the kept ones" if keeping and file.given[head.head.name] else ""
            lines.append(f"% no rule found{beside} that fires and binds the head")
        for found in head.rules:
            lines.append(
                f"% score {found.score:.3f}, precision {found.precision:.3f}, "
                f"coverage {found.coverage:.3f}, fires on {found.support:.1%}"
            )
            lines.append(found.clause.text())
    background = file.with_given if keeping else file.background
    text = "\n".join(lines[:header]) + "\n\n" + background.rstrip("\n") + "\n"
    text += "\n".join(lines[header:]) + "\n"
    formatted = format_text(text)
    if formatted is None:
        raise SearchError("the searched program does not parse; please report this")
    return formatted
