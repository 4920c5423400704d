"""The navigator's targets on a benchmark: the crossed bootstrap and the sign-flip test worked
out by hand, and the targets of the committed benchmark recomputed from its cells' files."""

import csv
import json
from pathlib import Path

import numpy as np
import pytest

from evofql.analysis.benchmark import read_benchmark
from evofql.analysis.benchmark_targets import (
    MET,
    MISSED,
    NOT_MEASURED,
    SIGN_FLIP_DRAWS,
    crossed_bootstrap_interval,
    judge_benchmark_targets,
    navigator_arm,
    sign_flip_test,
    targets_markdown,
)
from evofql.cli import main

ROOT = Path(__file__).resolve().parents[2]
BENCHMARK = ROOT / "results" / "benchmark"
NAVIGATOR = "fql-evofql-r1-evo-*"


def test_a_constant_matrix_has_no_spread():
    assert crossed_bootstrap_interval(np.full((3, 5), 0.4)) == pytest.approx((0.4, 0.4))


def test_the_seeds_are_resampled_as_well_as_the_layouts():
    """Two seeds, one always succeeding and one never, on layouts alike: a bootstrap of the
    layouts alone would give [0.5, 0.5]; drawing the seeds gives both seeds twice a quarter
    of the time each."""
    matrix = np.array([[1.0] * 6, [0.0] * 6])
    low, high = crossed_bootstrap_interval(matrix)
    assert (low, high) == (0.0, 1.0)


def test_one_seed_resamples_its_layouts():
    low, high = crossed_bootstrap_interval(np.array([[0.0, 1.0] * 10]))
    assert 0.2 < low < 0.5 < high < 0.8


def test_the_exact_sign_flip_test_by_hand():
    # 3 equal differences: only all + or all − are as extreme, 2 of the 8 assignments.
    assert sign_flip_test([1.0, 1.0, 1.0]) == pytest.approx(2 / 8)
    # [2, 1]: |mean| 1.5 for ++ and −−, 0.5 otherwise.
    assert sign_flip_test([2.0, 1.0]) == pytest.approx(2 / 4)
    assert sign_flip_test([1.0, -1.0]) == 1.0
    assert sign_flip_test([0.0, 0.0]) == 1.0


def test_many_layouts_draw_random_sign_flips():
    # 40 equal differences: no random assignment of the draws is as extreme (2 of 2⁴⁰).
    assert sign_flip_test([0.5] * 40) == pytest.approx(1 / (1 + SIGN_FLIP_DRAWS))
    assert sign_flip_test([1.0, -1.0] * 20) == 1.0


@pytest.fixture(scope="module")
def committed():
    return read_benchmark(BENCHMARK)


def _pooled(subject_dirs, family=None):
    """The share of successful episodes of the subjects' cells, from the files alone."""
    outcomes = []
    for subject in subject_dirs:
        for cell in sorted((BENCHMARK / "cells" / subject).iterdir()):
            if cell.name.startswith("scenario-") or (family and not cell.name.startswith(family)):
                continue
            with open(cell / "episodes.csv", newline="") as handle:
                outcomes += [row["outcome"] for row in csv.DictReader(handle)]
    return outcomes.count("success") / len(outcomes)


def test_the_committed_benchmarks_targets_are_its_files_figures(committed):
    arm, targets = judge_benchmark_targets(committed, [NAVIGATOR])
    subjects = sorted(s.name for s in arm.subjects)
    assert len(subjects) == 3 and arm.label.endswith("(3 seeds)")
    success, spl, bug2, ppo, scenarios = targets
    assert success.verdict == MISSED
    assert f"overall {100 * _pooled(subjects):.0f} % [" in success.detail
    assert f"pillars {100 * _pooled(subjects, 'pillars'):.0f} % [" in success.detail
    assert spl.verdict == MISSED and bug2.verdict == MISSED
    bug2_rooms = _pooled(["baseline-bug2"], "rooms")
    assert (f"rooms success {100 * _pooled(subjects, 'rooms'):.0f} % against "
            f"{100 * bug2_rooms:.0f} %") in bug2.detail
    assert ppo.verdict == NOT_MEASURED  # no PPO subject in this benchmark
    assert scenarios.verdict == MISSED and "scenario curve" in scenarios.detail
    lines = targets_markdown(arm, targets)
    assert lines[0] == "## The navigator's targets"
    assert sum(line.startswith("| ") for line in lines) == 1 + len(targets)


def test_bug2_against_itself_is_at_least_bug2(committed):
    """A navigator that is Bug2's own episodes meets the Bug2 target with p 1 everywhere."""
    from evofql.analysis.benchmark_targets import Arm, bug2_target
    bug2 = next(s for s in committed.plan.subjects if s.policy == "bug2")
    target = bug2_target(committed, Arm("bug2 again", (bug2,)))
    assert target.verdict == MET and target.detail.count("(p 1, Holm 1)") == 8


def test_the_navigators_pattern_must_match_trained_runs(committed):
    with pytest.raises(ValueError, match="no subject of the benchmark matches nothing-"):
        navigator_arm(committed, ["nothing-*"])
    with pytest.raises(ValueError, match="matches a baseline"):
        navigator_arm(committed, ["baseline-*"])


def test_the_page_gets_the_targets_with_navigator(tmp_path, capsys):
    page = tmp_path / "benchmark.md"
    assert main(["benchmark", "--report", str(BENCHMARK), "--markdown", str(page),
                 "--navigator", NAVIGATOR]) == 0
    document = page.read_text(encoding="utf-8")
    assert "## The navigator's targets" in document
    assert document.index("## The navigator's targets") < document.index("## Paths")
    # Its first seed's controller, drawn from the table it drove with.
    first = navigator_arm(read_benchmark(BENCHMARK), [NAVIGATOR]).subjects[0]
    table = json.loads((ROOT / first.run_dir / "qtable.json").read_text())
    preferred = sum(max(row) > min(row) for row in table["q"])
    assert (f"{preferred} of its {len(table['rules'])} rules hold a preference"
            in document and f"`evofql view-table {first.run_dir} --out FILE`" in document)
    assert (tmp_path / "figures" / "benchmark-navigator-table.png").stat().st_size > 0
    assert main(["benchmark", "--policy", "bug2", "--navigator", NAVIGATOR]) != 0
    assert "--navigator and --check go with --report DIR" in capsys.readouterr().err


def test_ppo_runs_of_two_budgets_are_two_arms(tmp_path):
    from types import SimpleNamespace

    from evofql.analysis.benchmark_targets import Arm, ppo_arms
    from evofql.experiments.benchmark_plan import Subject

    def ppo(seed, attempts, steps=None):
        run = tmp_path / f"ppo-{attempts}-{steps}-{seed}"
        run.mkdir()
        (run / "config.json").write_text(json.dumps(
            {"num_attempts": attempts, **({} if steps is None else {"num_steps": steps})}))
        return Subject(label=f"ppo {attempts} {seed}", name=run.name,
                       run_dir=str(run), learner="ppo-features-goal", preset="evofql",
                       variant="r1", trained_in="layouts corridor (train)", seed=seed)

    subjects = (ppo(1, 300), ppo(2, 300), ppo(1, 3000), ppo(1, 10**5, 3 * 10**6),
                ppo(2, 10**5, 3 * 10**5))
    arms = ppo_arms(SimpleNamespace(plan=SimpleNamespace(subjects=subjects)), Arm("none", ()))
    assert [(len(a.subjects), a.label.split(", ")[-1]) for a in arms] == [
        (2, "300 attempts (2 seeds)"), (1, "3000 attempts (1 seed)"),
        (1, "3000000 steps (1 seed)"), (1, "300000 steps (1 seed)")]


def test_a_guarded_bug2_is_an_arm_and_a_target_of_its_own(committed):
    """With Bug2 behind the safety routine in the benchmark (here: the plain Bug2's episodes
    under the guarded subject's name), the targets gain a row against it, and the plain
    Bug2's arm is still the plain one alone."""
    import dataclasses

    from evofql.analysis.benchmark_targets import bug2_arm
    from evofql.experiments.benchmark_plan import baseline_subject

    plain = next(s for s in committed.plan.subjects if s.policy == "bug2")
    guarded = baseline_subject("bug2", 0.3, 0.15)
    episodes = dict(committed.episodes)
    for (name, layout), value in committed.episodes.items():
        if name == plain.name:
            episodes[guarded.name, layout] = value
    results = dataclasses.replace(
        committed, episodes=episodes,
        plan=dataclasses.replace(committed.plan,
                                 subjects=(*committed.plan.subjects, guarded)))
    assert bug2_arm(results).subjects == (plain,)
    assert bug2_arm(results, guarded=True).subjects == (guarded,)
    _, before = judge_benchmark_targets(committed, [NAVIGATOR])
    _, targets = judge_benchmark_targets(results, [NAVIGATOR])
    assert len(targets) == len(before) + 1
    assert targets[3].name.endswith("of Bug2 behind the navigator's safety routine")
    assert targets[3].detail == targets[2].detail == before[2].detail  # the same episodes


def test_the_figure_draws_the_navigators_first_seed_beside_bug2_and_ppo(committed):
    from evofql.report.benchmark_markdown import benchmark_page, figure_subjects

    assert figure_subjects(committed) == committed.plan.subjects  # no arm named: every one
    arm = navigator_arm(committed, [NAVIGATOR])
    bug2 = next(s for s in committed.plan.subjects if s.policy == "bug2")
    assert figure_subjects(committed, [NAVIGATOR]) == (arm.subjects[0], bug2)
    _, page = benchmark_page(BENCHMARK, navigator=[NAVIGATOR])
    assert (f"The episodes of the navigator's first seed ({arm.subjects[0].label}) and of "
            f"{bug2.label} (the first seed of each arm) on 16 layouts") in page
    _, page = benchmark_page(BENCHMARK)
    assert "Every subject's episodes on 16 layouts" in page
