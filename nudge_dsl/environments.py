"""What the checker knows of an environment: its actions, keywords and valuation library.

Environments register an `EnvironmentInfo` under the `nudge_dsl.environments` entry-point
group, so the checker finds them by the name a rule file gives without importing them.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from importlib import metadata

ENTRY_POINT_GROUP = "nudge_dsl.environments"


@dataclass(frozen=True)
class KeywordSpec:
    """One constructor keyword an environment accepts, and the Python type of its value."""

    name: str
    kind: type | tuple[type, ...]
    description: str = ""


@dataclass(frozen=True)
class EnvironmentInfo:
    name: str
    actions: tuple[str, ...]
    valuation_module: str | None = None
    keywords: tuple[KeywordSpec, ...] = ()

    def keyword(self, name: str) -> KeywordSpec | None:
        return next((spec for spec in self.keywords if spec.name == name), None)


@dataclass(frozen=True)
class EnvironmentLookup:
    """The outcome of looking an environment up: its info, or why there is none."""

    info: EnvironmentInfo | None
    problem: str | None = None


EnvironmentResolver = Callable[[str], EnvironmentLookup]


def known_environments() -> list[str]:
    return sorted(entry.name for entry in metadata.entry_points(group=ENTRY_POINT_GROUP))


def find_environment(name: str) -> EnvironmentLookup:
    """Load the `EnvironmentInfo` registered under `name`."""
    entries = [e for e in metadata.entry_points(group=ENTRY_POINT_GROUP) if e.name == name]
    if not entries:
        return EnvironmentLookup(None, None)
    try:
        info = entries[0].load()
    except Exception as error:  # a broken plugin must not crash the checker
        return EnvironmentLookup(None, f"loading it raised {type(error).__name__}: {error}")
    if not isinstance(info, EnvironmentInfo):
        return EnvironmentLookup(None, f"`{entries[0].value}` is not an EnvironmentInfo")
    return EnvironmentLookup(info)
