"""A PPO training run: attempts of :class:`~evofql.learners.ppo.agent.PPOAgent` through
:func:`evofql.environment.rollout.rollout`, writing the same run directory as a FQL run.

The attempt budget is a FQL run's: ``num_attempts`` episodes, whatever their length; PPO
updates every ``n_steps`` steps within them. ``num_steps`` adds a budget of control steps
(:attr:`~evofql.learners.ppo.config.PPOConfig.num_steps`): PPO given N times a FQL run's
experience. The files (:class:`~evofql.training.run_dir.RunDir`)
are a FQL run's, less what only the FQL method has: ``config.json`` (:class:`PPOConfig`,
``"learner": "ppo"``, with torch's and SB3's versions in the provenance), ``attempts.csv``
(``evolved`` is 0; ``num_safety_steps`` counts the safety routine's steps, 0 without it),
``trajectories/``, ``ppo-model.zip`` (after
the first attempt and every attempt in which PPO updated), ``ppo-checkpoint.zip`` (after every
attempt, the other files first), ``summary.json`` and ``finished.json``. ``evofql evaluate``
evaluates the saved model greedily.

Resume: SB3's ``save`` keeps neither the rollout buffer nor the random streams' states, so the
checkpoint (:mod:`evofql.learners.ppo.checkpoint`) holds them beside the model; a run resumed
from it (``--resume``) continues with the next attempt and ends with the same rows,
trajectories and model parameters, bit for bit, as one that never stopped.
Reproducibility: a run is bit-for-bit reproducible for the same seed, library versions and
``num_threads``.
"""

from __future__ import annotations

import importlib.metadata
import json
from pathlib import Path
from typing import Any

from evofql.environment.rollout import AttemptResult
from evofql.learners.ppo import checkpoint as ppo_checkpoint
from evofql.learners.ppo.agent import PPOAgent
from evofql.learners.ppo.config import PPOConfig
from evofql.sim.backend import Backend
from evofql.training.attempt_run import AttemptRun
from evofql.training.files import CheckpointError
from evofql.training.provenance import provenance
from evofql.training.run_dir import RunDir

RL_LIBRARIES = ("torch", "stable-baselines3")
"""Libraries whose versions can change a PPO run's numbers, beside the simulator's."""


def rl_provenance() -> dict[str, Any]:
    """:func:`evofql.training.provenance.provenance` plus torch's and SB3's versions."""
    return {**provenance(), **{name: importlib.metadata.version(name) for name in RL_LIBRARIES}}


class PPOTrainingRun(AttemptRun):
    """A PPO run of ``config`` writing into ``out_dir``; :meth:`run` does the attempts.

    Parameters
    ----------
    config : PPOConfig
    out_dir : Path
    resume : bool
        Continue from ``out_dir``'s checkpoint (as :class:`~evofql.learners.fql.run.TrainingRun`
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
            self.rows = self._resumed_rows(checkpoint)
        self._start_attempts(backend)
        self._saved_updates = self.agent.num_updates if checkpoint else -1

    @property
    def step_budget(self) -> int | None:
        return self.config.num_steps


    def on_attempt_end(self, result: AttemptResult) -> None:
        """Write the attempt's row and trajectory, the model if PPO updated, then the
        checkpoint."""
        self._append_attempt(result, num_safety_steps=sum(
            step["safety"] for step in self._trajectory.rows))
        model = self.agent.save_model()
        if self.agent.num_updates != self._saved_updates:
            self.run_dir.save_ppo_model(model)
            self._saved_updates = self.agent.num_updates
        ppo_checkpoint.save(self.run_dir.file(RunDir.PPO_CHECKPOINT),
                            json.loads(json.dumps(self.config.to_dict())),
                            self.appended_state(), model, self.agent.learning_state())


def greedy_ppo_agent(run_dir: RunDir, config: PPOConfig) -> PPOAgent:
    """The run's saved model as a greedy policy (for ``evofql evaluate``)."""
    return PPOAgent(config, greedy=True, model=run_dir.load_ppo_model())
