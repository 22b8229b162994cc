"""atomic_write: whole or not at all, with the permissions a file had."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from nudge_dsl.files import atomic_write


def test_a_write_replaces_the_file_and_keeps_its_mode(tmp_path: Path) -> None:
    path = tmp_path / "trials.csv"
    path.write_text("old\n")
    path.chmod(0o640)
    with atomic_write(path) as handle:
        handle.write("new\n")
    assert path.read_text() == "new\n" and (path.stat().st_mode & 0o777) == 0o640
    assert sorted(p.name for p in tmp_path.iterdir()) == ["trials.csv"]


def test_a_new_file_gets_the_mode_of_the_umask(tmp_path: Path) -> None:
    with atomic_write(tmp_path / "latest.pt", "wb") as handle:
        handle.write(b"\x00")
    umask = os.umask(0)
    os.umask(umask)
    assert ((tmp_path / "latest.pt").stat().st_mode & 0o777) == 0o666 & ~umask


def test_an_error_keeps_the_old_file_and_leaves_no_temporary(tmp_path: Path) -> None:
    path = tmp_path / "metrics.csv"
    path.write_text("kept\n")
    with pytest.raises(RuntimeError), atomic_write(path) as handle:
        handle.write("half")
        raise RuntimeError("disk full")
    assert path.read_text() == "kept\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["metrics.csv"]


def test_the_temporary_a_kill_left_is_reused(tmp_path: Path) -> None:
    (tmp_path / ".best.pt.tmp").write_bytes(b"half of an older write")
    with atomic_write(tmp_path / "best.pt", "wb") as handle:
        handle.write(b"whole")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["best.pt"]
    assert (tmp_path / "best.pt").read_bytes() == b"whole"
