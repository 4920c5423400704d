"""What every learner's training run shares: its attempts through the one control loop, their
rows of ``attempts.csv``, the trajectory of the attempt in progress, the environment built
from the run's :class:`~evofql.environment.settings.EnvSettings`, and the summary of
``summary.json`` (:class:`RunSummary`). The FQL run
(:class:`~evofql.learners.fql.run.TrainingRun`) and the PPO run
(:class:`~evofql.learners.ppo.run.PPOTrainingRun`) add their learner and their files.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from evofql.environment.navigation_env import NavigationEnv
from evofql.environment.rollout import AttemptResult, Callback, Step, rollout
from evofql.environment.settings import EnvSettings, make_env
from evofql.sim.backend import Backend
from evofql.training.files import CheckpointError
from evofql.training.run_dir import RunDir
from evofql.world.metrics import shortest_path_length, success_weighted_by_path_length


@dataclass(frozen=True)
class RunSummary:
    """What a finished run achieved (``summary.json``)."""

    num_attempts: int
    num_successes: int
    first_success: int | None
    """1-based attempt of the first success; None if none."""
    best_distance_m: float
    num_children_bred: int
    success_rate: float
    """Share of the attempts that succeeded."""
    spl: float
    """Success weighted by path length over the attempts (:mod:`evofql.world.metrics`)."""
    shortest_path_m: float
    """ℓ of SPL: the shortest path from the start to the goal region (in a run that draws its
    layouts, the mean over its attempts' layouts)."""


def layout_row(attempt: int, env: NavigationEnv) -> dict[str, Any]:
    """The row of ``layouts.csv`` of ``attempt``, the layout ``env`` drew for it."""
    layout = env.scenario.layout
    return {"attempt": attempt, "layout": env.scenario.name, "family": layout.family,
            "seed": layout.seed, "shortest_path_m": layout.shortest_path_m}


class TrajectoryRecorder(Callback):
    """Keeps the rows of the attempt in progress (:data:`~evofql.training.run_dir.STEP_FIELDS`)."""

    def __init__(self) -> None:
        self.rows: list[dict[str, Any]] = []

    def on_attempt_start(self, attempt, observation, info) -> None:
        self.rows = []

    def on_step(self, step: Step) -> None:
        self.rows.append(step.record())


class AttemptRun(Callback):
    """What every learner's run shares: the attempts through
    :func:`evofql.environment.rollout.rollout`, their rows, the lazily built environment and
    the summary.

    A subclass sets ``config``, ``run_dir``, ``agent`` and ``rows`` (the rows of the attempts
    done: none, or :meth:`_resumed_rows` of its checkpoint) and calls :meth:`_start_attempts`;
    it writes each attempt's files in ``on_attempt_end`` (:meth:`_append_attempt`, then its
    checkpoint with :meth:`appended_state`).
    """

    config: Any
    run_dir: RunDir
    agent: Any
    rows: list[dict[str, Any]]

    def _start_attempts(self, backend: Backend | None) -> None:
        self._backend = backend
        self._env: NavigationEnv | None = None
        self._trajectory = TrajectoryRecorder()
        self.layout_rows = self.run_dir.read_layouts()
        """Each attempt's layout (``layouts.csv``) in a run that draws its layouts."""

    def _resumed_rows(self, checkpoint: dict[str, Any]) -> list[dict[str, Any]]:
        """The rows of the attempts a checkpoint counts, with the append-only files cut back
        to it (what a kill left past it dropped). A checkpoint of an earlier version holds
        the rows itself; the files are then rewritten from it."""
        run_dir = self.run_dir
        if "rows" in checkpoint:
            rows = checkpoint["rows"]
            layouts = run_dir.read_layouts()[:len(rows)]
            run_dir.cut_appended({})
            run_dir.write_attempts(rows)
            if layouts:
                run_dir.write_layouts(layouts)
            return rows
        run_dir.cut_appended(checkpoint["appended"])
        rows = run_dir.read_attempt_rows()
        if len(rows) != checkpoint["attempts_done"]:
            raise CheckpointError(
                f"{run_dir.file(RunDir.ATTEMPTS)}: {len(rows)} attempts, but the checkpoint "
                f"counts {checkpoint['attempts_done']}; the run cannot be resumed")
        return rows

    def appended_state(self) -> dict[str, Any]:
        """The checkpoint's record of the attempts done and of the append-only files'
        lengths after them (:meth:`_resumed_rows` reads it back)."""
        return {"attempts_done": len(self.rows), "appended": self.run_dir.appended_lengths()}

    def env_settings(self) -> EnvSettings:
        """The settings of the environment, scenario and reward (:func:`make_env`)."""
        return EnvSettings.of(self.config)

    @property
    def num_children_bred(self) -> int:
        """Tables bred by the evolutionary correction (eq. 7); none for a learner without it."""
        return 0

    @property
    def num_attempts_done(self) -> int:
        return len(self.rows)

    @property
    def step_budget(self) -> int | None:
        """Control steps after which the run ends, with the attempt that reaches them (a
        learner's setting, e.g. :attr:`~evofql.learners.ppo.config.PPOConfig.num_steps`);
        None: its attempts alone."""
        return None

    @property
    def budget_spent(self) -> bool:
        """Whether the run has done its ``num_attempts`` or reached its :attr:`step_budget`."""
        steps = self.step_budget
        return self.num_attempts_done >= self.config.num_attempts or (
            steps is not None and sum(int(row["num_steps"]) for row in self.rows) >= steps)

    @property
    def env(self) -> NavigationEnv:
        if self._env is None:
            self._env = make_env(self.env_settings(), self._backend)
        return self._env

    def run(self, callbacks: Sequence[Callback] = ()) -> RunSummary:
        """Do the remaining attempts; ``callbacks`` (e.g. a progress bar) see every step and
        every attempt's end after the run has written that attempt's files."""
        remaining = 0 if self.budget_spent else self.config.num_attempts - self.num_attempts_done
        try:
            if remaining > 0:
                rollout(self.env, self.agent, num_attempts=remaining,
                        first_attempt=self.num_attempts_done + 1, seed=self.config.seed,
                        callbacks=[self._trajectory, self, _EndOfBudget(self), *callbacks])
        finally:
            if self._env is not None:
                self._env.close()
        summary = self.summary()
        if self.budget_spent:
            self.run_dir.finish(asdict(summary))
        return summary

    def _append_attempt(self, result: AttemptResult, *, evolved: int = 0,
                        num_safety_steps: int = 0,
                        trajectory: Sequence[dict[str, Any]] | None = None,
                        layout: dict[str, Any] | None = None) -> None:
        """Write the attempt's trajectory (default: the one just recorded), then add its row
        to ``attempts.csv`` (and, in a run that draws its layouts, ``layout``'s, by default
        the env's :func:`layout_row`, to ``layouts.csv``)."""
        self.run_dir.write_trajectory(result.attempt, self._trajectory.rows
                                      if trajectory is None else trajectory)
        if self.env_settings().layouts is not None:
            self.layout_rows.append(layout or layout_row(result.attempt, self.env))
            self.run_dir.append_rows(RunDir.LAYOUTS, self.layout_rows[-1:])
        self.rows.append({
            "attempt": result.attempt, "outcome": result.outcome,
            "num_steps": result.num_steps, "sim_time_s": result.sim_time_s,
            "path_length_m": result.path_length_m,
            "min_target_distance_m": result.min_target_distance_m,
            "final_target_distance_m": result.final_target_distance_m,
            "reward_sum": result.reward_sum, "evolved": evolved,
            "num_safety_steps": num_safety_steps,
        })
        self.run_dir.append_rows(RunDir.ATTEMPTS, self.rows[-1:])

    def summary(self) -> RunSummary:
        """The run's summary; SPL with each attempt's own ℓ in a run that draws its layouts
        (and ``shortest_path_m`` their mean)."""
        successes = [r["attempt"] for r in self.rows if r["outcome"] == "success"]
        succeeded = [r["outcome"] == "success" for r in self.rows]
        lengths = [r["path_length_m"] for r in self.rows]
        if self.env_settings().layouts is not None:
            shortest_paths = [r["shortest_path_m"] for r in self.layout_rows]
            shortest = float(np.mean(shortest_paths)) if shortest_paths else math.inf
            spl = (float(np.mean([success_weighted_by_path_length([s], [p], ell) for s, p, ell
                                  in zip(succeeded, lengths, shortest_paths, strict=True)]))
                   if self.rows else 0.0)
        else:
            shortest = shortest_path_length(self.env_settings().load_scenario())
            spl = success_weighted_by_path_length(succeeded, lengths, shortest)
        return RunSummary(
            num_attempts=len(self.rows), num_successes=len(successes),
            first_success=successes[0] if successes else None,
            best_distance_m=min((r["min_target_distance_m"] for r in self.rows),
                                default=math.inf),
            num_children_bred=self.num_children_bred,
            success_rate=len(successes) / len(self.rows) if self.rows else 0.0,
            spl=spl, shortest_path_m=shortest,
        )


class _EndOfBudget(Callback):
    """Stops the rollout after the attempt that spends the run's budget
    (:attr:`AttemptRun.budget_spent`: its step budget; the attempts' is the rollout's own)."""

    def __init__(self, run: AttemptRun):
        self.run = run

    def on_attempt_end(self, result: AttemptResult) -> bool | None:
        return False if self.run.budget_spent else None
