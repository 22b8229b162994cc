"""How diagnostics word counts, articles and lists."""

from __future__ import annotations

from collections.abc import Iterable


def counted(number: int, singular: str, plural: str | None = None) -> str:
    if plural is not None:
        return f"{number} {singular if number == 1 else plural}"
    return f"{number} {singular}{'' if number == 1 else 's'}"


def a_type(type_name: str) -> str:
    """The type name in backticks after its article: an `agent`, a `player`."""
    return f"an `{type_name}`" if type_name[0] in "aeiou" else f"a `{type_name}`"


def with_article(kind: str) -> str:
    return f"an {kind}" if kind[0] in "aeiou" else f"a {kind}"


def known_list(what: str, names: Iterable[str]) -> str | None:
    names = list(names)
    return f"the {what} are {', '.join(f'`{n}`' for n in names)}" if names else None
