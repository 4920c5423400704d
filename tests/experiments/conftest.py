"""A tiny reproduction shared by the experiment tests: preset tuned, scenarios 1 and 2,
one seed, one attempt of at most 3 s per run (8 Table III/IV runs and 2 Table V runs)."""

from __future__ import annotations

import pytest

from evofql.experiments.jobs import PlanSettings
from evofql.experiments.reproduction import reproduce

TINY = PlanSettings(presets=("tuned",), scenarios=("curve", "s-curve"), num_seeds=1,
                    num_attempts=1,
                    num_transfer_attempts=1, time_limit_s=3.0)


@pytest.fixture(scope="session")
def tiny_settings():
    return TINY


@pytest.fixture(scope="session")
def tiny_reproduction(tmp_path_factory):
    out = tmp_path_factory.mktemp("reproduction")
    return out, reproduce(TINY, out, workers=2)
