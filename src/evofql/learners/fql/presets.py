r"""The three presets of a FQL run, as :class:`~evofql.learners.fql.config.TrainConfig` values.

- ``paper``: Table II as written (d_max may be 999; the progress term α(pdt − dt)/dt), with
  our defaults only where the paper is silent (docs/design.md, "What the paper leaves open");
- ``tuned``: the changes that were measured to make the method learn, each also a setting of
  its own: R1's d_max capped at the sonar range (1 m) and R1's progress term × 500;
- ``evofql``: our navigator, ``paper`` with the ingredients of
  :data:`~evofql.learners.fql.ingredients.EVOFQL_INGREDIENTS`.
"""

from __future__ import annotations

import dataclasses
from typing import Any

from evofql.environment.rewards import R1Settings
from evofql.learners.fql.config import PRESETS, TrainConfig
from evofql.learners.fql.ingredients import EVOFQL_INGREDIENTS, with_ingredients


def preset_config(preset: str, **overrides: Any) -> TrainConfig:
    """The :class:`TrainConfig` of ``preset`` with ``overrides`` (top-level fields, which
    replace the preset's own values of those fields)."""
    if preset not in PRESETS:
        raise ValueError(f"preset must be one of {', '.join(PRESETS)}, got {preset!r}")
    if preset == "tuned":
        base = TrainConfig(preset="tuned", r1=R1Settings.tuned())
    else:
        base = TrainConfig(preset="paper", r1=R1Settings.paper())
    if preset == "evofql":
        base = dataclasses.replace(with_ingredients(base, EVOFQL_INGREDIENTS), preset="evofql")
    return dataclasses.replace(base, **overrides)
