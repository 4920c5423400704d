"""The files of a training run: atomic writes, the Q-table format, the checkpoint.

Everything a run writes goes through :func:`write_atomic` (a temporary file in the same
directory, flushed, fsynced and renamed over the target), so a kill at any moment leaves
either the old or the new file, never half of one; or, for the files that only grow by a
row an attempt (``attempts.csv``, ``evolution.csv``, ``layouts.csv``), through
:func:`append_csv`, which writes the new rows at the end: what a kill leaves past the
length the last checkpoint recorded is cut off when the run resumes, so the cost of an
attempt's files does not grow with the run.

**Q-table files** (``qtable.json``) are JSON, readable and exact (Python writes float64 by
``repr``)::

    {"format": "evofql-qtable", "version": 1,
     "rules": ["TTT", "TTD", ..., "DDD"],          # Table I order, left region first
     "actions": ["a1 forward", "a2 left", "a3 right", "a4 back then turn right"],
     "q": [[q11, q12, q13, q14], ...]}              # one row per rule

**Checkpoints** (``checkpoint.json``) hold the whole state of a run at the end of an
attempt: the settings, the controller, the evolution (archive and trigger), the state of
every random stream, the number of attempts done and the length in bytes of each of the
run's append-only files then (:func:`append_csv`): a checkpoint of the same size at attempt
10 and at attempt 10 000. A resumed run cuts those files back to these lengths and reads its
rows from them. Version 2 (which held the rows of ``attempts.csv`` and every bred child
instead) is still read. A file that is not valid JSON, is of another format or version, or
lacks a part, is refused with :class:`CheckpointError`, and is never overwritten.

**Reading** any of these files gives its content or a :class:`RunFileError` (a
``ValueError``) whose one-line message starts with the file's path and says why: missing, a
directory, unreadable, not UTF-8, not valid JSON (NaN and infinities are not JSON), nested
too deeply, a CSV without the expected columns or with a value of the wrong kind
(:func:`read_table`). **Writing** that fails (a full disk) leaves the previous file as it
was and raises ``OSError`` naming the file (:func:`write_atomic`).
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
import tempfile
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from evofql.perception.fuzzy import rule_labels
from evofql.world.robot import ACTION_NAMES

QTABLE_FORMAT = "evofql-qtable"
CHECKPOINT_FORMAT = "evofql-checkpoint"
FORMAT_VERSION = 1
"""Version of the Q-table format."""
CHECKPOINT_VERSION = 3
"""Version of the checkpoint format (2: attempts counted by their rows, ``num_*`` names;
3: the rows and the bred children left to the append-only files, their lengths recorded)."""
CHECKPOINT_PARTS = {2: ("config", "controller", "evolution", "rng", "rows"),
                    3: ("config", "controller", "evolution", "rng", "attempts_done",
                        "appended")}
"""The parts of a checkpoint, by the versions read."""


class RunFileError(ValueError):
    """A file of a run that cannot be used; the one-line message starts with its path."""


class CheckpointError(RunFileError):
    """A checkpoint or Q-table file that cannot be used; the message says why."""


PARTIAL_PREFIX = "."
"""Temporary files of :func:`write_atomic` are ``.NAME.<random>`` beside ``NAME``."""


def write_atomic(path: Path, text: str | bytes) -> None:
    """Replace ``path`` with ``text`` (UTF-8) or bytes in one step (never a half-written file).

    Raises
    ------
    OSError
        When the text cannot be written in full (e.g. ``ENOSPC``, a full disk); the
        message names ``path``, and ``path`` is left as it was.
    """
    path = Path(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        handle, temporary = tempfile.mkstemp(dir=path.parent,
                                             prefix=f"{PARTIAL_PREFIX}{path.name}.")
    except OSError as error:
        raise _write_error(path, error) from error
    try:
        os.chmod(temporary, 0o666 & ~_umask())  # mkstemp makes 0600; give the usual mode
        data = memoryview(text if isinstance(text, bytes) else text.encode("utf-8"))
        while data:
            data = data[os.write(handle, data):]
        os.fsync(handle)
        os.close(handle)
        handle = -1
        os.replace(temporary, path)
    except BaseException as error:
        if handle >= 0:
            os.close(handle)
        Path(temporary).unlink(missing_ok=True)
        if isinstance(error, OSError):
            raise _write_error(path, error) from error
        raise


def append_csv(path: Path, fieldnames: Sequence[str], rows: Sequence[dict[str, Any]]) -> None:
    """Add ``rows`` at the end of the CSV file ``path``; a file not there yet (or empty) gets
    the header first, so the file is always what :func:`csv_text` gives for all its rows.

    The bytes are flushed and fsynced before it returns. A kill in the middle leaves a
    partial row at the end, which the resumed run cuts off (its checkpoint records the
    length). Raises ``OSError`` naming ``path`` when the rows cannot be written in full (a
    full disk), after cutting the file back to what it was.
    """
    path = Path(path)
    fresh = not path.exists() or path.stat().st_size == 0
    text = csv_text(fieldnames, rows)
    if not fresh:
        text = text.split("\n", 1)[1]
    if not text:
        return
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        handle = os.open(path, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o666)
    except OSError as error:
        raise _write_error(path, error) from error
    try:
        length = os.fstat(handle).st_size
        data = memoryview(text.encode("utf-8"))
        while data:
            data = data[os.write(handle, data):]
        os.fsync(handle)
    except OSError as error:
        os.ftruncate(handle, length)
        raise _write_error(path, error) from error
    finally:
        os.close(handle)


def _write_error(path: Path, error: OSError) -> OSError:
    reason = error.strerror or str(error)
    return OSError(error.errno, f"{path}: cannot write ({reason}); the file is as it was")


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


Column = Callable[[str], object]
"""How one CSV column is checked: a function of the cell's text that raises ``ValueError``."""


def integer(text: str) -> int:
    """A CSV cell holding an integer (of at most 18 digits)."""
    if len(text.strip()) > 18:
        raise ValueError(f"expected an integer of at most 18 digits, got {_clip(text)}")
    return int(text)


def number(text: str) -> float:
    """A CSV cell holding a finite number."""
    value = float(text)
    if not math.isfinite(value):
        raise ValueError(f"expected a finite number, got {_clip(text)}")
    return value


def optional(column: Column) -> Column:
    """A column whose cells may also be empty."""
    return lambda text: None if text == "" else column(text)


def several(column: Column) -> Column:
    """A column of space-separated values (possibly none)."""
    return lambda text: [column(part) for part in text.split()]


def one_of(choices: Sequence[str]) -> Column:
    def check(text: str) -> str:
        if text not in choices:
            raise ValueError(f"expected one of {', '.join(choices)}, got {_clip(text)}")
        return text
    return check


def read_table(path: Path, what: str, columns: Mapping[str, Column]) -> list[dict[str, str]]:
    """The rows of a CSV file with a header that holds ``columns``, every cell checked.

    The rows are returned as text (as :class:`csv.DictReader` gives them); a missing
    column, a row of another length or a cell that ``columns`` refuses is a
    :class:`RunFileError` naming the file, the line and the column.
    """
    text = read_text(path, what)
    try:
        reader = csv.DictReader(io.StringIO(text, newline=""))
        header = reader.fieldnames
        if not header:
            raise RunFileError(f"{path}: damaged {what} (empty, no header)")
        missing = [name for name in columns if name not in header]
        if missing:
            raise RunFileError(f"{path}: damaged {what} (no column {', '.join(missing)})")
        rows = []
        for row in reader:
            if None in row or None in row.values():
                raise RunFileError(f"{path}: damaged {what} (line {reader.line_num} has "
                                   f"another number of fields than the header)")
            for name, column in columns.items():
                try:
                    column(row[name])
                except ValueError as error:
                    raise RunFileError(f"{path}: damaged {what} (line {reader.line_num}, "
                                       f"{name}: {_reason(error)})") from None
            rows.append(row)
    except csv.Error as error:
        raise RunFileError(f"{path}: damaged {what} (not valid CSV: {error})") from None
    return rows


def _reason(error: Exception) -> str:
    return _clip(" ".join(str(error).split()), 120)


def _clip(text: str, size: int = 40) -> str:
    text = repr(text) if not text.isprintable() else text
    return text if len(text) <= size else text[:size - 3] + "..."


def save_qtable(path: Path, q: np.ndarray, rules: Sequence[str] | None = None) -> None:
    """Write ``q`` (num_rules, num_actions) as a Q-table file; ``rules`` names its rows
    (``PerceptionSettings.rule_labels``; default: Table I's for 2**n rows)."""
    num_rules, num_actions = q.shape
    if rules is None:
        rules = rule_labels(int(np.log2(num_rules)))
    if len(rules) != num_rules:
        raise ValueError(f"{len(rules)} rule names for a Q-table of {num_rules} rules")
    document = {
        "format": QTABLE_FORMAT, "version": FORMAT_VERSION,
        "rules": list(rules), "actions": list(ACTION_NAMES[:num_actions]),
        "q": [[float(v) for v in row] for row in q],
    }
    write_atomic(path, json.dumps(document, indent=1) + "\n")


def _qtable_file(path: Path) -> tuple[dict[str, Any], np.ndarray]:
    """A Q-table file's document and its values; :class:`CheckpointError` for what is not
    one."""
    document = read_json(Path(path), "Q-table")
    if document.get("format") != QTABLE_FORMAT:
        raise CheckpointError(f"{path}: not an evofql Q-table (format is "
                              f"{_clip(repr(document.get('format')))}, expected "
                              f"{QTABLE_FORMAT!r})")
    try:
        return document, number_table(document.get("q"))
    except ValueError as error:
        raise CheckpointError(f"{path}: the Q-table's 'q' {error}") from None


def load_qtable(path: Path, *, num_rules: int, num_actions: int) -> np.ndarray:
    """Read a Q-table file, checking that it fits ``num_rules`` × ``num_actions``."""
    _, q = _qtable_file(path)
    if q.shape != (num_rules, num_actions):
        raise CheckpointError(f"{path}: Q-table of shape {q.shape}, but this run needs "
                              f"({num_rules}, {num_actions}) (rules × actions)")
    return q


def read_qtable(path: Path) -> tuple[list[str], list[str], np.ndarray]:
    """A Q-table file's rule names, action names and values (rules × actions), whatever
    run it fits; :class:`CheckpointError` (one line naming the file) for what is not one."""
    document, q = _qtable_file(path)
    rules, actions = document.get("rules"), document.get("actions")
    if not (isinstance(rules, list) and isinstance(actions, list)
            and q.shape == (len(rules), len(actions))):
        raise CheckpointError(f"{path}: its 'rules' and 'actions' do not name the rows and "
                              f"columns of its {q.shape[0]} × {q.shape[1]} 'q'")
    return [str(rule) for rule in rules], [str(action) for action in actions], q


MAX_VALUE = 1e300
"""The largest size of a number in a table read from a file (beyond: not a usable q)."""


def number_table(value: Any) -> np.ndarray:
    """``value``, a non-empty list of equally long non-empty lists of finite numbers, as a
    float array; ``ValueError`` ("is not ...") otherwise."""
    if not (isinstance(value, list) and value and all(
            isinstance(row, list) and row and len(row) == len(value[0]) for row in value)):
        raise ValueError("is not a table (a list of equally long rows)")
    if not all(isinstance(v, int | float) and not isinstance(v, bool)
               and abs(v) <= MAX_VALUE for row in value for v in row):
        raise ValueError(f"is not a table of numbers of at most {MAX_VALUE:g} in size")
    return np.array(value, dtype=float)


def save_checkpoint(path: Path, state: dict[str, Any]) -> None:
    document = {"format": CHECKPOINT_FORMAT, "version": CHECKPOINT_VERSION, **state}
    write_atomic(path, json.dumps(document))


def load_checkpoint(path: Path) -> dict[str, Any]:
    """Read and check a checkpoint; raise :class:`CheckpointError` if it cannot be used."""
    document = read_json(Path(path), "checkpoint")
    check_checkpoint_header(document, path, name="checkpoint", format=CHECKPOINT_FORMAT,
                            parts=CHECKPOINT_PARTS)
    return document


def check_checkpoint_header(document: Any, path: Path, *, name: str, format: str,
                            parts: dict[int, tuple[str, ...]]) -> None:
    """Raise :class:`CheckpointError` naming ``path`` unless ``document`` (a checkpoint
    read from JSON) is an object of this ``format``, of one of the versions of ``parts``
    (version → the parts it has) with every one of that version's parts; ``name`` is what
    the messages call it ("checkpoint", "PPO checkpoint")."""
    found = document.get("format") if isinstance(document, dict) else None
    if found != format:
        raise CheckpointError(f"{path}: not an evofql {name} (format is {found!r}, expected "
                              f"{format!r})")
    version = document.get("version")
    if isinstance(version, bool) or version not in parts:
        readable = " and ".join(str(v) for v in sorted(parts))
        raise CheckpointError(f"{path}: {name} version {version!r}, this evofql reads "
                              f"version{'s' if len(parts) > 1 else ''} {readable}")
    missing = [part for part in parts[version] if part not in document]
    if missing:
        raise CheckpointError(f"{path}: damaged {name}, missing {', '.join(missing)}")


def read_text(path: Path, what: str) -> str:
    """The UTF-8 text of ``path``; :class:`RunFileError` naming it and why it cannot be read."""
    path = Path(path)
    try:
        data = path.read_bytes()
    except FileNotFoundError:
        raise RunFileError(f"{path}: no such {what} file") from None
    except IsADirectoryError:
        raise RunFileError(f"{path}: is a directory, not a {what} file") from None
    except OSError as error:
        raise RunFileError(f"{path}: cannot read the {what} ({error.strerror or error})"
                           ) from None
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as error:
        raise RunFileError(f"{path}: damaged {what} (not UTF-8 text: byte "
                           f"0x{data[error.start]:02x} at position {error.start})") from None


def read_json(path: Path, what: str) -> dict[str, Any]:
    """The JSON object in ``path``; :class:`CheckpointError` naming the file if it is not one.

    Strict JSON: NaN, Infinity and numbers too large for a float are refused.
    """
    text = read_text(path, what)
    try:
        document = json.loads(text, parse_constant=_refuse_constant, parse_float=_finite_float)
    except RecursionError:
        raise CheckpointError(f"{path}: damaged {what} (nested too deeply)") from None
    except ValueError as error:  # JSONDecodeError, the refusals above, too many digits
        raise CheckpointError(f"{path}: damaged {what} (not valid JSON: {_reason(error)})"
                              ) from None
    if not isinstance(document, dict):
        raise CheckpointError(f"{path}: damaged {what} (not a JSON object)")
    return document


def _refuse_constant(name: str) -> float:
    raise ValueError(f"{name} is not a number")


def _finite_float(text: str) -> float:
    value = float(text)
    if not math.isfinite(value):
        raise ValueError(f"{_clip(text)} is too large")
    return value
