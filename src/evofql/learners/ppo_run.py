"""A PPO training run: attempts of :class:`~evofql.agents.ppo.PPOAgent` through
:func:`evofql.rollout.rollout`, writing the same run directory as a FQL run.

The attempt budget is a FQL run's: ``num_attempts`` episodes, whatever their length; PPO
updates every ``n_steps`` steps within them. The files (:class:`~evofql.training.run_dir.RunDir`)
are a FQL run's, less what only the FQL method has: ``config.json`` (:class:`PPOConfig`,
``"learner": "ppo"``, with torch's and SB3's versions in the provenance), ``attempts.csv``
(``evolved`` and ``num_safety_steps`` are 0), ``trajectories/``, ``ppo-model.zip`` (after
the first attempt and every attempt in which PPO updated), ``ppo-checkpoint.zip`` (after every
attempt, the other files first), ``summary.json`` and ``finished.json``. ``evofql evaluate``
evaluates the saved model greedily.

Resume: SB3's ``save`` keeps neither the rollout buffer nor the random streams' states, so the
checkpoint (:mod:`evofql.learners.ppo_checkpoint`) holds them beside the model; a run resumed
from it (``--resume``) continues with the next attempt and ends with the same rows,
trajectories and model parameters, bit for bit, as one that never stopped.
Reproducibility: a run is bit-for-bit reproducible for the same seed, library versions and
``num_threads``.
"""

from __future__ import annotations

import importlib.metadata
import json
import math
from collections.abc import Sequence
from dataclasses import asdict
from pathlib import Path
from typing import Any

from evofql.agents.ppo import PPOAgent
from evofql.env import NavigationEnv
from evofql.learners import ppo_checkpoint
from evofql.learners.ppo_config import PPOConfig
from evofql.metrics import shortest_path_length, success_weighted_by_path_length
from evofql.provenance import provenance
from evofql.rollout import AttemptResult, Callback, rollout
from evofql.sim.backend import Backend
from evofql.training.files import CheckpointError
from evofql.training.run import RunSummary, TrajectoryRecorder, make_env, training_scenario
from evofql.training.run_dir import RunDir

RL_LIBRARIES = ("torch", "stable-baselines3")
"""Libraries whose versions can change a PPO run's numbers, beside the simulator's."""


def rl_provenance() -> dict[str, Any]:
    """:func:`evofql.provenance.provenance` plus torch's and SB3's versions."""
    return {**provenance(), **{name: importlib.metadata.version(name) for name in RL_LIBRARIES}}


class PPOTrainingRun(Callback):
    """A PPO run of ``config`` writing into ``out_dir``; :meth:`run` does the attempts.

    Parameters
    ----------
    config : PPOConfig
    out_dir : Path
    resume : bool
        Continue from ``out_dir``'s checkpoint (as :class:`~evofql.training.run.TrainingRun`
        does: without it a directory that holds a run is refused; with it and no checkpoint
        yet, the run starts afresh).
    backend : Backend, optional
        A ready backend; default: ``config.backend`` built here.
    """

    def __init__(self, config: PPOConfig, out_dir: Path, *, resume: bool = False,
                 backend: Backend | None = None):
        self.config = config
        self.run_dir = RunDir(out_dir)
        checkpoint = self.run_dir.open(config.to_dict(), rl_provenance(), resume=resume,
                                       checkpoint=RunDir.PPO_CHECKPOINT,
                                       load=lambda: ppo_checkpoint.load(
                                           self.run_dir.file(RunDir.PPO_CHECKPOINT)))
        if checkpoint is None:
            self.agent = PPOAgent(config)
            self.rows: list[dict[str, Any]] = []
        else:
            self.agent = PPOAgent(config, model=checkpoint["model"])
            try:
                self.agent.restore_learning_state(checkpoint["learning_state"])
            except ValueError as error:
                raise CheckpointError(
                    f"{self.run_dir.file(RunDir.PPO_CHECKPOINT)}: {error}") from None
            self.rows = checkpoint["rows"]
        self._backend = backend
        self._env: NavigationEnv | None = None
        self._trajectory = TrajectoryRecorder()
        self._saved_updates = self.agent.num_updates if checkpoint else -1

    @property
    def num_attempts_done(self) -> int:
        return len(self.rows)

    @property
    def env(self) -> NavigationEnv:
        if self._env is None:
            self._env = make_env(self.config.env_config(), self._backend)
        return self._env

    def run(self, callbacks: Sequence[Callback] = ()) -> RunSummary:
        """Do the remaining attempts; ``callbacks`` see every step and every attempt's end
        after the run has written that attempt's files."""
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

    def on_attempt_end(self, result: AttemptResult) -> None:
        """Write the attempt's row and trajectory, the model if PPO updated, then the
        checkpoint."""
        self.rows.append({
            "attempt": result.attempt, "outcome": result.outcome,
            "num_steps": result.num_steps, "sim_time_s": result.sim_time_s,
            "path_length_m": result.path_length_m,
            "min_target_distance_m": result.min_target_distance_m,
            "final_target_distance_m": result.final_target_distance_m,
            "reward_sum": result.reward_sum, "evolved": 0, "num_safety_steps": 0,
        })
        self.run_dir.write_trajectory(result.attempt, self._trajectory.rows)
        self.run_dir.write_attempts(self.rows)
        model = self.agent.save_model()
        if self.agent.num_updates != self._saved_updates:
            self.run_dir.save_ppo_model(model)
            self._saved_updates = self.agent.num_updates
        ppo_checkpoint.save(self.run_dir.file(RunDir.PPO_CHECKPOINT),
                            json.loads(json.dumps(self.config.to_dict())), self.rows, model,
                            self.agent.learning_state())

    def summary(self) -> RunSummary:
        successes = [r["attempt"] for r in self.rows if r["outcome"] == "success"]
        shortest = shortest_path_length(training_scenario(self.config.env_config()))
        return RunSummary(
            num_attempts=len(self.rows), num_successes=len(successes),
            first_success=successes[0] if successes else None,
            best_distance_m=min((r["min_target_distance_m"] for r in self.rows),
                                default=math.inf),
            num_children_bred=0,
            success_rate=len(successes) / len(self.rows) if self.rows else 0.0,
            spl=success_weighted_by_path_length(
                [r["outcome"] == "success" for r in self.rows],
                [r["path_length_m"] for r in self.rows], shortest),
            shortest_path_m=shortest,
        )


def greedy_ppo_agent(run_dir: RunDir, config: PPOConfig) -> PPOAgent:
    """The run's saved model as a greedy policy (for ``evofql evaluate``)."""
    return PPOAgent(config, greedy=True, model=run_dir.load_ppo_model())
