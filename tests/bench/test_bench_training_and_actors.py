"""``evofql bench training`` and ``evofql bench actors``: they measure what they say, and their
JSON is what ``docs/speed.md`` is generated from."""

import json
import time

import pytest

from evofql.bench.training import RunClock
from evofql.cli import main
from evofql.environment.rollout import AttemptResult
from evofql.report.speed_markdown import speed_markdown


def test_the_run_clock_keeps_the_peer_off_the_run_and_splits_steps_ends_and_starts():
    calls = []
    clock = RunClock(2, peer=lambda: (calls.append(1), time.sleep(0.05)))
    result = AttemptResult(attempt=2, outcome="timeout", num_steps=3, sim_time_s=0.3,
                           path_length_m=0.1, min_target_distance_m=1.0,
                           final_target_distance_m=1.0, reward_sum=0.0,
                           initial_target_distance_m=2.0)
    clock.on_attempt_start(1, None, {})
    for _ in range(3):
        clock.on_step(None)
    clock.on_attempt_end(result)  # attempt 2 of blocks of 2: the peer runs, off the clock
    clock.on_attempt_start(3, None, {})
    clock.on_step(None)
    assert calls == [1] and len(clock.steps) == 4 and len(clock.ends) == 1
    # The peer's 50 ms are paused time, in neither the attempt's end nor the next start.
    assert len(clock.starts) == 1 and clock.paused >= 0.05
    assert clock.ends[0] < 0.05 and clock.starts[0] < 0.05


def test_bench_training_and_actors_write_the_speed_page_figures(tmp_path, capsys):
    assert main(["bench", "training", "--attempts", "2", "--blocks", "1", "--time-limit", "1",
                 "--peer-steps", "20", "--json", str(tmp_path / "training.json")]) == 0
    assert "gap:" in capsys.readouterr().out
    timing = json.loads((tmp_path / "training.json").read_text())
    assert timing["num_attempts"] == 2 and timing["run_ms"] > 0 and timing["peer_ms"] > 0
    assert abs(timing["run_ms"] - timing["steps_ms"] - timing["ends_ms"]
               - timing["starts_ms"]) < 1e-9
    assert main(["bench", "actors", "--attempts", "2", "--time-limit", "1",
                 "--actor-updates", "lockstep", "--json",
                 str(tmp_path / "actors-lockstep.json")]) == 0
    actors = json.loads((tmp_path / "actors-lockstep.json").read_text())
    assert actors["actors"] == 2 and actors["actor_updates"] == "lockstep"
    assert actors["attempts_ratio"] > 0 and actors["steps_per_s_copies"] > 0
    assert actors["steps_of_copies"] == pytest.approx(
        actors["steps_per_s_actors"] / actors["steps_per_s_copies"])
    page = speed_markdown(tmp_path)
    assert "| **The run** |" in page and "| `--actors 2 --actor-updates lockstep` |" in page
    assert "| 2 one-robot runs at once |" in page
