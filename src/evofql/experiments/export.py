"""Results as data: a reproduction's or an ablation's compact files, copied into the
repository's ``results/<name>/``, and copied back to resume the experiment.

A navigator ablation (``evofql ablate --study navigator``) also has its runs' validation
cells (``validation/<variant>/seed-NN/<layout>/``: ``cell.json``, ``episodes.csv`` and
``paths.csv``, :func:`copy_validation_cells`), copied both ways like its runs.

An exported experiment holds its plan (``plan.json`` of ``evofql reproduce`` or
``ablation.json`` of ``evofql ablate``, each with the provenance it was started with),
``export.json`` (the provenance of the export and how many of the planned runs it holds),
``scenarios/`` (a reproduction's copies of its scenario files, where it has any: the layouts
its runs were made on), ``navigator/`` (a reproduction's copy of its trained navigator's
``config.json`` and ``qtable.json``, where it has one:
:mod:`~evofql.experiments.trained_navigator`), and per finished run (:data:`EXPORTED_FILES`,
in the run's own directory, the layout of :class:`~evofql.training.run_dir.RunDir`):
``config.json``, ``attempts.csv``, ``summary.json``, ``evolution.csv`` (where the run bred
children), ``layouts.csv`` (where the run drew its layouts), ``qtable.json`` (the final
Q-table: Table V's runs start from it when the experiment is resumed from the export;
a PPO run's final model, ``ppo-model.zip``, tens of kilobytes, in its place, so that a
benchmark can drive it from the export),
``timing.json`` (the run's wall time, measured from the times of the files left behind,
:mod:`~evofql.experiments.wall_time`), ``actions.csv`` (how often the controller and the
safety routine took each action in each attempt, counted from the trajectories:
:mod:`~evofql.training.action_counts`), ``finished.json`` and, where the run was evaluated
(``evofql evaluate RUN_DIR``), its greedy evaluations (:attr:`RunDir.EVALUATION_FOLDERS`:
``evaluation/evaluation.json`` and ``evaluation/episodes.csv``, both small, and the same in
``evaluation-disc/`` for ``--success disc``, ``evaluation-online/`` for ``--learning
online`` and ``evaluation-online-disc/`` for both; ``docs/results.md`` shows them). Not the
trajectories, the attempt starts nor the checkpoints: those make a run's directory
megabytes, these a few kilobytes; but the start records of the attempts an export is asked
for (``evofql export --starts N ...``: the tables of the points of a learning curve,
``evofql benchmark RUN --at-attempts N ...``, which the ``timing.json``'s time at each
attempt's end costs out). Without the trajectories, Table IV's distinct solutions
(:mod:`~evofql.analysis.frechet`) cannot be counted from an export: its tables show the
solutions only.

A Table V run's ``config.json`` names the Q-table it started from by an absolute path, and
a run on a scenario file names the experiment's copy of the file
(``scenarios/<stem>.yaml``, :mod:`~evofql.experiments.scenario_files`) likewise; the export
copies ``scenarios/`` and writes both paths relative to the experiment's directory (no path
of the exporting machine in the repository, :func:`portable_config`), and
:func:`seed_from_results` copies the scenario files back and writes the absolute paths in
the directory it seeds, so that ``evofql reproduce`` there counts the run as finished, its
Table V runs find their Q-tables and its runs on files find the layout they were made on.
A scenario file that the plan names by an absolute path is named in the export's plan by
that copy, ``scenarios/<stem>.yaml`` (:func:`portable_settings`; a relative path stays as it
was given, as in the plan). Likewise an ``evaluation.json`` names the run it evaluated as
given to ``evofql evaluate`` and its scenario as the run's config does: the export names the
run by its directory relative to the experiment's and the scenario relative to the
experiment (:func:`portable_evaluation`), and so does the directory seeded back. A trained
navigator's runs name its copied table (``navigator/qtable.json``) as a Table V run names
its source's, and a navigator given by an absolute path is named in the export's plan by its
copy, ``navigator``.

An export may go on from an older one: a plan that gained a navigator since
(:func:`~evofql.experiments.reproduction.covers`) is exported over its export without one,
and seeded from it.
"""

from __future__ import annotations

import dataclasses
import json
import shutil
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from evofql.evaluation.episodes import (
    EPISODES_FILE,
    SUMMARY_FILE,
    read_summary,
    write_summary,
)
from evofql.evaluation.paths import PATHS_FILE
from evofql.experiments.ablation import PLAN_FILE as ABLATION_PLAN
from evofql.experiments.ablation import load_ablation_plan, plan_ablation
from evofql.experiments.benchmark_run import CELL_FILE
from evofql.experiments.jobs import Job, PlanSettings, plan_jobs
from evofql.experiments.navigator_ablation import PLAN_FILE as NAVIGATOR_PLAN
from evofql.experiments.navigator_ablation import (
    VALIDATION,
    load_navigator_plan,
    plan_navigator_ablation,
)
from evofql.experiments.reproduction import PLAN_FILE, covers, read_plan
from evofql.experiments.scenario_files import (
    copy_scenario_files,
    is_scenario_file,
    scenario_copy,
)
from evofql.experiments.trained_navigator import NAVIGATOR_DIR, copy_navigator
from evofql.experiments.wall_time import run_timing, write_timing
from evofql.training.action_counts import copy_action_counts
from evofql.training.files import write_atomic
from evofql.training.provenance import provenance
from evofql.training.run_dir import RunDir

EXPORTED_FILES = (RunDir.ATTEMPTS, RunDir.SUMMARY, RunDir.EVOLUTION, RunDir.LAYOUTS,
                  RunDir.QTABLE, RunDir.PPO_MODEL)
"""The files of a finished run an export copies as they are, beside its ``config.json``
(rewritten, see the module) and, last, ``finished.json``."""
EXPORT_FILE = "export.json"
"""The provenance of the export and its counts of runs."""
REPRODUCTION, ABLATION, NAVIGATOR_ABLATION = "reproduction", "ablation", "navigator-ablation"
PLAN_FILES = {REPRODUCTION: PLAN_FILE, ABLATION: ABLATION_PLAN,
              NAVIGATOR_ABLATION: NAVIGATOR_PLAN}
"""Each kind of experiment's plan file."""
INIT_QTABLE, SCENARIO = "init_qtable", "scenario"
PATH_SETTINGS = (INIT_QTABLE, SCENARIO)
"""The settings of a run that :func:`~evofql.experiments.jobs.plan_jobs` may make absolute
paths in the experiment: the Q-table a Table V run starts from, the copy of a scenario
file."""


@dataclass(frozen=True)
class Experiment:
    """A reproduction or an ablation directory, with its planned jobs."""

    kind: str
    """:data:`REPRODUCTION`, :data:`ABLATION` or :data:`NAVIGATOR_ABLATION`."""
    root: Path
    settings: Any
    """:class:`~evofql.experiments.jobs.PlanSettings`,
    :class:`~evofql.experiments.ablation.AblationSettings` or
    :class:`~evofql.experiments.navigator_ablation.NavigatorAblationSettings`."""
    jobs: tuple[Job, ...]

    @property
    def plan_file(self) -> Path:
        return self.root / PLAN_FILES[self.kind]


def portable_settings(settings: Any) -> Any:
    """A reproduction's settings with each scenario file given by an absolute path (a path of
    the machine that planned it) named instead by the experiment's copy of it, relative to
    the experiment (``scenarios/<stem>.yaml``, the layout its runs were made on), and so its
    navigator (``navigator``); other settings, and an ablation's (shipped scenarios only),
    unchanged. An export's plan holds these."""
    scenarios = tuple(scenario_copy(Path(), s).as_posix()
                      if is_scenario_file(s) and Path(s).is_absolute() else s
                      for s in settings.scenarios)
    changed = {} if scenarios == settings.scenarios else {"scenarios": scenarios}
    navigator = getattr(settings, "navigator", None)
    if navigator is not None and Path(navigator).is_absolute():
        changed["navigator"] = NAVIGATOR_DIR
    return dataclasses.replace(settings, **changed) if changed else settings


def _write_portable_plan(experiment: Experiment, target: Path) -> None:
    """Copy ``experiment``'s plan into ``target`` with :func:`portable_settings`."""
    document = json.loads(experiment.plan_file.read_text(encoding="utf-8"))
    portable = portable_settings(experiment.settings)
    if "scenarios" in document:
        document["scenarios"] = list(portable.scenarios)
    if document.get("navigator") is not None:
        document["navigator"] = portable.navigator
    write_atomic(target / experiment.plan_file.name, json.dumps(document, indent=2) + "\n")


def open_experiment(root: Path) -> Experiment:
    """The experiment in ``root``: a reproduction (``plan.json``), an ablation
    (``ablation.json``) or a navigator ablation (``navigator-ablation.json``), with its jobs
    planned in ``root``.

    Raises
    ------
    ValueError
        One line naming ``root``: no plan file is there, or more than one.
    """

    root = Path(root)
    found = [kind for kind, name in PLAN_FILES.items() if (root / name).is_file()]
    if len(found) != 1:
        raise ValueError(f"{root}: not an experiment directory: expected one of {PLAN_FILE} "
                         f"(evofql reproduce), {ABLATION_PLAN} or {NAVIGATOR_PLAN} (evofql "
                         f"ablate), found {' and '.join(PLAN_FILES[k] for k in found) or 'none'}")
    if found[0] == REPRODUCTION:
        settings = read_plan(root / PLAN_FILE)
        return Experiment(REPRODUCTION, root, settings, tuple(plan_jobs(settings, root)))
    if found[0] == NAVIGATOR_ABLATION:
        settings = load_navigator_plan(root)
        return Experiment(NAVIGATOR_ABLATION, root, settings,
                          tuple(plan_navigator_ablation(settings, root)))
    settings = load_ablation_plan(root)
    return Experiment(ABLATION, root, settings, tuple(plan_ablation(settings, root)))


def _relative(document: dict[str, Any], name: str, root: Path) -> dict[str, Any]:
    """``document`` with its setting ``name``, where it is an absolute path, relative to
    ``root``."""
    value = document.get(name)
    if value is None or not Path(value).is_absolute():
        return document
    try:
        relative = Path(value).relative_to(Path(root).resolve())
    except ValueError:
        raise ValueError(f"{name} {value} is outside the experiment directory {root}: "
                         "cannot export it") from None
    return {**document, name: relative.as_posix()}


def portable_config(config: dict[str, Any], root: Path) -> dict[str, Any]:
    """``config`` with its settings of :data:`PATH_SETTINGS` relative to ``root`` (paths in
    ``root`` that :func:`~evofql.experiments.jobs.plan_jobs` made absolute); other settings
    unchanged."""
    for name in PATH_SETTINGS:
        config = _relative(config, name, root)
    return config


def is_exported_finished(job: Job, root: Path) -> bool:
    """Whether the export in ``root`` holds ``job``'s finished run, with the job's settings
    (its paths compared relative to ``root``)."""
    return RunDir(job.run_dir).is_finished(portable_config(job.config, root))


def portable_evaluation(document: dict[str, Any], key: str, root: Path) -> dict[str, Any]:
    """``document`` (an ``evaluation.json``) naming the run it evaluated by ``key``, its
    directory relative to the experiment's, instead of the path given to ``evofql
    evaluate``, and its scenario (the run's setting) relative to ``root``, the experiment's
    directory, where it is the absolute path of a copy there."""
    return _relative({**document, "run_dir": key}, SCENARIO, root)


def _copy_evaluations(source: RunDir, target: RunDir, key: str, root: Path) -> None:
    """Copy each of the run's evaluations (:attr:`RunDir.EVALUATION_FOLDERS`) where it has
    one, its ``episodes.csv``, then its ``evaluation.json`` with its ``run_dir`` made
    relative (:func:`portable_evaluation`), else remove the target's; ``root`` is the
    source's experiment directory."""
    for name in RunDir.EVALUATION_FOLDERS:
        evaluation = read_summary(source.file(name))
        episodes, summary = (target.file(f"{name}/{file}")
                             for file in (EPISODES_FILE, SUMMARY_FILE))
        if evaluation is None:
            summary.unlink(missing_ok=True)
            episodes.unlink(missing_ok=True)
            continue
        episodes.parent.mkdir(exist_ok=True)
        shutil.copyfile(source.file(f"{name}/{EPISODES_FILE}"), episodes)
        write_summary(summary.parent, portable_evaluation(evaluation, key, root))


def copy_run(source: RunDir, target: RunDir, config: dict[str, Any], key: str,
             root: Path, *, starts: Sequence[int] | None = ()) -> None:
    """Copy a finished run's compact files, ``config`` as its settings, its wall time
    (measured from the source's files, or the source's own ``timing.json`` where it is an
    export), its evaluation (named by ``key``; ``root`` the source's experiment directory),
    the start records of the attempts ``starts`` that it has (None: all it has), the marker
    last."""
    target.clear_finished()
    target.path.mkdir(parents=True, exist_ok=True)
    document = json.loads(source.file(RunDir.CONFIG).read_text())
    target.write_config(config, document.get("provenance"))
    for name in EXPORTED_FILES:
        if source.file(name).exists():
            shutil.copyfile(source.file(name), target.file(name))
        else:
            target.file(name).unlink(missing_ok=True)
    kept = (sorted(source.file(RunDir.STARTS).glob("attempt-*.json")) if starts is None
            else [source.start_file(attempt) for attempt in starts])
    for record in kept:
        if record.is_file():
            into = target.file(RunDir.STARTS) / record.name
            into.parent.mkdir(exist_ok=True)
            shutil.copyfile(record, into)
    write_timing(target, run_timing(source))
    copy_action_counts(source, target)
    _copy_evaluations(source, target, key, root)
    shutil.copyfile(source.file(RunDir.FINISHED), target.file(RunDir.FINISHED))


def copy_validation_cells(source: Path, target: Path, *, keep_done: bool) -> int:
    """Copy every done validation cell of a navigator ablation (``validation/<variant>/
    seed-NN/<layout>/``: its paths, its episodes, then its ``cell.json``) from the
    experiment ``source`` into ``target``; with ``keep_done``, not those ``target`` already
    holds done. How many were copied."""
    copied = 0
    for done in sorted(Path(source).glob(f"{VALIDATION}/*/*/*/{CELL_FILE}")):
        cell = done.parent.relative_to(source)
        into = Path(target) / cell
        if keep_done and (into / CELL_FILE).is_file():
            continue
        into.mkdir(parents=True, exist_ok=True)
        (into / CELL_FILE).unlink(missing_ok=True)
        for name in (PATHS_FILE, EPISODES_FILE, CELL_FILE):
            shutil.copyfile(done.parent / name, into / name)
        copied += 1
    return copied


@dataclass(frozen=True)
class ExportCounts:
    """What :func:`export_experiment` or :func:`seed_from_results` did."""

    copied: int
    """Finished runs copied."""
    finished: int
    """Finished runs the target holds now."""
    planned: int
    """Runs the plan has."""


def _count_finished(jobs: Sequence[Job], finished) -> int:
    return sum(1 for job in jobs if finished(job))


def _holds_plan_of(directory: Path, experiment: Experiment, *, other: str, advice: str,
                   kept: bool) -> bool:
    """Whether ``directory`` already holds the plan of ``experiment``; a ValueError saying it
    holds ``other`` experiment, then ``advice``, when it holds another one's. The plan that
    stays (``directory``'s where ``kept``, else ``experiment``'s) may have a navigator that
    the other lacks (:func:`~evofql.experiments.reproduction.covers`)."""
    if not (directory / experiment.plan_file.name).exists():
        return False
    held = open_experiment(directory)
    mine, theirs = portable_settings(held.settings), portable_settings(experiment.settings)
    if held.kind == experiment.kind == REPRODUCTION:
        agree = covers(mine, theirs) if kept else covers(theirs, mine)
    else:
        agree = mine == theirs
    if not agree:
        raise ValueError(f"{directory} holds {other} {held.kind} ({held.plan_file}) than "
                         f"{experiment.root}; {advice}")
    return True


def export_experiment(source: Path, target: Path, *, starts: Sequence[int] = ()
                      ) -> ExportCounts:
    """Copy the plan, the copies of its scenario files and every finished run of the
    experiment in ``source`` into ``target`` (created if need be; runs already there and not
    finished in ``source`` are kept), with each run's start records of the attempts
    ``starts`` (the tables a learning curve is judged at: ``evofql benchmark RUN
    --at-attempts``).

    Raises
    ------
    ValueError
        ``source`` is not an experiment directory, or ``target`` holds another experiment.
    """
    experiment = open_experiment(source)
    target = Path(target)
    _holds_plan_of(target, experiment, other="an export of another",
                   advice="export to another directory", kept=False)
    target.mkdir(parents=True, exist_ok=True)
    _write_portable_plan(experiment, target)
    copy_scenario_files(experiment.settings.scenarios, source, target)
    copy_navigator(source, target)
    copied = 0
    for job in experiment.jobs:
        run = RunDir(job.run_dir)
        if run.is_finished(job.config):
            copy_run(run, RunDir(target / job.key), portable_config(job.config, source),
                     job.key, source, starts=starts)
            copied += 1
    if experiment.kind == NAVIGATOR_ABLATION:
        copy_validation_cells(source, target, keep_done=False)
    exported = open_experiment(target)
    counts = ExportCounts(copied, _count_finished(
        exported.jobs, lambda job: is_exported_finished(job, target)), len(exported.jobs))
    write_atomic(target / EXPORT_FILE, json.dumps(
        {"kind": experiment.kind, "num_finished": counts.finished,
         "num_planned": counts.planned, "provenance": provenance()}, indent=2) + "\n")
    return counts


def seed_from_results(results: Path, out_dir: Path, settings: PlanSettings | None = None
                      ) -> ExportCounts:
    """Copy the exported experiment in ``results`` into ``out_dir``: its plan (when
    ``out_dir`` has none), the copies of its scenario files and every finished run that
    ``out_dir`` does not hold finished, so that ``evofql reproduce`` or ``evofql ablate
    --out out_dir`` counts them as done and runs only the rest.

    With ``settings``, a reproduction's plan that is not the export's (other presets or
    scenarios, say: neither plan covers the other, :func:`~.reproduction.covers`), only the
    runs that plan has too are copied, each where its directory and its settings are the
    same, with the copies of the scenario files the plan names; the plan is not copied
    (``evofql reproduce`` writes its own). A trained navigator's runs are not copied so.

    Raises
    ------
    ValueError
        ``results`` is not an exported experiment, or ``out_dir`` holds another one.
    """
    exported = open_experiment(results)
    out_dir = Path(out_dir)
    if settings is not None and exported.kind == REPRODUCTION and not (
            covers(settings, exported.settings) or covers(exported.settings, settings)):
        return _seed_runs_of_another_plan(exported, out_dir, settings)
    if not _holds_plan_of(out_dir, exported, other="another", advice="use another --out",
                          kept=True):
        out_dir.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(exported.plan_file, out_dir / exported.plan_file.name)
    copy_scenario_files(exported.settings.scenarios, results, out_dir)
    copy_navigator(results, out_dir)
    seeded = open_experiment(out_dir)
    if seeded.kind == NAVIGATOR_ABLATION:
        copy_validation_cells(results, out_dir, keep_done=True)
    by_key = {job.key: job for job in seeded.jobs}
    copied = 0
    for job in exported.jobs:
        local = by_key[job.key]
        if is_exported_finished(job, results) and not RunDir(local.run_dir).is_finished(
                local.config):
            copy_run(RunDir(job.run_dir), RunDir(local.run_dir), local.config, job.key,
                     results, starts=None)
            copied += 1
    return ExportCounts(copied, _count_finished(
        seeded.jobs, lambda job: RunDir(job.run_dir).is_finished(job.config)),
        len(seeded.jobs))


def _seed_runs_of_another_plan(exported: Experiment, out_dir: Path, settings: PlanSettings
                               ) -> ExportCounts:
    """The runs of ``exported`` that the plan ``settings`` has too, copied into ``out_dir``
    (:func:`seed_from_results`)."""
    local = {job.key: job for job in plan_jobs(dataclasses.replace(settings, navigator=None),
                                               out_dir)}
    copy_scenario_files(settings.scenarios, exported.root, out_dir)
    copied = 0
    for job in exported.jobs:
        mine = local.get(job.key)
        if (mine is None or not is_exported_finished(job, exported.root)
                or RunDir(mine.run_dir).is_finished(mine.config)
                or portable_config(mine.config, out_dir)
                != portable_config(job.config, exported.root)):
            continue
        copy_run(RunDir(job.run_dir), RunDir(mine.run_dir), mine.config, job.key,
                 exported.root)
        copied += 1
    return ExportCounts(copied, _count_finished(
        local.values(), lambda job: RunDir(job.run_dir).is_finished(job.config)), len(local))
