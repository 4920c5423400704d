"""The progress line of a training run stays readable in 80 columns."""

import io

from rich.console import Console

from evofql.environment.rollout import AttemptResult
from evofql.training.attempt_progress import attempt_progress, status_text


def result(attempt, outcome, closest_m):
    return AttemptResult(attempt=attempt, outcome=outcome, num_steps=10, sim_time_s=1.0,
                         path_length_m=1.0, min_target_distance_m=closest_m,
                         final_target_distance_m=closest_m, reward_sum=0.0,
                         initial_target_distance_m=5.0)


def test_the_line_shows_attempt_outcome_best_and_successes_in_80_columns():
    screen = io.StringIO()
    console = Console(file=screen, width=80, color_system=None)
    done = [{"outcome": "success", "min_target_distance_m": "0.40"}] * 11 + [
        {"outcome": "timeout", "min_target_distance_m": "2.50"}] * 111
    with attempt_progress("s-curve r1 evo tuned seed 12", 500, done, console=console) as line:
        line.on_attempt_end(result(123, "collision", 0.3456))
        line.on_attempt_end(result(124, "success", 0.9))
    lines = screen.getvalue().splitlines()
    assert lines[0] == "s-curve r1 evo tuned seed 12"
    last = lines[-1]
    assert last.startswith("attempt 124/500 ")
    assert "last success, best 0.35 m, 12 successes" in last
    assert last.endswith("0:00:00") and len(last) <= 80 and "…" not in last


def test_the_status_before_any_attempt_and_without_an_approach():
    assert status_text(None, float("inf"), 0) == "first attempt under way"
    assert status_text("timeout", float("inf"), 1) == "last timeout, best none, 1 success"
