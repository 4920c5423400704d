"""A training run: attempts (episodes) of the FQL agent, with the evolutionary correction
between them (Sections III.A–III.B, Fig. 2), checkpointed after every attempt.

The attempts run through :func:`evofql.rollout.rollout` with the :class:`~evofql.agents.FQLAgent`;
this module adds the callbacks that make a run of them: the trajectory of each attempt, the
evolutionary correction at its end (its Q-table and score, the smallest distance to the
target reached, go into the archive, and the trigger may replace the live table by a child
of the best ones, eq. 7), and the files of :class:`~evofql.training.run_dir.RunDir`,
the checkpoint last; and, as each attempt starts, the agent's state then (for replays).

Randomness: the root seed's :class:`numpy.random.SeedSequence` is spawned into one stream
for the controller's exploration and one for the mutation of eq. (7); the env's resets are
seeded per attempt (:func:`evofql.rollout.attempt_seed`); the simulator is deterministic. A
run resumed from its checkpoint therefore ends with the same files, bit for bit, as one that
never stopped (for the same versions of the libraries, :mod:`evofql.provenance`).
"""

from __future__ import annotations

import dataclasses
import json
import math
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from evofql import robot
from evofql.agents.fql import FQLAgent
from evofql.control.fql import FQLController
from evofql.env import NavigationEnv
from evofql.evolution import EvolutionaryCorrection
from evofql.metrics import shortest_path_length, success_weighted_by_path_length
from evofql.provenance import provenance
from evofql.rewards import make_reward
from evofql.rollout import AttemptResult, Callback, Step, rollout
from evofql.scenario import Scenario, load_scenario
from evofql.sim.backend import Backend
from evofql.sim.factory import make_backend
from evofql.training import files
from evofql.training.config import TrainConfig
from evofql.training.run_dir import RunDir


def training_scenario(config: TrainConfig) -> Scenario:
    """The scenario of ``config``, with its time limit replaced if the config sets one."""
    scenario = load_scenario(config.scenario)
    if config.time_limit_s is not None:
        scenario = dataclasses.replace(scenario, time_limit_s=config.time_limit_s)
    return scenario


def make_env(config: TrainConfig, backend: Backend | None = None, *,
             scenario: Scenario | None = None) -> NavigationEnv:
    """The environment of ``config``: its scenario (or ``scenario``), reward, d_l, drive and
    camera."""
    scenario = scenario or training_scenario(config)
    backend = backend or make_backend(config.backend, scenario,
                                      camera_fov_deg=config.camera_fov_deg)
    reward_settings = config.r1 if config.reward == "r1" else config.r0
    reward = make_reward(config.reward, **asdict(reward_settings))
    return NavigationEnv(scenario, reward=reward, backend=backend, drive=config.drive,
                         collision_distance_m=config.collision_distance_m)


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
    """Success weighted by path length over the attempts (:mod:`evofql.metrics`)."""
    shortest_path_m: float
    """ℓ of SPL: the shortest path from the start to the goal region."""


class TrajectoryRecorder(Callback):
    """Keeps the rows of the attempt in progress (:data:`~evofql.training.run_dir.STEP_FIELDS`)."""

    def __init__(self) -> None:
        self.rows: list[dict[str, Any]] = []

    def on_attempt_start(self, attempt, observation, info) -> None:
        self.rows = []

    def on_step(self, step: Step) -> None:
        self.rows.append(step.record())


class AttemptRun(Callback):
    """What every learner's run shares: the attempts through :func:`evofql.rollout.rollout`,
    their rows, the lazily built environment and the summary.

    A subclass sets ``config``, ``run_dir``, ``agent`` and ``rows`` (the rows of the attempts
    done, from its checkpoint when resumed) and calls :meth:`_start_attempts`; it writes each
    attempt's files in ``on_attempt_end``.
    """

    config: Any
    run_dir: RunDir
    agent: Any
    rows: list[dict[str, Any]]

    def _start_attempts(self, backend: Backend | None) -> None:
        self._backend = backend
        self._env: NavigationEnv | None = None
        self._trajectory = TrajectoryRecorder()

    def env_config(self) -> TrainConfig:
        """The configuration of the environment, scenario and reward (:func:`make_env`)."""
        return self.config

    @property
    def num_children_bred(self) -> int:
        """Tables bred by the evolutionary correction (eq. 7); none for a learner without it."""
        return 0

    @property
    def num_attempts_done(self) -> int:
        return len(self.rows)

    @property
    def env(self) -> NavigationEnv:
        if self._env is None:
            self._env = make_env(self.env_config(), self._backend)
        return self._env

    def run(self, callbacks: Sequence[Callback] = ()) -> RunSummary:
        """Do the remaining attempts; ``callbacks`` (e.g. a progress bar) see every step and
        every attempt's end after the run has written that attempt's files."""
        remaining = self.config.num_attempts - self.num_attempts_done
        try:
            if remaining > 0:
                rollout(self.env, self.agent, num_attempts=remaining,
                        first_attempt=self.num_attempts_done + 1, seed=self.config.seed,
                        callbacks=[self._trajectory, self, *callbacks])
        finally:
            if self._env is not None:
                self._env.close()
        summary = self.summary()
        if self.num_attempts_done >= self.config.num_attempts:
            self.run_dir.finish(asdict(summary))
        return summary

    def _append_row(self, result: AttemptResult, *, evolved: int = 0,
                    num_safety_steps: int = 0) -> None:
        """Add the attempt's row of ``attempts.csv``."""
        self.rows.append({
            "attempt": result.attempt, "outcome": result.outcome,
            "num_steps": result.num_steps, "sim_time_s": result.sim_time_s,
            "path_length_m": result.path_length_m,
            "min_target_distance_m": result.min_target_distance_m,
            "final_target_distance_m": result.final_target_distance_m,
            "reward_sum": result.reward_sum, "evolved": evolved,
            "num_safety_steps": num_safety_steps,
        })

    def summary(self) -> RunSummary:
        successes = [r["attempt"] for r in self.rows if r["outcome"] == "success"]
        shortest = shortest_path_length(training_scenario(self.env_config()))
        return RunSummary(
            num_attempts=len(self.rows), num_successes=len(successes),
            first_success=successes[0] if successes else None,
            best_distance_m=min((r["min_target_distance_m"] for r in self.rows),
                                default=math.inf),
            num_children_bred=self.num_children_bred,
            success_rate=len(successes) / len(self.rows) if self.rows else 0.0,
            spl=success_weighted_by_path_length(
                [r["outcome"] == "success" for r in self.rows],
                [r["path_length_m"] for r in self.rows], shortest),
            shortest_path_m=shortest,
        )


class TrainingRun(AttemptRun):
    """A run of ``config`` writing into ``out_dir``; :meth:`run` does the attempts.

    Parameters
    ----------
    config : TrainConfig
    out_dir : Path
    resume : bool
        Continue from ``out_dir``'s checkpoint. Without it, a directory that already holds a
        run is refused, so nothing is overwritten by mistake. With it, a directory with no
        checkpoint yet (a run stopped during its first attempt, or none at all) starts the
        run afresh, and says so on stderr.
    backend : Backend, optional
        A ready backend (e.g. a CoppeliaSim connection); default: ``config.backend`` built
        here. Every attempt resets it to the config's scenario.
    """

    def __init__(self, config: TrainConfig, out_dir: Path, *, resume: bool = False,
                 backend: Backend | None = None):
        self.config = config
        self.run_dir = RunDir(out_dir)
        self.out_dir = self.run_dir.path
        num_rules = config.perception.num_rules
        init_q = None if config.init_qtable is None else files.load_qtable(
            Path(config.init_qtable), num_rules=num_rules, num_actions=robot.NUM_ACTIONS)
        checkpoint = self._open(resume)
        seeds = np.random.SeedSequence(config.seed).spawn(2)
        self._controller_rng = np.random.default_rng(seeds[0])
        self._evolution_rng = np.random.default_rng(seeds[1])
        self.agent = FQLAgent(perception=config.perception, fql=config.fql,
                              rng=self._controller_rng,
                              safety_distance_m=config.safety_distance_m,
                              drive=config.drive, camera_fov_deg=config.camera_fov_deg)
        if checkpoint is None:
            if init_q is not None:
                self.agent.controller.set_q(init_q)
            self.evolution = EvolutionaryCorrection(config.evolution, self._evolution_rng)
            self.rows: list[dict[str, Any]] = []
        else:
            self._controller_rng.bit_generator.state = checkpoint["rng"]["controller"]
            self._evolution_rng.bit_generator.state = checkpoint["rng"]["evolution"]
            self.agent.controller = FQLController.from_state(checkpoint["controller"],
                                                             rng=self._controller_rng)
            self.evolution = EvolutionaryCorrection.from_state(checkpoint["evolution"],
                                                               rng=self._evolution_rng)
            self.rows = checkpoint["rows"]
        self._start_attempts(backend)

    @property
    def num_children_bred(self) -> int:
        return len(self.evolution.events)

    def _open(self, resume: bool) -> dict[str, Any] | None:
        """Check the run directory; return the checkpoint to resume from, if any."""
        return self.run_dir.open(self.config.to_dict(), provenance(), resume=resume,
                                 checkpoint=RunDir.CHECKPOINT,
                                 load=self.run_dir.load_checkpoint)

    def agent_state(self) -> tuple[np.ndarray, dict[str, Any]]:
        """The live Q-table and the controller RNG's state: between attempts, all that the
        next attempt depends on (the evolution acts only between attempts)."""
        return self.agent.controller.q, self._controller_rng.bit_generator.state

    def on_attempt_start(self, attempt, observation, info) -> None:
        """Record the agent's starting state, so that ``evofql replay`` can rerun the attempt."""
        self.run_dir.write_start(attempt, *self.agent_state())

    def on_attempt_end(self, result: AttemptResult) -> None:
        """Archive and maybe breed (eq. 7), then write the attempt's files, checkpoint last."""
        attempt = result.attempt
        evolved = int(bool(self.evolution.events)
                      and self.evolution.events[-1].attempt == attempt - 1)
        q_end = self.agent.controller.end_attempt()
        q_next, _ = self.evolution.end_attempt(attempt, q_end, result.min_target_distance_m,
                                               succeeded=result.success)
        self.agent.controller.set_q(q_next)
        trajectory = self._trajectory.rows
        self._append_row(result, evolved=evolved,
                         num_safety_steps=sum(step["safety"] for step in trajectory))
        self._write_attempt(attempt, trajectory)

    def _write_attempt(self, attempt: int, trajectory: list[dict[str, Any]]) -> None:
        """Write the attempt's files, then the checkpoint that makes them count."""
        run_dir = self.run_dir
        run_dir.write_trajectory(attempt, trajectory)
        run_dir.write_attempts(self.rows)
        run_dir.write_evolution([
            {"bred_after_attempt": e.attempt,
             "parent_attempts": " ".join(map(str, e.parent_attempts)),
             "parent_scores_m": " ".join(f"{s:.4f}" for s in e.parent_scores)}
            for e in self.evolution.events
        ])
        run_dir.save_qtable(self.agent.controller.q)
        run_dir.save_checkpoint({
            "config": json.loads(json.dumps(self.config.to_dict())),
            "controller": self.agent.controller.state_dict(),
            "evolution": self.evolution.state_dict(),
            "rng": {"controller": self._controller_rng.bit_generator.state,
                    "evolution": self._evolution_rng.bit_generator.state},
            "rows": self.rows,
        })
