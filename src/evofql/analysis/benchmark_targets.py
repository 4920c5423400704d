"""The targets of the navigator for layouts it has never seen, judged on a benchmark of the
``test`` suite (``evofql benchmark``): its trained runs driven frozen (ε = 0, no learning)
against the baselines and the PPO runs of the same benchmark.

**Arms.** A target is about a learner, not one run: the navigator's arm is every benchmark
subject the user names (by ``fnmatch`` patterns on the subjects' directory names, e.g.
``fql-evofql-r1-evo-layouts-*``), one a seed; each PPO arm is the PPO subjects that differ
only by seed (the same observation, preset, reward and training layouts); Bug2's arm is the
``bug2`` baseline (and, where the benchmark has it, Bug2 behind the safety routine, an arm
of its own). An arm's figure on a group of layouts (a family, the whole suite, or a
scenario given) is the mean over its seeds and the group's layouts of each (seed, layout)'s
mean over its episodes: every seed and every layout weighs the same (with the same episodes
on every layout, this is the pooled share of the episodes).

**Intervals (95 %).** The crossed ("pigeonhole") bootstrap of Owen (2007, "The pigeonhole
bootstrap", Ann. Appl. Stat. 1), for data crossed by two random factors: each resample
draws the seeds and, independently, the layouts with replacement, and takes the mean over
the drawn seeds × drawn layouts; the interval is the 2.5th and 97.5th percentiles of
:data:`~evofql.analysis.statistics.BOOTSTRAP_RESAMPLES` resamples (seeded: the same data give
the same interval). An arm of one subject (a baseline) resamples its layouts only, as the
benchmark's own cluster bootstrap does.

**Paired tests.** Two arms on the same layouts (a benchmark gives every subject the same
starts): per layout, the difference of the two arms' means over their seeds and episodes;
the sign-flip (permutation) test of the mean difference, two-sided, exact up to
:data:`EXACT_SIGN_FLIP_MAX` layouts and otherwise from :data:`SIGN_FLIP_DRAWS` seeded random
sign assignments (p = (1 + as extreme) / (1 + draws), Phipson & Smyth 2010). Its seeds are
taken as they are: the test speaks of these layouts, not of new seeds.

**Targets** (the rule; a target is **met** when its point estimates reach it, and its
interval or test is shown beside; **met, not significant** where the rule asks for "more"
and the paired test does not reject equality at α = :data:`SIGNIFICANCE`; **not measured**
where the benchmark lacks the subjects or layouts):

1. success ≥ :data:`SUCCESS_OVERALL` over the suite and ≥ :data:`SUCCESS_PER_FAMILY` in
   every family;
2. SPL ≥ :data:`SPL_OVERALL` over the suite;
3. at least Bug2's success and SPL in every family (8 paired tests, Holm-adjusted); where
   the benchmark also has Bug2 behind the navigator's safety routine (``--guarded-policy
   bug2``, :mod:`evofql.evaluation.guarded`), the same against it, a target of its own: the
   routine that keeps the navigator off the walls is then Bug2's too;
4. more success than every PPO arm over the suite, at about equal environment steps and at
   ≥ :data:`PPO_STEPS_FACTOR` × the navigator's (an arm's steps: the mean over its runs of
   the steps of their ``attempts.csv``; the ratio to the navigator's is shown);
5. success ≥ :data:`SUCCESS_SCENARIOS` on each scenario given (the shipped scenarios and
   the held-out files), none of them trained on.

Two targets of the same list need learning runs, not a benchmark of frozen tables, and are
not judged here: the first success in the paper's own setting on 20 test layouts
(:func:`~evofql.analysis.layout_learning.paper_setting_target`, which the benchmark page
adds to this list where its experiment of learning in the layouts has a trained
navigator), and the training cost to reach 90 % on the validation suite.
"""

from __future__ import annotations

import csv
import fnmatch
import itertools
import json
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from evofql.analysis.benchmark import BenchmarkResults
from evofql.analysis.navigator_targets import MET, MISSED, NOT_MEASURED, Target
from evofql.analysis.statistics import BOOTSTRAP_RESAMPLES, BOOTSTRAP_SEED, holm_adjusted
from evofql.experiments.benchmark_plan import OVERALL, BenchmarkLayout, Subject
from evofql.world.layouts import FAMILIES

SUCCESS_OVERALL = 0.90
SUCCESS_PER_FAMILY = 0.80
SPL_OVERALL = 0.70
SUCCESS_SCENARIOS = 0.95
PPO_STEPS_FACTOR = 10.0
EQUAL_STEPS_WITHIN = 2.0
"""A PPO arm trained "at equal steps" when its steps are within this factor of the
navigator's either way."""
SIGNIFICANCE = 0.05
EXACT_SIGN_FLIP_MAX = 16
SIGN_FLIP_DRAWS = 20_000
SIGN_FLIP_SEED = 0
BUG2 = "bug2"
MET_NOT_SIGNIFICANT = "met, not significant"
MEASURES = ("success", "spl")


@dataclass(frozen=True)
class Arm:
    """A learner's subjects in a benchmark, one per seed (or one baseline)."""

    label: str
    subjects: tuple[Subject, ...]

    def matrix(self, results: BenchmarkResults, layouts: Sequence[BenchmarkLayout],
               measure: str) -> np.ndarray:
        """(subjects, layouts): each subject's mean ``measure`` over its episodes of each
        layout (success: the share of successes; ``spl``: the mean SPL term)."""
        rows = []
        for subject in self.subjects:
            row = []
            for layout in layouts:
                episodes = results.episodes[subject.name, layout.name]
                values = ([o == "success" for o in episodes.outcomes] if measure == "success"
                          else episodes.spl_terms)
                row.append(math.fsum(values) / len(values))
            rows.append(row)
        return np.asarray(rows, dtype=float)


@dataclass(frozen=True)
class Estimate:
    """An arm's figure on a group of layouts, with its crossed-bootstrap interval."""

    value: float
    low: float
    high: float
    num_seeds: int
    num_layouts: int


@dataclass(frozen=True)
class PairedDifference:
    """Arm a minus arm b on the same layouts, with the sign-flip test's p."""

    difference: float
    p_value: float
    num_layouts: int


def crossed_bootstrap_interval(matrix: np.ndarray, *, resamples: int = BOOTSTRAP_RESAMPLES,
                               seed: int = BOOTSTRAP_SEED) -> tuple[float, float]:
    """The pigeonhole bootstrap's 95 % interval of the mean of ``matrix`` (rows: seeds,
    columns: layouts), rows and columns resampled independently (see the module)."""
    rows, columns = matrix.shape
    if not rows or not columns:
        raise ValueError("a crossed bootstrap needs at least one seed and one layout")
    rng = np.random.default_rng(seed)
    row_weights = rng.multinomial(rows, np.full(rows, 1 / rows), size=resamples)
    column_weights = rng.multinomial(columns, np.full(columns, 1 / columns), size=resamples)
    means = np.einsum("ri,ij,rj->r", row_weights, matrix, column_weights) / (rows * columns)
    low, high = np.percentile(means, [2.5, 97.5])
    return float(low), float(high)


def sign_flip_test(differences: Sequence[float]) -> float:
    """Two-sided p of the mean of paired ``differences`` under the null that each is as
    likely negated: exact over the 2ⁿ sign assignments for n ≤ :data:`EXACT_SIGN_FLIP_MAX`,
    else from :data:`SIGN_FLIP_DRAWS` seeded random ones (1 where every difference is 0)."""
    values = np.asarray(differences, dtype=float)
    if not len(values) or not np.any(values):
        return 1.0
    observed = abs(values.mean()) - 1e-12
    if len(values) <= EXACT_SIGN_FLIP_MAX:
        signs = np.array(list(itertools.product((1.0, -1.0), repeat=len(values))))
        return float(np.mean(np.abs(signs @ values) / len(values) >= observed))
    signs = np.random.default_rng(SIGN_FLIP_SEED).choice(
        (1.0, -1.0), size=(SIGN_FLIP_DRAWS, len(values)))
    extreme = int(np.sum(np.abs(signs @ values) / len(values) >= observed))
    return (1 + extreme) / (1 + SIGN_FLIP_DRAWS)


def group_layouts(results: BenchmarkResults, group: str) -> list[BenchmarkLayout]:
    """The layouts of ``group``: a family's, every generated one (:data:`OVERALL`), or a
    scenario's."""
    return [layout for layout in results.layouts
            if layout.group == group or (group == OVERALL and layout.generated)]


def estimate(results: BenchmarkResults, arm: Arm, group: str, measure: str) -> Estimate:
    """``arm``'s mean ``measure`` on ``group`` with its crossed-bootstrap interval."""
    layouts = group_layouts(results, group)
    matrix = arm.matrix(results, layouts, measure)
    return Estimate(float(matrix.mean()), *crossed_bootstrap_interval(matrix),
                    *matrix.shape)


def paired_difference(results: BenchmarkResults, a: Arm, b: Arm, group: str, measure: str
                      ) -> PairedDifference:
    """``a`` minus ``b`` on ``group``, paired by layout (each arm averaged over its seeds)."""
    layouts = group_layouts(results, group)
    differences = (a.matrix(results, layouts, measure).mean(axis=0)
                   - b.matrix(results, layouts, measure).mean(axis=0))
    return PairedDifference(float(differences.mean()), sign_flip_test(differences),
                            len(layouts))


def _seeds(count: int) -> str:
    return f"{count} seed{'s' if count > 1 else ''}"


def navigator_arm(results: BenchmarkResults, patterns: Sequence[str]) -> Arm:
    """The subjects whose directory names match any of ``patterns``, as one arm.

    Raises
    ------
    ValueError
        No subject matches, or a baseline does.
    """
    subjects = tuple(s for s in results.plan.subjects
                     if any(fnmatch.fnmatchcase(s.name, p) for p in patterns))
    if not subjects:
        names = ", ".join(s.name for s in results.plan.subjects)
        raise ValueError(f"no subject of the benchmark matches {', '.join(patterns)} "
                         f"(its subjects: {names})")
    if any(s.policy is not None for s in subjects):
        raise ValueError(f"{', '.join(patterns)} matches a baseline: the navigator's arm is "
                         "trained runs")
    learners = {(s.learner, s.preset, s.variant, s.trained_in) for s in subjects}
    label = (" + ".join(sorted(f"{learner} {preset} {variant}, {trained}"
                               for learner, preset, variant, trained in learners))
             + f" ({_seeds(len(subjects))})")
    return Arm(label, subjects)


def _budget(subject: Subject) -> str | None:
    """The budget the subject's run was given (its ``config.json``): ``300 attempts``, or
    with a step budget (a PPO run's ``num_steps``) ``3000000 steps``; None where the run's
    directory is not there."""
    path = Path(subject.run_dir or "") / "config.json"
    if subject.run_dir is None or not path.is_file():
        return None
    config = json.loads(path.read_text(encoding="utf-8"))
    if config.get("num_steps") is not None:
        return f"{config['num_steps']} steps"
    return f"{config.get('num_attempts')} attempts"


def ppo_arms(results: BenchmarkResults, exclude: Arm) -> list[Arm]:
    """The PPO subjects not in ``exclude``, one arm per (observation, preset, reward,
    training layouts, budget of attempts or steps): the runs of one setting at 1× and at
    10× the budget are two arms."""
    arms: dict[tuple, list[Subject]] = {}
    for subject in results.plan.subjects:
        if (subject.learner or "").startswith("ppo") and subject not in exclude.subjects:
            key = (subject.learner, subject.preset, subject.variant, subject.trained_in,
                   _budget(subject))
            arms.setdefault(key, []).append(subject)
    return [Arm(f"{learner} {preset} {variant}, {trained}"
                + ("" if budget is None else f", {budget}")
                + f" ({_seeds(len(subjects))})", tuple(subjects))
            for (learner, preset, variant, trained, budget), subjects in arms.items()]


def bug2_arm(results: BenchmarkResults, *, guarded: bool = False) -> Arm | None:
    """The ``bug2`` baseline alone, or (``guarded``) behind the navigator's safety routine
    (``--guarded-policy bug2``); None where the benchmark has no such subject."""
    subjects = tuple(s for s in results.plan.subjects if s.policy == BUG2
                     and (s.safety_distance_m is not None) == guarded)
    return Arm(subjects[0].label, subjects) if subjects else None


def training_steps(arm: Arm) -> float | None:
    """The mean over the arm's runs of the control steps of their training attempts
    (``attempts.csv``); None where a run's file is not there."""
    totals = []
    for subject in arm.subjects:
        path = Path(subject.run_dir or "") / "attempts.csv"
        if subject.run_dir is None or not path.is_file():
            return None
        with open(path, newline="") as handle:
            totals.append(sum(int(row["num_steps"]) for row in csv.DictReader(handle)))
    return math.fsum(totals) / len(totals)


def _percent(value: float) -> str:
    return f"{100 * value:.0f} %"


def _estimate_text(figure: Estimate, measure: str) -> str:
    if measure == "spl":
        return f"{figure.value:.2f} [{figure.low:.2f}–{figure.high:.2f}]"
    return (f"{100 * figure.value:.0f} % [{100 * figure.low:.0f}–{100 * figure.high:.0f}]")


def _families(results: BenchmarkResults) -> list[str]:
    return [family for family in FAMILIES if family in results.groups]


def success_target(results: BenchmarkResults, navigator: Arm) -> Target:
    """Target 1."""
    name = (f"success ≥ {_percent(SUCCESS_OVERALL)} over the suite and ≥ "
            f"{_percent(SUCCESS_PER_FAMILY)} in every family")
    families = _families(results)
    if not families:
        return Target(name, NOT_MEASURED, "the benchmark has no layout of the suite")
    overall = estimate(results, navigator, OVERALL, "success")
    parts = [f"overall {_estimate_text(overall, 'success')}"]
    met = overall.value >= SUCCESS_OVERALL
    for family in families:
        figure = estimate(results, navigator, family, "success")
        parts.append(f"{family} {_estimate_text(figure, 'success')}")
        met = met and figure.value >= SUCCESS_PER_FAMILY
    return Target(name, MET if met else MISSED, "; ".join(parts))


def spl_target(results: BenchmarkResults, navigator: Arm) -> Target:
    """Target 2."""
    name = f"SPL ≥ {SPL_OVERALL:.1f} over the suite"
    if OVERALL not in results.groups:
        return Target(name, NOT_MEASURED, "the benchmark has no layout of the suite")
    figure = estimate(results, navigator, OVERALL, "spl")
    return Target(name, MET if figure.value >= SPL_OVERALL else MISSED,
                  f"SPL {_estimate_text(figure, 'spl')}")


def bug2_target(results: BenchmarkResults, navigator: Arm, *, guarded: bool = False
                ) -> Target:
    """Target 3: at least Bug2's success and SPL in every family, 8 paired tests with
    Holm's adjustment shown; ``guarded``: against Bug2 behind the navigator's safety
    routine."""
    name = ("at least Bug2's success and SPL in every family" if not guarded else
            "at least the success and SPL in every family of Bug2 behind the navigator's "
            "safety routine")
    bug2, families = bug2_arm(results, guarded=guarded), _families(results)
    if bug2 is None or not families:
        return Target(name, NOT_MEASURED, "the benchmark has no bug2 baseline or no layout "
                                          "of the suite")
    pairs = [(family, measure, paired_difference(results, navigator, bug2, family, measure))
             for family in families for measure in MEASURES]
    adjusted = holm_adjusted([pair.p_value for _, _, pair in pairs])
    parts, met = [], True
    for (family, measure, pair), holm in zip(pairs, adjusted, strict=True):
        ours = estimate(results, navigator, family, measure).value
        theirs = estimate(results, bug2, family, measure).value
        met = met and ours >= theirs
        shown = (f"{ours:.2f} against {theirs:.2f}" if measure == "spl"
                 else f"{_percent(ours)} against {_percent(theirs)}")
        parts.append(f"{family} {measure.replace('spl', 'SPL')} {shown} (p {pair.p_value:.3g}"
                     f", Holm {holm:.3g})")
    return Target(name, MET if met else MISSED, "; ".join(parts))


def ppo_target(results: BenchmarkResults, navigator: Arm) -> Target:
    """Target 4: more success over the suite than every PPO arm, with PPO arms at about
    equal steps and at ≥ :data:`PPO_STEPS_FACTOR` × the navigator's."""
    name = (f"more success than PPO at equal and at ≥ {PPO_STEPS_FACTOR:g}× the "
            "environment steps")
    arms = ppo_arms(results, navigator)
    if not arms or OVERALL not in results.groups:
        return Target(name, NOT_MEASURED, "the benchmark has no PPO subject or no layout "
                                          "of the suite")
    ours_steps = training_steps(navigator)
    ours = estimate(results, navigator, OVERALL, "success").value
    verdicts, parts, ratios = [], [], []
    for arm in arms:
        steps = training_steps(arm)
        ratio = None if steps is None or not ours_steps else steps / ours_steps
        ratios.append(ratio)
        theirs = estimate(results, arm, OVERALL, "success").value
        pair = paired_difference(results, navigator, arm, OVERALL, "success")
        verdicts.append(MISSED if ours <= theirs
                        else MET if pair.p_value < SIGNIFICANCE else MET_NOT_SIGNIFICANT)
        steps_text = "steps unknown" if ratio is None else f"{ratio:.3g}× the steps"
        parts.append(f"{arm.label}, {steps_text}: {_percent(theirs)} against "
                     f"{_percent(ours)} (p {pair.p_value:.3g})")
    equal = any(r is not None and 1 / EQUAL_STEPS_WITHIN <= r <= EQUAL_STEPS_WITHIN
                for r in ratios)
    many = any(r is not None and r >= PPO_STEPS_FACTOR for r in ratios)
    if MISSED in verdicts:
        verdict = MISSED
    elif not (equal and many):
        verdict = NOT_MEASURED
        parts.append("no PPO arm " + ("at equal steps" if not equal else
                                      f"at ≥ {PPO_STEPS_FACTOR:g}× the steps"))
    else:
        verdict = MET_NOT_SIGNIFICANT if MET_NOT_SIGNIFICANT in verdicts else MET
    return Target(name, verdict, "; ".join(parts))


def scenarios_target(results: BenchmarkResults, navigator: Arm) -> Target:
    """Target 5: success ≥ :data:`SUCCESS_SCENARIOS` on each scenario given."""
    name = (f"success ≥ {_percent(SUCCESS_SCENARIOS)} on each shipped scenario and held-out "
            "file, none trained on")
    scenarios = [g for g in results.groups if g not in FAMILIES and g != OVERALL]
    if not scenarios:
        return Target(name, NOT_MEASURED, "the benchmark was given no scenario")
    parts, met = [], True
    for group in scenarios:
        figure = estimate(results, navigator, group, "success")
        met = met and figure.value >= SUCCESS_SCENARIOS
        episodes = sum(len(results.episodes[s.name, lay.name].outcomes)
                       for s in navigator.subjects for lay in group_layouts(results, group))
        parts.append(f"{group} {_estimate_text(figure, 'success')} ({episodes} episodes)")
    return Target(name, MET if met else MISSED, "; ".join(parts))


def judge_benchmark_targets(results: BenchmarkResults, patterns: Sequence[str]
                            ) -> tuple[Arm, list[Target]]:
    """The navigator's arm (``patterns``, :func:`navigator_arm`) and its targets, in the
    order of the module's list."""
    navigator = navigator_arm(results, patterns)
    guarded = ([bug2_target(results, navigator, guarded=True)]
               if bug2_arm(results, guarded=True) is not None else [])
    return navigator, [success_target(results, navigator), spl_target(results, navigator),
                       bug2_target(results, navigator), *guarded,
                       ppo_target(results, navigator), scenarios_target(results, navigator)]


def targets_markdown(navigator: Arm, targets: Sequence[Target]) -> list[str]:
    """The page's section: what was judged, the rule's reference, one row per target."""
    return ["## The navigator's targets", "",
            f"The navigator: {navigator.label}, frozen (ε = 0, no learning). Judged by "
            "`evofql.analysis.benchmark_targets`: a target is met when its point estimates "
            "reach it; intervals (95 %): the crossed bootstrap over seeds and layouts "
            "(Owen 2007); paired tests: sign flips over the layouts, two-sided, α = "
            f"{SIGNIFICANCE}. The first success in the paper's own setting and the training "
            "cost are measured by learning runs, not by this benchmark (the former's row is "
            "read from the experiment of learning in the layouts, where it has a trained "
            "navigator).", "",
            "| target | verdict | figures |", "|---|---|---|",
            *(f"| {t.name} | **{t.verdict}** | {t.detail} |" for t in targets), ""]
