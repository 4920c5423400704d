"""The sonar safety routine: Section V's central one, and its ring of side and rear sonars
(``safety_ring_m``), each reflex worked out by hand."""

import numpy as np
import pytest

from evofql.learners.fql.config import TrainConfig
from evofql.learners.fql.presets import preset_config
from evofql.learners.fql.safety import A1_FORWARD, A2_LEFT, A3_RIGHT, A4_ESCAPE, safety_action
from evofql.world.robot import NO_DETECTION


def _sonar(**readings: float) -> np.ndarray:
    """All 16 sonars clear but those given as s<index>=metres."""
    sonar = np.full(16, NO_DETECTION)
    for name, value in readings.items():
        sonar[int(name[1:])] = value
    return sonar


def test_the_central_routine_alone_is_section_five_s():
    assert safety_action(_sonar(s3=0.2), 0.3) == A4_ESCAPE
    assert safety_action(_sonar(s3=0.35), 0.3) is None
    assert safety_action(_sonar(s0=0.01, s11=0.01), 0.3) is None  # it sees no side or rear
    assert safety_action(_sonar(s3=0.01), None, 0.15) is None  # the routine off


def test_the_ring_turns_away_from_a_side_and_drives_away_from_the_rear():
    ring = dict(safety_distance_m=0.3, ring_m=0.15)
    assert safety_action(_sonar(s0=0.10), **ring) == A3_RIGHT  # a wall on the left
    assert safety_action(_sonar(s7=0.10), **ring) == A2_LEFT  # on the right
    assert safety_action(_sonar(s1=0.12, s6=0.08), **ring) == A2_LEFT  # the right nearer
    assert safety_action(_sonar(s11=0.05), **ring) == A1_FORWARD  # behind
    assert safety_action(_sonar(s0=0.2, s11=0.2), **ring) is None  # nothing near
    # The front blocked: a4, unless a4 would back into a wall; then the arc to the free side.
    assert safety_action(_sonar(s4=0.2), **ring) == A4_ESCAPE
    assert safety_action(_sonar(s4=0.2, s12=0.1, s0=0.5), **ring) == A3_RIGHT
    assert safety_action(_sonar(s4=0.2, s12=0.1, s7=0.5), **ring) == A2_LEFT


def test_without_a_ring_the_config_is_what_it_was_before_it():
    assert "safety_ring_m" not in preset_config("evofql").to_dict()
    config = TrainConfig(safety_distance_m=0.3, safety_ring_m=0.15)
    assert config.to_dict()["safety_ring_m"] == 0.15
    assert TrainConfig.from_dict(config.to_dict()) == config
    with pytest.raises(ValueError, match="set safety_distance_m too"):
        TrainConfig(safety_ring_m=0.15)
