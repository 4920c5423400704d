"""Perception: Horn–Schunck optical flow (eq. (1)), region densities (eq. (3)), memberships
and rule firing strengths (Fig. 3, Table I), the pipeline that chains them, and the true
image motion they are checked against.

- :mod:`~evofql.perception.accuracy`: How well a flow estimate measures what the camera sees:
  scores against the ground truth;
- :mod:`~evofql.perception.egomotion`: The image motion the robot causes by turning, predicted
  from its own wheels;
- :mod:`~evofql.perception.fuzzy`: Fuzzification of the region densities and the firing
  strengths of the rules (Section III.A, Fig. 3, Table I; FQL after Jouffe 1998);
- :mod:`~evofql.perception.groundtruth`: The true image motion between two camera frames, from
  the depth buffer and camera poses;
- :mod:`~evofql.perception.horn_schunck`: Horn–Schunck optical flow (Section II.B, eq. (1)),
  compiled with numba;
- :mod:`~evofql.perception.pipeline`: The perception of the controller (Section III.A, Fig. 2):
  camera frame → gray → optical flow (eq. (1)) → region densities (eq. (3)) → memberships (Fig.
  3) → normalised firing strengths φ of the Table I rules;
- :mod:`~evofql.perception.regions`: Flow densities of the image regions (Section III.A, eq.
  (3));
- :mod:`~evofql.perception.scripted_drive`: A fixed, deterministic drive through a scenario,
  with the true image motion of each step.
"""
from evofql.perception.fuzzy import (
    firing_strengths,
    memberships,
    rule_digits,
    rule_labels,
    thin_membership,
)
from evofql.perception.horn_schunck import downsample, horn_schunck, to_gray
from evofql.perception.pipeline import (
    FlowPerception,
    PerceptionOutput,
    PerceptionSettings,
    estimate_flow,
    num_rules,
)
from evofql.perception.regions import region_densities, region_means, strip_bounds

__all__ = [
    "FlowPerception",
    "PerceptionOutput",
    "PerceptionSettings",
    "downsample",
    "estimate_flow",
    "firing_strengths",
    "horn_schunck",
    "memberships",
    "num_rules",
    "region_densities",
    "region_means",
    "rule_digits",
    "rule_labels",
    "strip_bounds",
    "thin_membership",
    "to_gray",
]
