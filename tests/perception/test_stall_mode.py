"""The memory of recent progress: the seek / follow mode that splits the controller's rules
(``PerceptionSettings.stall_window_s``), off by default (the paper's state)."""

import json

import numpy as np
import pytest

from evofql.cli import main
from evofql.environment.perceiving import AgentPerception
from evofql.learners.fql.config import TrainConfig
from evofql.learners.fql.presets import preset_config
from evofql.perception.fuzzy import rule_labels
from evofql.perception.pipeline import PerceptionSettings
from evofql.perception.stall import StallMemory


def test_the_mode_follows_after_a_window_without_a_new_closest_distance():
    memory = StallMemory(window_steps=3, margin_m=0.05)
    seek, follow = [1.0, 0.0], [0.0, 1.0]
    assert memory.start(2.0).tolist() == seek
    # 1.97 is not 0.05 closer than 2.0: no progress; three such steps switch to follow.
    modes = [memory.update(d).tolist() for d in (1.97, 2.10, 2.30)]
    assert modes == [seek, seek, follow] and memory.steps_since_closer == 3
    assert memory.update(1.96).tolist() == follow  # 1.96 > 2.0 - 0.05: still no progress
    assert memory.update(1.90).tolist() == seek and memory.closest_m == 1.90
    assert memory.start(5.0).tolist() == seek and memory.closest_m == 5.0
    with pytest.raises(ValueError, match="at least one control step"):
        StallMemory(0, 0.05)


def test_the_rules_are_split_by_the_two_modes_last():
    labels = rule_labels(3, 3, stall=True)
    assert len(labels) == 48 and labels[:3] == ["TTT/L/S", "TTT/L/F", "TTT/A/S"]
    assert rule_labels(3, stall=True)[:2] == ["TTT/S", "TTT/F"]
    settings = PerceptionSettings(bearing_sets=3, stall_window_s=4.0)
    assert settings.num_rules == 48 and settings.rule_labels == labels
    with pytest.raises(ValueError, match="stall_window_s and stall_margin_m must be >= 0"):
        PerceptionSettings(stall_window_s=-1)


def test_the_strengths_are_split_by_the_mode_of_the_target_distance():
    settings = PerceptionSettings(bearing_sets=3, stall_window_s=0.2)  # 2 steps of 0.1 s
    perception = AgentPerception(settings)
    assert perception.stall.window_steps == 2
    frame = np.zeros((256, 256, 3), dtype=np.uint8)
    info = {"yaw": 0.0, "target_bearing": 0.0, "target_distance": 3.0}
    perception.start({"image": frame}, info)
    flow = perception.seen.strengths
    expected = np.outer(np.outer(flow, [0, 1, 0]).ravel(), [1, 0]).ravel()
    assert perception.num_rules == 48 and np.allclose(perception.strengths, expected)
    for _ in range(2):
        perception.stall.update(3.0)
    assert perception.stall.following
    assert perception._strengths({}, info, np.array([0.0, 1.0]))[1::2].sum() == pytest.approx(1)


def test_without_a_stall_window_the_config_is_what_it_was_before_it():
    document = preset_config("paper").to_dict()
    assert "stall_window_s" not in document["perception"]
    assert "stall_margin_m" not in document["perception"]
    config = TrainConfig(perception=PerceptionSettings(stall_window_s=5.0))
    assert config.to_dict()["perception"]["stall_window_s"] == 5.0
    assert TrainConfig.from_dict(config.to_dict()) == config


def test_a_run_with_the_mode_learns_a_table_of_48_named_rules(tmp_path):
    out = tmp_path / "run"
    assert main(["train", "--scenario", "curve", "--seed", "2", "--attempts", "2",
                 "--time-limit", "3", "--quiet", "--perception.bearing-sets", "3",
                 "--perception.stall-window-s", "0.5", "--out", str(out)]) == 0
    document = json.loads((out / "qtable.json").read_text())
    assert document["rules"] == rule_labels(3, 3, stall=True)
    assert main(["evaluate", str(out), "--episodes", "1", "--out", str(tmp_path / "eval")]) == 0
