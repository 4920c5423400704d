"""The sonar groups' near / far sets that split the controller's rules
(``PerceptionSettings.sonar_sets``), off by default (the paper's state)."""

import json

import numpy as np
import pytest

from evofql.cli import main
from evofql.environment.perceiving import AgentPerception
from evofql.learners.fql.config import TrainConfig
from evofql.learners.fql.presets import preset_config
from evofql.perception.fuzzy import rule_labels
from evofql.perception.pipeline import PerceptionSettings
from evofql.perception.sonar_sets import near_memberships, pattern_labels, pattern_strengths
from evofql.world.robot import NO_DETECTION, NUM_SONARS


def sonars(**readings: float) -> np.ndarray:
    """Every sonar reading nothing but those given by index, e.g. ``s3=0.5``."""
    ranges = np.full(NUM_SONARS, NO_DETECTION)
    for name, value in readings.items():
        ranges[int(name[1:])] = value
    return ranges


def test_a_group_reads_its_nearest_sonar_between_near_and_far():
    # Left: sonar 1 at 0.55 m, halfway from 0.3 to 0.8; ahead: sonar 4 at 0.2 (fully near)
    # although sonar 3 reads 0.9; right: sonar 8 (rear ring) is no member, so nothing.
    near = near_memberships(sonars(s1=0.55, s3=0.9, s4=0.2, s8=0.1), 0.3, 0.8)
    assert near.tolist() == pytest.approx([0.5, 1.0, 0.0])
    assert near_memberships(sonars(s7=0.8, s0=0.3), 0.3, 0.8).tolist() == [1.0, 0.0, 0.0]
    with pytest.raises(ValueError, match="near_m < far_m"):
        near_memberships(sonars(), 0.5, 0.5)


def test_the_patterns_are_the_products_of_the_groups_sets_in_table_i_order():
    assert pattern_labels() == ["FFF", "FFN", "FNF", "FNN", "NFF", "NFN", "NNF", "NNN"]
    strengths = pattern_strengths(sonars(s1=0.55, s4=0.2), 0.3, 0.8)
    # left 0.5 near, ahead 1 near, right 0 near: only F N F and N N F fire, half each.
    assert strengths.tolist() == pytest.approx([0, 0, 0.5, 0, 0, 0, 0.5, 0])
    rng = np.random.default_rng(0)
    for _ in range(20):
        assert pattern_strengths(rng.uniform(0, 1.2, NUM_SONARS), 0.3, 0.8).sum() == \
            pytest.approx(1)


def test_each_flow_rule_is_split_by_the_patterns_before_the_bearing():
    labels = rule_labels(3, 3, stall=True, sonar=True)
    assert len(labels) == 384 and labels[:4] == ["TTT/FFF/L/S", "TTT/FFF/L/F",
                                                "TTT/FFF/A/S", "TTT/FFF/A/F"]
    assert rule_labels(3, sonar=True)[7:9] == ["TTT/NNN", "TTD/FFF"]
    settings = PerceptionSettings(sonar_sets=3, bearing_sets=3, stall_window_s=5.0)
    assert settings.num_rules == 384 and settings.rule_labels == labels
    with pytest.raises(ValueError, match="sonar_sets must be 0 or 3"):
        PerceptionSettings(sonar_sets=2)
    with pytest.raises(ValueError, match="sonar_near_m and sonar_far_m"):
        PerceptionSettings(sonar_sets=3, sonar_near_m=0.9)


def test_the_strengths_are_the_flows_times_the_sonars_times_the_bearings():
    perception = AgentPerception(PerceptionSettings(sonar_sets=3, bearing_sets=3))
    frame = np.zeros((256, 256, 3), dtype=np.uint8)
    ranges = sonars(s6=0.3)  # right fully near
    perception.start({"image": frame, "sonar": ranges},
                     {"yaw": 0.0, "target_bearing": np.radians(90.0), "target_distance": 3.0})
    flow = perception.seen.strengths
    expected = np.outer(np.outer(flow, np.eye(8)[1]).ravel(), [1, 0, 0]).ravel()
    assert perception.num_rules == 192 and np.allclose(perception.strengths, expected)
    assert perception.strengths.sum() == pytest.approx(1)


def test_without_sonar_sets_the_config_is_what_it_was_before_them():
    document = preset_config("evofql").to_dict()
    assert not {"sonar_sets", "sonar_near_m", "sonar_far_m"} & set(document["perception"])
    config = TrainConfig(perception=PerceptionSettings(sonar_sets=3, sonar_far_m=0.9))
    assert config.to_dict()["perception"]["sonar_far_m"] == 0.9
    assert TrainConfig.from_dict(config.to_dict()) == config


def test_a_run_with_sonar_sets_learns_a_table_of_named_rules(tmp_path):
    out = tmp_path / "run"
    assert main(["train", "--scenario", "curve", "--seed", "2", "--attempts", "2",
                 "--time-limit", "3", "--quiet", "--perception.sonar-sets", "3",
                 "--perception.bearing-sets", "3", "--out", str(out)]) == 0
    document = json.loads((out / "qtable.json").read_text())
    assert document["rules"] == rule_labels(3, 3, sonar=True)
    assert np.abs(np.array(document["q"])).sum() > 0
    assert main(["evaluate", str(out), "--episodes", "1", "--out", str(tmp_path / "eval")]) == 0
