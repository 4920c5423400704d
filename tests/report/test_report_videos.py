"""Which runs and attempts the report replays (evofql.report.videos), on run directories
written by hand: no simulation."""

import pytest

from evofql.experiments.jobs import Job, PlanSettings, job_config, jobs_by_key, plan_jobs
from evofql.report.videos import (
    MAX_FRAMES,
    VideoResult,
    best_run,
    caption,
    make_video,
    shown_runs,
    video_requests,
)
from evofql.training.run_dir import ATTEMPT_FIELDS, RunDir


def write_run(job: Job, outcomes: list[str], num_steps: int = 100) -> None:
    """A finished run of ``job`` whose attempts had these outcomes."""
    run = RunDir(job.run_dir)
    run.write_config(job.config, {})
    rows = [dict.fromkeys(ATTEMPT_FIELDS, 0) | {"attempt": n, "outcome": outcome,
                                                "num_steps": num_steps + n}
            for n, outcome in enumerate(outcomes, start=1)]
    run.write_attempts(rows)
    run.finish({"num_attempts": len(rows)})


def seed_jobs(tmp_path, num_seeds: int, num_attempts: int = 5) -> list[Job]:
    return [Job(f"runs/tuned/curve/r1-evo/seed-{s:02d}",
                job_config("tuned", "curve", "r1", True, s, num_attempts, 3.0),
                str(tmp_path / f"seed-{s:02d}")) for s in range(num_seeds)]


def test_the_best_run_has_most_successes_then_the_earliest_first(tmp_path):
    jobs = seed_jobs(tmp_path, 4)
    write_run(jobs[0], ["collision", "success", "timeout", "timeout", "timeout"])
    write_run(jobs[1], ["collision", "collision", "success", "success", "timeout"])
    write_run(jobs[2], ["success", "timeout", "timeout", "success", "timeout"])
    write_run(jobs[3], ["success"] * 5 + ["success"])  # six rows, a budget of five
    RunDir(jobs[3].run_dir).clear_finished()  # unfinished: never shown
    best = best_run("cell", jobs)
    assert best.job is jobs[2] and best.first_success == 1 and best.num_successes == 2
    write_run(jobs[3], ["success"] * 5 + ["success"])
    best = best_run("cell", jobs)
    assert best.job is jobs[3] and len(best.rows) == 5 and best.last_attempt == 5
    assert best_run("cell", []) is None


def test_a_run_shows_its_first_success_and_its_last_attempt(tmp_path):
    jobs = seed_jobs(tmp_path, 3)
    write_run(jobs[0], ["collision", "success", "timeout", "timeout", "timeout"],
              num_steps=MAX_FRAMES * 4 - 2)
    write_run(jobs[1], ["collision"] * 4 + ["success"])
    write_run(jobs[2], ["collision"] * 5, num_steps=10)
    requests = video_requests([best_run(f"cell {n}", [job]) for n, job in enumerate(jobs)],
                              tmp_path / "report")
    assert [(r.run.job, r.attempt, r.why) for r in requests] == [
        (jobs[0], 2, "first success"), (jobs[0], 5, "last attempt"),
        (jobs[1], 5, "first success and last attempt"), (jobs[2], 5, "last attempt")]
    # 598 steps: every 4th drawn; 603 steps: every 5th; at most MAX_FRAMES + 1 frames.
    assert [r.every for r in requests] == [4, 5, 1, 1]
    assert requests[0].out == tmp_path / "report" / "tuned-curve-r1-evo-seed-00-a2.webm"
    text = caption(VideoResult(requests[0], num_frames=151, size_bytes=300 * 1024))
    assert text == ("cell 0: runs/tuned/curve/r1-evo/seed-00, attempt 2 (first success): "
                    "success after 600 steps; one frame per 4 steps, 151 frames, 300 KB")


def test_each_cell_shows_one_run_and_r0_cells_once(tmp_path):
    settings = PlanSettings(presets=("paper", "tuned"), scenarios=("curve", "s-curve"),
                            num_seeds=2, num_attempts=2, num_transfer_attempts=2,
                            time_limit_s=3.0)
    jobs = plan_jobs(settings, tmp_path)
    for job in jobs:
        write_run(job, ["timeout", "success" if job.run_dir.endswith("01") else "timeout"])
    shown = shown_runs(settings, jobs_by_key(jobs))
    # 2 presets x 2 scenarios x (2 R1 models) + 2 scenarios x 2 R0 models + 2 presets x 2
    # Table V variants.
    assert len(shown) == 8 + 4 + 4
    assert all(run.job.key.endswith("seed-01") for run in shown)
    labels = [run.cell for run in shown]
    assert labels[:2] == ["R0 non evo, Scenario 1 (curve), both presets",
                          "R1 non evo, Scenario 1 (curve), preset 'paper'"]
    assert "R1 evo, Scenario 1 to 2, preset 'tuned'" in labels
    assert len({run.job.key for run in shown}) == len(shown)


def test_a_video_that_cannot_be_made_is_reported_in_one_line(tmp_path):
    job = seed_jobs(tmp_path, 1)[0]
    write_run(job, ["timeout"])
    report = make_video(job.run_dir, 1, str(tmp_path / "a.webm"), 1)
    assert set(report) == {"error"} and "\n" not in report["error"]
    assert not (tmp_path / "a.webm").exists()


@pytest.mark.parametrize("argv, message", [(["--max-videos", "-1"], "--max-videos must be"),
                                           (["--workers", "0"], "--workers must be")])
def test_report_command_refuses_bad_settings(tmp_path, capsys, argv, message):
    from evofql.cli import main

    assert main(["report", str(tmp_path), *argv]) == 2
    assert message in capsys.readouterr().err
