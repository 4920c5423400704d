"""Perception: Horn–Schunck optical flow (eq. (1)), region densities (eq. (3)), memberships
and rule firing strengths (Fig. 3, Table I), and the pipeline that chains them."""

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
