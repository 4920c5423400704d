"""Actors in lockstep on one table (``evofql train --actors N --actor-updates lockstep``): the
learner's turns update the table in the actors' order, worked out here by hand; one actor is
the one-robot run bit for bit; N actors are deterministic given the seed and N; a run stopped
in a block resumes to the files of a run never stopped."""

import dataclasses

import numpy as np
import pytest

from evofql.cli import main
from evofql.control.fuzzy_q import select_action
from evofql.environment.rollout import AttemptResult
from evofql.evaluation.replay import attempt_start, run_config
from evofql.learners.fql import lockstep
from evofql.learners.fql.lockstep import LockstepTrainingRun
from evofql.learners.fql.presets import preset_config
from evofql.learners.fql.run import TrainingRun
from evofql.training.run_dir import RunDir
from run_files import Killed, kill_before_row, run_files


def tiny_config(actors=1, num_attempts=5):
    config = preset_config("tuned", scenario="curve", seed=7, num_attempts=num_attempts,
                           time_limit_s=1.0, actors=actors)
    return dataclasses.replace(config, actor_updates="lockstep", evolution=dataclasses.replace(
        config.evolution, patience=1))


def without(found: dict[str, bytes], *names: str) -> dict[str, bytes]:
    return {k: v for k, v in found.items() if k not in names}


@pytest.fixture(scope="module")
def two_actors(tmp_path_factory):
    out = tmp_path_factory.mktemp("two") / "run"
    LockstepTrainingRun(tiny_config(actors=2), out).run()
    return out


def test_one_actor_is_the_one_robot_run_bit_for_bit(tmp_path):
    one_robot = dataclasses.replace(tiny_config(), actor_updates="sum")
    TrainingRun(one_robot, tmp_path / "one-robot").run()
    LockstepTrainingRun(tiny_config(), tmp_path / "one-actor").run()
    expected = without(run_files(tmp_path / "one-robot"), "checkpoint.json", "config.json")
    assert without(run_files(tmp_path / "one-actor"), "checkpoint.json",
                   "config.json") == expected


def test_two_actors_are_deterministic(two_actors, tmp_path):
    LockstepTrainingRun(tiny_config(actors=2), tmp_path / "again").run()
    assert run_files(tmp_path / "again") == run_files(two_actors)
    run = RunDir(two_actors)
    assert [int(r["attempt"]) for r in run.read_attempts()] == [1, 2, 3, 4, 5]
    # Attempts 1 and 2 began together, from the same table, each with its own stream.
    first, second = run.read_start(1), run.read_start(2)
    assert first["q"] == second["q"] and first["rng"] != second["rng"]


class ScriptedActor:
    """An actor's pipe that sends the messages it was given and keeps what it is sent."""

    def __init__(self, messages):
        self.messages, self.received = list(messages), []

    def recv(self):
        return self.messages.pop(0)

    def send(self, value):
        self.received.append(value)


def result(attempt):
    return AttemptResult(attempt=attempt, outcome="timeout", num_steps=2, sim_time_s=0.2,
                         path_length_m=0.1, min_target_distance_m=5.0 - attempt,
                         final_target_distance_m=5.0, reward_sum=0.0,
                         initial_target_distance_m=5.0)


def test_each_turn_learns_the_actors_steps_in_their_order_on_one_table(tmp_path):
    """Actor 0 (the learner's own robot, its messages given to the block directly) and actor
    1 (a scripted pipe) each take two controlled steps and end; every update and choice is
    worked out here by hand on the shared table, in the turns' order."""
    config = dataclasses.replace(tiny_config(actors=2, num_attempts=2), evolution=dataclasses
                                 .replace(tiny_config().evolution, enabled=False))
    run = LockstepTrainingRun(config, tmp_path / "run")
    fql, (rules, actions) = config.fql, config.qtable_shape
    rng = np.random.default_rng(3)
    phi = [[rng.dirichlet(np.ones(rules)) for _ in range(3)] for _ in range(2)]
    rewards = [[0.5, -1.0], [2.0, 0.25]]
    actor1 = ScriptedActor([
        ("step", None, phi[1][0]),
        ("step", (rewards[1][0], phi[1][1], False), phi[1][1]),
        ("end", (rewards[1][1], phi[1][2], False), result(2), [], None)])
    block = lockstep._Block(run, [actor1], 1, 2, [])
    assert block.hand_out(0) == 1 and block.hand_out(1) == 2 and actor1.received == [2]

    q = np.full((rules, actions), fql.initial_q)
    streams = [np.random.default_rng(), np.random.default_rng()]
    for stream, state in zip(streams, run.stream_states, strict=True):
        stream.bit_generator.state = state
    pending = [None, None]

    def choose(actor, state):
        action, chosen = select_action(q, state, exploration=fql.exploration,
                                       rng=streams[actor])
        pending[actor] = (state, chosen)
        return int(action)

    def learn(actor, reward, state_next):
        nonlocal q
        state, chosen = pending[actor]
        value = sum(state[i] * q[i, chosen[i]] for i in range(rules))
        target = reward + fql.discount * sum(state_next[i] * q[i].max() for i in range(rules))
        q = q.copy()
        q[np.arange(rules), chosen] += fql.learning_rate * (target - value) * state

    # Turn 1: both choose from the untouched table.
    answer = block.local(("step", None, phi[0][0]))
    assert answer == choose(0, phi[0][0]) and actor1.received[-1] == choose(1, phi[1][0])
    # Turn 2: actor 0's first step learned, then it chooses; then actor 1's, then it chooses.
    answer = block.local(("step", (rewards[0][0], phi[0][1], False), phi[0][1]))
    learn(0, rewards[0][0], phi[0][1])
    assert answer == choose(0, phi[0][1])
    learn(1, rewards[1][0], phi[1][1])
    assert actor1.received[-1] == choose(1, phi[1][1])
    # Turn 3: both second steps learned, actor 0's first; both attempts end.
    assert block.local(("end", (rewards[0][1], phi[0][2], False), result(1), [], None)) is None
    learn(0, rewards[0][1], phi[0][2])
    learn(1, rewards[1][1], phi[1][2])
    np.testing.assert_allclose(block.q, q, rtol=0, atol=1e-12)
    assert not block.driving and [r["attempt"] for r in RunDir(run.out_dir).read_attempts()] == [
        "1", "2"]


def test_a_run_stopped_in_a_block_resumes_to_the_files_of_one_never_stopped(
        two_actors, tmp_path, monkeypatch):
    monkeypatch.setattr(lockstep, "ATTEMPTS_PER_ACTOR", 1)  # blocks of 2 attempts
    whole = tmp_path / "whole"
    LockstepTrainingRun(tiny_config(actors=2), whole).run()
    out = tmp_path / "stopped"
    lift = kill_before_row(monkeypatch, 4)  # in block two: the block's checkpoint not written
    with pytest.raises(Killed):
        LockstepTrainingRun(tiny_config(actors=2), out).run()
    lift()
    assert len(RunDir(out).read_attempts()) == 3
    assert RunDir(out).load_checkpoint()["attempts_done"] == 2
    LockstepTrainingRun(tiny_config(actors=2), out, resume=True).run()
    assert run_files(out) == run_files(whole)


def test_an_attempt_of_lockstep_actors_is_not_replayed_alone(two_actors):
    run_dir = RunDir(two_actors)
    with pytest.raises(ValueError, match="cannot be rerun alone"):
        attempt_start(run_dir, run_config(run_dir), 2)


def test_the_command_trains_in_lockstep_and_refuses_a_scheduler(tmp_path, capsys):
    out = tmp_path / "run"
    flags = ["train", "--scenario", "curve", "--seed", "7", "--attempts", "2", "--time-limit",
             "1", "--quiet", "--actors", "2", "--actor-updates", "lockstep", "--out", str(out)]
    assert main(flags) == 0
    assert len(RunDir(out).read_attempts()) == 2 and RunDir(out).is_finished()
    assert main([*flags[:-1], str(tmp_path / "dask"), "--scheduler",
                 "tcp://127.0.0.1:8786"]) == 2
    assert "--actor-updates lockstep runs its actors on this machine" in capsys.readouterr().err


def test_lockstep_is_the_default_and_a_config_of_the_days_of_sum_reads_as_sum():
    from pathlib import Path

    from evofql.learners.fql.config import TrainConfig, read_train_config

    two = preset_config("tuned", scenario="curve", actors=2)
    assert two.actor_updates == "lockstep" and two.to_dict()["actor_updates"] == "lockstep"
    assert TrainConfig.from_dict(two.to_dict()) == two
    rounds = dataclasses.replace(two, actor_updates="sum")
    assert "actor_updates" not in rounds.to_dict()  # as such configs were written
    assert TrainConfig.from_dict(rounds.to_dict()) == rounds
    committed = Path(__file__).parents[2] / "results" / "actors" / "two" / "seed-100"
    assert read_train_config(RunDir(committed)).actor_updates == "sum"
    assert "actors" not in preset_config("tuned", scenario="curve").to_dict()


def test_a_damaged_lockstep_checkpoint_is_named(two_actors, tmp_path):
    import json
    import shutil

    from evofql.training.files import CheckpointError

    out = tmp_path / "damaged"
    shutil.copytree(two_actors, out)
    path = out / "checkpoint.json"
    checkpoint = json.loads(path.read_text())
    checkpoint["state"] = {"from_child": "yes"}
    path.write_text(json.dumps(checkpoint))
    with pytest.raises(CheckpointError, match=r"state\.from_child"):
        LockstepTrainingRun(tiny_config(actors=2), out, resume=True)
