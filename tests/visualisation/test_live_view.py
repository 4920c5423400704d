"""The live view of a run: a PNG of the current attempt, without changing the run."""

import numpy as np
import pytest
from PIL import Image

from evofql.cli import main
from evofql.learners.fql.presets import preset_config
from evofql.learners.fql.run import TrainingRun
from evofql.visualisation.attempt_frame import FRAME_SIZE_PX
from evofql.visualisation.live import LiveView


def test_train_with_live_writes_the_picture_and_the_same_run(tmp_path):
    argv = ["train", "--scenario", "curve", "--seed", "2", "--attempts", "2",
            "--time-limit", "1.5", "--quiet"]
    assert main([*argv, "--out", str(tmp_path / "plain")]) == 0
    assert main([*argv, "--out", str(tmp_path / "watched"), "--live", str(tmp_path / "live"),
                 "--live-every", "0"]) == 0
    picture = Image.open(tmp_path / "live" / "live.png")
    assert picture.size == FRAME_SIZE_PX
    assert np.asarray(picture.convert("L")).std() > 10  # a drawn frame, not a blank one
    for name in ("attempts.csv", "qtable.json", "trajectories/attempt-0002.csv"):
        assert (tmp_path / "watched" / name).read_bytes() == (
            tmp_path / "plain" / name).read_bytes()


def test_the_live_view_refreshes_at_most_as_often_as_asked(tmp_path):
    config = preset_config("tuned", scenario="curve", num_attempts=1, seed=0, time_limit_s=1.0)
    training = TrainingRun(config, tmp_path / "run")
    every_step = LiveView(training.agent, config, tmp_path / "a", interval_s=0)
    rarely = LiveView(training.agent, config, tmp_path / "b", interval_s=3600)
    training.run([every_step, rarely])
    num_steps = training.rows[0]["num_steps"]
    assert every_step.num_writes == num_steps + 1
    assert rarely.num_writes == 2  # the first frame and the attempt's end
    with pytest.raises(ValueError, match="--live-every"):
        LiveView(training.agent, config, tmp_path / "c", interval_s=-1)
    for view in (every_step, rarely):
        view.close()

