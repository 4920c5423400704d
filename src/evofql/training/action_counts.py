"""How often each of Table I's actions was taken in each attempt of a run, by the controller
and by the sonar safety routine: a run's ``actions.csv``.

It is the compact record of the trajectories' ``action`` and ``safety`` columns
(:data:`~evofql.training.run_dir.STEP_FIELDS`), a row per attempt, so that an export, which
leaves the trajectories behind (megabytes), still says what the controller learned to do:
e.g. the share of a run's steps in which it chose a4, back then turn, or the routine took
over. Columns (:data:`ACTION_COUNT_FIELDS`): ``attempt``; ``a1`` … ``a4``, the steps whose
action the controller chose; ``routine_a1`` … ``routine_a4``, those the routine chose.
"""

from __future__ import annotations

import shutil

from evofql.training import files
from evofql.training.run_dir import RunDir
from evofql.world.robot import NUM_ACTIONS

ACTIONS_FILE = "actions.csv"
"""The file of a run (and of its export) that holds the counts."""
CONTROLLER_COLUMNS = tuple(f"a{k + 1}" for k in range(NUM_ACTIONS))
ROUTINE_COLUMNS = tuple(f"routine_a{k + 1}" for k in range(NUM_ACTIONS))
ACTION_COUNT_FIELDS = ("attempt", *CONTROLLER_COLUMNS, *ROUTINE_COLUMNS)


def action_counts(run: RunDir) -> list[dict[str, int]] | None:
    """A row of counts per recorded attempt of ``run``, from its trajectories; None when an
    attempt's trajectory is missing (a run recorded without them, or an export)."""
    rows = []
    for attempt in range(1, len(run.read_attempts()) + 1):
        if not run.trajectory_file(attempt).exists():
            return None
        row = dict.fromkeys(ACTION_COUNT_FIELDS, 0)
        row["attempt"] = attempt
        for step in run.read_trajectory(attempt):
            columns = ROUTINE_COLUMNS if step["safety"] == "1" else CONTROLLER_COLUMNS
            row[columns[int(step["action"]) - 1]] += 1
        rows.append(row)
    return rows


def read_action_counts(run: RunDir) -> list[dict[str, int]] | None:
    """``run``'s counts: its ``actions.csv`` where it has one (an export), else counted from
    its trajectories; None with neither."""
    path = run.path / ACTIONS_FILE
    if path.exists():
        table = files.read_table(path, "action counts", dict.fromkeys(ACTION_COUNT_FIELDS,
                                                                      files.integer))
        return [{name: int(row[name]) for name in ACTION_COUNT_FIELDS} for row in table]
    return action_counts(run)


def copy_action_counts(source: RunDir, target: RunDir) -> None:
    """Write ``target``'s ``actions.csv`` from ``source``'s trajectories, or copy
    ``source``'s own file where it has no trajectories (it is an export); remove
    ``target``'s where ``source`` has neither."""
    counts = action_counts(source)
    path = target.path / ACTIONS_FILE
    if counts is not None:
        files.write_atomic(path, files.csv_text(ACTION_COUNT_FIELDS, counts))
    elif (source.path / ACTIONS_FILE).exists():
        shutil.copyfile(source.path / ACTIONS_FILE, path)
    else:
        path.unlink(missing_ok=True)
