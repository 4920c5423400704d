"""The checks of a checkpoint's content, so that a damaged one is refused at load, not deep in
a resumed run (issue 13, item 1).

:func:`evofql.training.files.load_checkpoint` checks the format, the version and that every
part is there; :func:`check_checkpoint` checks what each part holds: the settings
(:meth:`~evofql.training.config.TrainConfig.from_dict`), the controller's Q-table and pending
step, the evolution's archive and events, the random streams' states and the rows of
``attempts.csv``, each of the types and shapes the run needs.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from evofql import robot
from evofql.control.fql import FQLSettings
from evofql.evolution import EvolutionSettings
from evofql.rollout import OUTCOMES
from evofql.training.config import TrainConfig, settings_from_dict
from evofql.training.files import CheckpointError, number_table


class _Part:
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

    def settings(self, cls: type, value: Any, key: str) -> None:
        try:
            settings_from_dict(cls, value, f"{key}.")
        except ValueError as error:
            raise self.fail(key, str(error)) from None


def check_checkpoint(document: dict[str, Any], path: Path, *, row_integers: Sequence[str],
                     row_numbers: Sequence[str]) -> None:
    """Raise :class:`CheckpointError` naming ``path`` and the key of the first part of
    ``document`` that a resumed run could not use.

    ``row_integers`` and ``row_numbers`` are the integer and the number columns of a row of
    ``attempts.csv`` (the rows' ``outcome`` is one of :data:`evofql.rollout.OUTCOMES`).
    """
    part = _Part(path)
    try:
        config = TrainConfig.from_dict(document["config"])
    except ValueError as error:
        raise part.fail("config", str(error)) from None
    shape = (config.perception.num_rules, robot.NUM_ACTIONS)
    _check_controller(part, document["controller"], shape)
    _check_evolution(part, document["evolution"], shape)
    rng = part.mapping(document["rng"], "rng", ("controller", "evolution"))
    for name in ("controller", "evolution"):
        try:
            np.random.PCG64().state = rng[name]
        except (TypeError, ValueError, KeyError, OverflowError) as error:
            raise part.fail(f"rng.{name}", f"not a PCG64 state ({error})") from None
    check_rows(document["rows"], path, config.num_attempts, row_integers=row_integers,
               row_numbers=row_numbers)


def check_rows(rows: Any, path: Path, num_attempts: int, *, row_integers: Sequence[str],
               row_numbers: Sequence[str]) -> None:
    """Raise :class:`CheckpointError` naming ``path`` unless ``rows`` are the rows of
    ``attempts.csv`` of at most ``num_attempts`` attempts, numbered from 1 (columns as for
    :func:`check_checkpoint`); a PPO checkpoint's rows are checked by it too."""
    part = _Part(path)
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


def _check_controller(part: _Part, value: Any, shape: tuple[int, int]) -> None:
    controller = part.mapping(value, "controller", ("settings", "q", "pending"))
    part.settings(FQLSettings, controller["settings"], "controller.settings")
    part.table(controller["q"], "controller.q", shape)
    pending = controller["pending"]
    if pending is not None:
        pending = part.mapping(pending, "controller.pending", ("phi", "chosen"))
        phi = part.items(pending["phi"], "controller.pending.phi", shape[0])
        for k, v in enumerate(phi):
            part.number(v, f"controller.pending.phi[{k}]")
        chosen = part.items(pending["chosen"], "controller.pending.chosen", shape[0])
        for k, v in enumerate(chosen):
            part.integer(v, f"controller.pending.chosen[{k}]", 0, shape[1] - 1)


def _check_evolution(part: _Part, value: Any, shape: tuple[int, int]) -> None:
    evolution = part.mapping(value, "evolution", (
        "settings", "archive", "best_score", "attempts_without_improvement", "events"))
    part.settings(EvolutionSettings, evolution["settings"], "evolution.settings")
    archive = part.mapping(evolution["archive"], "evolution.archive",
                           ("attempts", "scores", "q_tables"))
    attempts = part.items(archive["attempts"], "evolution.archive.attempts")
    size = len(attempts)
    for k, v in enumerate(attempts):
        part.integer(v, f"evolution.archive.attempts[{k}]", 1)
    for k, v in enumerate(part.items(archive["scores"], "evolution.archive.scores", size)):
        part.number(v, f"evolution.archive.scores[{k}]")
    for k, q in enumerate(part.items(archive["q_tables"], "evolution.archive.q_tables", size)):
        part.table(q, f"evolution.archive.q_tables[{k}]", shape)
    if evolution["best_score"] is not None:
        part.number(evolution["best_score"], "evolution.best_score")
    part.integer(evolution["attempts_without_improvement"],
                 "evolution.attempts_without_improvement")
    for k, event in enumerate(part.items(evolution["events"], "evolution.events")):
        key = f"evolution.events[{k}]"
        event = part.mapping(event, key, ("attempt", "parent_attempts", "parent_scores"))
        part.integer(event["attempt"], f"{key}.attempt", 1)
        parents = part.items(event["parent_attempts"], f"{key}.parent_attempts")
        for j, v in enumerate(parents):
            part.integer(v, f"{key}.parent_attempts[{j}]", 1)
        scores = part.items(event["parent_scores"], f"{key}.parent_scores", len(parents))
        for j, v in enumerate(scores):
            part.number(v, f"{key}.parent_scores[{j}]")
