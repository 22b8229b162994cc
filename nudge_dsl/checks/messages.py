"""Every diagnostic the checker makes, declared once with its code (as pyflakes declares
its messages): the wording is a format string of named fields, and a diagnostic is made
by filling exactly those fields, which is checked when it is made."""

from __future__ import annotations

import string
from dataclasses import dataclass, field

from nudge_dsl.diagnostics import CODES


@dataclass(frozen=True)
class Message:
    code: str
    text: str  # str.format fields by name: `undefined predicate `{indicator}``
    hint: str = ""  # the same; a hint that formats to "" is no hint
    fields: frozenset[str] = field(init=False, compare=False)

    def __post_init__(self) -> None:
        if self.code not in CODES:
            raise ValueError(f"message `{self.text}` has the unknown code {self.code}")
        named = {
            name for template in (self.text, self.hint)
            for _, name, _, _ in string.Formatter().parse(template) if name is not None
        }  # fmt: skip
        if "" in named or any(not name.isidentifier() for name in named):
            raise ValueError(f"{self.code} `{self.text}`: name every field, e.g. `{{name}}`")
        object.__setattr__(self, "fields", frozenset(named))

    def format(self, values: dict[str, object]) -> tuple[str, str | None]:
        """The message and its hint (None when empty); TypeError unless `values` fills
        exactly this message's fields. A field given None reads as nothing."""
        missing, extra = self.fields - values.keys(), values.keys() - self.fields
        if missing or extra:
            raise TypeError(
                f"{self.code} `{self.text}`: missing {sorted(missing)}, unexpected {sorted(extra)}"
            )
        filled = {name: "" if value is None else value for name, value in values.items()}
        return self.text.format(**filled), self.hint.format(**filled) or None


# --- the environment and keywords ---------------------------------------------------------

SECOND_ENV = Message("E106", "a second `env` declaration", "it is declared on line {line}")
ENV_NOT_MADE = Message("E111", "environment `{name}`: {problem}")
UNKNOWN_ENV = Message("E111", "unknown environment `{name}`{problem}", "{suggestion}")
NO_ENV_TO_TRAIN = Message(  # made by training, which needs what checking does not
    "E111",
    "the rule file declares no environment to train in",
    "declare one at the top, e.g. `:- env meetingroom with n_floors = 4.`",
)
ACTIONS_KEYWORD = Message("E116", "{problem}")
KEYWORD_CHOICE = Message("E116", "`{keyword}` is one of {allowed}", "{description}")
KEYWORD_TWICE = Message("E116", "keyword `{keyword}` given twice")
UNKNOWN_ENV_KEYWORD = Message("E116", "`{env}` has no keyword `{keyword}`", "{suggestion}")
KEYWORD_KIND = Message("E116", "`{keyword}` expects {kind}, got {value}", "{description}")

# --- types and declarations ---------------------------------------------------------------

TYPE_TWICE = Message(
    "E106", "type `{name}` is declared twice", "first declared on line {line}; merge the two lists"
)
EMPTY_TYPE = Message(
    "E119", "type `{name}` has no constants", "list its objects: `:- type enemy = [e1, e2].`"
)
CONSTANT_TWICE = Message(
    "E106",
    "constant `{name}` already belongs to type `{owner}`",
    "a constant belongs to exactly one type",
)
CONSTANT_LIKE_VARIABLE = Message(
    "W205",
    "constant `{name}` looks like a variable",
    "variables start with an uppercase letter (`{lookalike}`); rename the constant "
    "if a constant is meant",
)
PREDICATE_TWICE = Message(
    "E106",
    "`{name}` is already declared as {kind} on line {line}",
    "each predicate is declared once",
)
UNKNOWN_TYPE = Message("E112", "unknown type `{name}`", "{suggestion}")
ACTION_WITHOUT_ENV = Message(
    "E111",
    "action `{action}` needs an environment, and none is declared",
    "declare one first: `:- env meetingroom.`",
)
UNKNOWN_ACTION = Message("E110", "`{env}` has no action `{action}`", "{suggestion}")

# --- options -------------------------------------------------------------------------------

CHOICE_TWICE = Message("E113", "`{choice}` is listed twice")
CHOICE_IS_ACTION_HEAD = Message(
    "E113",
    "`{choice}` is an action head; options choose over env actions or other options",
    "name the env action `{action}`",
)
CHOICE_WITHOUT_ENV = Message(
    "E111",
    "`{choice}` is not an option, and without an environment it cannot be an action",
    "declare one first: `:- env meetingroom.`",
)
UNKNOWN_CHOICE = Message(
    "E113", "`{choice}` is neither an option nor an action of `{env}`", "{suggestion}"
)
MISSING_CHECKPOINT = Message(
    "W208",
    "`{option}`'s checkpoint {checkpoint} does not exist",
    "pretrain it: `nudge pretrain {rule_file} --option {option}`, "
    "or fix the path (it is read relative to this file, as {path})",
)
UNKNOWN_OPTION_KEYWORD = Message("E116", "options have no keyword `{keyword}`", "{suggestion}")
OPTION_KEYWORD_VALUE = Message("E116", "{problem}", "{hint}")
REWARD_WITHOUT_GOAL = Message(
    "E116",
    "`{keyword}` shapes the reward for reaching the option's goal, but `{option}` has none",
    "declare a goal after the choices: `over [...] until done(agent)`",
)
OPTION_CYCLE = Message(
    "E117",
    "options choose over each other in a cycle: {chain}",
    "an option may choose only over lower-level options and actions",
)
TIMEOUT_RANGE = Message(
    "E122",
    "option `{option}` times out after {timeout} steps",
    "a time-out counts steps the option runs: write `within N` with N from 1 to {most:,}",
)
GOAL_READS_CHOICE = Message(
    "E121",
    "the goal of `{option}` reads the {kind} head `{head}`{through}, which is a choice of "
    "the meta policy, not a fact of the state",
    "name a valuation or a derived predicate that says the sub-task is done",
)
UNSAFE_GOAL_VARIABLE = Message(
    "E104",
    "variable `{variable}` in `not {predicate}` of the goal of `{option}` is not bound by a "
    "positive goal atom",
    "a goal's variables mean 'some value'; bind each one in a positive literal of the goal, "
    "or write a constant",
)
GOAL_NEVER_HOLDS = Message(
    "W207",
    "the goal of `{option}` can never hold, so the option runs until it times out or the "
    "episode ends",
    "a goal that asks for a literal and its negation, or reads a predicate no live rule "
    "derives, is always false",
)
GOAL_ALWAYS_HOLDS = Message(
    "W206",
    "the goal of `{option}` holds wherever a rule chooses the option, so it ends after one step",
    "name the state the option should bring about, not the one it starts in",
)

# --- valuations ---------------------------------------------------------------------------

UNREADABLE_CONSTANT = Message(
    "E105",
    "valuation `{valuation}` cannot read a constant: {problem}",
    "rename the constant in its type's list",
)
VALUATION_NOT_FOUND = Message("E108", "valuation `{valuation}`: {problem}", "{hint}")
VALUATION_ARITY = Message(
    "E109",
    "`{function}` {problem}, but `{valuation}` passes {passed}: the observation batch and "
    "{arguments}",
    "a valuation function takes the observation batch, then one argument per predicate "
    "argument: `def {name}(obs{parameters})`",
)
NO_VALUATION_LIBRARY = Message(
    "E108",
    "`{env}` has no valuation library to find `{valuation}` in",
    'bind it: `= "package.module:function"` or `= "file.py"` next to the rule file',
)
VALUATION_UNBOUND = Message(
    "E108",
    "valuation `{valuation}` names no function and no environment",
    'bind it: `= "package.module:function"` or `= "file.py"` next to the rule file',
)

# --- rules --------------------------------------------------------------------------------

UNINFERRED_TYPE = Message(
    "E120",
    "the type of argument {position} of `{predicate}` cannot be inferred",
    "bind the argument in a rule body through a declared predicate, or write a constant",
)
WEIGHT_RANGE = Message(
    "E114",
    "rule weight {weight:g} is outside [0, 1]",
    "weights are probabilities; the learned-rule printer writes them the same way",
)
DERIVES_VALUATION = Message(
    "E115",
    "`{predicate}` is a valuation predicate; rules cannot derive it",
    "rename the head, or remove the `valuation` declaration to make it derived",
)
RULE_FOR_NEURAL_CHOICE = Message(
    "E118",
    "option `{option}` is chosen by the neural option `{parent}`, so this rule has no effect",
    "remove the rule, or remove `{option}` from `{parent}`'s choices",
)
UNDEFINED_PREDICATE = Message("E101", "undefined predicate `{indicator}`", "{suggestion}")
ARITY = Message(
    "E102",
    "`{predicate}` takes {expected}, but {given} given",
    "`{indicator}` is {where} on line {line}",
)
VARIABLE_TYPES_CLASH = Message(
    "E103",
    "`{variable}` is {expected} as argument {position} of `{predicate}` but {seen} as "
    "argument {seen_position} of `{seen_predicate}`, so {outcome}",
    "no constant has both types; use separate variables or fix a declaration",
)
UNKNOWN_CONSTANT = Message("E105", "unknown constant `{constant}`", "{suggestion}")
CONSTANT_TYPE = Message(
    "E103",
    "`{constant}` is {actual}, but argument {position} of `{predicate}` is {expected}, "
    "so {outcome}",
    "{constants}",
)
UNSAFE_VARIABLE = Message(
    "E104", "variable `{variable}` in {where} is not bound by a positive body atom", "{hint}"
)
NEGATION_CYCLE = Message(
    "E107",
    "`{head}` depends on `not {body}`, which depends on `{head}`",
    "negation must not take part in a recursive cycle",
)

# --- lints --------------------------------------------------------------------------------

SINGLETON = Message(
    "W201",
    "variable `{variable}` occurs only once in the rule",
    "write `_` (or `_{variable}`) if any value will do",
)
DUPLICATE_RULE = Message(
    "W202", "this rule repeats the rule on line {line}", "remove one of the two"
)
UNUSED_TYPE = Message(
    "W203", "type `{name}` is never used", "remove it, or use it in a declaration"
)
UNUSED_VALUATION = Message(
    "W203",
    "valuation `{name}` is never used in a rule or goal",
    "remove the declaration, or use it in a rule body or an option's goal",
)
NEVER_CHOSEN = Message(
    "W204",
    "no rule derives the {kind} head `{name}`, so it is never chosen",
    "add a rule `{name}(...) :- ...`, or remove the declaration",
)
