"""A training run: attempts (episodes) of the FQL agent, with the evolutionary correction
between them (Sections III.A–III.B, Fig. 2), checkpointed after every attempt.

The attempts run through :func:`evofql.environment.rollout.rollout` with the
:class:`~evofql.learners.fql.agent.FQLAgent`;
this module adds the callbacks that make a run of them: the trajectory of each attempt, the
evolutionary correction at its end (its Q-table and score, the smallest distance to the
target reached, go into the archive, and the trigger may replace the live table by a child
of the best ones, eq. 7), and the files of :class:`~evofql.training.run_dir.RunDir`,
the checkpoint last; and, as each attempt starts, the agent's state then (for replays).

Randomness: the root seed's :class:`numpy.random.SeedSequence` is spawned into one stream
for the controller's exploration and one for the mutation of eq. (7); the env's resets are
seeded per attempt (:func:`evofql.environment.rollout.attempt_seed`); the simulator is
deterministic. A
run resumed from its checkpoint therefore ends with the same files, bit for bit, as one that
never stopped (for the same versions of the libraries, :mod:`evofql.training.provenance`).
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from evofql.control.evolution import BreedEvent, EvolutionaryCorrection, attempt_score
from evofql.control.fuzzy_q import FQLController
from evofql.environment.rollout import AttemptResult
from evofql.learners.fql.agent import FQLAgent, agent_settings
from evofql.learners.fql.checkpoint import load_checkpoint
from evofql.learners.fql.config import TrainConfig
from evofql.sim.backend import Backend
from evofql.training import files
from evofql.training.attempt_run import AttemptRun
from evofql.training.files import CheckpointError
from evofql.training.provenance import provenance
from evofql.training.run_dir import RunDir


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
        num_rules, num_actions = config.qtable_shape
        init_q = None if config.init_qtable is None else files.load_qtable(
            Path(config.init_qtable), num_rules=num_rules, num_actions=num_actions)
        checkpoint = self._open(resume)
        self._resumed_rng = None if checkpoint is None else checkpoint["rng"]
        """The random streams' states of the checkpoint resumed from (None: a fresh run)."""
        self._resumed_state = {} if checkpoint is None else checkpoint.get("state", {})
        """What a subclass added to the checkpoint resumed from (:meth:`_save_state`)."""
        seeds = np.random.SeedSequence(config.seed).spawn(2)
        self._controller_rng = np.random.default_rng(seeds[0])
        self._evolution_rng = np.random.default_rng(seeds[1])
        self.agent = FQLAgent(**agent_settings(config), rng=self._controller_rng)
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
            self.rows = self._resumed_rows(checkpoint)
            self.evolution = EvolutionaryCorrection.from_state(
                self._evolution_state(checkpoint), rng=self._evolution_rng)
            if "rows" in checkpoint:  # version 2: the children were in the checkpoint
                self.run_dir.write_evolution(evolution_rows(self.evolution.events))
        self._start_attempts(backend)

    @property
    def num_children_bred(self) -> int:
        return len(self.evolution.events)

    def _open(self, resume: bool) -> dict[str, Any] | None:
        """Check the run directory; return the checkpoint to resume from, if any."""
        return self.run_dir.open(self.config.to_dict(), provenance(), resume=resume,
                                 checkpoint=RunDir.CHECKPOINT,
                                 load=lambda: load_checkpoint(self.run_dir))

    def _evolution_state(self, checkpoint: dict[str, Any]) -> dict[str, Any]:
        """The evolution's state: a version-2 checkpoint's own; from version 3 on, the
        checkpoint's without the children, which are read from ``evolution.csv`` (cut back
        to the checkpoint) and must be as many as it counts."""
        state = checkpoint["evolution"]
        if "events" in state:
            return state
        path = self.run_dir.file(RunDir.EVOLUTION)
        events = [{"attempt": int(row["bred_after_attempt"]),
                   "parent_attempts": [int(a) for a in row["parent_attempts"].split()],
                   "parent_scores": [float(s) for s in row["parent_scores_m"].split()]}
                  for row in self.run_dir.read_evolution()]
        if len(events) != state["num_events"]:
            raise CheckpointError(f"{path}: {len(events)} children, but the checkpoint counts "
                                  f"{state['num_events']}; the run cannot be resumed")
        return {**{k: v for k, v in state.items() if k != "num_events"}, "events": events}

    def attempt_score(self, result: AttemptResult) -> float:
        """What the evolution archives the attempt with (``evolution.score``)."""
        return attempt_score(self.config.evolution.score, result.min_target_distance_m,
                             result.initial_target_distance_m)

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
        q_next, event = self.evolution.end_attempt(
            attempt, q_end, self.attempt_score(result), succeeded=result.success)
        self.agent.controller.set_q(q_next)
        self._append_attempt(result, evolved=evolved, num_safety_steps=sum(
            step["safety"] for step in self._trajectory.rows))
        self._write_attempt(event)

    def _write_attempt(self, event: BreedEvent | None) -> None:
        """After the attempt's trajectory and row: the child bred after it, if any, the
        Q-table, then the checkpoint that makes them count (of the same size however long
        the run: the rows and the children are in the append-only files it measures)."""
        self.run_dir.append_rows(RunDir.EVOLUTION, evolution_rows([event] if event else []))
        self._save_state()

    def _save_state(self, rng: dict[str, Any] | None = None,
                    state: dict[str, Any] | None = None) -> None:
        """The Q-table, then the checkpoint (``rng``: more random streams' states for it;
        ``state``: more of the run's state, read back as ``_resumed_state``)."""
        run_dir = self.run_dir
        run_dir.save_qtable(self.agent.controller.q, self.config.perception.rule_labels)
        evolution = self.evolution.state_dict(events=False)
        run_dir.save_checkpoint({
            "config": json.loads(json.dumps(self.config.to_dict())),
            "controller": self.agent.controller.state_dict(),
            "evolution": evolution,
            "rng": {"controller": self._controller_rng.bit_generator.state,
                    "evolution": self._evolution_rng.bit_generator.state, **(rng or {})},
            **self.appended_state(),
            **({"state": state} if state else {}),
        })


def evolution_rows(events: Sequence[BreedEvent]) -> list[dict[str, str | int]]:
    """The rows of ``evolution.csv`` of these children (scores to 0.1 mm)."""
    return [{"bred_after_attempt": e.attempt,
             "parent_attempts": " ".join(map(str, e.parent_attempts)),
             "parent_scores_m": " ".join(f"{s:.4f}" for s in e.parent_scores)}
            for e in events]
