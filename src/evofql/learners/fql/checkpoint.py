"""A FQL run's checkpoint, checked part by part so that a damaged one is refused at load, not
deep in a resumed run: the settings (:meth:`~evofql.learners.fql.config.TrainConfig.from_dict`),
the controller's Q-table and pending step, the evolution's archive and trigger, the random
streams' states, and the attempts done with the lengths of the append-only files (a version-2
checkpoint: the rows of ``attempts.csv`` and the bred children instead), each of the types and
shapes the run needs.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from evofql.control.evolution import EvolutionSettings
from evofql.control.fuzzy_q import FQLSettings
from evofql.learners.fql.config import SETTING_RANGES, TrainConfig
from evofql.training import files
from evofql.training.checkpoint_checks import CheckpointPart, check_appended, check_rows
from evofql.training.run_dir import ATTEMPT_INTEGERS, ATTEMPT_NUMBERS, RunDir


def load_checkpoint(run_dir: RunDir) -> dict[str, Any]:
    """The checkpoint of the FQL run in ``run_dir``, every part checked
    (:func:`check_checkpoint`)."""
    path = run_dir.file(RunDir.CHECKPOINT)
    document = files.load_checkpoint(path)
    check_checkpoint(document, path)
    return document


def check_checkpoint(document: dict[str, Any], path: Path) -> None:
    """Raise :class:`~evofql.training.files.CheckpointError` naming ``path`` and the key of
    the first part of ``document`` that a resumed run could not use."""
    part = CheckpointPart(path)
    try:
        config = TrainConfig.from_dict(document["config"])
    except ValueError as error:
        raise part.fail("config", str(error)) from None
    shape = config.qtable_shape
    _check_controller(part, document["controller"], shape)
    _check_evolution(part, document["evolution"], shape)
    rng = part.mapping(document["rng"], "rng", ("controller", "evolution"))
    for name in ("controller", "evolution"):
        try:
            np.random.PCG64().state = rng[name]
        except (TypeError, ValueError, KeyError, OverflowError) as error:
            raise part.fail(f"rng.{name}", f"not a PCG64 state ({error})") from None
    if document["version"] == 2:
        check_rows(document["rows"], path, config.num_attempts, row_integers=ATTEMPT_INTEGERS,
                   row_numbers=ATTEMPT_NUMBERS)
    else:
        check_appended(document, path, config.num_attempts, RunDir.APPENDED)


def _check_controller(part: CheckpointPart, value: Any, shape: tuple[int, int]) -> None:
    controller = part.mapping(value, "controller", ("settings", "q", "pending"))
    part.settings(FQLSettings, controller["settings"], "controller.settings", SETTING_RANGES)
    part.table(controller["q"], "controller.q", shape)
    pending = controller["pending"]
    if pending is not None:
        pending = part.mapping(pending, "controller.pending", ("phi", "chosen"))
        phi = part.items(pending["phi"], "controller.pending.phi", shape[0])
        for k, v in enumerate(phi):
            part.number(v, f"controller.pending.phi[{k}]")
        chosen = part.items(pending["chosen"], "controller.pending.chosen", shape[0])
        for k, v in enumerate(chosen):
            part.integer(v, f"controller.pending.chosen[{k}]", 0, shape[1] - 1)


def _check_evolution(part: CheckpointPart, value: Any, shape: tuple[int, int]) -> None:
    evolution = part.mapping(value, "evolution", (
        "settings", "archive", "best_score", "attempts_without_improvement"))
    part.settings(EvolutionSettings, evolution["settings"], "evolution.settings",
                  SETTING_RANGES)
    archive = part.mapping(evolution["archive"], "evolution.archive",
                           ("attempts", "scores", "q_tables"))
    attempts = part.items(archive["attempts"], "evolution.archive.attempts")
    size = len(attempts)
    for k, v in enumerate(attempts):
        part.integer(v, f"evolution.archive.attempts[{k}]", 1)
    for k, v in enumerate(part.items(archive["scores"], "evolution.archive.scores", size)):
        part.number(v, f"evolution.archive.scores[{k}]")
    for k, q in enumerate(part.items(archive["q_tables"], "evolution.archive.q_tables", size)):
        part.table(q, f"evolution.archive.q_tables[{k}]", shape)
    if evolution["best_score"] is not None:
        part.number(evolution["best_score"], "evolution.best_score")
    part.integer(evolution["attempts_without_improvement"],
                 "evolution.attempts_without_improvement")
    if "events" not in evolution:  # version 3: the children are in evolution.csv
        part.integer(part.mapping(evolution, "evolution", ("num_events",))["num_events"],
                     "evolution.num_events")
        return
    for k, event in enumerate(part.items(evolution["events"], "evolution.events")):
        key = f"evolution.events[{k}]"
        event = part.mapping(event, key, ("attempt", "parent_attempts", "parent_scores"))
        part.integer(event["attempt"], f"{key}.attempt", 1)
        parents = part.items(event["parent_attempts"], f"{key}.parent_attempts")
        for j, v in enumerate(parents):
            part.integer(v, f"{key}.parent_attempts[{j}]", 1)
        scores = part.items(event["parent_scores"], f"{key}.parent_scores", len(parents))
        for j, v in enumerate(scores):
            part.number(v, f"{key}.parent_scores[{j}]")
