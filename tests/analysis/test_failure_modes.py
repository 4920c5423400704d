import numpy as np

from evofql.analysis.failure_modes import OVERSHOOT, SIDE_SCRAPE, classify_collision


def _steps(yaws, d_min_last, densities_first, densities_last):
    rows = [{"x": "0", "y": "0", "yaw": str(y), "d_min_central_m": "0.5",
             "densities": densities_first} for y in yaws]
    rows[-1]["d_min_central_m"] = str(d_min_last)
    rows[-1]["densities"] = densities_last
    return rows


def test_contact_unseen_by_central_sonars_is_a_side_scrape():
    kind, detail = classify_collision(_steps([0.0] * 10, 999, "1 0.5 0.2", "1 0.5 0.2"), 0.14)
    assert kind == SIDE_SCRAPE and "nothing" in detail


def test_sharp_turn_away_from_a_dense_side_then_face_on_is_an_overshoot():
    yaws = np.linspace(0, np.radians(80), 30)
    kind, _ = classify_collision(_steps(yaws, 0.12, "1 0.4 0.3", "0.9 0.3 1"), 0.14)
    assert kind == OVERSHOOT


def test_face_on_without_a_turn_is_neither():
    assert classify_collision(_steps([0.1] * 30, 0.12, "1 0.4 0.3", "0.9 0.3 1"), 0.14) is None
    # A turn, but the centre was the densest region at its start: not an overshoot.
    yaws = np.linspace(0, np.radians(80), 30)
    assert classify_collision(_steps(yaws, 0.12, "0.4 1 0.3", "0.9 0.3 1"), 0.14) is None


def test_the_run_s_own_collision_distance_decides_what_the_sonars_saw():
    steps = _steps([0.0] * 10, 0.2, "1 0.5 0.2", "1 0.5 0.2")
    assert classify_collision(steps, 0.14)[0] == SIDE_SCRAPE  # 0.2 m > d_l: unseen
    assert classify_collision(steps, 0.25) is None  # seen at d_l = 0.25, and no turn
