r"""The presets of a FQL run, as :class:`~evofql.learners.fql.config.TrainConfig` values.

- ``paper``: Table II as written (d_max may be 999; the progress term α(pdt − dt)/dt), with
  our defaults only where the paper is silent (docs/design.md, "What the paper leaves open");
- ``tuned``: the changes that were measured to make the method learn, each also a setting of
  its own: R1's d_max capped at the sonar range (1 m) and R1's progress term × 500;
- ``evofql``: our navigator, ``paper`` with the ingredients of
  :data:`~evofql.learners.fql.ingredients.EVOFQL_INGREDIENTS`;
- ``paper-classic``: ``paper`` with the paper's own perception as well: single-scale
  Horn–Schunck on the full 256² frame, α = 1, 100 iterations (Section III-A;
  ``perception.flow_method = "classic"``), where ``paper`` runs our default flow.
"""

from __future__ import annotations

import dataclasses
from typing import Any

from evofql.environment.rewards import R1Settings
from evofql.learners.fql.config import PRESETS, TrainConfig
from evofql.learners.fql.ingredients import EVOFQL_INGREDIENTS, with_ingredients
from evofql.perception.pipeline import PerceptionSettings

PAPER_FLOW_METHOD = "classic"
"""The flow the paper ran (Section III-A): single-scale Horn–Schunck on the full 256² frame
(:attr:`evofql.perception.pipeline.PerceptionSettings.flow_method`)."""


def preset_config(preset: str, **overrides: Any) -> TrainConfig:
    """The :class:`TrainConfig` of ``preset`` with ``overrides`` (top-level fields, which
    replace the preset's own values of those fields)."""
    if preset not in PRESETS:
        raise ValueError(f"preset must be one of {', '.join(PRESETS)}, got {preset!r}")
    if preset == "tuned":
        base = TrainConfig(preset="tuned", r1=R1Settings.tuned())
    elif preset == "paper-classic":
        base = TrainConfig(preset="paper-classic", r1=R1Settings.paper(),
                           perception=PerceptionSettings(flow_method=PAPER_FLOW_METHOD))
    else:
        base = TrainConfig(preset="paper", r1=R1Settings.paper())
    if preset == "evofql":
        base = dataclasses.replace(with_ingredients(base, EVOFQL_INGREDIENTS), preset="evofql")
    return dataclasses.replace(base, **overrides)
