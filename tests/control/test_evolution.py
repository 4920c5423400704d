"""The evolutionary correction (Section III.B, eq. (7)): breed, the archive, the trigger."""

import json

import numpy as np
import pytest

from evofql.control.evolution import (
    Archive,
    BreedEvent,
    EvolutionaryCorrection,
    EvolutionSettings,
    breed,
)


def _parents(seed=0, shape=(8, 4)):
    rng = np.random.default_rng(seed)
    return [rng.uniform(0.5, 2.0, size=shape) for _ in range(3)]


def test_breed_keeps_the_shape():
    child = breed(_parents(), np.random.default_rng(1))
    assert child.shape == (8, 4)
    assert breed(_parents(shape=(2, 3)), np.random.default_rng(1)).shape == (2, 3)


def test_breed_without_mutation_is_the_mean():
    # (Q1 + Q2 + Q3)/3 with R_rand ≡ 1: ([1, 2] + [3, 4] + [5, 12])/3 = [3, 6]
    parents = [np.array([[1.0, 2.0]]), np.array([[3.0, 4.0]]), np.array([[5.0, 12.0]])]
    child = breed(parents, np.random.default_rng(0), low=1.0, high=1.0)
    np.testing.assert_array_equal(child, [[3.0, 6.0]])


def test_breed_factors_lie_in_range():
    parents = _parents()
    mean = np.mean(parents, axis=0)
    rng = np.random.default_rng(2)
    factors = np.array([breed(parents, rng) / mean for _ in range(500)])
    assert factors.min() >= 0.95 - 1e-12
    assert factors.max() <= 1.05 + 1e-12
    # they fill the range, not a corner of it
    assert factors.min() < 0.951 and factors.max() > 1.049


def test_breed_mean_over_many_draws_is_the_parents_mean():
    parents = _parents()
    mean = np.mean(parents, axis=0)
    rng = np.random.default_rng(3)
    children = np.array([breed(parents, rng) for _ in range(4000)])
    # factor sd = 0.1/√12 ≈ 0.029; over 4000 draws the mean factor's sd ≈ 0.00046
    np.testing.assert_allclose(children.mean(axis=0), mean, rtol=0.0025)


def test_breed_does_not_mutate_parents_and_is_seeded():
    parents = _parents()
    copies = [p.copy() for p in parents]
    first = breed(parents, np.random.default_rng(4))
    np.testing.assert_array_equal(first, breed(parents, np.random.default_rng(4)))
    for parent, copy in zip(parents, copies, strict=True):
        np.testing.assert_array_equal(parent, copy)
    with pytest.raises(ValueError, match="parent"):
        breed([], np.random.default_rng(0))


def test_archive_best_smallest_score_first_ties_to_earlier_attempt():
    archive = Archive()
    for attempt, score in enumerate([5.0, 2.0, 3.0, 2.0, 1.0]):
        archive.add(attempt, score, np.full((2, 2), float(attempt)))
    best = archive.best(3)
    assert [e.attempt for e in best] == [4, 1, 3]
    assert [e.score for e in best] == [1.0, 2.0, 2.0]
    np.testing.assert_array_equal(best[0].q, np.full((2, 2), 4.0))
    assert len(archive.best(10)) == len(archive) == 5
    with pytest.raises(ValueError, match="NaN"):
        archive.add(5, float("nan"), np.zeros((2, 2)))


def test_archive_keeps_copies():
    archive = Archive()
    q = np.zeros((2, 2))
    archive.add(0, 1.0, q)
    q[0, 0] = 7.0
    archive.best(1)[0].q[0, 1] = 7.0
    np.testing.assert_array_equal(archive.best(1)[0].q, np.zeros((2, 2)))


def _q(attempt):
    return np.full((8, 4), float(attempt + 1))


def test_trigger_after_patience_attempts_without_a_new_best():
    correction = EvolutionaryCorrection(EvolutionSettings(), np.random.default_rng(5))
    # attempt: score → counter of attempts without a new best
    #   0: 5.0 → 0 (first), 1: 4.0 → 0 (new best), 2: 4.5 → 1,
    #   3: 4.0 → 2 (a tie is no better), 4: 6.0 → 3 = patience → breed, counter 0
    #   5: 7.0 → 1, 6: 3.0 → 0 (new best), 7: 3.5 → 1, 8: 3.2 → 2, 9: 9.0 → 3 → breed
    scores = [5.0, 4.0, 4.5, 4.0, 6.0, 7.0, 3.0, 3.5, 3.2, 9.0]
    counters = [0, 0, 1, 2, 0, 1, 0, 1, 2, 0]
    events = {}
    for attempt, (score, counter) in enumerate(zip(scores, counters, strict=True)):
        q_next, event = correction.end_attempt(attempt, _q(attempt), score)
        assert correction.attempts_without_improvement == counter
        if event is None:
            np.testing.assert_array_equal(q_next, _q(attempt))
        else:
            events[attempt] = (event, q_next)
    assert sorted(events) == [4, 9]
    event, child = events[4]
    # the 3 best after attempt 4: attempt 1 (4.0), attempt 3 (4.0, later), attempt 2 (4.5)
    assert event == BreedEvent(attempt=4, parent_attempts=(1, 3, 2), parent_scores=(4.0, 4.0, 4.5))
    # tables are constant 2, 4 and 3: the child is their mean 3 times factors in [0.95, 1.05]
    assert np.all((child >= 3 * 0.95) & (child <= 3 * 1.05))
    assert events[9][0].parent_attempts == (6, 8, 7)
    assert correction.events == [events[4][0], events[9][0]]
    assert correction.best_score == 3.0


# Closest approaches of a run that reaches the target (success radius 0.3 m) at attempt 2:
# later successes (0.30, 0.29) cannot beat its 0.28, then two failures.
SUCCESS_RUN = [(1.20, False), (0.28, True), (0.30, True), (0.29, True), (0.90, False),
               (0.80, False)]


def _counters(settings):
    correction = EvolutionaryCorrection(settings, np.random.default_rng(9))
    counters, bred = [], []
    for attempt, (score, succeeded) in enumerate(SUCCESS_RUN, start=1):
        _, event = correction.end_attempt(attempt, _q(attempt), score, succeeded=succeeded)
        counters.append(correction.attempts_without_improvement)
        bred += [attempt] if event else []
    return counters, bred


def test_without_the_success_rule_breeding_replaces_a_table_that_just_succeeded():
    # 1: first → 0, 2: new best → 0, 3: 0.30 ≥ 0.28 → 1, 4: → 2, 5: → 3 = patience → breed, 0;
    # 6: → 1. The child replaced the table of attempt 5 right after three successes
    counters, bred = _counters(EvolutionSettings(patience=3))
    assert counters == [0, 0, 1, 2, 0, 1]
    assert bred == [5]
    # with patience 2, the table of attempt 4, which had just succeeded, is replaced
    counters, bred = _counters(EvolutionSettings(patience=2))
    assert counters == [0, 0, 1, 0, 1, 0]
    assert bred == [4, 6]


def test_a_success_counts_as_no_decrease_with_success_resets_patience():
    # 3 and 4 succeed: counter back to 0 each time; 5: 1, 6: 2 = patience → breed
    counters, bred = _counters(EvolutionSettings(patience=2, success_resets_patience=True))
    assert counters == [0, 0, 0, 0, 1, 0]
    assert bred == [6]
    counters, bred = _counters(EvolutionSettings(patience=3, success_resets_patience=True))
    assert counters == [0, 0, 0, 0, 1, 2]
    assert bred == []


def test_the_success_rule_survives_a_checkpoint():
    settings = EvolutionSettings(patience=2, success_resets_patience=True)
    correction = EvolutionaryCorrection(settings, np.random.default_rng(10))
    correction.end_attempt(1, _q(1), 1.0)
    state = json.loads(json.dumps(correction.state_dict()))
    restored = EvolutionaryCorrection.from_state(state, rng=np.random.default_rng(10))
    assert restored.settings.success_resets_patience is True
    restored.end_attempt(2, _q(2), 1.5, succeeded=True)
    assert restored.attempts_without_improvement == 0


def test_trigger_waits_for_enough_archived_tables():
    settings = EvolutionSettings(patience=1, parents=3)
    correction = EvolutionaryCorrection(settings, np.random.default_rng(6))
    assert correction.end_attempt(0, _q(0), 1.0)[1] is None  # first attempt: new best
    assert correction.end_attempt(1, _q(1), 2.0)[1] is None  # counter 1, only 2 tables
    event = correction.end_attempt(2, _q(2), 3.0)[1]  # counter 2, 3 tables → breed
    assert event is not None and event.parent_attempts == (0, 1, 2)


def test_disabled_never_breeds_but_archives():
    correction = EvolutionaryCorrection(
        EvolutionSettings(enabled=False, patience=1), np.random.default_rng(7)
    )
    for attempt in range(10):
        q_next, event = correction.end_attempt(attempt, _q(attempt), 10.0 + attempt)
        assert event is None
        np.testing.assert_array_equal(q_next, _q(attempt))
    assert len(correction.archive) == 3 and correction.events == []  # the 3 best, parents
    assert [e.attempt for e in correction.archive.best(3)] == [0, 1, 2]


def test_an_archive_of_the_parents_best_breeds_what_an_unbounded_one_would():
    """Bounded to ``parents`` entries, the archive gives the same best parents at every
    attempt as one that keeps every table, so the run is the same; it stays that size."""
    rng = np.random.default_rng(11)
    bounded, unbounded = Archive(capacity=3), Archive()
    for attempt in range(1, 201):
        score = float(rng.choice([0.5, 1.0, 1.5, rng.uniform(0, 3)]))  # ties included
        q = rng.normal(size=(2, 2))
        bounded.add(attempt, score, q)
        unbounded.add(attempt, score, q)
        got, want = bounded.best(3), unbounded.best(3)
        assert [(e.attempt, e.score) for e in got] == [(e.attempt, e.score) for e in want]
        assert all(np.array_equal(g.q, w.q) for g, w in zip(got, want, strict=True))
    assert len(bounded) == 3 and len(bounded.state_dict()["q_tables"]) == 3
    with pytest.raises(ValueError, match="keeps the 3 best"):
        bounded.best(4)
    restored = Archive.from_state(unbounded.state_dict(), capacity=3)  # an older checkpoint
    assert [e.attempt for e in restored.best(3)] == [e.attempt for e in unbounded.best(3)]


def test_end_attempt_does_not_mutate_or_alias_q():
    correction = EvolutionaryCorrection(EvolutionSettings(), np.random.default_rng(8))
    q = _q(0)
    q_next, _ = correction.end_attempt(0, q, 1.0)
    q_next[0, 0] = -1.0
    np.testing.assert_array_equal(q, _q(0))
    np.testing.assert_array_equal(correction.archive.best(1)[0].q, _q(0))


def test_settings_validation():
    with pytest.raises(ValueError, match="parents"):
        EvolutionSettings(parents=0)
    with pytest.raises(ValueError, match="low"):
        EvolutionSettings(low=1.1, high=1.0)


def _drive(correction, scores, start):
    out = []
    for offset, score in enumerate(scores):
        q_next, event = correction.end_attempt(start + offset, _q(start + offset), score)
        out.append((q_next.tolist(), None if event is None else event.to_dict()))
    return out


def test_state_round_trip_resumes_bit_for_bit():
    scores = np.random.default_rng(9).uniform(1.0, 5.0, size=40).tolist()
    correction = EvolutionaryCorrection(EvolutionSettings(), np.random.default_rng(10))
    _drive(correction, scores[:20], 0)
    state = json.loads(json.dumps(correction.state_dict()))
    rng = np.random.default_rng()
    rng.bit_generator.state = correction.rng.bit_generator.state
    resumed = EvolutionaryCorrection.from_state(state, rng=rng)
    assert resumed.settings == correction.settings
    assert resumed.events == correction.events
    assert _drive(correction, scores[20:], 20) == _drive(resumed, scores[20:], 20)
    assert resumed.state_dict() == correction.state_dict()
    assert len(correction.events) > 0
