"""Many actors, one learner (``evofql train --actors N``): one actor is the one-robot run bit
for bit; N actors are deterministic given the seed and N; a run stopped in the middle of a
round resumes to the files of a run never stopped."""

import dataclasses
import json

import numpy as np
import pytest

from evofql.cli import main
from evofql.learners.fql.actors import ActorsTrainingRun, actor_stream_states
from evofql.learners.fql.presets import preset_config
from evofql.learners.fql.run import TrainingRun
from evofql.training.run_dir import RunDir
from run_files import Killed, kill_before_row, run_files


def tiny_config(actors=1, num_attempts=5):
    config = preset_config("tuned", scenario="curve", seed=7, num_attempts=num_attempts,
                           time_limit_s=1.0, actors=actors, actor_updates="sum")
    return dataclasses.replace(config, evolution=dataclasses.replace(config.evolution,
                                                                    patience=1))


def without_checkpoint(found: dict[str, bytes]) -> dict[str, bytes]:
    return {k: v for k, v in found.items() if k != "checkpoint.json"}


@pytest.fixture(scope="module")
def two_actors(tmp_path_factory):
    out = tmp_path_factory.mktemp("two") / "run"
    ActorsTrainingRun(tiny_config(actors=2), out).run()
    return out


def test_actor_zero_draws_the_one_robot_stream_and_the_others_their_own():
    states = actor_stream_states(7, 3)
    one_robot = np.random.default_rng(np.random.SeedSequence(7).spawn(2)[0])
    assert states[0] == one_robot.bit_generator.state
    assert len({json.dumps(s, sort_keys=True) for s in states}) == 3


def test_one_actor_is_the_one_robot_run_bit_for_bit(tmp_path):
    TrainingRun(tiny_config(), tmp_path / "one-robot").run()
    ActorsTrainingRun(tiny_config(), tmp_path / "one-actor").run()
    expected = without_checkpoint(run_files(tmp_path / "one-robot"))
    assert without_checkpoint(run_files(tmp_path / "one-actor")) == expected


def test_two_actors_are_deterministic_and_share_one_table(two_actors, tmp_path):
    again = tmp_path / "again"
    ActorsTrainingRun(tiny_config(actors=2), again).run()
    assert run_files(again) == run_files(two_actors)
    run = RunDir(two_actors)
    assert [int(r["attempt"]) for r in run.read_attempts()] == [1, 2, 3, 4, 5]
    config = json.loads((two_actors / "config.json").read_text())
    assert config["actors"] == 2
    # Attempts 1 and 2 started from the same table (one round); 3 from their sum, or a child.
    starts = [run.read_start(a) for a in (1, 2, 3)]
    assert starts[0]["q"] == starts[1]["q"] and starts[0]["rng"] != starts[1]["rng"]


def test_a_run_stopped_in_a_round_resumes_to_the_files_of_one_never_stopped(two_actors,
                                                                            tmp_path,
                                                                            monkeypatch):
    out = tmp_path / "stopped"
    lift = kill_before_row(monkeypatch, 4)  # in round two: the round's checkpoint not written
    with pytest.raises(Killed):
        ActorsTrainingRun(tiny_config(actors=2), out).run()
    lift()
    assert len(RunDir(out).read_attempts()) == 3
    assert RunDir(out).load_checkpoint()["attempts_done"] == 2
    ActorsTrainingRun(tiny_config(actors=2), out, resume=True).run()
    assert run_files(out) == run_files(two_actors)


def test_the_command_trains_with_two_actors_and_refuses_the_live_view(tmp_path, capsys):
    out = tmp_path / "run"
    flags = ["train", "--scenario", "curve", "--seed", "7", "--attempts", "2", "--time-limit",
             "1", "--quiet", "--actors", "2", "--actor-updates", "sum", "--out", str(out)]
    assert main(flags) == 0
    assert len(RunDir(out).read_attempts()) == 2 and RunDir(out).is_finished()
    assert main([*flags[:-1], str(tmp_path / "live"), "--live", str(tmp_path / "live.png")]) == 2
    assert "--live follows one robot's steps" in capsys.readouterr().err


def test_dask_actors_write_the_files_of_local_actors(two_actors, tmp_path, dask_command_line):
    """Two actors on two one-thread Dask workers started the usual way: the same run, bit
    for bit, as on local processes."""
    address = dask_command_line.scheduler()
    for _ in range(2):
        dask_command_line.worker(nthreads=1)
    dask_command_line.wait_for_workers(2)
    out = tmp_path / "run-on-dask"  # tmp_path / "dask" is the cluster's
    ActorsTrainingRun(tiny_config(actors=2), out, scheduler=address).run()
    assert run_files(out) == run_files(two_actors)


def test_a_scheduler_needs_actors(tmp_path, capsys):
    assert main(["train", "--scenario", "curve", "--attempts", "1", "--quiet", "--scheduler",
                 "tcp://127.0.0.1:8786", "--out", str(tmp_path / "run")]) == 2
    assert "--scheduler places the actors of --actors N" in capsys.readouterr().err


def test_replay_learns_from_the_steps_as_the_controller_did():
    from evofql.control.fuzzy_q import FQLController, FQLSettings, Transitions, replay

    settings = FQLSettings(learning_rate=0.2, discount=0.9, exploration=0.3)
    rng = np.random.default_rng(4)
    controller = FQLController(3, 2, settings=settings, rng=rng, q=rng.normal(size=(3, 2)))
    start, steps = controller.q, []
    for k in range(6):
        phi = rng.dirichlet(np.ones(3))
        controller.act(phi)
        phi_next, terminal = rng.dirichlet(np.ones(3)), k == 5
        steps.append((*controller.pending, k - 2.5, phi_next, terminal))
        controller.learn(k - 2.5, None if terminal else phi_next, terminal=terminal)
    transitions = Transitions(*(np.array([s[i] for s in steps]) for i in range(5)))
    replayed = replay(start, transitions, learning_rate=0.2, discount=0.9)
    np.testing.assert_array_equal(replayed, controller.q)  # bit for bit
    # By hand, the first step: q[i, k_i] += 0.2 (r + 0.9 V(x') - Q(x, a)) phi_i.
    phi, chosen, reward, phi_next, _ = steps[0]
    value = sum(phi[i] * start[i, chosen[i]] for i in range(3))
    delta = reward + 0.9 * sum(phi_next[i] * start[i].max() for i in range(3)) - value
    first = replay(start, Transitions(*(np.array([steps[0][i]]) for i in range(5))),
                   learning_rate=0.2, discount=0.9)
    expected = start.copy()
    expected[np.arange(3), chosen] += 0.2 * delta * phi
    np.testing.assert_allclose(first, expected, rtol=1e-12)


def replay_config(actors):
    config = dataclasses.replace(tiny_config(actors=actors, num_attempts=3),
                                 actor_updates="replay")
    return dataclasses.replace(config, evolution=dataclasses.replace(config.evolution,
                                                                    enabled=False))


def test_replayed_actors_learn_each_others_steps_in_turn(tmp_path):
    """One actor replaying is the one-robot run; with two, the table after a round is actor
    0's steps then actor 1's learned from again on the round's table."""
    from evofql.control.fuzzy_q import replay
    from evofql.learners.fql.actors import Actor

    TrainingRun(dataclasses.replace(replay_config(1), actor_updates="sum"),
                tmp_path / "one-robot").run()
    ActorsTrainingRun(replay_config(1), tmp_path / "one-actor").run()
    one_robot = without_checkpoint(run_files(tmp_path / "one-robot"))
    one_actor = without_checkpoint(run_files(tmp_path / "one-actor"))
    assert {k: v for k, v in one_actor.items() if k != "config.json"} == \
        {k: v for k, v in one_robot.items() if k != "config.json"}
    config = replay_config(2)
    ActorsTrainingRun(config, tmp_path / "two").run()
    assert json.loads((tmp_path / "two" / "config.json").read_text())["actor_updates"] == \
        "replay"
    actor, q0 = Actor(config), np.zeros((8, 4))
    reports = [actor.drive(1 + i, q0, state)
               for i, state in enumerate(actor_stream_states(config.seed, 2))]
    actor.env.close()
    np.testing.assert_array_equal(replay(q0, reports[0].transitions, learning_rate=0.2,
                                         discount=0.9), reports[0].q_end)
    shared = q0
    for report in reports:
        shared = replay(shared, report.transitions, learning_rate=0.2, discount=0.9)
    assert RunDir(tmp_path / "two").read_start(3)["q"] == shared.tolist()
    summed = reports[0].q_end + (reports[1].q_end - q0)
    assert not np.array_equal(shared, summed)
