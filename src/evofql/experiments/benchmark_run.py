"""The cells of a benchmark driven: every (subject, layout), on this process, a local process
pool or a Dask cluster, resumably.

Layout of a benchmark directory ``DIR`` (every file written atomically)::

    benchmark-plan.json              the plan and the provenance (:mod:`.benchmark_plan`)
    scenarios/<stem>.yaml            the copies of the scenario files given
    cells/<subject>/<layout>/        one cell: a subject's episodes on one layout
        paths.csv                    the robot's position every second of each episode
                                     (:mod:`evofql.evaluation.paths`)
        episodes.csv                 one row per episode (:data:`~evofql.evaluation.episodes.
                                     EPISODE_FIELDS`)
        cell.json                    the cell's summary, written last: the cell is done
    benchmark.csv, benchmark.json    the statistics, once every cell is done
    README.md                        what the directory holds, in one line and the command
                                     (:mod:`evofql.report.benchmark_files`)

``<subject>`` is :attr:`~.benchmark_plan.Subject.name`, ``<layout>``
:attr:`~.benchmark_plan.BenchmarkLayout.name`. A cell is done when its ``cell.json``
exists (the plan file guarantees it was made with this plan); a rerun skips the done cells and
drives the others, so a benchmark killed at any moment ends, rerun, with the same files as
one never stopped: every cell depends only on its subject, its layout and the plan.

:func:`run_cells` drives the cells layout-major (every subject on the first layout, then on the
second…), so that what is done when a benchmark stops is a paired comparison. With one
worker and no scheduler, in this process; otherwise through
:func:`~evofql.experiments.executor.make_executor`, as ``evofql reproduce`` runs its jobs (a
pool of single-threaded processes, or with a scheduler a Dask cluster whose every cell runs in
a process of its own; its workers must see ``DIR`` and the runs' directories at the same
paths). A cell that fails is reported with its error and the others go on.
"""

from __future__ import annotations

import concurrent.futures as cf
import csv
import dataclasses
import hashlib
import json
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from evofql.environment.rewards import COLLISION_DISTANCE_M
from evofql.environment.settings import EnvSettings, make_env
from evofql.evaluation.episodes import (
    EPISODE_FIELDS,
    EPISODES_FILE,
    evaluate_policy,
    evaluation_scenario,
)
from evofql.evaluation.guarded import GuardedPolicy
from evofql.evaluation.paths import PATH_FIELDS, PATHS_FILE, PathRecorder, path_rows
from evofql.experiments.benchmark_plan import (
    BenchmarkLayout,
    BenchmarkPlan,
    Subject,
    layout_seed,
)
from evofql.experiments.evaluations import run_env_config, trained_agent
from evofql.experiments.executor import JobCounts, make_executor
from evofql.experiments.own_process import JobProcessError
from evofql.sim.factory import make_backend
from evofql.training import files
from evofql.training.provenance import provenance
from evofql.training.run_dir import RunDir
from evofql.world.scenario import Scenario

CELLS = "cells"
"""The directory of a benchmark's cells."""
CELL_FILE = "cell.json"
"""A cell's summary (:class:`~evofql.evaluation.episodes.EvaluationSummary`, what was driven
and the provenance), written last. Not ``evaluation.json``: the cells are not evaluations of
their own, and the documents that gather every ``evaluation.json`` under a directory
(:mod:`evofql.analysis.policy_comparison`) leave them out."""
DONE, SKIPPED, FAILED = "done", "skipped", "failed"
"""What became of a cell (:attr:`CellResult.status`)."""


@dataclass(frozen=True)
class Cell:
    """One subject on one layout."""

    subject: Subject
    layout: BenchmarkLayout
    out: Path
    """``DIR/cells/<subject>/<layout>``."""

    @property
    def key(self) -> str:
        return f"{self.subject.name}/{self.layout.name}"

    def is_done(self) -> bool:
        return (self.out / CELL_FILE).is_file()


@dataclass(frozen=True)
class CellResult:
    cell: Cell
    status: str
    """:data:`DONE`, :data:`SKIPPED` (done before) or :data:`FAILED`."""
    seconds: float = 0.0
    error: str | None = None


def cell_dir(root: Path, subject: Subject, layout: BenchmarkLayout) -> Path:
    """``root/cells/<subject>/<layout>``: the directory of a cell of the benchmark in ``root``."""
    return Path(root) / CELLS / subject.name / layout.name


def plan_cells(plan: BenchmarkPlan, root: Path) -> list[Cell]:
    """Every cell of ``plan`` in the benchmark directory ``root``, layout-major."""
    return [Cell(subject, layout, cell_dir(root, subject, layout))
            for layout in plan.layouts(root) for subject in plan.subjects]


def cell_policy(subject: Subject, seed: int):
    """The policy of ``subject`` and the environment settings it drives in: a run's own
    perception, drive, camera and safety routine (its layouts off: the benchmark's layout is
    the one driven), or a baseline with the defaults (behind the safety routine where the
    subject gives one); ``seed`` seeds its draws. What counts as
    a collision is the task's, the same for every subject: d_l is
    :data:`~evofql.environment.rewards.COLLISION_DISTANCE_M` whatever a run trained with."""
    if subject.policy is not None:
        from evofql.baselines.registry import make_baseline

        policy = make_baseline(subject.policy, seed=seed)
        if subject.safety_distance_m is not None:
            policy = GuardedPolicy(policy, subject.safety_distance_m, subject.safety_ring_m)
        return policy, EnvSettings()
    run = RunDir(Path(subject.run_dir))
    settings = dataclasses.replace(EnvSettings.of(run_env_config(run)), layouts=None,
                                   time_limit_s=None, backend="mujoco",
                                   collision_distance_m=COLLISION_DISTANCE_M)
    agent, _ = trained_agent(run, seed=seed, attempt=subject.attempt)
    return agent, settings


def layout_digest(scenario: Scenario) -> str:
    """A fingerprint of everything a cell's episodes depend on in ``scenario`` (its walls,
    start, jitter, target, rule, time limit, record; not where its file lies): the cells of
    one layout must share it, or the layout changed while the benchmark ran (the generator,
    or a scenario file's copy, was edited between two runs of it)."""
    return hashlib.sha256(repr(dataclasses.replace(scenario, source="")).encode()).hexdigest()


def read_cell(out: Path) -> dict[str, Any]:
    """The :data:`CELL_FILE` document of the cell in ``out``."""
    return files.read_json(Path(out) / CELL_FILE, "benchmark cell")


def run_cell(subject: dict[str, Any], layout: dict[str, Any], num_episodes: int,
             seed: int, time_limit_s: float | None, out: str) -> dict[str, Any]:
    """Drive one cell and write its files (:data:`~evofql.evaluation.paths.PATHS_FILE`, the
    episodes, then :data:`CELL_FILE`); plain data in and out, so that it runs in a process of
    its own. ``seed`` is the benchmark's; the cell's is
    :func:`~.benchmark_plan.layout_seed` of it and the layout's name. Every cell runs in
    MuJoCo.

    Returns
    -------
    dict
        ``seconds``: the wall time the cell took.
    """
    start = time.perf_counter()
    who, where = Subject.from_dict(subject), BenchmarkLayout.from_dict(layout)
    cell_seed = layout_seed(seed, where.name)
    scenario = evaluation_scenario(where.load(time_limit_s))
    policy, settings = cell_policy(who, cell_seed)
    backend = make_backend("mujoco", scenario, camera_fov_deg=settings.camera_fov_deg)
    env = PathRecorder(make_env(settings, backend, scenario=scenario))
    try:
        rows, summary = evaluate_policy(env, policy, num_episodes=num_episodes, seed=cell_seed)
    finally:
        env.close()
    out_dir = Path(out)
    files.write_atomic(out_dir / PATHS_FILE, files.csv_text(PATH_FIELDS, path_rows(env.paths)))
    files.write_atomic(out_dir / EPISODES_FILE, files.csv_text(EPISODE_FIELDS, rows))
    document = {**dataclasses.asdict(summary), "subject": who.label, "layout": where.name,
                "layout_digest": layout_digest(scenario), "group": where.group,
                "scenario": scenario.name,
                "time_limit_s": scenario.time_limit_s,
                "safety_distance_m": who.safety_distance_m, "provenance": provenance()}
    files.write_atomic(out_dir / CELL_FILE, json.dumps(document, indent=1) + "\n")
    return {"seconds": time.perf_counter() - start}


def read_paths(out: Path) -> list[np.ndarray]:
    """The paths of a cell's episodes (``paths.csv``), each an (n, 2) array of x, y in
    metres, in episode order."""
    with open(Path(out) / PATHS_FILE, newline="") as file:
        rows = list(csv.DictReader(file))
    episodes: dict[str, list[tuple[float, float]]] = {}
    for row in rows:
        episodes.setdefault(row["episode"], []).append((float(row["x"]), float(row["y"])))
    return [np.asarray(points) for points in episodes.values()]


def run_cells(plan: BenchmarkPlan, cells: Sequence[Cell], *, workers: int = 1,
              scheduler: str | None = None,
              on_change: Callable[[JobCounts, CellResult | None], None] | None = None
              ) -> list[CellResult]:
    """Drive every cell of ``cells`` that is not done; one result per cell, in order.

    ``workers`` cells at a time (1 without a scheduler: in this process), or on the Dask
    cluster at ``scheduler``. ``on_change(counts, result)`` follows every change (``result``:
    the cell just ended, None when cells were started).
    """
    if workers < 1:
        raise ValueError(f"workers must be >= 1, got {workers}")
    counts = JobCounts(total=len(cells))
    results: dict[str, CellResult] = {}

    def notify(result: CellResult | None) -> None:
        if on_change is not None:
            on_change(counts, result)

    def settle(result: CellResult) -> None:
        results[result.cell.key] = result
        if result.status == DONE:
            counts.done += 1
            counts.seconds_per_job.append(result.seconds)
        elif result.status == SKIPPED:
            counts.skipped += 1
        else:
            counts.failed += 1
        notify(result)

    todo = []
    for cell in cells:
        if cell.is_done():
            settle(CellResult(cell, SKIPPED))
        else:
            todo.append(cell)
    notify(None)

    def arguments(cell: Cell) -> tuple:
        subject = cell.subject
        if subject.run_dir is not None:  # the worker may run elsewhere: an absolute path
            subject = dataclasses.replace(subject, run_dir=str(Path(subject.run_dir).resolve()))
        return (subject.to_dict(), cell.layout.to_dict(), plan.num_episodes, plan.seed,
                plan.time_limit_s, str(cell.out.resolve()))

    if workers == 1 and scheduler is None:
        for cell in todo:
            counts.running = 1
            notify(None)
            result = _ended(cell, lambda cell=cell: run_cell(*arguments(cell)))
            counts.running = 0
            settle(result)
        return [results[cell.key] for cell in cells]

    with make_executor(workers, scheduler) as (executor, slots):
        counts.slots = slots
        waiting = list(todo)
        in_flight: dict[cf.Future, Cell] = {}
        while waiting or in_flight:
            while waiting and len(in_flight) < slots:
                cell = waiting.pop(0)
                in_flight[executor.submit(run_cell, *arguments(cell))] = cell
                counts.running += 1
                notify(None)
            ended, _ = cf.wait(in_flight, return_when=cf.FIRST_COMPLETED)
            for future in ended:
                cell = in_flight.pop(future)
                counts.running -= 1
                settle(_ended(cell, future.result))
    return [results[cell.key] for cell in cells]


def _ended(cell: Cell, result: Callable[[], dict[str, Any]]) -> CellResult:
    """``cell`` done in the seconds ``result()`` reports, or failed with its error."""
    try:
        return CellResult(cell, DONE, float(result()["seconds"]))
    except JobProcessError as error:  # its message names the error raised in the process
        return CellResult(cell, FAILED, error=str(error))
    except cf.CancelledError:  # the executor itself went away: stop, do not go on
        raise
    except Exception as error:  # reported with the cell; the other cells go on
        return CellResult(cell, FAILED, error=f"{type(error).__name__}: {error}")
