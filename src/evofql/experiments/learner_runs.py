"""Where the learner runs are: a directory of runs laid out as::

    results/learners/attempts-<B>/<learner>/<scenario>/seed-<NN>/   (config.json, attempts.csv, ...)

where ``<learner>`` names the learner and its settings (``ppo-features``, ``ppo-image``,
``fql-paper``, ``fql-evofql``: ``evofql train --learner ppo --ppo-observation features``,
``evofql train --preset paper`` ...) and ``<B>`` the run's budget; beside them, the FQL
method's runs of an exported reproduction (:func:`reproduction_runs`). Only finished runs
(``finished.json``) count. :mod:`evofql.analysis.learners_table` compares them.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from evofql.experiments.export import (
    copy_run,
    is_exported_finished,
    open_experiment,
    portable_config,
)
from evofql.experiments.jobs import SCENARIOS
from evofql.training.run_dir import RunDir

BUDGET_PREFIX = "attempts-"


@dataclass(frozen=True)
class LearnerRun:
    budget: int
    learner: str
    scenario: str
    seed: int
    path: Path

    def attempts(self) -> list[dict[str, str]]:
        return RunDir(self.path).read_attempts()


def has_learner_runs(root: Path) -> bool:
    """Whether ``root`` holds runs laid out as this module reads them."""
    return any(p.is_dir() and p.name.startswith(BUDGET_PREFIX) for p in Path(root).iterdir())


def learner_runs(root: Path) -> list[LearnerRun]:
    """The finished runs under ``root`` (``attempts-<B>/<learner>/<scenario>/seed-<NN>``)."""
    found = []
    for path in sorted(Path(root).glob(f"{BUDGET_PREFIX}*/*/*/seed-*")):
        if not (path / "finished.json").is_file():
            continue
        budget = path.parts[-4].removeprefix(BUDGET_PREFIX)
        if not budget.isdigit() or not path.name.removeprefix("seed-").isdigit():
            raise ValueError(f"{path}: not attempts-<B>/<learner>/<scenario>/seed-<NN>")
        found.append(LearnerRun(int(budget), path.parts[-3], path.parts[-2],
                                int(path.name.removeprefix("seed-")), path))
    return found


def reproduction_runs(root: Path) -> list[LearnerRun]:
    """The finished runs of R1 with evolution from scratch (the paper's proposed model) of an
    exported reproduction in ``root``, as the learner ``fql-<preset>``: the FQL method's
    runs of the reproduction's budget, beside the learner runs (the same seeds and settings
    as ``evofql train --preset <preset>``)."""
    experiment = open_experiment(root)
    found = []
    for job in experiment.jobs:
        if job.is_main_model and is_exported_finished(job, experiment.root):
            owner, group = job.place.owner, job.place.group
            found.append(LearnerRun(job.num_attempts, f"fql-{owner}", group, job.seed,
                                    Path(job.run_dir)))
    return found


def runs_with_reproductions(root: Path, reproductions: Sequence[Path]
                        ) -> tuple[list[LearnerRun], list[Path], list[str]]:
    """The finished runs under ``root`` with the FQL runs of the exported ``reproductions``
    (:func:`reproduction_runs`) on the scenarios the learner runs cover; the reproductions
    that lent runs; the scenarios, the paper's first. All empty without finished learner
    runs under ``root``."""
    runs = learner_runs(root)
    if not runs:
        return [], [], []
    covered = {run.scenario for run in runs}
    lent = {Path(path): [run for run in reproduction_runs(path) if run.scenario in covered]
            for path in reproductions}
    lenders = [path for path, borrowed in lent.items() if borrowed]
    runs += [run for borrowed in lent.values() for run in borrowed]
    scenarios = [s for s in SCENARIOS if any(r.scenario == s for r in runs)]
    scenarios += sorted({r.scenario for r in runs} - set(scenarios))
    return runs, lenders, scenarios


def export_learner_runs(source: Path, target: Path, *, starts: Sequence[int] = ()) -> int:
    """Copy the compact files of every finished run under ``source`` laid out as
    :func:`learner_runs` reads them (``attempts-<B>/<learner>/
    <scenario>/seed-<NN>``, no plan: e.g. PPO and FQL runs of ``evofql train``) into the same
    place under ``target``, with the start records of the attempts ``starts`` (a FQL run's,
    :func:`~evofql.experiments.export.copy_run`); the number copied. A PPO run's final
    model (``ppo-model.zip``) is copied too, its checkpoint left behind with the
    trajectories.

    Raises
    ------
    ValueError
        ``source`` holds no such runs, or a run's settings name a path outside ``source``.
    """
    source, target = Path(source), Path(target)
    if not source.is_dir() or not has_learner_runs(source):
        raise ValueError(f"{source}: neither an experiment directory nor a directory of "
                         "learner runs (attempts-<B>/<learner>/<scenario>/seed-<NN>)")
    runs = learner_runs(source)
    for run in runs:
        key = run.path.relative_to(source).as_posix()
        config = portable_config(RunDir(run.path).read_settings(), source)
        copy_run(RunDir(run.path), RunDir(target / key), config, key, source, starts=starts)
    return len(runs)
