"""Scenario files in a reproduction, beside the paper's scenarios: ``evofql reproduce
--scenarios heldout/zigzag.yaml``, so that a navigator is judged on layouts it was not
chosen on.

- ``--scenarios`` takes the shipped names (:data:`~evofql.world.scenario.BUILTIN_NAMES`) and
  paths of scenario files (anything else, read by :func:`evofql.world.scenario.load_scenario`),
  for Tables III and IV; Table V's transfers stay the paper's, between shipped scenarios.
  ``plan.json`` records a file as it was given (a relative path stays relative).
- A file's runs go in ``runs/<preset>/<stem>/<variant>/seed-NN`` (:func:`scenario_group`):
  its stem names them, so two files of one stem, a stem that is a shipped name or a
  transfer's directory, and a stem that is no plain directory name are refused
  (:func:`check_scenarios`).
- At plan time the file is loaded (one line naming it, otherwise) and copied into
  ``DIR/scenarios/<stem>.yaml`` (:func:`new_copies`), and every run of it names that copy as
  its scenario by its absolute path (:func:`run_scenario`), as a Table V run names its
  Q-table. So the runs, a resumed reproduction, a Dask worker, ``evofql evaluate`` and the
  report all read the layout the runs were made on, from whatever directory they are run:
  only a new plan needs the file where it was given. A file edited since its copy was made
  is refused, not mixed in. ``evofql export`` copies ``scenarios/`` with the runs and names
  the copy relative to the experiment (:func:`~evofql.experiments.export.portable_config`),
  and ``--from-results`` copies it back (:func:`copy_scenario_files`).
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Sequence
from pathlib import Path

from evofql.training.files import write_atomic
from evofql.world.scenario import BUILTIN_NAMES, load_scenario

SCENARIO_DIR = "scenarios"
"""The directory of an experiment that holds the copies of its scenario files."""
TRANSFER_PREFIX = "transfer-"
"""How the directories of Table V's runs start (:func:`~evofql.experiments.jobs.transfer_group`)."""
_STEM = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.-]*")
"""A stem that names a directory as it is: letters, digits, ``_``, ``.`` and ``-``."""


def is_scenario_file(scenario: str) -> bool:
    """Whether a plan's scenario is a file: anything that is not a shipped name."""
    return scenario not in BUILTIN_NAMES


def scenario_group(scenario: str) -> str:
    """The directory of a scenario's runs under ``runs/<preset>/``: a shipped name as it is,
    a file by its stem (``zigzag`` for ``heldout/zigzag.yaml``)."""
    return Path(scenario).stem if is_scenario_file(scenario) else scenario


def check_scenarios(scenarios: Sequence[str]) -> None:
    """Refuse the files among ``scenarios`` whose stem cannot name their runs' directory.

    Raises
    ------
    ValueError
        One line naming the file: a stem that is no plain directory name, a shipped name,
        or a transfer's directory, or that another file has too.
    """
    stems: dict[str, str] = {}
    for scenario in filter(is_scenario_file, scenarios):
        stem = scenario_group(scenario)
        if not _STEM.fullmatch(stem) or stem.startswith(TRANSFER_PREFIX):
            raise ValueError(f"scenario file {scenario!r}: its stem {stem!r} names its runs' "
                             "directory: it must be letters, digits, '_', '.' and '-', "
                             f"start with a letter or digit and not with '{TRANSFER_PREFIX}'")
        if stem in BUILTIN_NAMES:
            raise ValueError(f"scenario file {scenario}: its stem {stem} is a shipped "
                             "scenario's name, and would share its runs' directory: rename "
                             "the file")
        if stem in stems:
            raise ValueError(f"scenario files {stems[stem]} and {scenario} have the same stem "
                             f"{stem}, which names their runs' directory: rename one")
        stems[stem] = scenario


def scenario_copy(root: Path, scenario: str) -> Path:
    """Where the experiment in ``root`` keeps its copy of the file ``scenario``."""
    return Path(root) / SCENARIO_DIR / f"{scenario_group(scenario)}.yaml"


def run_scenario(root: Path, scenario: str) -> str:
    """The ``scenario`` setting of a run of the experiment in ``root``: a shipped name as it
    is, a file as the absolute path of its copy (:func:`scenario_copy`)."""
    if not is_scenario_file(scenario):
        return scenario
    return str(scenario_copy(Path(root).resolve(), scenario))


def new_copies(scenarios: Iterable[str], root: Path) -> dict[Path, bytes]:
    """The copies of the files among ``scenarios`` that the experiment in ``root`` lacks,
    each file loaded first; a copy already there is kept.

    Raises
    ------
    ValueError
        A file that is not a scenario (:class:`~evofql.world.scenario.ScenarioError`, one line
        naming it), or one that differs from the copy its runs were made on.
    """
    copies = {}
    for scenario in filter(is_scenario_file, scenarios):
        copy, given = scenario_copy(root, scenario), Path(scenario)
        if copy.is_file():
            if given.is_file() and given.read_bytes() != copy.read_bytes():
                raise ValueError(f"{scenario} differs from {copy}, the copy this "
                                 "reproduction's runs were made on: restore the file or use "
                                 "another --out")
            continue
        load_scenario(given)
        copies[copy] = given.read_bytes()
    return copies


def copy_scenario_files(scenarios: Iterable[str], source: Path, target: Path) -> None:
    """Copy the experiment in ``source``'s copies of the files among ``scenarios`` into the
    experiment in ``target`` (an export, or a directory seeded from one); a copy that
    ``source`` lacks is left out.

    Raises
    ------
    ValueError
        ``target`` holds another copy of one of the files.
    """

    for scenario in filter(is_scenario_file, scenarios):
        held, copy = scenario_copy(source, scenario), scenario_copy(target, scenario)
        if not held.is_file():
            continue
        if copy.is_file() and copy.read_bytes() != held.read_bytes():
            raise ValueError(f"{copy} differs from {held}: {target} holds another "
                             f"reproduction's copy of {scenario}; use another directory")
        write_atomic(copy, held.read_bytes())
