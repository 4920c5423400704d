"""The checks of a checkpoint's content, so that a damaged one is refused at load, not deep in
a resumed run.

:func:`evofql.training.files.load_checkpoint` checks the format, the version and that every
part is there; :class:`CheckpointPart` checks what a part holds (mappings, lists, integers,
finite numbers, tables, settings), naming the file and the key of the first bad value, and
:func:`check_appended` the count of attempts and the lengths of the append-only files that
every learner's checkpoint holds (:func:`check_rows`: the rows a version-2 one held). Each
learner checks its own parts with them (:mod:`evofql.learners.fql.checkpoint`,
:mod:`evofql.learners.ppo.checkpoint`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from evofql.environment.rollout import OUTCOMES
from evofql.training.files import CheckpointError, number_table
from evofql.training.settings_loader import settings_from_dict


class CheckpointPart:
    """Checks of one part of the checkpoint; :meth:`fail` names the file and the key."""

    def __init__(self, path: Path):
        self.path = path

    def fail(self, key: str, reason: str) -> CheckpointError:
        return CheckpointError(f"{self.path}: damaged checkpoint ({key}: {reason})")

    def mapping(self, value: Any, key: str, names: Sequence[str]) -> dict[str, Any]:
        if not isinstance(value, dict):
            raise self.fail(key, f"expected an object, got {type(value).__name__}")
        missing = [name for name in names if name not in value]
        if missing:
            raise self.fail(key, f"missing {', '.join(missing)}")
        return value

    def items(self, value: Any, key: str, length: int | None = None) -> list[Any]:
        if not isinstance(value, list):
            raise self.fail(key, f"expected a list, got {type(value).__name__}")
        if length is not None and len(value) != length:
            raise self.fail(key, f"expected {length} entries, got {len(value)}")
        return value

    def integer(self, value: Any, key: str, low: int = 0, high: int = 2**63 - 1) -> int:
        if isinstance(value, bool) or not isinstance(value, int) or not low <= value <= high:
            shown = repr(value) if len(repr(value)) <= 30 else repr(value)[:27] + "..."
            raise self.fail(key, f"expected an integer from {low} to {high}, got {shown}")
        return value

    def number(self, value: Any, key: str) -> float:
        if isinstance(value, bool) or not isinstance(value, int | float) or not (
                abs(value) <= 1e300 and math.isfinite(value)):  # a huge int: no float
            raise self.fail(key, f"expected a finite number, got {type(value).__name__}")
        return float(value)

    def table(self, value: Any, key: str, shape: tuple[int, int]) -> None:
        try:
            q = number_table(value)
        except ValueError as error:
            raise self.fail(key, str(error)) from None
        if q.shape != shape:
            raise self.fail(key, f"a table of shape {q.shape}, expected {shape}")

    def settings(self, cls: type, value: Any, key: str,
                 ranges: dict[str, tuple[float, float]] | None = None) -> None:
        try:
            settings_from_dict(cls, value, f"{key}.", ranges=ranges)
        except ValueError as error:
            raise self.fail(key, str(error)) from None


def check_rows(rows: Any, path: Path, num_attempts: int, *, row_integers: Sequence[str],
               row_numbers: Sequence[str]) -> None:
    """Raise :class:`CheckpointError` naming ``path`` unless ``rows`` are the rows of
    ``attempts.csv`` of at most ``num_attempts`` attempts, numbered from 1 (columns as for
    :func:`evofql.learners.fql.checkpoint.check_checkpoint`); a PPO checkpoint's rows are
    checked by it too."""
    part = CheckpointPart(path)
    rows = part.items(rows, "rows")
    if len(rows) > num_attempts:
        raise part.fail("rows", f"{len(rows)} attempts, more than the run's {num_attempts}")
    for index, row in enumerate(rows):
        key = f"rows[{index}]"
        row = part.mapping(row, key, ("outcome", *row_integers, *row_numbers))
        if row["attempt"] != index + 1:
            raise part.fail(f"{key}.attempt", f"expected {index + 1}, got {row['attempt']!r}")
        if row["outcome"] not in OUTCOMES:
            raise part.fail(f"{key}.outcome", f"expected one of {', '.join(OUTCOMES)}")
        for name in row_integers:
            part.integer(row[name], f"{key}.{name}")
        for name in row_numbers:
            part.number(row[name], f"{key}.{name}")


def check_appended(document: dict[str, Any], path: Path, num_attempts: int,
                   names: Sequence[str]) -> None:
    """Raise :class:`CheckpointError` naming ``path`` unless ``document`` counts at most
    ``num_attempts`` attempts done (``attempts_done``) and records a length in bytes for each
    of the append-only files ``names`` (``appended``)."""
    part = CheckpointPart(path)
    part.integer(document["attempts_done"], "attempts_done", 0, num_attempts)
    lengths = part.mapping(document["appended"], "appended", names)
    for name in names:
        part.integer(lengths[name], f"appended.{name}")
