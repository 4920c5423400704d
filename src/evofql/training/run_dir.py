"""The run directory: the one place that knows where a training run's files are and how they
are read and written.

Layout (every file written atomically, :func:`evofql.training.files.write_atomic`, but the
three that grow by a row an attempt, which are appended to, :func:`RunDir.append_rows`)::

    config.json          every setting (TrainConfig.to_dict), plus "provenance"
    attempts.csv         one row per attempt (ATTEMPT_FIELDS)
    layouts.csv          a run that draws its layouts: each attempt's layout (LAYOUT_FIELDS)
    evolution.csv        one row per child bred (EVOLUTION_FIELDS; the parents' scores in m,
                         or shares of the start distance with evolution.score "relative")
    trajectories/attempt-NNNN.csv   every step of attempt NNNN (STEP_FIELDS)
    starts/attempt-NNNN.json        the agent's state when attempt NNNN began (its Q-table
                                    and exploration RNG): what ``evofql replay`` needs
    qtable.json          the Q-table after the last attempt
    ppo-model.zip        instead of the Q-table, a PPO run's model (SB3's ``save``)
    checkpoint.json      the state to resume from, written after each attempt's other files
    ppo-checkpoint.zip   instead, a PPO run's (:mod:`evofql.learners.ppo.checkpoint`)
    summary.json         what the run achieved, when it is finished
    finished.json        written last, atomically: the run is finished
    evaluation/          what ``evofql evaluate`` found (episodes.csv, evaluation.json)
    evaluation-disc/     the same with success only inside the target disc (--success disc)
    evaluation-online/   the same with the table learning within each episode (--learning
                         online); evaluation-online-disc/ with both
    evaluation-NAME/     the evaluation in another scenario, NAME (evaluate --scenario;
                         -disc, -online, -online-disc as above)

A run counts as finished only when ``finished.json`` exists (and, for a planned job, its
``config.json`` holds the job's settings): a run killed while writing its last attempt has
no marker and is resumed, never counted.

Attempts are numbered from 1 (``attempt`` columns, file names, ``bred_after_attempt``).

Every file is checked as it is read (:func:`evofql.training.files.read_table`, the checks
of :mod:`evofql.training.checkpoint_checks`, :meth:`TrainConfig.from_dict
<evofql.learners.fql.config.TrainConfig.from_dict>`): a damaged one is a
:class:`~evofql.training.files.RunFileError` whose one-line message names it and says why.
"""

from __future__ import annotations

import json
import math
import os
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any, ClassVar

import numpy as np

from evofql.environment.rollout import OUTCOMES
from evofql.training import files

ATTEMPT_FIELDS = (
    "attempt", "outcome", "num_steps", "sim_time_s", "path_length_m", "min_target_distance_m",
    "final_target_distance_m", "reward_sum", "evolved", "num_safety_steps",
)
"""Columns of ``attempts.csv``; ``evolved`` is 1 when the attempt started from a bred child;
``num_safety_steps`` counts the steps the sonar safety routine took over (0 when it is off)."""
STEP_FIELDS = (
    "step", "sim_time_s", "x", "y", "yaw", "action", "reward", "d_min_central_m",
    "target_distance_m", "densities", "top_rule", "safety",
)
"""Columns of a trajectory file; ``action`` is 1-based (a1–a4); ``densities`` are eq. (3)'s,
left to right, joined by spaces; ``top_rule`` is the rule with the largest φ (1-based,
Table I) when the action was chosen; ``safety`` is 1 where the sonar safety routine chose
the action instead. A policy without perception leaves ``densities`` and ``top_rule`` empty."""
EVOLUTION_FIELDS = ("bred_after_attempt", "parent_attempts", "parent_scores_m")
"""Columns of ``evolution.csv``: the attempt after which a child was bred, its parents'
attempt numbers and scores (closest approaches, m), space-separated."""
LAYOUT_FIELDS = ("attempt", "layout", "family", "seed", "shortest_path_m")
"""Columns of ``layouts.csv``: the generated layout of each attempt (its name, family and
seed, :mod:`evofql.world.layouts`) and ℓ, its shortest path from the nominal start (m)."""
LAYOUT_COLUMNS: dict[str, files.Column] = {
    "attempt": files.integer, "layout": str, "family": str, "seed": files.integer,
    "shortest_path_m": files.number}
ATTEMPT_INTEGERS = ("attempt", "num_steps", "evolved", "num_safety_steps")
"""The integer columns of ``attempts.csv``; ``outcome`` is text, the others numbers."""
ATTEMPT_NUMBERS = tuple(n for n in ATTEMPT_FIELDS
                        if n not in ATTEMPT_INTEGERS and n != "outcome")
"""The number columns of ``attempts.csv``."""
ATTEMPT_COLUMNS: dict[str, files.Column] = {
    name: files.integer if name in ATTEMPT_INTEGERS
    else files.one_of(OUTCOMES) if name == "outcome" else files.number
    for name in ATTEMPT_FIELDS}
STEP_COLUMNS: dict[str, files.Column] = {
    "step": files.integer, "sim_time_s": files.number, "x": files.number, "y": files.number,
    "yaw": files.number, "action": files.integer, "reward": files.number,
    "d_min_central_m": files.number, "target_distance_m": files.number,
    "densities": files.several(files.number), "top_rule": files.optional(files.integer),
    "safety": files.integer}
EVOLUTION_COLUMNS: dict[str, files.Column] = {
    "bred_after_attempt": files.integer, "parent_attempts": files.several(files.integer),
    "parent_scores_m": files.several(files.number)}
"""How the cells of each CSV file are checked as they are read."""
PROVENANCE_KEY = "provenance"
"""The key of ``config.json`` that holds :func:`evofql.training.provenance.provenance`."""


class RunDir:
    """A training run's directory.

    Parameters
    ----------
    path : Path
        The directory (need not exist yet).
    """

    CONFIG = "config.json"
    ATTEMPTS = "attempts.csv"
    LAYOUTS = "layouts.csv"
    EVOLUTION = "evolution.csv"
    TRAJECTORIES = "trajectories"
    STARTS = "starts"
    QTABLE = "qtable.json"
    PPO_MODEL = "ppo-model.zip"
    CHECKPOINT = "checkpoint.json"
    PPO_CHECKPOINT = "ppo-checkpoint.zip"
    SUMMARY = "summary.json"
    FINISHED = "finished.json"
    EVALUATION = "evaluation"
    """The folder ``evofql evaluate`` writes into by default."""
    EVALUATION_DISC = "evaluation-disc"
    """``evofql evaluate --success disc``'s, beside the evaluation under the scenario's rule."""
    EVALUATION_ONLINE = "evaluation-online"
    """``evofql evaluate --learning online``'s (under the scenario's rule)."""
    EVALUATION_ONLINE_DISC = "evaluation-online-disc"
    """``--learning online --success disc``'s."""
    EVALUATION_FOLDERS = (EVALUATION, EVALUATION_DISC, EVALUATION_ONLINE,
                          EVALUATION_ONLINE_DISC)
    """Every folder ``evofql evaluate`` writes into."""

    @classmethod
    def evaluation_folder(cls, *, disc: bool, online: bool) -> str:
        """The folder of an evaluation by the disc or the scenario's rule, of the table
        frozen or learning within each episode."""
        return {(False, False): cls.EVALUATION, (True, False): cls.EVALUATION_DISC,
                (False, True): cls.EVALUATION_ONLINE,
                (True, True): cls.EVALUATION_ONLINE_DISC}[disc, online]

    def __init__(self, path: Path | str):
        self.path = Path(path)

    def __repr__(self) -> str:
        return f"RunDir({str(self.path)!r})"

    def file(self, name: str) -> Path:
        """The path of one of the run's files (a class constant such as ``RunDir.CONFIG``)."""
        return self.path / name

    def trajectory_file(self, attempt: int) -> Path:
        return self.path / self.TRAJECTORIES / f"attempt-{attempt:04d}.csv"

    # --- settings ---------------------------------------------------------------------------

    def holds_run(self) -> bool:
        """Whether a run was started here (a config or a checkpoint exists)."""
        return any(self.file(name).exists()
                   for name in (self.CONFIG, self.CHECKPOINT, self.PPO_CHECKPOINT))

    def open(self, settings: dict[str, Any], provenance: dict[str, Any], *, resume: bool,
             checkpoint: str, load: Callable[[], dict[str, Any]]) -> dict[str, Any] | None:
        """Make the directory ready for a run of ``settings``; return the checkpoint to
        resume from, if any (``load()``: the checkpoint file ``checkpoint``, read and
        checked, with the run's settings under ``"config"``).

        Without ``resume``, a directory that already holds a run is refused
        (FileExistsError), so nothing is overwritten by mistake. With it, the partial writes
        of a kill are removed; a checkpoint of other settings is refused
        (:class:`~evofql.training.files.CheckpointError`); a directory with no checkpoint
        yet (a run stopped during its first attempt, or none at all) starts the run afresh,
        and says so on stderr. A fresh run gets its ``config.json`` here.
        """
        mine = json.loads(json.dumps(settings))
        if resume:
            self.remove_partial_writes()
        if resume and self.file(checkpoint).exists():
            document = load()
            saved = document["config"]
            if saved != mine:
                differ = sorted(k for k in set(saved) | set(mine)
                                if saved.get(k) != mine.get(k))
                raise files.CheckpointError(
                    f"{self.file(checkpoint)}: the run was started with other settings "
                    f"({', '.join(differ)} differ); resume with the same command")
            return document
        if not resume and self.holds_run():
            raise FileExistsError(
                f"{self.path} already holds a training run; continue it with --resume "
                "or choose another --out")
        if resume:
            saved = self.read_settings() if self.file(self.CONFIG).exists() else None
            if saved is not None and saved != mine:
                raise files.CheckpointError(
                    f"{self.file(self.CONFIG)}: the run was started with other settings "
                    "and has no checkpoint yet; resume with the same command or choose "
                    "another --out")
            print(f"{self.path}: no checkpoint yet, starting the run afresh", file=sys.stderr)
        self.clear_finished()
        self.cut_appended({})
        self.write_config(settings, provenance)
        return None

    def write_config(self, settings: dict[str, Any], provenance: dict[str, Any]) -> None:
        document = {**settings, PROVENANCE_KEY: provenance}
        files.write_atomic(self.file(self.CONFIG),
                           json.dumps(document, indent=2, sort_keys=True) + "\n")

    def _config_document(self) -> dict[str, Any] | None:
        path = self.file(self.CONFIG)
        if not path.exists():
            return None
        return files.read_json(path, "run config")

    def read_settings(self) -> dict[str, Any] | None:
        """The run's settings (``TrainConfig.to_dict()``), None if there is no config."""
        document = self._config_document()
        if document is None:
            return None
        return {k: v for k, v in document.items() if k != PROVENANCE_KEY}

    def read_provenance(self) -> dict[str, Any] | None:
        document = self._config_document()
        return None if document is None else document.get(PROVENANCE_KEY)

    # --- per attempt ------------------------------------------------------------------------

    def write_trajectory(self, attempt: int, steps: Sequence[dict[str, Any]]) -> None:
        files.write_atomic(self.trajectory_file(attempt), files.csv_text(STEP_FIELDS, steps))

    def read_trajectory(self, attempt: int) -> list[dict[str, str]]:
        return files.read_table(self.trajectory_file(attempt), "trajectory", STEP_COLUMNS)

    def trajectory_xy(self, attempt: int) -> np.ndarray:
        """(steps, 2) positions of one attempt."""
        rows = self.read_trajectory(attempt)
        return np.array([[float(r["x"]), float(r["y"])] for r in rows]).reshape(-1, 2)

    def start_file(self, attempt: int) -> Path:
        return self.path / self.STARTS / f"attempt-{attempt:04d}.json"

    def write_start(self, attempt: int, q: np.ndarray, rng_state: dict[str, Any]) -> None:
        """Record the agent's state as ``attempt`` begins: the live Q-table and the
        ``bit_generator.state`` of the controller's RNG (exact: floats and ints in JSON)."""
        document = {"attempt": attempt, "q": np.asarray(q, dtype=float).tolist(),
                    "rng": rng_state}
        files.write_atomic(self.start_file(attempt), json.dumps(document) + "\n")

    def read_start(self, attempt: int) -> dict[str, Any] | None:
        """The state recorded by :meth:`write_start` (``"q"``, ``"rng"``), None if the run
        has no record for ``attempt`` (a run from before the records existed)."""
        path = self.start_file(attempt)
        if not path.exists():
            return None
        document = files.read_json(path, "attempt start")
        if document.get("attempt") != attempt or not {"q", "rng"} <= set(document):
            raise files.CheckpointError(f"{path}: damaged attempt start record")
        return document

    APPENDED: ClassVar[dict[str, tuple[str, ...]]] = {
        ATTEMPTS: ATTEMPT_FIELDS, LAYOUTS: LAYOUT_FIELDS, EVOLUTION: EVOLUTION_FIELDS}
    """The files that only grow, a row an attempt (or a child), and their columns."""

    def append_rows(self, name: str, rows: Sequence[dict[str, Any]]) -> None:
        """Add ``rows`` at the end of the append-only file ``name`` (one of
        :attr:`APPENDED`); no rows still make the file, with its header."""
        files.append_csv(self.file(name), self.APPENDED[name], rows)

    def appended_lengths(self) -> dict[str, int]:
        """The length in bytes of each append-only file (0: not there): what a checkpoint
        records, so that a resumed run can cut what a kill left past it."""
        return {name: self.file(name).stat().st_size if self.file(name).exists() else 0
                for name in self.APPENDED}

    def cut_appended(self, lengths: dict[str, int]) -> None:
        """Cut each append-only file back to the length ``lengths`` (a checkpoint's)
        records: the rows of the attempts after it, or half of one, are dropped, to be
        written again. A file shorter than that is damaged (:class:`RunFileError`)."""
        for name in self.APPENDED:
            path, length = self.file(name), lengths.get(name, 0)
            size = path.stat().st_size if path.exists() else 0
            if size < length:
                raise files.RunFileError(
                    f"{path}: damaged ({size} bytes, but the checkpoint counts {length}); "
                    "the run cannot be resumed")
            if length == 0:
                path.unlink(missing_ok=True)
            elif size > length:
                os.truncate(path, length)

    def write_attempts(self, rows: Sequence[dict[str, Any]]) -> None:
        """``attempts.csv`` rewritten whole (a run resumed from a version-2 checkpoint)."""
        files.write_atomic(self.file(self.ATTEMPTS), files.csv_text(ATTEMPT_FIELDS, rows))

    def read_attempts(self) -> list[dict[str, str]]:
        """Rows of ``attempts.csv``; empty when the run has not written one yet."""
        path = self.file(self.ATTEMPTS)
        if not path.exists():
            return []
        rows = files.read_table(path, "attempts file", ATTEMPT_COLUMNS)
        for number, row in enumerate(rows, start=1):
            if int(row["attempt"]) != number:
                raise files.RunFileError(f"{path}: damaged attempts file (row {number} is "
                                         f"attempt {row['attempt']})")
        return rows

    def read_attempt_rows(self) -> list[dict[str, Any]]:
        """Rows of ``attempts.csv`` with their values as the run made them (ints, floats and
        the outcome; Python writes a float by its shortest exact repr, so they read back
        equal)."""
        return [{name: (row[name] if name == "outcome" else
                        int(row[name]) if name in ATTEMPT_INTEGERS else float(row[name]))
                 for name in ATTEMPT_FIELDS} for row in self.read_attempts()]

    def write_layouts(self, rows: Sequence[dict[str, Any]]) -> None:
        """``layouts.csv`` rewritten whole (a run resumed from a version-2 checkpoint)."""
        files.write_atomic(self.file(self.LAYOUTS), files.csv_text(LAYOUT_FIELDS, rows))

    def read_layouts(self) -> list[dict[str, Any]]:
        """Rows of ``layouts.csv`` as written (attempt and seed ints, ℓ a float); empty when
        there is none."""
        path = self.file(self.LAYOUTS)
        if not path.exists():
            return []
        rows = files.read_table(path, "layouts file", LAYOUT_COLUMNS)
        for number, row in enumerate(rows, start=1):
            if int(row["attempt"]) != number:
                raise files.RunFileError(f"{path}: damaged layouts file (row {number} is "
                                         f"attempt {row['attempt']})")
        return [{"attempt": int(r["attempt"]), "layout": r["layout"], "family": r["family"],
                 "seed": int(r["seed"]), "shortest_path_m": float(r["shortest_path_m"])}
                for r in rows]

    def write_evolution(self, rows: Sequence[dict[str, Any]]) -> None:
        """``evolution.csv`` rewritten whole (a run resumed from a version-2 checkpoint)."""
        files.write_atomic(self.file(self.EVOLUTION), files.csv_text(EVOLUTION_FIELDS, rows))

    def read_evolution(self) -> list[dict[str, str]]:
        path = self.file(self.EVOLUTION)
        return files.read_table(path, "evolution file", EVOLUTION_COLUMNS) if path.exists() else []

    def save_qtable(self, q: np.ndarray, rules: Sequence[str] | None = None) -> None:
        files.save_qtable(self.file(self.QTABLE), q, rules)

    def load_qtable(self, *, num_rules: int, num_actions: int) -> np.ndarray:
        return files.load_qtable(self.file(self.QTABLE), num_rules=num_rules,
                                 num_actions=num_actions)

    def save_ppo_model(self, model: bytes) -> None:
        """A PPO run's model, as :meth:`evofql.learners.ppo.agent.PPOAgent.save_model` gives it."""
        files.write_atomic(self.file(self.PPO_MODEL), model)

    def load_ppo_model(self) -> bytes:
        path = self.file(self.PPO_MODEL)
        if not path.exists():
            raise FileNotFoundError(f"{path}: no PPO model; has the run finished an attempt?")
        return path.read_bytes()

    def save_checkpoint(self, state: dict[str, Any]) -> None:
        files.save_checkpoint(self.file(self.CHECKPOINT), state)

    def has_checkpoint(self) -> bool:
        return self.file(self.CHECKPOINT).exists()

    def load_checkpoint(self) -> dict[str, Any]:
        """The checkpoint, its header checked (:func:`~evofql.training.files.load_checkpoint`;
        each learner checks its parts: :func:`evofql.learners.fql.checkpoint.load_checkpoint`)."""
        return files.load_checkpoint(self.file(self.CHECKPOINT))

    def remove_partial_writes(self) -> None:
        """Delete what a kill in the middle of :func:`~evofql.training.files.write_atomic`
        left behind (its temporary ``.NAME.*`` files: every hidden file of the run
        directory), so that a resumed run ends with the files of one never stopped."""
        if self.path.is_dir():
            for partial in self.path.rglob(f"{files.PARTIAL_PREFIX}*"):
                if partial.is_file():
                    partial.unlink(missing_ok=True)

    # --- the end ----------------------------------------------------------------------------

    def finish(self, summary: dict[str, Any]) -> None:
        """Write ``summary.json``, then the marker that makes the run finished."""
        files.write_atomic(self.file(self.SUMMARY),
                           json.dumps(_json_safe(summary), indent=1) + "\n")
        files.write_atomic(self.file(self.FINISHED), json.dumps(
            {"num_attempts": int(summary["num_attempts"])}) + "\n")

    def read_summary(self) -> dict[str, Any] | None:
        path = self.file(self.SUMMARY)
        return files.read_json(path, "run summary") if path.exists() else None

    def is_finished(self, settings: dict[str, Any] | None = None) -> bool:
        """Whether the run here is finished (its marker exists) and, if ``settings`` are
        given, was run with exactly those settings."""
        if not self.file(self.FINISHED).exists():
            return False
        if settings is None:
            return True
        return self.read_settings() == json.loads(json.dumps(settings))

    def clear_finished(self) -> None:
        """Remove the marker (before a finished run's files change again)."""
        self.file(self.FINISHED).unlink(missing_ok=True)


def _json_safe(document: dict[str, Any]) -> dict[str, Any]:
    """Infinities (a run that never came near) as None, the rest unchanged."""
    return {k: None if isinstance(v, float) and not math.isfinite(v) else v
            for k, v in document.items()}
