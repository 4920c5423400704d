"""Replay one attempt of a training run, exactly, from what the run directory recorded.

The simulator, the perception and the controller are deterministic given the agent's state
when the attempt began (its Q-table and the exploration RNG's state; the evolution acts only
between attempts), so an attempt is rerun rather than stored as frames. That state comes
from ``starts/attempt-NNNN.json`` (:meth:`~evofql.training.run_dir.RunDir.write_start`);
a run recorded before those files existed is retrained from attempt 1 up to the one asked
for, in a temporary directory (slower, same result). Every replayed step is checked against
``trajectories/attempt-NNNN.csv`` as it happens: the first difference raises
:class:`ReplayMismatch`, so a replay never shows something other than what happened.
"""

from __future__ import annotations

import csv
import dataclasses
import io
import sys
import tempfile
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from evofql.environment.navigation_env import NavigationEnv
from evofql.environment.rollout import AttemptResult, Callback, Step, rollout
from evofql.environment.settings import EnvSettings, make_env
from evofql.learners.fql.agent import FQLAgent, agent_settings
from evofql.learners.fql.config import TrainConfig
from evofql.learners.fql.run import TrainingRun
from evofql.sim.backend import Backend
from evofql.training import files
from evofql.training.run_dir import STEP_FIELDS, RunDir
from evofql.world.layouts import generate_layout
from evofql.world.scenario import Scenario


class ReplayMismatch(RuntimeError):
    """The replayed attempt differs from the recorded one; the message says where."""


@dataclass(frozen=True)
class AttemptStart:
    """The agent's state as an attempt began."""

    q: np.ndarray
    """The live Q-table, shape (num_rules, num_actions)."""
    rng_state: dict[str, Any]
    """``bit_generator.state`` of the controller's exploration RNG."""
    recorded: bool
    """True if read from the run's start record, False if retrained."""


def run_config(run_dir: RunDir) -> TrainConfig:
    """The settings the run was started with (``config.json``)."""
    settings = run_dir.read_settings()
    if settings is None:
        raise FileNotFoundError(f"{run_dir.file(RunDir.CONFIG)}: no such run config; "
                                "is this a training run directory?")
    return TrainConfig.from_dict(settings)


def attempt_start(run_dir: RunDir, config: TrainConfig, attempt: int) -> AttemptStart:
    """The agent's state at the start of ``attempt``: recorded, or else retrained.

    Retraining runs attempts 1 … ``attempt`` − 1 of ``config`` in a temporary directory and
    takes the agent's state after them (:meth:`TrainingRun.agent_state`).
    """
    if config.actors > 1 and config.actor_updates == "lockstep":
        raise ValueError(f"{run_dir.path}: the attempts of actors in lockstep cannot be rerun "
                         "alone (their table changed with the other robots' steps as they "
                         "drove)")
    record = run_dir.read_start(attempt)
    if record is not None:
        return AttemptStart(np.array(record["q"], dtype=float), record["rng"], True)
    if attempt > 1:
        print(f"{run_dir.path}: no start record for attempt {attempt}; retraining attempts "
              f"1-{attempt - 1} to reach it", file=sys.stderr)
    with tempfile.TemporaryDirectory(prefix="evofql-replay-") as scratch:
        budget = dataclasses.replace(config, num_attempts=max(attempt - 1, 1))
        training = TrainingRun(budget, Path(scratch))
        if attempt > 1:
            training.run()
        q, rng_state = training.agent_state()
    return AttemptStart(q, rng_state, False)


def _csv_row(record: dict[str, Any]) -> dict[str, str]:
    """A step's record as the trajectory file holds it (the CSV writer's text)."""
    return next(csv.DictReader(io.StringIO(files.csv_text(STEP_FIELDS, [record]))))


class TrajectoryCheck(Callback):
    """Compares each replayed step with the recorded trajectory; raises on the first difference.

    Parameters
    ----------
    recorded : sequence of dict
        Rows of ``trajectories/attempt-NNNN.csv``.
    source : Path
        That file, for the messages.
    """

    def __init__(self, recorded: Sequence[dict[str, str]], source: Path):
        self.recorded, self.source = list(recorded), source

    def on_step(self, step: Step) -> None:
        if step.index > len(self.recorded):
            raise ReplayMismatch(f"{self.source}: the replay goes on past the recorded "
                                 f"{len(self.recorded)} steps")
        replayed, recorded = _csv_row(step.record()), self.recorded[step.index - 1]
        differ = [k for k in STEP_FIELDS if replayed[k] != recorded.get(k)]
        if differ:
            field = differ[0]
            raise ReplayMismatch(
                f"{self.source}: the replay differs at step {step.index} ({field} "
                f"{replayed[field]} vs recorded {recorded.get(field)}); were the libraries "
                "or the code changed since the run? (config.json has their versions)")

    def on_attempt_end(self, result: AttemptResult) -> None:
        if result.num_steps != len(self.recorded):
            raise ReplayMismatch(f"{self.source}: the replay ended after {result.num_steps} "
                                 f"steps, the recording after {len(self.recorded)}")


class AttemptReplay:
    """One recorded attempt of a training run, ready to be rerun.

    Parameters
    ----------
    run_path : Path
        A training run directory (:class:`~evofql.training.run_dir.RunDir`).
    attempt : int
        1-based attempt number; it must have a trajectory file.

    Attributes
    ----------
    config : TrainConfig
        The run's settings.
    agent : FQLAgent
        The agent in its state at the attempt's start; callbacks may read its ``seen``.
    recorded : list of dict
        The attempt's rows of ``trajectories/attempt-NNNN.csv``.
    """

    def __init__(self, run_path: Path, attempt: int):
        self.run_dir = RunDir(run_path)
        self.attempt = attempt
        self.config = run_config(self.run_dir)
        self.trajectory_file = self.run_dir.trajectory_file(attempt)
        if attempt < 1 or not self.trajectory_file.exists():
            done = len(self.run_dir.read_attempts())
            raise ValueError(f"{self.run_dir.path}: no recorded attempt {attempt} (the run "
                             f"has attempts 1-{done})")
        self.recorded = self.run_dir.read_trajectory(attempt)
        start = attempt_start(self.run_dir, self.config, attempt)
        rng = np.random.default_rng()
        rng.bit_generator.state = start.rng_state
        self.agent = FQLAgent(**agent_settings(self.config), rng=rng, q=start.q)

    @property
    def scenario(self) -> Scenario:
        """The scenario of the attempt: the run's, or in a run that draws its layouts the
        attempt's layout (``layouts.csv``; the rerun's env draws the same one)."""
        settings = EnvSettings.of(self.config)
        if settings.layouts is not None:
            row = self.run_dir.read_layouts()[self.attempt - 1]
            return settings.with_time_limit(generate_layout(row["family"], row["seed"]))
        return settings.load_scenario()

    def run(self, callbacks: Sequence[Callback] = (), *, backend: Backend | None = None
            ) -> AttemptResult | None:
        """Rerun the attempt once, checked step by step against its record.

        Parameters
        ----------
        callbacks : sequence of Callback
            Watch the replay (e.g. draw its frames); they see each step after it was checked.
        backend : Backend, optional
            The simulator to rerun it in (e.g. a CoppeliaSim at another address); default:
            the run's own backend, built as training builds it. It must be the kind the run
            was made in: another simulator does not repeat its steps.

        Returns
        -------
        AttemptResult or None
            The attempt's result; None when a callback stopped the replay first.

        Raises
        ------
        ReplayMismatch
            At the first step that differs from the recording.
        """
        env = make_env(EnvSettings.of(self.config), backend)
        try:
            return self.run_in(env, callbacks)
        finally:
            env.close()

    def run_in(self, env: NavigationEnv, callbacks: Sequence[Callback] = ()
               ) -> AttemptResult | None:
        """:meth:`run` in ``env``, an environment of the run's settings that the caller made
        (e.g. to give a callback its backend) and closes; None when a callback stopped the
        replay before the attempt's end (``on_step`` returning False)."""
        check = TrajectoryCheck(self.recorded, self.trajectory_file)
        results = rollout(env, self.agent, num_attempts=1, first_attempt=self.attempt,
                          seed=self.config.seed, callbacks=[check, *callbacks])
        return results[0] if results else None
