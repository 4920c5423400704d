"""How long an experiment's runs took on the machine that ran them (so that the
results state the whole experiment's wall time), measured from the run directories' own files.

A training run writes ``config.json`` when it starts and, for each attempt, the agent's state
as the attempt begins (``starts/attempt-NNNN.json``) and its trajectory as it ends
(``trajectories/attempt-NNNN.csv``, :class:`~evofql.training.run_dir.RunDir`). By the files'
modification times, attempt *i* took the time from its start record to its trajectory
(simulation, rendering, perception, learning, the evolutionary correction, the writing of its
files) plus the time *before* it: from attempt *i − 1*'s trajectory (for the first attempt,
``config.json``) to its start record, the reset and first observation, for the first attempt
the making of the simulator. Measuring from the files keeps every other file of the run as it
is (same-seed runs still match bit for bit) and times runs made before this module as well.

A time before an attempt longer than :data:`MAX_BREAK_S` is a break, not work: the run was
stopped and resumed later (a kill, the end of a session) and the attempt rerun from its
checkpoint, which rewrote its start record. The break is left out and counted
(``num_breaks``); so is what the stopped process had done of that attempt, which makes a total
with breaks a slight underestimate. On the 436 runs of ``results/tables`` (Tables III–V and
the first fidelity rows) the time before an attempt was at most 1.3 s for the first attempt
and 0.7 s for the others, and the eight breaks 247–267 s.

:func:`measure_run` gives a run's :data:`TIMING_FILE` document; :func:`~evofql.experiments.
export.copy_run` writes it into the export (where the trajectories and start records, and so
the times, are left behind), and :func:`wall_time_rows` sums the documents for
``docs/results.md`` and the HTML report (``evofql report``). A run without start records (a
PPO run) is not timed. The figures describe the machine and its load (how many runs shared
its cores), which the experiment's notes must state.
"""

from __future__ import annotations

import json
import statistics
from collections.abc import Mapping, Sequence
from typing import Any

from evofql.experiments.jobs import Job
from evofql.training import files
from evofql.training.run_dir import RunDir

TIMING_FILE = "timing.json"
"""A finished run's wall time in an export (:func:`measure_run`)."""
MAX_BREAK_S = 60.0
"""The longest time before an attempt still counted as work (s); more is a break."""
METHOD = "file modification times (evofql.experiments.wall_time)"


def measure_run(run: RunDir, *, max_break_s: float = MAX_BREAK_S,
                before_attempt: int | None = None) -> dict[str, Any] | None:
    """The wall time of the run in ``run`` from its files' modification times: a document
    with ``wall_time_s`` (the attempts' sum, breaks left out), ``num_attempts``,
    ``num_breaks``, ``num_steps`` (the attempts' control steps), ``method``, and per attempt
    ``attempt_end_s`` (the wall time at its end) and ``attempt_breaks`` (the breaks until
    then); None when the run lacks a trajectory or start record to time (e.g. an export, a
    PPO run). With ``before_attempt``, of the attempts before it only."""
    attempts = [row for row in run.read_attempts()
                if before_attempt is None or int(row["attempt"]) < before_attempt]
    numbers = [int(row["attempt"]) for row in attempts]
    records = [(run.start_file(n), run.trajectory_file(n)) for n in numbers]
    if not attempts or not all(a.exists() and b.exists() for a, b in records):
        return None
    seconds, breaks = 0.0, 0
    ends, breaks_by = [], []
    previous = run.file(RunDir.CONFIG).stat().st_mtime_ns
    for start, trajectory in records:
        began, ended = start.stat().st_mtime_ns, trajectory.stat().st_mtime_ns
        before_s, during_s = (began - previous) / 1e9, (ended - began) / 1e9
        if during_s < 0:
            return None  # files copied or touched since: their times say nothing
        if before_s > max_break_s:
            breaks += 1
        else:
            seconds += max(before_s, 0.0)
        seconds += during_s
        previous = ended
        ends.append(round(seconds, 3))
        breaks_by.append(breaks)
    return {"wall_time_s": round(seconds, 3), "num_attempts": len(attempts),
            "num_breaks": breaks,
            "num_steps": sum(int(row["num_steps"]) for row in attempts), "method": METHOD,
            "attempt_end_s": ends, "attempt_breaks": breaks_by}


def timing_before(run: RunDir, attempt: int) -> dict[str, Any] | None:
    """:func:`measure_run` of the attempts before ``attempt``, from the run's files where
    they are there, else from its :data:`TIMING_FILE`'s times of each attempt's end (an
    export's, :func:`~evofql.experiments.export.copy_run`); None where neither times them."""
    measured = measure_run(run, before_attempt=attempt)
    if measured is not None:
        return measured
    document = read_timing(run)
    rows = [row for row in run.read_attempts() if int(row["attempt"]) < attempt]
    ends = [] if document is None else document.get("attempt_end_s") or []
    if not rows or len(ends) < len(rows):
        return None
    return {"wall_time_s": ends[len(rows) - 1], "num_attempts": len(rows),
            "num_breaks": document["attempt_breaks"][len(rows) - 1],
            "num_steps": sum(int(row["num_steps"]) for row in rows), "method": METHOD}


def write_timing(run: RunDir, document: dict[str, Any] | None) -> None:
    """Write ``document`` as the run's :data:`TIMING_FILE`; with None, remove it."""
    path = run.file(TIMING_FILE)
    if document is None:
        path.unlink(missing_ok=True)
    else:
        files.write_atomic(path, json.dumps(document, indent=1) + "\n")


def read_timing(run: RunDir) -> dict[str, Any] | None:
    """The run's :data:`TIMING_FILE` document, None if it has none."""
    path = run.file(TIMING_FILE)
    if not path.exists():
        return None
    document = files.read_json(path, "run timing")
    names = ("wall_time_s", "num_attempts", "num_breaks", "num_steps")
    if not all(isinstance(document.get(name), (int, float)) and document[name] >= 0
               for name in names):
        raise files.RunFileError(f"{path}: damaged run timing (expected {', '.join(names)})")
    return document


def run_timing(run: RunDir) -> dict[str, Any] | None:
    """The run's wall time: measured from its files (:func:`measure_run`) where they are
    there, else its :data:`TIMING_FILE` (an export's), else None."""
    return measure_run(run) or read_timing(run)


def job_groups(jobs: Sequence[Job]) -> dict[str, list[Job]]:
    """A reproduction's finished ``jobs`` by kind, kinds without a job left out: Tables
    III–IV, Table V (a run that starts from another's Q-table), the fidelity rows."""
    groups: dict[str, list[Job]] = {"Tables III–IV": [], "Table V": [], "fidelity rows": []}
    for job in jobs:
        group = ("fidelity rows" if job.fidelity else
                 "Table V" if job.depends_on is not None else "Tables III–IV")
        groups[group].append(job)
    return {label: members for label, members in groups.items() if members}


WALL_TIME_HEADER = ("Runs", "timed", "breaks left out", "run-hours", "median run (min)",
                    "ms a control step")


def wall_time_rows(groups: Mapping[str, Sequence[dict[str, Any] | None]]) -> list[list[str]]:
    """The wall time of each group of finished runs (label → each run's timing document,
    None for a run without one), one row of :data:`WALL_TIME_HEADER` each: runs timed,
    breaks left out, run-hours, the median run's minutes and milliseconds a control step;
    then the total. Empty when no run is timed."""
    every = [document for documents in groups.values() for document in documents]
    if not any(every):
        return []
    return [*(_row(label, documents) for label, documents in groups.items()),
            _row("all", every)]


def wall_time_markdown(groups: Mapping[str, Sequence[dict[str, Any] | None]]) -> list[str]:
    """:func:`wall_time_rows` as the lines of a Markdown table; empty when no run is timed."""
    rows = wall_time_rows(groups)
    if not rows:
        return []
    return ["| " + " | ".join(WALL_TIME_HEADER) + " |",
            "|" + "---|" * len(WALL_TIME_HEADER), *("| " + " | ".join(row) + " |"
                                                   for row in rows)]


def _row(label: str, documents: Sequence[dict[str, Any] | None]) -> list[str]:
    timed = [document for document in documents if document]
    if not timed:
        return [label, f"0 of {len(documents)}", "–", "–", "–", "–"]
    seconds = sum(d["wall_time_s"] for d in timed)
    steps = sum(d["num_steps"] for d in timed)
    median = statistics.median(d["wall_time_s"] for d in timed) / 60
    return [label, f"{len(timed)} of {len(documents)}", str(sum(d["num_breaks"] for d in timed)),
            f"{seconds / 3600:.1f}", f"{median:.1f}",
            f"{1000 * seconds / steps:.1f}" if steps else "–"]
