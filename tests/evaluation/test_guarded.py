"""A baseline behind the navigator's safety routine: the reflex wins where it acts, the
baseline sees every step, and the benchmark labels and drives it as a subject of its own."""

import json

import numpy as np
import pytest

from evofql.cli import main
from evofql.evaluation.guarded import GuardedPolicy
from evofql.experiments.benchmark_plan import BenchmarkPlan, Subject, baseline_subject
from evofql.experiments.benchmark_run import cell_policy
from evofql.learners.fql.safety import A2_LEFT, A3_RIGHT, A4_ESCAPE


class Recording:
    """A baseline that always chooses a1 and counts what it is shown."""

    def __init__(self):
        self.acted = self.observed = self.resets = 0

    def reset(self, observation, info):
        self.resets += 1

    def act(self, observation, info):
        self.acted += 1
        return 0

    def observe(self, transition):
        self.observed += 1

    def step_details(self):
        return {"mode": "test"}


def _sonar(**readings):
    sonar = np.full(16, 999.0)
    for index, value in readings.items():
        sonar[int(index[1:])] = value
    return {"sonar": sonar}


def test_the_reflex_replaces_the_baselines_action_where_it_acts():
    inner = Recording()
    guarded = GuardedPolicy(inner, 0.3, 0.15)
    guarded.reset(_sonar(), {})
    assert guarded.act(_sonar(), {}) == 0 and guarded.step_details() == {
        "mode": "test", "safety": 0}
    assert guarded.act(_sonar(s3=0.25), {}) == A4_ESCAPE  # a central sonar below 0.3 m
    assert guarded.step_details()["safety"] == 1
    assert guarded.act(_sonar(s3=0.25, s12=0.1, s0=0.9, s7=0.5), {}) == A2_LEFT  # rear near
    assert guarded.act(_sonar(s0=0.1), {}) == A3_RIGHT  # the ring: a wall on the left
    assert inner.acted == 4  # the baseline chose on every step, the reflex's too
    guarded.observe(None)
    assert (inner.observed, inner.resets) == (1, 1)
    central_only = GuardedPolicy(Recording(), 0.3)
    assert central_only.act(_sonar(s0=0.1), {}) == 0  # no ring: a side wall is not its
    with pytest.raises(ValueError, match="must be > 0 m"):
        GuardedPolicy(Recording(), 0.0)


def test_a_guarded_baseline_is_a_subject_of_its_own():
    plain, guarded = baseline_subject("bug2"), baseline_subject("bug2", 0.3, 0.15)
    policy, _ = cell_policy(guarded, seed=0)
    assert isinstance(policy, GuardedPolicy)
    assert (policy.safety_distance_m, policy.safety_ring_m) == (0.3, 0.15)
    assert not isinstance(cell_policy(plain, seed=0)[0], GuardedPolicy)
    with pytest.raises(ValueError, match="needs the safety routine's distance"):
        baseline_subject("bug2", safety_ring_m=0.15)
    assert plain.label == "bug2 (baseline)" and plain.name == "baseline-bug2"
    assert guarded.label == "bug2 (baseline, safety routine 0.3 m, ring 0.15 m)"
    assert guarded.name == "baseline-bug2-guarded-0.3-0.15"
    assert (guarded.safety_distance_m, guarded.safety_ring_m) == (0.3, 0.15)
    # a plan saved before the ring was a field reads as the same plan
    old = {k: v for k, v in plain.to_dict().items() if k != "safety_ring_m"}
    assert Subject.from_dict(old) == plain
    plan = BenchmarkPlan(subjects=(plain, guarded))
    assert BenchmarkPlan.from_dict(json.loads(json.dumps(plan.to_dict()))) == plan


def test_the_benchmark_drives_a_guarded_baseline_beside_the_plain_one(tmp_path):
    out = tmp_path / "bench"
    assert main(["benchmark", "--policy", "forward", "--guarded-policy", "forward",
                 "--per-family", "1", "--episodes", "1", "--time-limit", "4", "--quiet",
                 "--workers", "1", "--out", str(out)]) == 0
    rows = {}
    for name in ("baseline-forward", "baseline-forward-guarded-0.3-0.15"):
        cells = sorted((out / "cells" / name).glob("*/cell.json"))
        assert len(cells) == 4
        rows[name] = [json.loads(c.read_text()) for c in cells]
    assert all(c["safety_distance_m"] == 0.3 for c in rows["baseline-forward-guarded-0.3-0.15"])
    assert all(c["safety_distance_m"] is None for c in rows["baseline-forward"])
    plan = json.loads((out / "benchmark-plan.json").read_text())
    assert [s["label"] for s in plan["subjects"]] == [
        "forward (baseline)", "forward (baseline, safety routine 0.3 m, ring 0.15 m)"]
