"""Source files and the spans that locate every syntax node in them."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path


@dataclass(frozen=True, order=True)
class Span:
    """A half-open region of a source file; lines and columns count from 1."""

    start_offset: int
    end_offset: int
    line: int
    column: int
    end_line: int
    end_column: int

    def to(self, other: Span) -> Span:
        """The span from the start of this one to the end of `other`."""
        return Span(
            self.start_offset,
            other.end_offset,
            self.line,
            self.column,
            other.end_line,
            other.end_column,
        )

    def after(self) -> Span:
        """The empty span just past the end of this one (where a missing token belongs)."""
        return Span(
            self.end_offset,
            self.end_offset,
            self.end_line,
            self.end_column,
            self.end_line,
            self.end_column,
        )


@dataclass(frozen=True)
class SourceFile:
    """The text of a rule file and the name diagnostics call it by."""

    name: str
    text: str

    @classmethod
    def read(cls, path: str | Path) -> SourceFile:
        path = Path(path)
        return cls(str(path), path.read_text(encoding="utf-8", errors="replace"))

    @property
    def directory(self) -> Path:
        return Path(self.name).resolve().parent

    def line_text(self, line: int) -> str:
        lines = self.text.splitlines()
        return lines[line - 1] if 1 <= line <= len(lines) else ""

    def span_at(self, offset: int, length: int = 1) -> Span:
        """The span of `length` characters starting at `offset` (clamped to the text)."""
        offset = max(0, min(offset, len(self.text)))
        end = max(offset, min(offset + length, len(self.text)))
        line, column = self._position(offset)
        end_line, end_column = self._position(end)
        return Span(offset, end, line, column, end_line, end_column)

    def _position(self, offset: int) -> tuple[int, int]:
        line = self.text.count("\n", 0, offset) + 1
        column = offset - (self.text.rfind("\n", 0, offset) + 1) + 1
        return line, column
