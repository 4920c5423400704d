"""Many actors, one learner: ``evofql train --actors N``.

N robots, each in a process of its own with its own simulator, drive attempts in parallel for
one shared fuzzy Q-table. The run goes in **rounds**: each round, the learner hands the same
table Q to N actors, and actor i drives attempt k + i (the attempts are numbered as in a
one-robot run, so that each meets the start, the jitter and, in a run that draws its
layouts, the layout of that attempt: the resets are seeded by the attempt,
:func:`~evofql.environment.rollout.attempt_seed`), learning online within it exactly as the
one-robot loop does (eqs. 4–6, from its own exploration stream). Back at the learner, the
actors' updates are summed onto the shared table, in the actors' order:

    Q ← Q_0 + Σ_{i ≥ 1} (Q_i − Q),

where Q_i is actor i's table at the end of its attempt: the accumulated updates of
asynchronous one-step Q-learning (Mnih et al., "Asynchronous methods for deep reinforcement
learning", ICML 2016), applied once a round instead of as they come, so that the run is
deterministic given its seed and N (and with N = 1 it is the one-robot run, bit for bit:
Q ← Q_0). With ``actor_updates = "replay"`` (``--actor-updates replay``), the actors send
back the steps they learned from instead, and the learner learns from them again, actor
after actor, each step's ΔQ of eq. (4) taken against the shared table as it is then
(:func:`~evofql.control.fuzzy_q.replay`): batched updates from the actors' transitions.
Actor 0's steps give Q_0 exactly; actor 1's then move the table from there rather than from
Q, so that two actors' changes of the same entries are not counted twice over (a sum of two
changes of step ε each is one change of step 2ε). Still deterministic, and the one-robot run
with N = 1. Each attempt is then archived and scored by the evolutionary correction in
attempt order, as in a one-robot run (its table: the actor's Q_i); when the trigger breeds
a child after one of the round's attempts (eq. 7), the last child bred is the next round's
table instead of the sum.

Exploration: actor 0 draws from the controller's stream of a one-robot run (the root seed's
first spawned stream), actor i ≥ 1 from the root seed's stream 1 + i (stream 1 is the
evolution's); the learner keeps every actor's stream state and hands it over with the table,
so any process can drive any actor's attempt. The files are those of a one-robot run, each
attempt's written in attempt order after its round; the checkpoint is written at the end of
each round and holds the actors' stream states besides (``rng.actors``). A run stopped in the
middle of a round resumes at the round's start (the attempts after the checkpoint are cut
from the append-only files and driven again), ending with the files of a run never stopped.

The actors are processes of this machine (``multiprocessing``'s spawn start method: each
builds its own MuJoCo scene and renderer once), or, with ``--scheduler tcp://HOST:PORT``,
Dask actors (:class:`Actor` objects living on the cluster's workers, ``client.submit(Actor,
..., actor=True)``), placed round robin over the workers; start the workers with one thread
each (``dask worker tcp://HOST:PORT --nthreads 1``; more workers than cores gains nothing),
since a worker runs its actors' calls one at a time. As any process can drive any actor's
attempt, a run on Dask writes the files of the same run on local processes, bit for bit.
A scheduler or worker lost in a round stops the run with its last round's checkpoint
written: the same command with ``--resume`` goes on from there. The live view (``--live``)
follows one robot's steps and is not offered with more than one actor; nor is the
CoppeliaSim backend (one simulator).
"""

from __future__ import annotations

import concurrent.futures as cf
import contextlib
import multiprocessing
from collections.abc import Callable, Iterator, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from evofql.control.fuzzy_q import Transitions, replay
from evofql.environment.rollout import AttemptResult, Callback, rollout
from evofql.environment.settings import EnvSettings, make_env
from evofql.learners.fql.agent import FQLAgent, agent_settings
from evofql.learners.fql.config import TrainConfig
from evofql.learners.fql.run import TrainingRun, evolution_rows
from evofql.sim.backend import Backend
from evofql.training.attempt_run import TrajectoryRecorder, layout_row
from evofql.training.files import CheckpointError
from evofql.training.run_dir import RunDir


def actor_stream_states(seed: int, num_actors: int) -> list[dict[str, Any]]:
    """The initial exploration stream state of each actor (module docstring)."""
    children = np.random.SeedSequence(seed).spawn(num_actors + 1)
    streams = [children[0], *children[2:]]
    return [np.random.default_rng(child).bit_generator.state for child in streams]


@dataclass(frozen=True)
class AttemptReport:
    """What an actor sends back from one attempt."""

    result: AttemptResult
    trajectory: list[dict[str, Any]]
    """The rows of ``trajectories/attempt-NNNN.csv``."""
    q_end: np.ndarray
    """The actor's table at the end of the attempt."""
    stream_state: dict[str, Any]
    """Its exploration stream's state after the attempt."""
    layout: dict[str, Any] | None
    """The row of ``layouts.csv`` (a run that draws its layouts), else None."""
    transitions: Transitions | None = None
    """The steps the actor learned from (``actor_updates = "replay"``), else None."""


class Actor:
    """One robot: the environment of the run's settings and a learning FQL agent, driving the
    attempts it is handed (in a worker process: :func:`_start_actor`, :func:`_drive`)."""

    def __init__(self, config: TrainConfig):
        self.config = config
        self.env = make_env(EnvSettings.of(config))
        self.rng = np.random.default_rng()
        self.agent = FQLAgent(**agent_settings(config), rng=self.rng)

    def drive(self, attempt: int, q: np.ndarray, stream_state: dict[str, Any]) -> AttemptReport:
        """Attempt ``attempt`` from table ``q`` with the exploration stream at
        ``stream_state``, learning online (and recording the steps learned from, with
        ``actor_updates = "replay"``)."""
        controller = self.agent.controller
        controller.set_q(q)
        self.rng.bit_generator.state = stream_state
        recorder = TrajectoryRecorder()
        steps: list[tuple] = []
        if self.config.actor_updates == "replay":
            learn = controller.learn

            def recording_learn(reward, phi_next, *, terminal):
                phi, chosen = controller.pending
                steps.append((phi, chosen, reward,
                              None if phi_next is None else np.array(phi_next, dtype=float),
                              terminal))
                return learn(reward, phi_next, terminal=terminal)

            controller.learn = recording_learn
        try:
            result, = rollout(self.env, self.agent, num_attempts=1, first_attempt=attempt,
                              seed=self.config.seed, callbacks=[recorder])
        finally:
            vars(controller).pop("learn", None)
        layout = layout_row(attempt, self.env) if self.config.layouts is not None else None
        transitions = (_transitions(steps, controller.num_rules)
                       if self.config.actor_updates == "replay" else None)
        return AttemptReport(result, recorder.rows, controller.end_attempt(),
                             self.rng.bit_generator.state, layout, transitions)


def _transitions(steps: list[tuple], num_rules: int) -> Transitions:
    """The recorded ``(phi, chosen, reward, phi_next, terminal)`` steps as arrays (a
    terminal step's ``phi_next``, which may be None, as NaN)."""
    empty = np.full(num_rules, np.nan)
    return Transitions(
        phi=np.array([s[0] for s in steps], dtype=float).reshape(-1, num_rules),
        chosen=np.array([s[1] for s in steps], dtype=np.int64).reshape(-1, num_rules),
        reward=np.array([s[2] for s in steps], dtype=float),
        phi_next=np.array([empty if s[3] is None else s[3] for s in steps],
                          dtype=float).reshape(-1, num_rules),
        terminal=np.array([s[4] for s in steps], dtype=bool))


_ACTOR: Actor | None = None
"""The worker process's actor (:func:`_start_actor`)."""


def _start_actor(config: dict[str, Any]) -> None:
    global _ACTOR
    _ACTOR = Actor(TrainConfig.from_dict(config))


def _drive(attempt: int, q: np.ndarray, stream_state: dict[str, Any]) -> AttemptReport:
    return _ACTOR.drive(attempt, q, stream_state)


class DaskActor(Actor):
    """An :class:`Actor` built on a Dask worker from the run's settings as plain data."""

    def __init__(self, config: dict[str, Any]):
        super().__init__(TrainConfig.from_dict(config))


Drive = Callable[[int, int, np.ndarray, dict[str, Any]], Any]
"""``drive(actor, attempt, q, stream_state)``: a future-like (``.result()``) of actor number
``actor``'s :class:`AttemptReport`."""


@contextlib.contextmanager
def local_actors(config: TrainConfig) -> Iterator[Drive]:
    """``config.actors`` actors in processes of this machine."""
    context = multiprocessing.get_context("spawn")
    with cf.ProcessPoolExecutor(config.actors, mp_context=context, initializer=_start_actor,
                                initargs=(config.to_dict(),)) as pool:
        yield lambda actor, attempt, q, state: pool.submit(_drive, attempt, q, state)


@contextlib.contextmanager
def dask_actors(config: TrainConfig, scheduler: str) -> Iterator[Drive]:
    """``config.actors`` Dask actors on the workers of the scheduler at ``scheduler``.

    Raises
    ------
    OSError
        The scheduler cannot be reached.
    ValueError
        Not a scheduler address.
    RuntimeError
        The cluster has no workers.
    """
    from distributed import Client

    try:
        client = Client(scheduler, timeout="20s")
    except OSError as error:
        raise OSError(f"cannot reach the Dask scheduler at {scheduler}: {error}") from error
    except ValueError as error:
        raise ValueError(f"not a Dask scheduler address: {scheduler}: {error}") from None
    try:
        workers = sorted(client.nthreads())
        if not workers:
            raise RuntimeError(f"the Dask cluster at {scheduler} has no workers")
        futures = [client.submit(DaskActor, config.to_dict(), actor=True, pure=False,
                                 workers=[workers[i % len(workers)]])
                   for i in range(config.actors)]
        actors = [future.result() for future in futures]
        yield lambda actor, attempt, q, state: actors[actor].drive(attempt, q, state)
    finally:
        client.close()


class ActorsTrainingRun(TrainingRun):
    """A :class:`~evofql.learners.fql.run.TrainingRun` whose attempts ``config.actors``
    actors drive in rounds (module docstring); the same files, checkpoint and resume.

    ``backend`` is not used (each actor builds its own simulator) and is closed at once;
    ``scheduler``: the Dask scheduler whose workers hold the actors (None: local processes).
    """

    def __init__(self, config: TrainConfig, out_dir: Path, *, resume: bool = False,
                 backend: Backend | None = None, scheduler: str | None = None):
        if backend is not None:
            backend.close()
        super().__init__(config, out_dir, resume=resume)
        self.scheduler = scheduler
        states = actor_stream_states(config.seed, config.actors)
        if self._resumed_rng is not None:
            saved = self._resumed_rng.get("actors")
            if not isinstance(saved, list) or len(saved) != config.actors - 1:
                raise CheckpointError(
                    f"{self.run_dir.file(RunDir.CHECKPOINT)}: damaged checkpoint (rng.actors: "
                    f"expected the stream states of {config.actors - 1} actors)")
            for state in saved:
                try:
                    np.random.PCG64().state = state
                except (TypeError, ValueError, KeyError, OverflowError) as error:
                    raise CheckpointError(
                        f"{self.run_dir.file(RunDir.CHECKPOINT)}: damaged checkpoint "
                        f"(rng.actors: not a PCG64 state: {error})") from None
            states = [self._controller_rng.bit_generator.state, *saved]
        self.stream_states = states
        """Each actor's exploration stream state now (actor 0's is the controller's)."""
        self._round_from_child = bool(self.evolution.events) and (
            self.evolution.events[-1].attempt == len(self.rows))

    def run(self, callbacks: Sequence[Callback] = ()):
        """Do the remaining attempts in rounds; ``callbacks`` see each attempt's end (not its
        steps, which are in the actors' processes) after its files are written."""
        if self.config.actor_updates not in ("sum", "replay"):
            raise ValueError(f"rounds of actors update the table by sum or replay, not "
                             f"{self.config.actor_updates!r} (lockstep: LockstepTrainingRun)")
        if self.num_attempts_done < self.config.num_attempts:
            actors = (local_actors(self.config) if self.scheduler is None
                      else dask_actors(self.config, self.scheduler))
            with actors as drive:
                while self.num_attempts_done < self.config.num_attempts:
                    self._round(drive, callbacks)
        summary = self.summary()
        if self.num_attempts_done >= self.config.num_attempts:
            self.run_dir.finish(asdict(summary))
        return summary

    def _round(self, drive: Drive, callbacks: Sequence[Callback]) -> None:
        first = self.num_attempts_done + 1
        count = min(self.config.actors, self.config.num_attempts - first + 1)
        q = self.agent.controller.q
        starts = self.stream_states[:count]
        reports = [future.result() for future in [
            drive(i, first + i, q, starts[i]) for i in range(count)]]
        evolved = int(self._round_from_child)
        child = None
        for report, start in zip(reports, starts, strict=True):
            result = report.result
            self.run_dir.write_start(result.attempt, q, start)
            q_next, event = self.evolution.end_attempt(
                result.attempt, report.q_end, self.attempt_score(result),
                succeeded=result.success)
            if event is not None:
                child = q_next
            self._append_attempt(result, evolved=evolved, trajectory=report.trajectory,
                                 layout=report.layout, num_safety_steps=sum(
                                     step["safety"] for step in report.trajectory))
            self.run_dir.append_rows(RunDir.EVOLUTION,
                                     evolution_rows([event] if event else []))
        for i, report in enumerate(reports):
            self.stream_states[i] = report.stream_state
        if child is not None:
            shared = child
        elif self.config.actor_updates == "replay":
            shared = q
            for report in reports:
                shared = replay(shared, report.transitions,
                                learning_rate=self.config.fql.learning_rate,
                                discount=self.config.fql.discount)
        else:
            shared = reports[0].q_end.copy()
            for report in reports[1:]:
                shared += report.q_end - q
        self._round_from_child = child is not None
        self.agent.controller.set_q(shared)
        self._controller_rng.bit_generator.state = self.stream_states[0]
        self._save_state({"actors": self.stream_states[1:]})
        for report in reports:
            for callback in callbacks:
                callback.on_attempt_end(report.result)
