"""A replay's frame names the rule the controller acts on: for a navigator, the flow's rule
of Table I split by its sonar pattern, bearing set and seek / follow mode, not Table I's
alone."""

import dataclasses
import json
from pathlib import Path

import numpy as np

from evofql.learners.fql.config import TrainConfig
from evofql.perception.pipeline import PerceptionOutput
from evofql.visualisation.attempt_frame import FrameState, FrameView
from evofql.world.robot import NO_DETECTION, Pose
from evofql.world.scenario import load_scenario

NAVIGATOR = (Path(__file__).resolve().parents[2] / "results" / "navigator-round-2" / "runs"
             / "layouts" / "full" / "seed-11" / "config.json")


def _state(perception, strengths: np.ndarray) -> FrameState:
    grid = 256 // perception.flow_grid_factor
    flow_rules = np.zeros(2 ** perception.num_regions)
    flow_rules[0] = 1.0
    seen = PerceptionOutput(flow=np.zeros((2, grid, grid), dtype=np.float32),
                            densities=np.zeros(perception.num_regions), strengths=flow_rules)
    return FrameState(attempt=1, step=3, sim_time_s=0.3,
                      image=np.zeros((256, 256, 3), dtype=np.uint8), seen=seen,
                      strengths=strengths, sonar=np.full(16, NO_DETECTION),
                      pose=Pose(0.0, 0.0, 0.0), path_xy=np.zeros((1, 2)),
                      target_distance_m=2.0, action=0, safety=False, caption="")


def test_the_frame_names_the_controller_s_dominant_rule():
    document = json.loads(NAVIGATOR.read_text())
    document.pop("provenance")
    perception = TrainConfig.from_dict(document).perception
    labels = perception.rule_labels
    assert len(labels) == perception.num_rules > 2 ** perception.num_regions
    dominant = len(labels) - 2  # beyond Table I's rules: sonar pattern, bearing and mode
    strengths = np.full(len(labels), 0.1 / (len(labels) - 1))
    strengths[dominant] = 0.9
    view = FrameView(load_scenario("curve"), perception, 0.14)
    frame = view.draw(_state(perception, strengths))
    assert frame.dtype == np.uint8 and frame.ndim == 3
    text = view._text.get_text()  # the panel of the step: its rule, action, distance
    assert f"{dominant + 1} {labels[dominant]}  φ = 0.90" in text
    assert labels[dominant].count("/") == 3  # e.g. DDD/NNF/R/S
    assert "(flow/sonars/bearing/mode)" in text

    paper = dataclasses.replace(perception, bearing_sets=0, sonar_sets=0, stall_window_s=0.0)
    view = FrameView(load_scenario("curve"), paper, 0.14)
    view.draw(_state(paper, np.eye(8)[5]))
    assert "6 DTD  φ = 1.00" in view._text.get_text()  # Table I's rules, as before
    assert "(flow" not in view._text.get_text()
