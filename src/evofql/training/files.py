"""The files of a training run: atomic writes, the Q-table format, the checkpoint.

Everything a run writes goes through :func:`write_atomic` (a temporary file in the same
directory, flushed, fsynced and renamed over the target), so a kill at any moment leaves
either the old or the new file, never half of one.

**Q-table files** (``qtable.json``) are JSON, readable and exact (Python writes float64 by
``repr``)::

    {"format": "evofql-qtable", "version": 1,
     "rules": ["TTT", "TTD", ..., "DDD"],          # Table I order, left region first
     "actions": ["a1 forward", "a2 left", "a3 right", "a4 back then turn right"],
     "q": [[q11, q12, q13, q14], ...]}              # one row per rule

**Checkpoints** (``checkpoint.json``) hold the whole state of a run at the end of an
attempt: the settings, the controller, the evolution (archive, trigger, events), the state
of every random stream and the rows of ``attempts.csv`` so far. A file that is not valid
JSON, is of another format or version, or lacks a part, is refused with
:class:`CheckpointError`, and is never overwritten.
"""

from __future__ import annotations

import csv
import io
import itertools
import json
import os
import tempfile
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from evofql.robot import ACTION_NAMES

QTABLE_FORMAT = "evofql-qtable"
CHECKPOINT_FORMAT = "evofql-checkpoint"
FORMAT_VERSION = 1
"""Version of the Q-table format."""
CHECKPOINT_VERSION = 2
"""Version of the checkpoint format (2: attempts counted by their rows, ``num_*`` names)."""
CHECKPOINT_PARTS = ("config", "controller", "evolution", "rng", "rows")


class CheckpointError(ValueError):
    """A checkpoint or Q-table file that cannot be used; the message says why."""


def write_atomic(path: Path, text: str | bytes) -> None:
    """Replace ``path`` with ``text`` (or bytes) in one step (never a half-written file)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.")
    try:
        os.chmod(temporary, 0o666 & ~_umask())  # mkstemp makes 0600; give the usual mode
        opened = (os.fdopen(handle, "wb") if isinstance(text, bytes)
                  else os.fdopen(handle, "w", newline=""))
        with opened as file:
            file.write(text)
            file.flush()
            os.fsync(file.fileno())
        os.replace(temporary, path)
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def csv_text(fieldnames: Sequence[str], rows: Sequence[dict[str, Any]]) -> str:
    """Rows as CSV text with a header."""
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=list(fieldnames), lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    return buffer.getvalue()


def read_csv(path: Path) -> list[dict[str, str]]:
    """The rows of a CSV file with a header (``attempts.csv``, a trajectory file)."""
    with open(path, newline="") as file:
        return list(csv.DictReader(file))


def rule_labels(num_regions: int) -> list[str]:
    """Table I's rule labels, "TTT", "TTD", …, "DDD" for three regions."""
    return ["".join(labels) for labels in itertools.product("TD", repeat=num_regions)]


def save_qtable(path: Path, q: np.ndarray) -> None:
    """Write ``q`` (num_rules, num_actions) as a Q-table file."""
    num_rules, num_actions = q.shape
    num_regions = int(np.log2(num_rules))
    document = {
        "format": QTABLE_FORMAT, "version": FORMAT_VERSION,
        "rules": rule_labels(num_regions), "actions": list(ACTION_NAMES[:num_actions]),
        "q": [[float(v) for v in row] for row in q],
    }
    write_atomic(path, json.dumps(document, indent=1) + "\n")


def load_qtable(path: Path, *, num_rules: int, num_actions: int) -> np.ndarray:
    """Read a Q-table file, checking that it fits ``num_rules`` × ``num_actions``."""
    document = read_json(Path(path), "Q-table")
    if document.get("format") != QTABLE_FORMAT:
        raise CheckpointError(f"{path}: not an evofql Q-table (format is "
                              f"{document.get('format')!r}, expected {QTABLE_FORMAT!r})")
    try:
        q = np.array(document["q"], dtype=float)
    except (KeyError, TypeError, ValueError) as error:
        raise CheckpointError(f"{path}: the Q-table's 'q' is missing or not a table of numbers"
                              ) from error
    if q.shape != (num_rules, num_actions):
        raise CheckpointError(f"{path}: Q-table of shape {q.shape}, but this run needs "
                              f"({num_rules}, {num_actions}) (rules × actions)")
    if not np.all(np.isfinite(q)):
        raise CheckpointError(f"{path}: the Q-table holds non-finite values")
    return q


def save_checkpoint(path: Path, state: dict[str, Any]) -> None:
    document = {"format": CHECKPOINT_FORMAT, "version": CHECKPOINT_VERSION, **state}
    write_atomic(path, json.dumps(document))


def load_checkpoint(path: Path) -> dict[str, Any]:
    """Read and check a checkpoint; raise :class:`CheckpointError` if it cannot be used."""
    document = read_json(Path(path), "checkpoint")
    if document.get("format") != CHECKPOINT_FORMAT:
        raise CheckpointError(f"{path}: not an evofql checkpoint (format is "
                              f"{document.get('format')!r}, expected {CHECKPOINT_FORMAT!r})")
    if document.get("version") != CHECKPOINT_VERSION:
        raise CheckpointError(f"{path}: checkpoint version {document.get('version')!r}, this "
                              f"evofql reads version {CHECKPOINT_VERSION}")
    missing = [part for part in CHECKPOINT_PARTS if part not in document]
    if missing:
        raise CheckpointError(f"{path}: damaged checkpoint, missing {', '.join(missing)}")
    return document


def read_json(path: Path, what: str) -> dict[str, Any]:
    """The JSON object in ``path``; :class:`CheckpointError` naming the file if it is not one."""
    try:
        document = json.loads(path.read_text())
    except FileNotFoundError:
        raise CheckpointError(f"{path}: no such {what} file") from None
    except (json.JSONDecodeError, UnicodeDecodeError) as error:
        raise CheckpointError(f"{path}: damaged {what} (not valid JSON: {error})") from error
    if not isinstance(document, dict):
        raise CheckpointError(f"{path}: damaged {what} (not a JSON object)")
    return document
