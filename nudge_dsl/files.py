"""Files written whole or not at all."""

from __future__ import annotations

import contextlib
import os
import stat
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import IO

_UMASK = os.umask(0o022)  # read once: a new file gets the mode open() would give it
os.umask(_UMASK)


@contextlib.contextmanager
def atomic_write(path: Path, mode: str = "w") -> Iterator[IO]:
    """Write `path` through a temporary file beside it, on disk (fsync) before it is renamed
    over `path`: a crash or a kill leaves the old file or the new one, never half of one.
    A file it replaces keeps its permissions (and, where allowed, its owner); an error
    leaves no temporary file behind."""
    path = Path(path)
    descriptor, name = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    temporary = Path(name)
    try:
        text = {"encoding": "utf-8", "newline": ""} if "b" not in mode else {}
        with os.fdopen(descriptor, mode, **text) as handle:
            yield handle
            handle.flush()
            os.fsync(handle.fileno())
        try:
            status = path.stat()
        except FileNotFoundError:
            os.chmod(temporary, 0o666 & ~_UMASK)  # mkstemp's own 0600 would hide it
        else:
            os.chmod(temporary, stat.S_IMODE(status.st_mode))
            with contextlib.suppress(PermissionError):  # only root can give a file away
                os.chown(temporary, status.st_uid, status.st_gid)
        temporary.replace(path)
    except BaseException:
        temporary.unlink(missing_ok=True)
        raise
