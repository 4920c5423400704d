"""The goal in the state: fuzzy sets over the target's bearing that split Table I's rules
(``PerceptionSettings.bearing_sets``), off by default (the paper's state)."""

import json

import numpy as np
import pytest

from evofql.cli import main
from evofql.environment.perceiving import AgentPerception
from evofql.learners.fql.config import TrainConfig
from evofql.learners.fql.presets import preset_config
from evofql.perception.fuzzy import bearing_memberships, rule_labels
from evofql.perception.pipeline import PerceptionSettings
from evofql.training.files import load_qtable


def test_the_bearing_sets_are_a_partition_of_unity_held_at_the_ends():
    span = np.radians(90)
    for bearing in np.linspace(-np.pi, np.pi, 73):
        for sets in (3, 5):
            mu = bearing_memberships(bearing, sets, span)
            assert mu.shape == (sets,) and np.isclose(mu.sum(), 1.0) and (mu >= 0).all()
    assert bearing_memberships(span, 3, span).tolist() == [1.0, 0.0, 0.0]  # left
    assert bearing_memberships(0.0, 3, span).tolist() == [0.0, 1.0, 0.0]  # ahead
    assert bearing_memberships(-2.5, 3, span).tolist() == [0.0, 0.0, 1.0]  # right, beyond
    assert np.allclose(bearing_memberships(np.radians(45), 3, span), [0.5, 0.5, 0.0])
    assert np.allclose(bearing_memberships(np.radians(45), 5, span), [0, 1, 0, 0, 0])
    with pytest.raises(ValueError, match="bearing sets must be one of 3, 5"):
        bearing_memberships(0.0, 4, span)


def test_the_rules_are_table_one_s_split_by_the_sets():
    labels = rule_labels(3, 3)
    assert len(labels) == 24 and labels[:4] == ["TTT/L", "TTT/A", "TTT/R", "TTD/L"]
    assert rule_labels(3) == rule_labels(3, 0) == PerceptionSettings().rule_labels
    settings = PerceptionSettings(bearing_sets=3)
    assert settings.num_rules == 24 and settings.num_flow_rules == 8
    with pytest.raises(ValueError, match="bearing_sets must be 0 or one of 3, 5"):
        PerceptionSettings(bearing_sets=2)
    with pytest.raises(ValueError, match="bearing_span_deg must be in"):
        PerceptionSettings(bearing_sets=3, bearing_span_deg=0)


def test_the_strengths_are_the_flow_rules_times_the_bearing_memberships():
    perception = AgentPerception(PerceptionSettings(bearing_sets=3))
    frame = np.zeros((256, 256, 3), dtype=np.uint8)
    perception.start({"image": frame}, {"yaw": 0.0, "target_bearing": np.radians(45)})
    flow = perception.seen.strengths
    assert perception.num_rules == 24 and np.isclose(perception.strengths.sum(), 1.0)
    assert np.allclose(perception.strengths.reshape(8, 3), np.outer(flow, [0.5, 0.5, 0.0]))
    plain = AgentPerception()
    plain.start({"image": frame}, {"yaw": 0.0, "target_bearing": 1.0})
    assert plain.strengths is plain.seen.strengths and plain.num_rules == 8


def test_without_bearing_sets_the_config_is_what_it_was_before_them():
    document = preset_config("paper").to_dict()
    assert "bearing_sets" not in document["perception"]
    assert TrainConfig.from_dict(document) == preset_config("paper")
    config = TrainConfig(perception=PerceptionSettings(bearing_sets=3))
    assert config.to_dict()["perception"]["bearing_sets"] == 3
    assert TrainConfig.from_dict(config.to_dict()) == config


def test_a_run_with_the_bearing_sets_learns_a_table_of_24_named_rules(tmp_path):
    out = tmp_path / "run"
    assert main(["train", "--scenario", "curve", "--seed", "2", "--attempts", "2",
                 "--time-limit", "2", "--quiet", "--perception.bearing-sets", "3",
                 "--out", str(out)]) == 0
    document = json.loads((out / "qtable.json").read_text())
    assert document["rules"] == rule_labels(3, 3)
    q = load_qtable(out / "qtable.json", num_rules=24, num_actions=4)
    assert np.any(q != 0)
    assert json.loads((out / "config.json").read_text())["perception"]["bearing_sets"] == 3
    # The frozen table, evaluated greedily, perceives with the same 24 rules.
    assert main(["evaluate", str(out), "--episodes", "1", "--out", str(tmp_path / "eval")]) == 0
    assert json.loads((tmp_path / "eval" / "evaluation.json").read_text())["num_episodes"] == 1

