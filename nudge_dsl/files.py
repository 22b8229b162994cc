"""Files written whole or not at all."""

from __future__ import annotations

import contextlib
import os
import stat
from collections.abc import Iterator
from pathlib import Path
from typing import IO


@contextlib.contextmanager
def atomic_write(path: Path, mode: str = "w") -> Iterator[IO]:
    """Write `path` through `.NAME.tmp` beside it, on disk (fsync) before it is renamed over
    `path`: a crash or a kill leaves the old file or the new one, never half of one, and
    the next write reuses the temporary a kill left. A file it replaces keeps its
    permissions (and, where allowed, its owner); an error leaves no temporary behind."""
    path = Path(path)
    temporary = path.with_name(f".{path.name}.tmp")
    flags = os.O_WRONLY | os.O_CREAT | os.O_TRUNC | getattr(os, "O_BINARY", 0)
    descriptor = os.open(temporary, flags, 0o666)  # a new file: the mode the umask gives
    try:
        text = {"encoding": "utf-8", "newline": ""} if "b" not in mode else {}
        with os.fdopen(descriptor, mode, **text) as handle:
            yield handle
            handle.flush()
            os.fsync(handle.fileno())
        with contextlib.suppress(FileNotFoundError):
            status = path.stat()
            os.chmod(temporary, stat.S_IMODE(status.st_mode))
            with contextlib.suppress(PermissionError):  # only root can give a file away
                os.chown(temporary, status.st_uid, status.st_gid)
        temporary.replace(path)
    except BaseException:
        temporary.unlink(missing_ok=True)
        raise
