"""The targets for our navigator (preset ``evofql``) against the paper's method (preset
``paper``), judged from a reproduction's runs of R1 with evolution from scratch (Section III's
proposed model) on the same seeds, 50 attempts a run:

1. **fewer attempts**: the attempts to the first success at least :data:`FEWER_FACTOR` times
   fewer on ``s-curve`` and on the maze, by the Kaplan–Meier medians (a run without a success
   censored at the budget B; a median not reached within B is a lower bound, so "> B"
   against m is a factor of more than B/m);
2. **the maze's target disc**: reached in at least :data:`DISC_SHARE` of the seeds. The
   maze's success rule ends an attempt at 10 % of the initial distance, before the disc
   (0.3 m), so training never reaches it; the trained policy is asked for it by
   ``evofql evaluate --success disc`` (``evaluation-disc/``): a seed reaches the disc when at
   least one of its greedy episodes does;
3. **no worse on curve**: the navigator's KM median of the first success no larger than the
   paper's, and the log-rank test not significantly against it;
4. **greedy evaluation**: after training, ``evofql evaluate`` (20 jittered starts, ε = 0,
   the table frozen) reaches the target, by the scenario's rule, in at least
   :data:`GREEDY_SHARE` of the episodes on the scenario trained (the episodes of all seeds
   pooled), on every scenario. Where the runs also have ``evofql evaluate --learning
   online`` (ε = 0, the table learning within each episode as in training), its share is
   shown beside, not judged.

A reproduction of scenario files (``reproduce --scenarios heldout/*.yaml``, layouts nothing
was chosen on) is judged on each file by targets 1 and 3, and each file joins target 4.

Each target gets **met**, **missed** or **not measured** (its runs or evaluations are
missing), with the figures and the test behind it; target 1 may also be **met by the
medians, not significant**. Targets 1 and 3 give the log-rank test (two-sided, unadjusted,
:data:`SIGNIFICANCE`). The PPO comparison has its own table
(:mod:`~evofql.analysis.learners_table`); only the reproduction's data is judged here.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

from evofql.analysis.statistics import (
    AttemptsCell,
    SurvivalComparison,
    first_success,
    logrank_test,
    mann_whitney_test,
    successes_within,
)
from evofql.evaluation.episodes import ONLINE_TEXT, read_summary
from evofql.experiments.evaluations import SUCCESS_CRITERION
from evofql.experiments.jobs import Job
from evofql.training.run_dir import RunDir

NAVIGATOR, REFERENCE = "evofql", "paper"
"""The presets compared: ours against the paper's method."""
FEWER_FACTOR = 2.0
FEWER_SCENARIOS = ("s-curve", "maze")
NO_WORSE_SCENARIO = "curve"
DISC_SCENARIO = "maze"
DISC_SHARE = 0.5
GREEDY_SHARE = SUCCESS_CRITERION
SIGNIFICANCE = 0.05
FROZEN, DISC = RunDir.EVALUATION, RunDir.EVALUATION_DISC
ONLINE, ONLINE_DISC = RunDir.EVALUATION_ONLINE, RunDir.EVALUATION_ONLINE_DISC
"""The run folders of ``evofql evaluate``: frozen or ``--learning online``, by the scenario's
rule or ``--success disc`` (:meth:`~evofql.training.run_dir.RunDir.evaluation_folder`)."""
BESIDE = ONLINE_TEXT.removeprefix(", ") + " (not the target's measure): "
"""What introduces an online evaluation's figure beside a target's."""
MET, MISSED, NOT_MEASURED = "met", "missed", "not measured"
MET_NOT_SIGNIFICANT = "met by the medians, not significant"


@dataclass(frozen=True)
class Target:
    """One target's verdict, its figures and the test behind it."""

    name: str
    verdict: str
    detail: str


@dataclass(frozen=True)
class PresetRuns:
    """One preset's finished R1-evo runs of one scenario: per seed, its attempts and its
    greedy evaluations (``evaluation.json`` by the scenario's rule, by the disc, and with the
    table learning within each episode)."""

    budget: int
    attempts: dict[int, list[dict[str, str]]]
    evaluations: dict[str, dict[int, dict]] = field(default_factory=dict)
    """Per folder of :attr:`RunDir.EVALUATION_FOLDERS`, per seed, its ``evaluation.json``."""

    def evaluated(self, folder: str) -> dict[int, dict]:
        return self.evaluations.get(folder, {})

    def first_successes(self, seeds: Sequence[int]) -> AttemptsCell:
        return AttemptsCell(tuple(first_success(self.attempts[s], self.budget) for s in seeds),
                            self.budget)

    def successes(self, seeds: Sequence[int]) -> list[int]:
        return [successes_within(self.attempts[s], self.budget) for s in seeds]


def preset_runs(jobs: Sequence[Job], finished: Callable[[Job], bool]
                ) -> dict[tuple[str, str], PresetRuns]:
    """The finished runs of R1 with evolution from scratch (:attr:`Job.is_main_model`) of
    :data:`NAVIGATOR` and :data:`REFERENCE`, by (preset, scenario), with their evaluations
    where they have them."""
    found: dict[tuple[str, str], PresetRuns] = {}
    for job in jobs:
        owner, group = job.place.owner, job.place.group
        if owner not in (NAVIGATOR, REFERENCE) or not job.is_main_model or not finished(job):
            continue
        runs = found.setdefault((owner, group), PresetRuns(job.num_attempts, {}))
        run = RunDir(job.run_dir)
        runs.attempts[job.seed] = run.read_attempts()
        for folder in RunDir.EVALUATION_FOLDERS:
            document = read_summary(run.file(folder))
            if document is not None:
                runs.evaluations.setdefault(folder, {})[job.seed] = document
    return found


@dataclass(frozen=True)
class Paired:
    """Both presets' runs of one scenario on the seeds both finished, with their
    first-success cells and the log-rank test of ours against theirs."""

    navigator: PresetRuns
    reference: PresetRuns
    seeds: list[int]
    ours: AttemptsCell
    theirs: AttemptsCell

    def logrank(self) -> tuple[str, SurvivalComparison]:
        test = logrank_test(self.ours.first_successes, self.ours.budget,
                            self.theirs.first_successes, self.theirs.budget)
        ratio = "–" if test.hazard_ratio is None else f"{test.hazard_ratio:.2f}"
        return (f"log-rank HR {ratio} (> 1: `{NAVIGATOR}` sooner), p {test.p_value:.3g}",
                test)

    def medians_text(self) -> str:
        return (f"KM median {self.ours.attempts_text(self.ours.km.median)} against "
                f"{self.theirs.attempts_text(self.theirs.km.median)}")


def _paired(runs: dict[tuple[str, str], PresetRuns], scenario: str) -> Paired | None:
    navigator, reference = runs.get((NAVIGATOR, scenario)), runs.get((REFERENCE, scenario))
    if navigator is None or reference is None:
        return None
    seeds = sorted(set(navigator.attempts) & set(reference.attempts))
    if not seeds:
        return None
    return Paired(navigator, reference, seeds, navigator.first_successes(seeds),
                  reference.first_successes(seeds))


def fewer_attempts(runs: dict[tuple[str, str], PresetRuns], scenario: str) -> Target:
    """Target 1 on one scenario."""
    name = f"first success ≥ {FEWER_FACTOR:g}× fewer attempts on `{scenario}`"
    paired = _paired(runs, scenario)
    if paired is None:
        return Target(name, NOT_MEASURED, "no finished runs of both presets")
    ours, theirs = paired.ours, paired.theirs
    mine, other = ours.km.median, theirs.km.median
    if mine is None:
        factor, met = "no median", False
    elif other is None:
        factor, met = f"> {theirs.budget / mine:.3g}×", theirs.budget / mine >= FEWER_FACTOR
    else:
        factor, met = f"{other / mine:.3g}×", other / mine >= FEWER_FACTOR
    test_text, test = paired.logrank()
    significant = test.p_value < SIGNIFICANCE
    verdict = MISSED if not met else MET if significant else MET_NOT_SIGNIFICANT
    significance = "significant" if significant else "not significant at this sample size"
    detail = (f"{paired.medians_text()} ({len(paired.seeds)} seeds; {ours.succeeded} and "
              f"{theirs.succeeded} with a success): "
              f"factor {factor}; {test_text}, {significance}")
    return Target(name, verdict, detail)


def no_worse(runs: dict[tuple[str, str], PresetRuns], scenario: str = NO_WORSE_SCENARIO
             ) -> Target:
    """Target 3: no larger KM median, and no significant log-rank difference against."""
    name = f"no worse on `{scenario}`"
    paired = _paired(runs, scenario)
    if paired is None:
        return Target(name, NOT_MEASURED, "no finished runs of both presets")
    mine, other = paired.ours.km.median, paired.theirs.km.median
    larger = (mine is None and other is not None) or (
        mine is not None and other is not None and mine > other)
    test_text, test = paired.logrank()
    against = test.p_value < SIGNIFICANCE and (test.hazard_ratio or 1.0) < 1.0
    seeds = paired.seeds
    counts = mann_whitney_test(paired.navigator.successes(seeds),
                               paired.reference.successes(seeds))
    detail = (f"first success: {paired.medians_text()}, {test_text}"
              + (", significantly slower" if against else "")
              + f"; successes per run: Mann–Whitney r {counts.rank_biserial:+.2f} "
                f"(> 0: `{NAVIGATOR}` more), p {counts.p_value:.3g} ({len(seeds)} seeds)")
    return Target(name, MISSED if larger or against else MET, detail)


def disc_reached(runs: dict[tuple[str, str], PresetRuns], scenario: str = DISC_SCENARIO
                 ) -> Target:
    """Target 2: seeds whose disc evaluation (frozen) reaches the disc at least once; the
    evaluation learning within each episode shown beside, not judged."""
    name = f"`{scenario}`'s target disc reached in ≥ {DISC_SHARE:.0%} of the seeds"
    navigator = runs.get((NAVIGATOR, scenario))
    if navigator is None or not navigator.evaluated(DISC):
        return Target(name, NOT_MEASURED,
                      "no disc evaluation (`evofql evaluate RUN_DIR --success disc`)")
    reference = runs.get((REFERENCE, scenario))
    detail = [_disc_text(navigator.evaluated(DISC), NAVIGATOR)]
    if reference is not None and reference.evaluated(DISC):
        detail.append(_disc_text(reference.evaluated(DISC), REFERENCE))
    if navigator.evaluated(ONLINE_DISC):
        detail.append(BESIDE + _disc_text(navigator.evaluated(ONLINE_DISC), NAVIGATOR))
    documents, seeds = navigator.evaluated(DISC), len(navigator.attempts)
    if len(documents) < seeds:
        return Target(name, NOT_MEASURED, f"{len(documents)} of {seeds} runs evaluated so "
                                          "far: " + "; ".join(detail))
    reached = sum(d["success_rate"] > 0 for d in documents.values())
    return Target(name, MET if reached / seeds >= DISC_SHARE else MISSED, "; ".join(detail))


def _disc_text(evaluations: dict[int, dict], preset: str) -> str:
    reached = sum(d["success_rate"] > 0 for d in evaluations.values())
    successes, total = _episodes(evaluations)
    return (f"`{preset}`: {reached}/{len(evaluations)} seeds reach the disc in a greedy "
            f"episode ({successes:.0f} of {total} episodes)")


def greedy_success(runs: dict[tuple[str, str], PresetRuns], scenarios: Sequence[str]
                   ) -> Target:
    """Target 4: the pooled greedy success rate on each scenario trained."""
    name = f"greedy evaluation reaches the target in ≥ {GREEDY_SHARE:.0%} of the episodes"
    parts, verdicts = [], []
    for scenario in scenarios:
        navigator = runs.get((NAVIGATOR, scenario))
        if navigator is None or len(navigator.evaluated(FROZEN)) < len(navigator.attempts):
            done = 0 if navigator is None else len(navigator.evaluated(FROZEN))
            total = 0 if navigator is None else len(navigator.attempts)
            parts.append(f"`{scenario}`: {done} of {total} runs evaluated")
            verdicts.append(NOT_MEASURED)
            continue
        share = _pooled_share(navigator.evaluated(FROZEN))
        text = f"`{scenario}`: {share:.0%}"
        reference = runs.get((REFERENCE, scenario))
        if reference is not None and reference.evaluated(FROZEN):
            text += f" (`{REFERENCE}`: {_pooled_share(reference.evaluated(FROZEN)):.0%})"
        if navigator.evaluated(ONLINE):
            text += (f"; {BESIDE}{_pooled_share(navigator.evaluated(ONLINE)):.0%} of "
                     f"{len(navigator.evaluated(ONLINE))} runs")
        parts.append(text)
        verdicts.append(MET if share >= GREEDY_SHARE else MISSED)
    verdict = (NOT_MEASURED if NOT_MEASURED in verdicts and MISSED not in verdicts
               else MISSED if MISSED in verdicts else MET)
    return Target(name, verdict, "; ".join(parts) + " (episodes of every seed pooled)")


def _episodes(documents: dict[int, dict]) -> tuple[float, int]:
    """(successful episodes, episodes) of the evaluations, every seed's pooled."""
    return (sum(d["success_rate"] * d["num_episodes"] for d in documents.values()),
            sum(d["num_episodes"] for d in documents.values()))


def _pooled_share(documents: dict[int, dict]) -> float:
    successes, total = _episodes(documents)
    return successes / total


def judge_targets(jobs: Sequence[Job], finished: Callable[[Job], bool],
                  scenarios: Sequence[str], heldout: Sequence[str] = ()) -> list[Target]:
    """Every target, in the order of the module docstring's list, from the finished jobs of
    a reproduction.

    ``scenarios`` are the shipped ones the plan holds; ``heldout`` the directories (stems) of
    its scenario files, layouts nothing was chosen on (:func:`targets_of`)."""
    return targets_of(preset_runs(jobs, finished), scenarios, heldout)


def targets_of(runs: dict[tuple[str, str], PresetRuns], scenarios: Sequence[str],
               heldout: Sequence[str] = ()) -> list[Target]:
    """The targets of :func:`judge_targets` from :func:`preset_runs`' runs: on each held-out
    scenario targets 1 and 3 (half the paper's attempts, and no worse), and each joins
    target 4's scenarios."""
    targets = [fewer_attempts(runs, s) for s in FEWER_SCENARIOS if s in scenarios]
    if DISC_SCENARIO in scenarios:
        targets.append(disc_reached(runs))
    if NO_WORSE_SCENARIO in scenarios:
        targets.append(no_worse(runs))
    for scenario in heldout:
        targets += [fewer_attempts(runs, scenario), no_worse(runs, scenario)]
    targets.append(greedy_success(runs, [*scenarios, *heldout]))
    return targets


def targets_markdown(targets: Sequence[Target]) -> list[str]:
    """The section's lines: a legend and one table row per target."""
    return [f"### The navigator's targets: `{NAVIGATOR}` against `{REFERENCE}`", "",
            f"R1 with evolution from scratch, the same seeds, the budget of the tables "
            f"above; judged by `evofql.analysis.navigator_targets` (first success: "
            f"Kaplan–Meier medians, runs without a success censored at the budget; log-rank "
            f"two-sided, unadjusted, α = {SIGNIFICANCE}).", "",
            "| target | verdict | figures and test |", "|---|---|---|",
            *(f"| {t.name} | **{t.verdict}** | {t.detail} |" for t in targets), ""]
