"""TensorBoard scalars for a run, written by a background thread.

Making TensorBoard's event records costs about 0.1 ms a scalar, two milliseconds an
update; on a thread of its own that work overlaps training (the tensor operations
release the GIL) instead of adding to it. metrics.csv has the same numbers either way.
"""

from __future__ import annotations

import math
import queue
import threading
from pathlib import Path

from .optionppo import TrainingError

SKIPPED = ("update", "steps")  # the x axis, not a curve


class Board:
    def __init__(self, writer) -> None:
        self._writer = writer
        self._rows: queue.Queue[dict | None] = queue.Queue()
        self._error: Exception | None = None  # raised in the training thread, not lost
        self._thread = threading.Thread(target=self._write, name="tensorboard", daemon=True)
        self._thread.start()

    def log(self, row: dict) -> None:
        self.raise_failure()
        self._rows.put(dict(row))

    def close(self) -> None:
        """Write what is queued, then close the event file; never raises, so it cannot
        hide the error a run stops with (call `raise_failure` after it)."""
        self._rows.put(None)
        self._thread.join()
        self._writer.close()

    def raise_failure(self) -> None:
        if self._error is not None:
            raise TrainingError(
                f"TensorBoard logging failed ({self._error}); metrics.csv has every update"
            ) from None

    def _write(self) -> None:
        try:
            while (row := self._rows.get()) is not None:
                for key, value in row.items():
                    if key not in SKIPPED and not math.isnan(value):
                        self._writer.add_scalar(key, value, row["steps"])
        except Exception as error:  # handed to the training thread
            self._error = error
            while self._rows.get() is not None:  # drain, so close() does not wait forever
                pass


def open_board(directory: Path, steps: int = 0) -> Board | None:
    """A board into RUN/tensorboard when `tensorboard` is installed, else None; on resume,
    points logged after the checkpoint (at `steps`) are purged, as in metrics.csv."""
    try:
        from torch.utils.tensorboard import SummaryWriter
    except ImportError:  # optional: metrics.csv always has the same numbers
        return None
    writer = SummaryWriter(str(directory / "tensorboard"), purge_step=steps + 1 if steps else None)
    return Board(writer)
