"""Many actors in lockstep on one table: ``evofql train --actors N --actor-updates lockstep``.

N robots, each with its own simulator and perception, drive attempts at the same time, and
every step of every robot is chosen from, and learned into, one shared fuzzy Q-table held by
the learner: Q-learning from N robots' transitions as
they come, the way asynchronous one-step Q-learning shares its parameters (Mnih et al.,
"Asynchronous methods for deep reinforcement learning", ICML 2016), made deterministic.

An actor runs the one-robot loop (:func:`~evofql.environment.rollout.rollout` with the
:class:`~evofql.learners.fql.agent.FQLAgent`: perception, Section V's safety routine, the
trajectory) with the controller's two calls sent to the learner: each control step it sends
one message, the state's firing strengths φ for an action the controller chooses (eq. 5), or
a pass on a step the safety routine drives, with the outcome of its previous controlled
step (reward, φ of the state reached, terminal) for the update of eqs. (4) and (6); an
attempt's end sends its result. Actor 0 is the learner's own robot, in this process; the
others are processes of their own, talking through pipes (N processes for N cores: a process
doing nothing but learning would wait on every step and, with the cores taken, be woken
late). The learner serves the actors in turns, one message of each actor running an attempt
per turn, in the actors' order (actor 0's message opens a turn), so the updates of different robots
are interleaved in the same order every time: the run is deterministic given its seed and N,
whatever the processes' speeds (and with one actor it is the one-robot run, bit for bit). A
robot therefore drives with the updates of every other robot's steps so far, not with a copy
of the table from the start of its attempt (the rounds of ``"sum"`` and ``"replay"``,
:mod:`evofql.learners.fql.actors`); and no robot waits for another's attempt to end, only
for its step (and for all to end theirs at a block's end, below). The default of
``--actor-updates``: by its comparison's rule it learns not worse per attempt than one robot
(``results/actors-lockstep``), where both rounds learned worse.

Attempts are numbered as they are handed out: actor i takes attempt k + i first, then the
next number free when one of its attempts ends (its start, jitter and layout those of that
attempt, :func:`~evofql.environment.rollout.attempt_seed`). Each attempt's end archives the
shared table as it is then and may breed a child that replaces it (eq. 7), in the order the
attempts end; the files are written in attempt order. Exploration: actor i draws from the
stream of the rounds' actor i (:func:`~evofql.learners.fql.actors.actor_stream_states`).

The run goes in blocks of :data:`ATTEMPTS_PER_ACTOR` attempts an actor: an actor whose
block has no attempt left waits for the others to end theirs, then the checkpoint is
written. A run stopped in a block resumes at its start, its attempts driven again, and ends
with the files of a run never stopped. An attempt of a run of several lockstep actors cannot
be replayed alone (its table changed with the other robots' steps as it drove); its start
record holds the table it began with. The actors are processes of this machine (a step's
messages cost a round trip; Dask's actors, ``--scheduler``, are offered to the rounds only).
Throughput: each step waits for the slowest robot's, so N robots in lockstep make less than
N independent runs at once (``evofql bench actors --actor-updates lockstep`` measures both).
"""

from __future__ import annotations

import multiprocessing
import traceback
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass
from multiprocessing.connection import Connection
from pathlib import Path
from typing import Any

import numpy as np

from evofql.control.evolution import BreedEvent
from evofql.control.fuzzy_q import _apply_td_error, select_action, td_error
from evofql.environment.rollout import AttemptResult, Callback, rollout
from evofql.environment.settings import EnvSettings, make_env
from evofql.learners.fql.actors import ActorsTrainingRun
from evofql.learners.fql.agent import FQLAgent, agent_settings
from evofql.learners.fql.config import TrainConfig
from evofql.learners.fql.run import evolution_rows
from evofql.sim.backend import Backend
from evofql.training.attempt_run import TrajectoryRecorder, layout_row
from evofql.training.files import CheckpointError
from evofql.training.run_dir import RunDir

ATTEMPTS_PER_ACTOR = 10
"""Attempts of each actor between two checkpoints (a block; module docstring)."""

_STEP, _PASS, _END, _FAILED = "step", "pass", "end", "failed"
"""The kinds of an actor's messages: a step for the controller, a step of the safety
routine, an attempt's end, an error in the actor."""

Outcome = tuple[float, "np.ndarray | None", bool]
"""A controlled step's outcome for the update: reward, φ of the state reached (None at a
terminal state), terminal."""


class _LearnerLink:
    """An actor's stand-in for :class:`~evofql.control.fuzzy_q.FQLController`: :meth:`act`
    asks the learner for the action; :meth:`learn` keeps the outcome to send with the next
    message. ``ask(message)`` delivers a message and returns the learner's answer."""

    def __init__(self, ask: Callable[[tuple], Any]):
        self._ask = ask
        self._outcome: Outcome | None = None
        self.awaiting_reward = False

    def act(self, phi: np.ndarray) -> int:
        action = self._ask((_STEP, self.take_outcome(), np.array(phi, dtype=float)))
        self.awaiting_reward = True
        return action

    def learn(self, reward: float, phi_next: np.ndarray | None, *, terminal: bool) -> None:
        self._outcome = (float(reward),
                         None if phi_next is None else np.array(phi_next, dtype=float),
                         bool(terminal))
        self.awaiting_reward = False

    def pass_step(self) -> None:
        """A step the safety routine drives: the learner's turn goes by."""
        self._ask((_PASS, self.take_outcome()))

    def take_outcome(self) -> Outcome | None:
        outcome, self._outcome = self._outcome, None
        return outcome

    def end_attempt(self) -> None:
        """Nothing to do here: the learner ends the attempt on the message of its end."""


class _ActorAgent(FQLAgent):
    """The FQL agent of an actor: every step sends the learner one message."""

    def act(self, observation: dict[str, np.ndarray], info: dict[str, Any]) -> int:
        action = super().act(observation, info)
        if self._details["safety"]:
            self.controller.pass_step()
        return action


class _Robot:
    """An actor's environment and agent, its controller's calls going to ``ask``."""

    def __init__(self, config: TrainConfig, env, ask: Callable[[tuple], Any]):
        self.config, self.env = config, env
        self.agent = _ActorAgent(**agent_settings(config), rng=np.random.default_rng())
        self.link = self.agent.controller = _LearnerLink(ask)
        self.recorder = TrajectoryRecorder()

    def drive(self, attempt: int) -> tuple:
        """Attempt ``attempt``; the message of its end."""
        result, = rollout(self.env, self.agent, num_attempts=1, first_attempt=attempt,
                          seed=self.config.seed, callbacks=[self.recorder])
        layout = layout_row(attempt, self.env) if self.config.layouts is not None else None
        return _END, self.link.take_outcome(), result, self.recorder.rows, layout


def _actor(connection: Connection, config: dict[str, Any]) -> None:
    """An actor process: drives the attempts it is handed until handed None."""

    def ask(message: tuple) -> Any:
        connection.send(message)
        return connection.recv() if message[0] == _STEP else None

    try:
        settings = TrainConfig.from_dict(config)
        robot = _Robot(settings, make_env(EnvSettings.of(settings)), ask)
        while (attempt := connection.recv()) is not None:
            connection.send(robot.drive(attempt))
    except (EOFError, BrokenPipeError, KeyboardInterrupt):
        pass  # the learner stopped, or Ctrl-C stops all (the learner's checkpoint stands)
    except Exception:  # the learner raises it, with the actor's traceback
        connection.send((_FAILED, None, traceback.format_exc()))
    finally:
        connection.close()


@dataclass
class _Ended:
    """An attempt ended, waiting for its turn to be written (attempt order)."""

    result: AttemptResult
    trajectory: list[dict[str, Any]]
    layout: dict[str, Any] | None
    event: BreedEvent | None
    evolved: int


class _Block:
    """The learner's side of a block of attempts ``first`` … ``last``: the shared table, the
    actors' exploration streams and pending steps, and the turns (module docstring).

    Actor 0 is the learner's own robot, in this process: each of its messages
    (:meth:`local`) is its turn's first, and the turn goes on with one message of each other
    actor driving (:meth:`serve_others`), read from its pipe.
    """

    def __init__(self, run: LockstepTrainingRun, connections: list[Connection], first: int,
                 last: int, callbacks: Sequence[Callback]):
        self.run, self.connections, self.callbacks = run, connections, callbacks
        self.last = last
        self.q = run.agent.controller.q
        self.rngs = [np.random.default_rng() for _ in range(run.config.actors)]
        for rng, state in zip(self.rngs, run.stream_states, strict=True):
            rng.bit_generator.state = state
        self.pending: list[tuple[np.ndarray, np.ndarray] | None] = [None] * len(self.rngs)
        self.driving: dict[int, int] = {}  # actor -> its attempt
        self.ended: dict[int, _Ended] = {}
        self.evolved_at_start: dict[int, int] = {}
        self.to_write = self.next_attempt = first
        self.from_child = run.from_child

    def hand_out(self, actor: int) -> int | None:
        """The next attempt for ``actor`` (sent to it unless actor 0), None if the block has
        none left."""
        attempt = self.next_attempt
        if attempt > self.last:
            self.driving.pop(actor, None)
            return None
        self.run.run_dir.write_start(attempt, self.q, self.rngs[actor].bit_generator.state)
        self.evolved_at_start[attempt] = int(self.from_child)
        self.driving[actor] = attempt
        self.next_attempt += 1
        if actor > 0:
            self.connections[actor - 1].send(attempt)
        return attempt

    def local(self, message: tuple) -> Any:
        """Actor 0's message, then the rest of its turn; actor 0's answer."""
        answer = self.handle(0, message)
        self.serve_others()
        return answer

    def serve_others(self) -> None:
        """One message of each other actor driving, in the actors' order."""
        for actor in sorted(a for a in self.driving if a > 0):
            try:
                message = self.connections[actor - 1].recv()
            except EOFError:
                raise RuntimeError(f"actor {actor} ended without a word (killed?); the run "
                                   "resumes from its last block with --resume") from None
            if message[0] == _FAILED:
                raise RuntimeError(f"actor {actor} failed:\n{message[2]}")
            answer = self.handle(actor, message)
            if message[0] == _STEP:
                self.connections[actor - 1].send(answer)

    def handle(self, actor: int, message: tuple) -> Any:
        """The update of the outcome it carries, then a step's action (eq. 5), or an
        attempt's end (archive, eq. 7) and the actor's next attempt."""
        kind, outcome, *rest = message
        fql = self.run.config.fql
        if outcome is not None:
            phi, chosen = self.pending[actor]
            reward, phi_next, terminal = outcome
            delta = td_error(self.q, phi, chosen, reward, phi_next, discount=fql.discount,
                             terminal=terminal)
            self.q = _apply_td_error(self.q, phi, chosen, delta,
                                     learning_rate=fql.learning_rate)
            self.pending[actor] = None
            self.from_child = False
        if kind == _STEP:
            action, chosen = select_action(self.q, rest[0], exploration=fql.exploration,
                                           rng=self.rngs[actor])
            self.pending[actor] = (rest[0], chosen)
            return int(action)
        if kind == _END:
            result, trajectory, layout = rest
            q_next, event = self.run.evolution.end_attempt(
                result.attempt, self.q, self.run.attempt_score(result),
                succeeded=result.success)
            if event is not None:
                self.q = q_next
            self.from_child = event is not None
            self.ended[result.attempt] = _Ended(result, trajectory, layout, event,
                                                self.evolved_at_start.pop(result.attempt))
            self.write_ended()
            return self.hand_out(actor)
        return None

    def write_ended(self) -> None:
        """The files of the attempts ended, in attempt order, as far as none is missing."""
        while self.to_write in self.ended:
            ended = self.ended.pop(self.to_write)
            self.run._append_attempt(ended.result, evolved=ended.evolved,
                                     trajectory=ended.trajectory, layout=ended.layout,
                                     num_safety_steps=sum(step["safety"]
                                                          for step in ended.trajectory))
            self.run.run_dir.append_rows(RunDir.EVOLUTION, evolution_rows(
                [ended.event] if ended.event else []))
            for callback in self.callbacks:
                callback.on_attempt_end(ended.result)
            self.to_write += 1


class LockstepTrainingRun(ActorsTrainingRun):
    """A :class:`~evofql.learners.fql.run.TrainingRun` whose attempts ``config.actors``
    actors drive in lockstep on one table (module docstring): actor 0 in this process,
    the others in processes of their own; the same files, checkpoint and resume.
    ``backend``: actor 0's (default: built from the settings; the others build their own).
    """

    def __init__(self, config: TrainConfig, out_dir: Path, *, resume: bool = False,
                 backend: Backend | None = None):
        super().__init__(config, out_dir, resume=resume)
        self._backend = backend
        saved = self._resumed_state
        if not (isinstance(saved, dict) and isinstance(saved.get("from_child", False), bool)):
            raise CheckpointError(f"{self.run_dir.file(RunDir.CHECKPOINT)}: damaged checkpoint "
                                  "(state.from_child: expected true or false)")
        self.from_child = saved.get("from_child", False)
        """Whether the shared table is a child bred with no step learned on it since (an
        attempt handed out then has ``evolved`` 1)."""
        self._robot: _Robot | None = None
        """Actor 0: the learner's own robot."""
        self._block_now: _Block | None = None

    def run(self, callbacks: Sequence[Callback] = ()):
        """Do the remaining attempts in blocks; ``callbacks`` see each attempt's end (not its
        steps) after its files are written."""
        if self.num_attempts_done < self.config.num_attempts:
            context = multiprocessing.get_context("spawn")
            pipes = [context.Pipe() for _ in range(self.config.actors - 1)]
            processes = [context.Process(target=_actor, args=(child, self.config.to_dict()),
                                         daemon=True) for _, child in pipes]
            for process in processes:
                process.start()
            for _, child in pipes:
                child.close()  # so that an actor's death reads as the end of its pipe
            connections = [ours for ours, _ in pipes]
            try:
                while self.num_attempts_done < self.config.num_attempts:
                    self._block(connections, callbacks)
                for connection in connections:
                    connection.send(None)
            finally:
                for connection in connections:
                    connection.close()  # an actor still driving ends at its next message
                for process in processes:
                    process.join(timeout=10)
                    if process.is_alive():
                        process.terminate()
        summary = self.summary()
        if self.num_attempts_done >= self.config.num_attempts:
            self.run_dir.finish(asdict(summary))
        return summary

    def _block(self, connections: list[Connection], callbacks: Sequence[Callback]) -> None:
        """The next block of attempts, driven in turns; its files, then the checkpoint."""
        first = self.num_attempts_done + 1
        last = min(first + ATTEMPTS_PER_ACTOR * self.config.actors,
                   self.config.num_attempts + 1) - 1
        block = self._block_now = _Block(self, connections, first, last, callbacks)
        if self._robot is None:
            self._robot = _Robot(self.config, self.env,
                                 lambda message: self._block_now.local(message))
        attempt = block.hand_out(0)
        for actor in range(1, self.config.actors):
            block.hand_out(actor)
        while attempt is not None:
            attempt = block.local(self._robot.drive(attempt))
        while block.driving:
            block.serve_others()
        self.from_child = block.from_child
        self.stream_states = [rng.bit_generator.state for rng in block.rngs]
        self.agent.controller.set_q(block.q)
        self._controller_rng.bit_generator.state = self.stream_states[0]
        self._save_state({"actors": self.stream_states[1:]}, {"from_child": block.from_child})
