"""Runs that draw a new generated layout every attempt: the env's draw, the run's
``layouts.csv``, resume bit for bit, and the same config.json as before for runs without."""

import csv
import dataclasses
import io
import json

import numpy as np
import pytest

from evofql.environment.navigation_env import NavigationEnv
from evofql.environment.rollout import Callback, attempt_seed
from evofql.environment.settings import EnvSettings
from evofql.learners.fql.config import TrainConfig
from evofql.learners.fql.presets import preset_config
from evofql.learners.fql.run import TrainingRun
from evofql.world.layouts import FAMILIES, SPLITS, generate_layout
from run_files import run_files

FAMILY_LIST = ",".join(FAMILIES)


def layout_config(**overrides):
    """Four 2 s attempts, each in a layout drawn from every family's train split."""
    config = preset_config("evofql", num_attempts=4, seed=3, time_limit_s=2.0,
                           layouts=FAMILY_LIST)
    return dataclasses.replace(config, **overrides)


@pytest.fixture(scope="module")
def layout_run(tmp_path_factory):
    directory = tmp_path_factory.mktemp("layouts")
    summary = TrainingRun(layout_config(), directory).run()
    return directory, summary


def test_the_env_draws_a_layout_of_the_split_at_every_reset_decided_by_the_seed():
    env = NavigationEnv(layouts=FAMILIES, split="validation")
    try:
        drawn = []
        for seed in (1, 2, 3, 1):
            env.reset(seed=seed)
            layout = env.scenario.layout
            assert layout.family in FAMILIES and layout.seed in SPLITS["validation"]
            drawn.append(env.scenario.name)
        assert drawn[0] == drawn[3]  # the same seed, the same layout
        assert len(set(drawn[:3])) == 3
        _, info = env.reset(seed=5, options={"scenario": "curve"})
        assert env.scenario.name == "curve" and info["x"] == 0.0
    finally:
        env.close()


def test_unknown_families_and_splits_are_one_line_errors():
    with pytest.raises(ValueError, match="unknown family 'mazes'"):
        NavigationEnv(layouts=("mazes",))
    with pytest.raises(ValueError, match="split"):
        TrainConfig.from_dict({**preset_config("evofql").to_dict(), "layouts": "maze",
                               "split": "held-out"})
    with pytest.raises(ValueError, match="unknown family 'room'"):
        TrainConfig.from_dict({**preset_config("evofql").to_dict(), "layouts": "room"})


def test_a_run_without_layouts_writes_the_config_it_wrote_before_layouts():
    written = preset_config("paper").to_dict()
    assert "layouts" not in written and "split" not in written
    assert TrainConfig.from_dict(written) == preset_config("paper")
    with_layouts = layout_config().to_dict()
    assert with_layouts["layouts"] == FAMILY_LIST and with_layouts["split"] == "train"


def test_a_layout_run_records_each_attempts_layout_as_the_env_drew_it(layout_run):
    directory, summary = layout_run
    rows = list(csv.DictReader(io.StringIO((directory / "layouts.csv").read_text())))
    assert [int(r["attempt"]) for r in rows] == [1, 2, 3, 4]
    settings = EnvSettings.of(layout_config())
    for row in rows:
        scenario = generate_layout(row["family"], int(row["seed"]))
        assert scenario.name == row["layout"]
        assert int(row["seed"]) in SPLITS["train"]
        assert float(row["shortest_path_m"]) == scenario.layout.shortest_path_m
    env = NavigationEnv(layouts=settings.layout_families, split="train")
    try:
        env.reset(seed=attempt_seed(3, 2))
        assert env.scenario.name == rows[1]["layout"]
    finally:
        env.close()
    mean = np.mean([float(r["shortest_path_m"]) for r in rows])
    assert summary.shortest_path_m == pytest.approx(mean)
    assert json.loads((directory / "config.json").read_text())["layouts"] == FAMILY_LIST


class Stop(KeyboardInterrupt):
    pass


def test_a_layout_run_resumed_after_a_stop_ends_as_one_that_never_stopped(layout_run,
                                                                         tmp_path):
    directory, _ = layout_run

    class StopAfterTwo(Callback):
        def on_attempt_end(self, result):
            if result.attempt == 2:
                raise Stop

    with pytest.raises(Stop):
        TrainingRun(layout_config(), tmp_path).run([StopAfterTwo()])
    TrainingRun(layout_config(), tmp_path, resume=True).run()
    assert run_files(tmp_path) == run_files(directory)


def test_an_attempt_of_a_layout_run_replays_in_its_own_layout(layout_run):
    from evofql.evaluation.replay import AttemptReplay

    directory, _ = layout_run
    replay = AttemptReplay(directory, 3)
    rows = list(csv.DictReader(io.StringIO((directory / "layouts.csv").read_text())))
    assert replay.scenario.name == rows[2]["layout"]
    assert replay.scenario.time_limit_s == 2.0
    result = replay.run()  # raises ReplayMismatch at the first step that differs
    assert result.attempt == 3
