"""Source files and the spans that locate every syntax node in them."""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path
from typing import NamedTuple


class Span(NamedTuple):
    """A half-open region of a source file; lines and columns count from 1.

    A named tuple, not a dataclass: the parser makes one per token, and tuples are cheap.
    """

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


BOM = "\ufeff"
_ESCAPED_BYTE = re.compile("[\udc80-\udcff]")  # how `surrogateescape` keeps a bad byte
_LINE_END = re.compile("\r\n|\r|\n")


@dataclass(frozen=True)
class SourceFile:
    """The text of a rule file and the name diagnostics call it by.

    The text has `\n` line endings whatever the file used (`newline` remembers which), and
    a UTF-8 byte-order mark is kept apart (`bom`), so that no diagnostic points at an
    invisible character and a rewrite gives both back. Bytes that are not UTF-8 read as
    U+FFFD and are listed in `undecodable` as (offset in the text, the byte).
    """

    name: str
    text: str
    bom: bool = False
    undecodable: tuple[tuple[int, int], ...] = ()
    newline: str = "\n"

    @classmethod
    def read(cls, path: str | Path) -> SourceFile:
        path = Path(path)
        return cls.decode(str(path), path.read_bytes())

    @classmethod
    def decode(cls, name: str, raw: bytes) -> SourceFile:
        bom = raw.startswith(BOM.encode("utf-8"))
        text = (raw[3:] if bom else raw).decode("utf-8", "surrogateescape")
        first = _LINE_END.search(text)  # a file that mixes endings is rewritten with its first
        newline = first.group() if first else "\n"
        text = text.replace("\r\n", "\n").replace("\r", "\n")
        undecodable = tuple(
            (match.start(), ord(match.group()) - 0xDC00) for match in _ESCAPED_BYTE.finditer(text)
        )
        if undecodable:
            text = _ESCAPED_BYTE.sub("\ufffd", text)
        return cls(name, text, bom, undecodable, newline)

    def encode(self, text: str) -> bytes:
        """`text` as this file's bytes: UTF-8, its line endings, its byte-order mark if any."""
        if self.newline != "\n":
            text = text.replace("\n", self.newline)
        return (BOM if self.bom else "").encode("utf-8") + text.encode("utf-8")

    @property
    def directory(self) -> Path:
        return Path(self.name).resolve().parent

    def line_text(self, line: int) -> str:
        lines = self.text.split("\n")  # as lark and `_position` count: not at ^L or U+2028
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
