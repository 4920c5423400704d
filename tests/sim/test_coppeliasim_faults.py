"""A CoppeliaSim that stops answering, or dies, in the middle of a run (issue 13, item 4).

Either gives a one-line error naming ``host:port`` and the timeout within
``--coppeliasim-timeout``, and a training run stopped that way resumes from its
checkpoint with a fresh server and ends as a run that never stopped.
"""

from __future__ import annotations

import json
import time

import pytest

pytest.importorskip("coppeliasim_zmqremoteapi_client")

from fake_coppeliasim import FakeCoppeliaSim, World, stock_world

from evofql.cli import main
from evofql.learners.fql.config import TrainConfig
from evofql.learners.fql.run import TrainingRun
from evofql.sim.coppeliasim import (
    CallbackRefusedError,
    CoppeliaSimBackend,
    CoppeliaSimTimeoutError,
)
from evofql.world.robot import WheelCommand
from evofql.world.scenario import load_scenario

TIMEOUT_S = 1.0
"""Long enough that a loaded machine (CI runs the suite on 2 busy workers) is not taken for a
stalled server; every fault test waits it out once."""
STEPS_PER_ATTEMPT = 6
"""The fake's 0.05 s steps in a 0.3 s attempt of 0.1 s control periods."""


def connect(server):
    return CoppeliaSimBackend(load_scenario("curve"), host="127.0.0.1", port=server.port,
                              timeout_s=TIMEOUT_S)


@pytest.mark.parametrize("fault", ["stall_after_steps", "die_after_steps"])
def test_a_server_lost_mid_drive_is_named_within_the_timeout(fault):
    with FakeCoppeliaSim(stock_world(with_walls=True)) as server:
        backend = connect(server)
        setattr(server, fault, 2)  # during the second step of the command
        start = time.monotonic()
        with pytest.raises(CoppeliaSimTimeoutError) as error:
            backend.drive(WheelCommand(1.0, 1.0, 0.1))
        assert time.monotonic() - start < TIMEOUT_S + 1.5  # not hanging: one timeout
        message = str(error.value)
        assert f"127.0.0.1:{server.port}" in message
        assert f"within {TIMEOUT_S:g} s" in message
        assert "\n" not in message
        backend.close()  # returns at once: the client is already dropped
        assert server.dead == (fault == "die_after_steps")


def training_config():
    return TrainConfig(num_attempts=3, backend="coppeliasim", time_limit_s=0.3, seed=1)


def train(out_dir, *, resume=False, die_after_steps=None):
    with FakeCoppeliaSim(World()) as server:
        server.die_after_steps = die_after_steps
        return TrainingRun(training_config(), out_dir, resume=resume,
                           backend=connect(server)).run()


def test_a_run_whose_server_dies_resumes_with_a_fresh_one(tmp_path):
    stopped = tmp_path / "stopped"
    with pytest.raises(CoppeliaSimTimeoutError):
        train(stopped, die_after_steps=STEPS_PER_ATTEMPT + 3)  # during attempt 2
    assert (stopped / "checkpoint.json").exists()
    assert not (stopped / "summary.json").exists()
    summary = train(stopped, resume=True)
    assert summary.num_attempts == 3
    train(tmp_path / "whole")
    for name in ("attempts.csv", "qtable.json", "summary.json"):
        assert (stopped / name).read_text() == (tmp_path / "whole" / name).read_text()


def test_the_command_line_reports_a_dead_server_in_one_line(tmp_path, capsys):
    with FakeCoppeliaSim(World()) as server:
        server.die_after_steps = 3
        status = main(["train", "--backend", "coppeliasim", "--host", "127.0.0.1",
                       "--port", str(server.port), "--coppeliasim-timeout", str(TIMEOUT_S),
                       "--attempts", "2", "--time-limit", "0.3", "--quiet",
                       "--out", str(tmp_path / "run")])
    assert status == 2
    error = capsys.readouterr().err
    assert error.count("\n") == 1
    assert error.startswith("evofql: error: no reply from CoppeliaSim at 127.0.0.1:")
    assert f"within {TIMEOUT_S:g} s" in error


def test_a_server_cannot_make_the_client_run_a_function(monkeypatch):
    import __main__

    ran = []
    monkeypatch.setattr(__main__, "exposed", ran.append, raising=False)
    with FakeCoppeliaSim(stock_world(with_walls=True)) as server:
        backend = connect(server)
        server.callback = "exposed"
        with pytest.raises(CallbackRefusedError, match="'exposed'") as error:
            backend.sonar_ranges()
        assert f"127.0.0.1:{server.port}" in str(error.value)
        assert ran == []  # the official client alone would have called it
        backend.close()


def test_a_coppeliasim_run_replays_on_the_server_it_is_told_of(tmp_path, capsys):
    run = tmp_path / "run"
    train(run)
    video = tmp_path / "attempt-2.gif"
    with FakeCoppeliaSim(World()) as server:
        status = main(["replay", str(run), "--attempt", "2", "--out", str(video),
                       "--backend", "coppeliasim", "--host", "127.0.0.1",
                       "--port", str(server.port), "--coppeliasim-timeout", str(TIMEOUT_S)])
    assert status == 0, capsys.readouterr().err
    assert "matches trajectories/attempt-0002.csv" in capsys.readouterr().out
    assert video.stat().st_size > 0
    assert main(["replay", str(run), "--attempt", "2", "--out", str(video)]) == 2
    assert "trained in coppeliasim: replay it there" in capsys.readouterr().err


def test_a_run_records_where_coppeliasim_is_and_its_config_finds_it_again(tmp_path, capsys):
    out = tmp_path / "run"
    with FakeCoppeliaSim(World()) as server:
        flags = ["train", "--backend", "coppeliasim", "--host", "127.0.0.1", "--port",
                 str(server.port), "--coppeliasim-timeout", str(TIMEOUT_S), "--attempts", "1",
                 "--time-limit", "0.3", "--quiet", "--out", str(out)]
        assert main(flags) == 0, capsys.readouterr().err
        config = json.loads((out / "config.json").read_text())
        assert config["coppeliasim"] == {"host": "127.0.0.1", "port": server.port,
                                         "timeout_s": TIMEOUT_S, "scene": "build"}
        # Its config alone (no connection flags) finds the same server.
        again = tmp_path / "again"
        assert main(["train", "--config", str(out / "config.json"), "--quiet", "--out",
                     str(again)]) == 0, capsys.readouterr().err
    assert (again / "attempts.csv").read_text() == (out / "attempts.csv").read_text()
