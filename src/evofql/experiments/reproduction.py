"""A whole reproduction: plan the jobs and run them with progress (its tables are written by
:mod:`evofql.report.reproduction`).

Files in the output directory: ``plan.json`` (the :class:`PlanSettings`), ``scenarios/``
(the copies of its scenario files that the runs are made on, where it has any:
:mod:`~evofql.experiments.scenario_files`), ``navigator/`` (the copy of its trained
navigator's run, where it has one: :mod:`~evofql.experiments.trained_navigator`), ``runs/``
(one training run per job, see :mod:`~evofql.experiments.jobs`), ``tables/tables.csv``
(every cell and statistic, long format), ``tables/tables.md`` (the tables beside the paper's
values and the claims tested), and ``failures.txt`` (the jobs that failed, with their
errors). Table IV's distinct solutions are counted only when every finished run has its
trajectories (runs seeded from exported results, :mod:`~evofql.experiments.export`, have
none).
"""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

from evofql.experiments import trained_navigator
from evofql.experiments.executor import JobResult, make_executor, run_jobs
from evofql.experiments.jobs import Job, PlanSettings, plan_jobs
from evofql.experiments.scenario_files import new_copies
from evofql.learners.fql.config import PRESETS
from evofql.training.files import write_atomic
from evofql.training.provenance import provenance

PLAN_FILE = "plan.json"


_PLAN_TYPES = {"tables": list, "presets": list, "scenarios": list, "num_seeds": int,
               "num_attempts": int, "num_transfer_attempts": int,
               "time_limit_s": (int, float, type(None)), "fidelity": bool, "models": list,
               "first_seed": int, "navigator": (str, type(None))}
"""The JSON type of each field of ``plan.json`` (beside them, ``provenance``: the versions
the reproduction was started with, :mod:`evofql.training.provenance`)."""
_ADDED_PLAN_KEYS = {"fidelity", "models", "first_seed", "navigator"}
"""Fields that a ``plan.json`` of an older evofql lacks: it gets their default."""
PROVENANCE_KEY = "provenance"
_PLAN_ITEM_TYPES = {"tables": int, "presets": str, "scenarios": str, "models": str}


def read_plan(path: Path) -> PlanSettings:
    """The :class:`PlanSettings` saved in ``path`` (a ``plan.json``).

    Raises
    ------
    ValueError
        One line naming ``path`` and the reason: not a readable file, not UTF-8 JSON, not an
        object, an unknown or missing key (those of :data:`_ADDED_PLAN_KEYS` may be
        missing), a value of the wrong type, an unknown preset (they name directories and
        files), or settings that :class:`PlanSettings` refuses.
    """
    def fail(reason: str) -> ValueError:
        return ValueError(f"{path}: not a plan of evofql reproduce: {reason}")

    try:
        data = json.loads(Path(path).read_bytes().decode("utf-8"))
    except OSError as error:
        raise fail(error.strerror or type(error).__name__) from None
    except UnicodeDecodeError:
        raise fail("not UTF-8 text") from None
    except json.JSONDecodeError as error:
        raise fail(f"not valid JSON ({error})") from None
    if not isinstance(data, dict):
        raise fail(f"expected a JSON object, got {type(data).__name__}")
    if not isinstance(data.pop(PROVENANCE_KEY, {}), dict):
        raise fail(f"{PROVENANCE_KEY}: expected a JSON object")
    unknown = sorted(set(data) - set(_PLAN_TYPES))
    missing = sorted(set(_PLAN_TYPES) - set(data) - _ADDED_PLAN_KEYS)
    if unknown or missing:
        raise fail(f"unknown keys {unknown}" if unknown else f"missing keys {missing}")
    for key, kind in _PLAN_TYPES.items():
        if key not in data:
            continue
        value = data[key]
        if isinstance(value, bool) != (kind is bool) or not isinstance(value, kind):
            raise fail(f"{key}: wrong type {type(value).__name__}")
        items = _PLAN_ITEM_TYPES.get(key)
        if items and any(isinstance(v, bool) or not isinstance(v, items) for v in value):
            raise fail(f"{key}: expected a list of {items.__name__}")
    unknown = sorted(set(data["presets"]) - set(PRESETS))
    if unknown:  # the presets name directories and files: only the known ones
        raise fail(f"presets: unknown {unknown}, expected some of {', '.join(PRESETS)}")
    if data["time_limit_s"] is not None and not 0 < data["time_limit_s"] < float("inf"):
        raise fail(f"time_limit_s: expected a positive finite number, got {data['time_limit_s']}")
    try:
        return PlanSettings.from_dict(data)
    except ValueError as error:
        raise fail(str(error)) from None


def covers(settings: PlanSettings, other: PlanSettings) -> bool:
    """Whether a plan of ``settings`` holds every run of a plan of ``other``: the same
    settings, but that ``other`` may lack the navigator that ``settings`` has."""
    return (replace(settings, navigator=None) == replace(other, navigator=None)
            and other.navigator in (None, settings.navigator))


def save_plan(settings: PlanSettings, out_dir: Path) -> PlanSettings:
    """Write ``plan.json``; refuse a directory planned with other settings. The tables asked
    for may differ, and the plan then covers the union; a plan without a navigator may get
    one, and a plan's navigator stays when none is asked for."""
    path = Path(out_dir) / PLAN_FILE
    if path.exists():
        saved = read_plan(path)
        navigator = settings.navigator or saved.navigator
        if not covers(replace(settings, navigator=navigator),
                      replace(saved, tables=settings.tables)):
            raise ValueError(f"{out_dir} holds a reproduction with other settings ({path}); "
                             "use the same flags or another --out")
        settings = replace(settings, navigator=navigator,
                           tables=tuple(sorted(set(saved.tables) | set(settings.tables))))
    write_atomic(path, json.dumps({**settings.to_dict(), PROVENANCE_KEY: _first_provenance(path)},
                                  indent=2) + "\n")  # a kill leaves the old plan or the new one
    return settings


def _first_provenance(path: Path) -> dict:
    """The provenance the reproduction in ``path`` was started with (kept when it is resumed,
    so the report compares every run with the start), or this process's for a new one."""
    if path.exists():
        saved = json.loads(path.read_text()).get(PROVENANCE_KEY)
        if isinstance(saved, dict):
            return saved
    return provenance()


def run_reproduction(settings: PlanSettings, out_dir: Path, *, workers: int = 2,
                     scheduler: str | None = None, on_change=None
                     ) -> tuple[list[Job], list[JobResult]]:
    """Run every job of ``settings`` that is not finished; its jobs and their results
    (:func:`evofql.report.reproduction.reproduce` then writes the tables).

    Its scenario files and its navigator's run are loaded (or compared with their copies,
    on resuming) before anything is written, and copied into ``out_dir`` with the plan.

    Parameters
    ----------
    settings : PlanSettings
    out_dir : Path
    workers : int
        Local process-pool size (one single-threaded job per core).
    scheduler : str, optional
        ``tcp://HOST:PORT`` of a Dask scheduler instead of the local pool.
    on_change : callable, optional
        ``on_change(counts, result)``, see :func:`~evofql.experiments.executor.run_jobs`.
    """
    out_dir = Path(out_dir)
    copies = {**new_copies(settings.scenarios, out_dir),
              **trained_navigator.new_copies(settings.navigator, out_dir)}
    save_plan(settings, out_dir)
    for path, data in copies.items():
        write_atomic(path, data)
    jobs = plan_jobs(settings, out_dir)
    with make_executor(workers, scheduler) as (executor, slots):
        results = run_jobs(jobs, executor, slots, on_change=on_change)
    failures = [r for r in results if r.status == "failed"]
    failure_file = out_dir / "failures.txt"
    if failures:
        write_atomic(failure_file, "".join(f"{r.job.key}: {r.error}\n" for r in failures))
    else:
        failure_file.unlink(missing_ok=True)
    return jobs, results
