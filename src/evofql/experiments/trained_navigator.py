"""A trained navigator in a reproduction: the paper's own setting (Section IV: learn in the
layout judged, first success and solutions within a budget), with the robot starting from a
table trained elsewhere instead of from zeros.

``evofql reproduce --navigator RUN`` adds to Tables III and IV's plan one run per scenario
and seed that starts from the final Q-table of the finished training run ``RUN`` (e.g. a
navigator trained across the train split's layouts) and learns on, with ``RUN``'s own
settings: its perception, reward, controller and evolution, only the scenario, seed, budget,
time limit and starting table the plan's. It is the transfer of Table V from many layouts
to an unseen one, judged as the presets from scratch beside it are.

- When the plan is made, ``RUN``'s ``config.json`` and ``qtable.json`` are read (one line
  naming the file otherwise: no finished run, a bad setting, a table that does not fit its
  settings' rules and actions) and copied into ``DIR/navigator/`` (:func:`new_copies`); the
  runs read the copy, as a Table V run reads its source's table, so that a resumed
  reproduction, a Dask worker and an export need only ``DIR``. A run edited since its copy
  was made is refused, not mixed in.
- Its runs go in ``runs/navigator/<scenario>/<reward>-<evo|noevo>/seed-NN``
  (:data:`NAVIGATOR_OWNER`, :func:`navigator_place`), its model ``RUN``'s.
- A plan made without a navigator may be given one later (its other runs are unchanged;
  a plan's navigator is never changed): the navigator joins an experiment of the presets
  from scratch, e.g. ``--from-results results/layout-learning``.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any

from evofql.learners.fql.config import TrainConfig
from evofql.training.files import RunFileError, load_qtable, write_atomic
from evofql.training.run_dir import RunDir

NAVIGATOR_OWNER = "navigator"
"""The directory of the navigator's runs under ``runs/`` (no preset has this name)."""
NAVIGATOR_DIR = "navigator"
"""The directory of an experiment that holds the copy of the navigator's run."""
COPIED = (RunDir.CONFIG, RunDir.QTABLE)
"""The files of the navigator's run that are copied: its settings and its final table."""


def navigator_copy(root: Path) -> RunDir:
    """The copy of the navigator's run in the experiment in ``root``."""
    return RunDir(Path(root) / NAVIGATOR_DIR)


def _checked(run: RunDir, *, finished: bool = True) -> TrainConfig:
    """The settings of the navigator's run ``run`` (or its copy, not ``finished``), its
    table checked against them.

    Raises
    ------
    ValueError
        One line naming the run or its file: not a finished run, or its settings or its
        Q-table unreadable or not fitting each other.
    """
    if (finished and not run.file(RunDir.FINISHED).is_file()) or not run.file(
            RunDir.QTABLE).is_file():
        raise ValueError(f"--navigator {run.path}: not a finished FQL training run (no "
                         f"{RunDir.FINISHED} or no {RunDir.QTABLE})")
    try:
        settings = run.read_settings()
        if settings is None:
            raise RunFileError(f"{run.file(RunDir.CONFIG)}: no such file")
        config = TrainConfig.from_dict(settings)
        load_qtable(run.file(RunDir.QTABLE), num_rules=config.qtable_shape[0],
                    num_actions=config.qtable_shape[1])
    except ValueError as error:
        raise ValueError(f"--navigator {run.path}: {error}") from None
    return config


def new_copies(navigator: str | None, root: Path) -> dict[Path, bytes]:
    """The copy of the run ``navigator`` that the experiment in ``root`` lacks (its files by
    path), the run checked first (:func:`_checked`); nothing for no navigator or a copy
    already there.

    Raises
    ------
    ValueError
        A run that cannot be the navigator, or one whose files differ from the copy the
        experiment's runs were made from.
    """
    if navigator is None:
        return {}
    copy, given = navigator_copy(root), RunDir(Path(navigator))
    if copy.file(RunDir.QTABLE).is_file():
        for name in COPIED:
            if given.file(name).is_file() and (given.file(name).read_bytes()
                                               != copy.file(name).read_bytes()):
                raise ValueError(f"--navigator {navigator}: its {name} differs from "
                                 f"{copy.file(name)}, the copy this reproduction's runs "
                                 "were made from: restore the run or use another --out")
        return {}
    _checked(given)
    return {copy.file(name): given.file(name).read_bytes() for name in COPIED}


def copy_navigator(source: Path, target: Path) -> None:
    """Copy the experiment in ``source``'s copy of its navigator's run into the experiment
    in ``target`` (an export, or a directory seeded from one); nothing where ``source`` has
    none.

    Raises
    ------
    ValueError
        ``target`` holds another navigator's copy.
    """
    held, into = navigator_copy(source), navigator_copy(target)
    if not held.file(RunDir.QTABLE).is_file():
        return
    for name in COPIED:
        if into.file(name).is_file() and into.file(name).read_bytes() != held.file(
                name).read_bytes():
            raise ValueError(f"{into.file(name)} differs from {held.file(name)}: {target} "
                             "holds another reproduction's navigator; use another directory")
    for name in COPIED:
        write_atomic(into.file(name), held.file(name).read_bytes())


def navigator_config(root: Path) -> TrainConfig:
    """The settings of the navigator's run copied into the experiment in ``root``.

    Raises
    ------
    ValueError
        One line: the experiment has no copy of its navigator (a plan that names one was
        opened without its ``navigator/`` directory), or the copy is unreadable.
    """
    copy = navigator_copy(root)
    if not copy.file(RunDir.CONFIG).is_file():
        raise ValueError(f"{root}: its plan has a navigator but {copy.file(RunDir.CONFIG)} is "
                         "missing: copy the experiment whole")
    return _checked(copy, finished=False)


def navigator_job_config(root: Path, scenario: str, seed: int, num_attempts: int,
                         time_limit_s: float | None) -> dict[str, Any]:
    """The :class:`~evofql.learners.fql.config.TrainConfig` dict of the navigator's run of
    ``scenario`` (a shipped name or the absolute path of a scenario file's copy) and
    ``seed``: its run's settings, one scenario instead of drawn layouts, the plan's budget
    and time limit, and its copied table to start from."""
    config = navigator_config(root)
    return dataclasses.replace(
        config, scenario=scenario, layouts=None, split="train", seed=seed,
        num_attempts=num_attempts, time_limit_s=time_limit_s,
        init_qtable=str(navigator_copy(Path(root).resolve()).file(RunDir.QTABLE))).to_dict()

