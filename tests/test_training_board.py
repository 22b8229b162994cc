"""The background TensorBoard writer: every scalar arrives, in order; failures surface."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from nudge_dsl.training.board import Board
from nudge_dsl.training.optionppo import TrainingError

ROOT = Path(__file__).resolve().parent.parent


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
    board.close()  # never raises: it runs in `finally` and must not hide another error
    with pytest.raises(TrainingError, match=r"TensorBoard logging failed .*disk full"):
        board.raise_failure()


class FailingOnRow:
    def __init__(self, row: int) -> None:
        self.row = row

    def add_scalar(self, key: str, value: float, step: int) -> None:
        if step == self.row:
            raise OSError("disk full")

    def close(self) -> None: ...


def test_a_writer_failing_on_the_last_update_still_leaves_the_checkpoints(
    tmp_path, monkeypatch
) -> None:
    from nudge_dsl.training import session as sessions
    from nudge_dsl.training.config import load

    config = load(None, None, total_steps=2048, num_envs=16, checkpoint_every=100)
    run = sessions.create(ROOT / "rules" / "meetingroom_flat.pl", config, tmp_path)
    monkeypatch.setattr(sessions, "open_board", lambda *a, **k: Board(FailingOnRow(2048)))
    with pytest.raises(TrainingError, match="TensorBoard logging failed"):
        sessions.train(run)
    assert (run.checkpoints / "latest.pt").is_file() and (run.checkpoints / "best.pt").is_file()
    resumed = sessions.resume(run.directory)
    assert resumed.trainer.steps == 2048


def test_an_interrupt_is_not_replaced_by_a_logging_failure(tmp_path, monkeypatch) -> None:
    from nudge_dsl.training import session as sessions
    from nudge_dsl.training.config import load

    config = load(None, None, total_steps=2048, num_envs=16)
    run = sessions.create(ROOT / "rules" / "meetingroom_flat.pl", config, tmp_path)
    monkeypatch.setattr(sessions, "open_board", lambda *a, **k: Board(FailingOnRow(1024)))

    def interrupt(row: dict) -> None:  # the writer fails on this same row, in its thread
        if row["update"] == 2:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        sessions.train(run, interrupt)
