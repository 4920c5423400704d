"""Replays: an attempt rerun from its recorded start is the recorded attempt, step for step,
and its video has a frame per observation."""

import base64
import dataclasses
import json
import os
import shutil
import subprocess
import tempfile

import numpy as np
import pytest

from evofql.cli import main
from evofql.evaluation.replay import (
    AttemptReplay,
    ReplayMismatch,
    attempt_start,
    run_config,
)
from evofql.learners.fql.presets import preset_config
from evofql.learners.fql.run import TrainingRun
from evofql.training.attempt_run import TrajectoryRecorder
from evofql.training.run_dir import RunDir

imageio_ffmpeg = pytest.importorskip("imageio_ffmpeg")


@pytest.fixture(scope="module")
def run_path(tmp_path_factory):
    """Three 2.5 s attempts; evolution breeds after one attempt without progress, so a
    later attempt starts from a bred child."""
    config = preset_config("tuned", scenario="curve", num_attempts=3, seed=5, time_limit_s=2.5)
    config = dataclasses.replace(config, evolution=dataclasses.replace(config.evolution,
                                                                       patience=1))
    path = tmp_path_factory.mktemp("run")
    TrainingRun(config, path).run()
    return path


def video_frames(path):
    """(width, height) and the number of frames of a video file, decoded by ffmpeg."""
    reader = imageio_ffmpeg.read_frames(str(path))
    meta = next(reader)
    return tuple(meta["size"]), sum(1 for _ in reader)


def test_each_attempt_records_its_start(run_path):
    run_dir = RunDir(run_path)
    first = run_dir.read_start(1)
    assert np.all(np.array(first["q"]) == 0.0)  # the preset's initial q
    later = [np.array(run_dir.read_start(a)["q"]) for a in (2, 3)]
    assert np.any(later[0] != 0.0) and not np.array_equal(later[0], later[1])
    assert first["rng"] != run_dir.read_start(2)["rng"]


@pytest.mark.parametrize("attempt", [1, 3])
def test_a_replay_reproduces_the_recorded_trajectory_exactly(run_path, attempt):
    replay = AttemptReplay(run_path, attempt)
    recorder = TrajectoryRecorder()
    result = replay.run([recorder])
    recorded = RunDir(run_path).read_trajectory(attempt)
    assert result.num_steps == len(recorded) == len(recorder.rows)
    assert [float(r["x"]) for r in recorded] == [row["x"] for row in recorder.rows]
    assert [float(r["yaw"]) for r in recorded] == [row["yaw"] for row in recorder.rows]
    assert [int(r["action"]) for r in recorded] == [row["action"] for row in recorder.rows]


def test_a_run_without_start_records_is_retrained_to_the_same_start(run_path, tmp_path):
    shutil.copytree(run_path, tmp_path, dirs_exist_ok=True)
    shutil.rmtree(tmp_path / RunDir.STARTS)
    run_dir = RunDir(tmp_path)
    start = attempt_start(run_dir, run_config(run_dir), 3)
    record = RunDir(run_path).read_start(3)
    assert not start.recorded
    assert np.array_equal(start.q, np.array(record["q"]))
    assert json.loads(json.dumps(start.rng_state)) == record["rng"]


def test_a_replay_that_differs_from_the_record_fails(run_path, tmp_path):
    shutil.copytree(run_path, tmp_path, dirs_exist_ok=True)
    trajectory = RunDir(tmp_path).trajectory_file(2)
    lines = trajectory.read_text().splitlines()
    fields = lines[5].split(",")
    fields[2] = str(float(fields[2]) + 1e-9)  # x of step 5, off by a nanometre
    lines[5] = ",".join(fields)
    trajectory.write_text("\n".join(lines) + "\n")
    with pytest.raises(ReplayMismatch, match=r"step 5 \(x "):
        AttemptReplay(tmp_path, 2).run()


def test_replay_command_writes_a_frame_per_observation(run_path, tmp_path, capsys):
    num_steps = len(RunDir(run_path).read_trajectory(2))
    mp4, gif = tmp_path / "attempt-2.mp4", tmp_path / "attempt-2.gif"
    assert main(["replay", str(run_path), "--attempt", "2", "--out", str(mp4)]) == 0
    assert "matches trajectories/attempt-0002.csv" in capsys.readouterr().out
    assert video_frames(mp4) == ((960, 540), num_steps + 1)
    assert main(["replay", str(run_path), "--attempt", "2", "--out", str(gif)]) == 0
    assert video_frames(gif) == ((480, 270), num_steps + 1)
    assert 10_000 < mp4.stat().st_size < 2_000_000


def test_replay_command_refuses_bad_input_in_one_line(run_path, tmp_path, capsys):
    assert main(["replay", str(run_path), "--attempt", "9", "--out",
                 str(tmp_path / "a.mp4")]) == 2
    assert "no recorded attempt 9" in capsys.readouterr().err
    assert main(["replay", str(run_path), "--attempt", "1", "--out",
                 str(tmp_path / "a.avi")]) == 2
    assert "must end in .mp4, .webm or .gif" in capsys.readouterr().err
    shutil.copytree(run_path, tmp_path / "run")
    trajectory = RunDir(tmp_path / "run").trajectory_file(1)
    trajectory.write_text(trajectory.read_text().replace(",1,", ",2,", 1))
    out = tmp_path / "bad.mp4"
    assert main(["replay", str(tmp_path / "run"), "--attempt", "1", "--out", str(out)]) == 2
    error = capsys.readouterr().err
    assert "the replay differs at step" in error and error.count("\n") == 1
    assert not out.exists() and not list(tmp_path.glob(".bad*"))


def test_every_kth_frame_makes_a_shorter_video(run_path, tmp_path):
    from evofql.visualisation.attempt_video import write_attempt_video
    num_steps = len(RunDir(run_path).read_trajectory(3))
    video = write_attempt_video(run_path, 3, tmp_path / "a.mp4", every=4)
    # Frames 0, 4, 8, … of the n + 1, and always the last.
    expected = len(range(0, num_steps, 4)) + 1
    assert video.num_frames == expected == video_frames(video.path)[1]
    assert video.size_bytes == video.path.stat().st_size
    with pytest.raises(ValueError, match="--every"):
        write_attempt_video(run_path, 3, tmp_path / "b.mp4", every=0)


CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")


@pytest.mark.skipif(CHROMIUM is None and os.environ.get("CI") != "true",
                    reason="chromium is not installed (scripts/setup.sh installs it)")
def test_the_video_plays_in_headless_chromium(run_path, tmp_path):
    """WebM (VP9), which every Chromium decodes; H.264 needs a build with its codecs."""
    from evofql.visualisation.attempt_video import write_attempt_video
    if CHROMIUM is None:
        pytest.fail("CI=true but chromium is missing: run scripts/setup.sh as root")
    video = write_attempt_video(run_path, 2, tmp_path / "a.webm", every=2, width_px=480)
    data = base64.b64encode(video.path.read_bytes()).decode()
    page = tmp_path / "page.html"
    page.write_text(
        f'<video id="v" muted src="data:video/webm;base64,{data}"></video>'
        '<p id="out">pending</p><script>const v = document.getElementById("v");'
        'const out = document.getElementById("out");'
        'v.onloadeddata = () => { out.textContent = `loaded ${v.videoWidth}x${v.videoHeight}`; };'
        'v.onerror = () => { out.textContent = `error ${v.error.code}`; };</script>')
    with tempfile.TemporaryDirectory() as profile:
        dom = subprocess.run(
            [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
             f"--user-data-dir={profile}", "--virtual-time-budget=10000", "--dump-dom",
             page.resolve().as_uri()],
            capture_output=True, text=True, timeout=120, check=True).stdout
    assert '<p id="out">loaded 480x270</p>' in dom
