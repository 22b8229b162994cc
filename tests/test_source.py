"""Reading rule files as bytes: UTF-8 with or without a byte-order mark, and what is not."""

from __future__ import annotations

import re

from hypothesis import assume, given
from hypothesis import strategies as st

from nudge_dsl.parser import parse
from nudge_dsl.source import SourceFile


def test_every_bad_byte_is_listed_where_it_lands_in_the_text() -> None:
    source = SourceFile.decode("x.pl", b"% caf\xe9\nq(a) :- p(a).\xff\xfe\n")
    assert source.text == "% caf\ufffd\nq(a) :- p(a).\ufffd\ufffd\n"
    assert source.undecodable == ((5, 0xE9), (20, 0xFF), (21, 0xFE))
    (diagnostic,) = parse(source).diagnostics
    assert diagnostic.headline == (
        "x.pl:1:6: error[E007]: byte 0xe9 is not UTF-8 (3 such bytes in the file); "
        "nothing else was checked"
    )


def test_a_byte_order_mark_is_kept_apart_and_written_back() -> None:
    source = SourceFile.decode("x.pl", b"\xef\xbb\xbfa.\n")
    assert (source.text, source.bom, parse(source).diagnostics) == ("a.\n", True, ())
    assert source.encode("b.\n") == b"\xef\xbb\xbfb.\n"


@given(st.text())
def test_utf8_text_round_trips_byte_for_byte(text: str) -> None:
    assume(len(set(re.findall("\r\n|\r|\n", text))) <= 1)  # one kind of line ending
    raw = text.encode("utf-8", "surrogatepass")
    source = SourceFile.decode("x.pl", raw)
    if source.undecodable:  # lone surrogates are not UTF-8
        return
    assert source.encode(source.text) == raw


def test_line_endings_read_as_newlines_and_are_written_back() -> None:
    for newline in ("\r\n", "\r"):
        raw = f":- env meetingroom.{newline}% a comment{newline}p :- q.{newline}".encode()
        source = SourceFile.decode("x.pl", raw)
        assert source.text == ":- env meetingroom.\n% a comment\np :- q.\n"
        assert source.encode(source.text) == raw


def test_decoding_many_bad_bytes_takes_linear_time() -> None:
    import subprocess
    import sys

    code = (
        "from nudge_dsl.source import SourceFile;"
        "s = SourceFile.decode('x', b'% caf\\xe9 ' * 200_000);"
        "assert len(s.undecodable) == 200_000 and s.undecodable[1] == (12, 0xE9)"
    )
    subprocess.run([sys.executable, "-c", code], check=True, timeout=60)


def test_a_file_that_mixes_line_endings_is_written_with_its_first() -> None:
    source = SourceFile.decode("x.pl", b"a.\r\nb.\nc.\r")
    assert (source.text, source.newline) == ("a.\nb.\nc.\n", "\r\n")
    assert source.encode(source.text) == b"a.\r\nb.\r\nc.\r\n"
