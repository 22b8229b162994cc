"""The background TensorBoard writer: every scalar arrives, in order; failures surface."""

from __future__ import annotations

import math

import pytest

from nudge_dsl.training.board import Board
from nudge_dsl.training.optionppo import TrainingError


class Recorder:
    def __init__(self, fail_at: int | None = None) -> None:
        self.scalars: list[tuple[str, float, int]] = []
        self.closed = False
        self.fail_at = fail_at

    def add_scalar(self, key: str, value: float, step: int) -> None:
        if self.fail_at is not None and len(self.scalars) == self.fail_at:
            raise OSError("disk full")
        self.scalars.append((key, value, step))

    def close(self) -> None:
        self.closed = True


def test_every_scalar_is_written_in_order_without_axes_or_nans() -> None:
    recorder = Recorder()
    board = Board(recorder)
    for update in range(1, 51):
        row = {"update": update, "steps": update * 512, "return": update / 10, "success": math.nan}
        board.log(row)
        row["return"] = -1.0  # the board keeps its own copy of each row
    board.close()
    assert recorder.closed
    assert recorder.scalars == [("return", u / 10, u * 512) for u in range(1, 51)]


def test_a_failing_writer_stops_training_with_a_clear_error() -> None:
    board = Board(Recorder(fail_at=3))
    for update in range(1, 6):
        board.log({"update": update, "steps": update, "return": 0.0})
    with pytest.raises(TrainingError, match=r"TensorBoard logging failed .*disk full"):
        board.close()
