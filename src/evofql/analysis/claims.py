"""The paper's three claims (Sections IV–V), each tested on one preset's tables.

(a) R1 needs fewer attempts than R0 (Table III): per scenario and evolution variant, R1's
    attempts to the first success against R0's, by the log-rank test, runs without a
    success censored at the budget; effect sizes Peto's hazard ratio of R1 over R0 (> 1:
    R1 succeeds sooner) and the difference of the restricted mean attempts.
(b) Evolution finds more solutions (Table IV): per scenario and reward, the successes per
    run within the budget, evo against non evo, by the Mann–Whitney U test; effect size the
    rank-biserial correlation (> 0: evo has more).
(c) Starting from the previous scenario's model does not help (Table V): per transfer and
    evolution variant, the transferred runs against R1 from scratch on the target scenario
    (Table III's runs), by the log-rank test; hazard ratio of transferred over scratch.

Every test is two-sided at :data:`SIGNIFICANCE`, its p-values Holm-adjusted over the
comparisons of one claim for one preset (the chance of any false "significant" among them is
at most :data:`SIGNIFICANCE`; claims and presets are not adjusted for each other). A
comparison where a cell has no finished run is listed and not tested. The fidelity rows of
Tables III–IV (preset ``paper`` with the paper's own flow) are shown, not tested: each claim
compares the main rows only (:mod:`~evofql.analysis.fidelity` compares them with the
preset's own rows). So are the columns of scenario files
(:mod:`~evofql.experiments.scenario_files`): the claims are the paper's, about its scenarios,
and are tested on those only; a table without any of them tests no claim, and a claim's
detail names the files' columns it left out.

The verdict of a claim for a preset, from its comparisons significant after the adjustment:
**agrees** when at least one goes the claim's way and none against it; **disagrees** the
reverse; **mixed** when both occur; otherwise **not shown at this sample size**, with a power
note: the smallest effect the comparisons could detect with :data:`POWER` at the
per-comparison level α/m (Holm's first step), and the sample the largest observed effect
would need. Claim (c) asserts the absence of a benefit, which no test can show: it agrees
when the transferred runs are significantly *slower* (what the paper observed: transfer took
more attempts), disagrees when significantly faster, and is otherwise not shown (an
equivalence test would need a margin the paper does not give).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass

from evofql.analysis.cells import Column, ModelRow, ScenarioColumn
from evofql.analysis.statistics import (
    CountComparison,
    SurvivalComparison,
    detectable_hazard_ratio,
    detectable_paired_rank_biserial,
    detectable_rank_biserial,
    events_needed,
    holm_adjusted,
    logrank_test,
    mann_whitney_test,
    pairs_needed_rank_biserial,
    runs_needed_rank_biserial,
    wilcoxon_signed_rank_test,
)
from evofql.analysis.tables import Table
from evofql.experiments.jobs import MODELS

SIGNIFICANCE = 0.05
"""Family-wise level of each claim for each preset (two-sided tests, Holm-adjusted)."""
POWER = 0.8
"""The power of the power notes."""
CLAIMS = {3: "R1 needs fewer attempts than R0 (Table III)",
          4: "evolution finds more solutions (Table IV)",
          5: "starting from the previous scenario's model does not help (Table V)"}
"""Each claim by the table that tests it."""
TESTS = {3: "log-rank test of the attempts to the first success, R1 against R0",
         4: "Wilcoxon signed-rank test of the successes per run, evo against non evo, paired "
            "by seed (a seed's two runs are one run until the first bred child)",
         5: "log-rank test of the attempts to the first success, transferred against from "
            "scratch"}
"""The test behind each claim, by table."""
NOT_SHOWN = "not shown at this sample size"
NO_CLAIMS = ("No claim is tested: the claims are the paper's, about its scenarios and its "
             "four models, and these tables have scenario files only, or not every model.")
"""What the outputs say where :func:`check_claims` finds no table to test."""
LOGRANK, MANN_WHITNEY, WILCOXON = "log-rank", "Mann–Whitney U", "Wilcoxon signed-rank"


@dataclass(frozen=True)
class Comparison:
    """One test between two cells of a table."""

    label: str
    """``Scenario 2 (s-curve), evo: R1 against R0``."""
    test: str
    """:data:`LOGRANK`, :data:`MANN_WHITNEY` or :data:`WILCOXON`."""
    result: SurvivalComparison | CountComparison | None
    """None: a cell has no finished run, nothing tested."""
    for_claim: bool | None
    """Whether the observed effect goes the claim's way; None without a direction (no
    effect, or not tested)."""
    adjusted_p: float | None = None
    """Holm-adjusted over the claim's tested comparisons."""
    detectable: float | None = None
    """The smallest effect (hazard ratio ≥ 1 or |rank-biserial r|) detectable with
    :data:`POWER` at level α/m; None where none is (no first success at all)."""
    needed: float | None = None
    """Events (log-rank, both cells), runs per cell (Mann–Whitney) or pairs (Wilcoxon) that
    the observed effect would need to be detected with :data:`POWER` at level α/m; None for
    no effect."""
    scenario: str | None = None
    """The label of the table's column (scenario or transfer) it compares in."""

    @property
    def significant(self) -> bool:
        return self.adjusted_p is not None and self.adjusted_p < SIGNIFICANCE

    @property
    def effect(self) -> float | None:
        """The hazard ratio or the rank-biserial correlation."""
        if isinstance(self.result, SurvivalComparison):
            return self.result.hazard_ratio
        return None if self.result is None else self.result.rank_biserial


@dataclass(frozen=True)
class Claim:
    """One of the paper's claims, tested on one preset's table."""

    preset: str
    claim: str
    verdict: str
    """"agrees", "disagrees", "mixed" or :data:`NOT_SHOWN`."""
    detail: str
    """One line: how many comparisons were significant, and which way."""
    comparisons: tuple[Comparison, ...] = ()
    power_note: str = ""
    """Where the claim is not shown: what these comparisons could have detected."""

    def by_scenario(self) -> list[tuple[str, str]]:
        """(column, verdict) for each column of the table, by :func:`verdict_of` over that
        column's comparisons (their p-values Holm-adjusted with the whole claim's): the
        scenarios an overall verdict rests on, and those it does not."""
        columns = dict.fromkeys(c.scenario for c in self.comparisons if c.scenario)
        return [(column, verdict_of([c for c in self.comparisons if c.scenario == column]))
                for column in columns]


def survival_comparison(label: str, a, b, for_claim_when_faster: bool) -> Comparison:
    """The log-rank test of two :class:`AttemptsCell` s, ``a`` against ``b``; it goes the
    claim's way when ``a`` succeeds sooner, if ``for_claim_when_faster``. Untested (no
    result) where a cell has no finished run."""
    if not a.seeds or not b.seeds:
        return Comparison(label, LOGRANK, None, None)
    result = logrank_test(a.first_successes, a.budget, b.first_successes, b.budget)
    ratio = result.hazard_ratio
    direction = None if ratio is None or ratio == 1 else (ratio > 1) == for_claim_when_faster
    return Comparison(label, LOGRANK, result, direction)


def count_comparison(label: str, a, b) -> Comparison:
    """The Mann–Whitney U test of two :class:`CellStats`, ``a`` against ``b``; it goes the
    claim's way when ``a`` has more. Untested where a cell has no finished run."""
    if not a.seeds or not b.seeds:
        return Comparison(label, MANN_WHITNEY, None, None)
    result = mann_whitney_test(a.values, b.values)
    direction = None if result.rank_biserial == 0 else result.rank_biserial > 0
    return Comparison(label, MANN_WHITNEY, result, direction)


def paired_count_comparison(label: str, a, b) -> Comparison:
    """The Wilcoxon signed-rank test of two :class:`CellStats` paired by seed (the seeds of
    both, :attr:`CellStats.run_seeds`), ``a`` against ``b``; it goes the claim's way when
    ``a`` has more. Untested where the cells share no seed."""
    by_seed_b = dict(zip(b.run_seeds, b.values, strict=True))
    pairs = [(value, by_seed_b[seed]) for seed, value in zip(a.run_seeds, a.values, strict=True)
             if seed in by_seed_b]
    if not pairs:
        return Comparison(label, WILCOXON, None, None)
    result = wilcoxon_signed_rank_test([p[0] for p in pairs], [p[1] for p in pairs])
    direction = None if result.rank_biserial == 0 else result.rank_biserial > 0
    return Comparison(label, WILCOXON, result, direction)


def _tested_columns(table: Table) -> list[Column]:
    """The columns of ``table`` that its claim is tested on: the paper's scenarios."""
    return [c for c in table.columns if not isinstance(c, ScenarioColumn) or c.in_paper]


def _comparisons(table: Table) -> list[Comparison]:
    """The claim's comparisons of ``table``, in table order."""
    found = []
    for column in _tested_columns(table):
        if table.number == 3:
            for evolution in (False, True):
                found.append(dataclasses.replace(survival_comparison(
                    f"{column.label}, {'evo' if evolution else 'non evo'}: R1 against R0",
                    table.cells[(ModelRow("r1", evolution), column)][0],
                    table.cells[(ModelRow("r0", evolution), column)][0], True),
                    scenario=column.label))
        elif table.number == 4:
            for reward in ("r0", "r1"):
                found.append(dataclasses.replace(paired_count_comparison(
                    f"{column.label}, {reward.upper()}: evo against non evo",
                    table.cells[(ModelRow(reward, True), column)][0],
                    table.cells[(ModelRow(reward, False), column)][0]),
                    scenario=column.label))
        else:
            for evolution in (False, True):
                found.append(dataclasses.replace(survival_comparison(
                    f"{column.label}, {'evo' if evolution else 'non evo'}: transferred "
                    "against from scratch",
                    table.cells[(ModelRow("r1", evolution), column)][0],
                    table.cells[(ModelRow("r1", evolution, scratch_baseline=True), column)][0],
                    False), scenario=column.label))
    return found


def holm_with_power(found: Sequence[Comparison]) -> list[Comparison]:
    """``found`` with the tested ones' p-values Holm-adjusted together and their power
    figures at α/m (:func:`_with_power`); the untested as they are."""
    tested = [c for c in found if c.result is not None]
    level = SIGNIFICANCE / max(len(tested), 1)
    adjusted = iter(holm_adjusted([c.result.p_value for c in tested]))
    return [c if c.result is None else _with_power(c, next(adjusted), level) for c in found]


def _with_power(comparison: Comparison, adjusted_p: float, level: float) -> Comparison:
    result = comparison.result
    if isinstance(result, SurvivalComparison):
        detectable = detectable_hazard_ratio(result.num_events, alpha=level, power=POWER)
        needed = (None if result.hazard_ratio is None
                  else events_needed(result.hazard_ratio, alpha=level, power=POWER))
    elif result.paired:
        detectable = detectable_paired_rank_biserial(result.n[0], alpha=level, power=POWER)
        needed = pairs_needed_rank_biserial(result.rank_biserial, alpha=level, power=POWER)
    else:
        detectable = detectable_rank_biserial(*result.n, alpha=level, power=POWER)
        needed = runs_needed_rank_biserial(result.rank_biserial, alpha=level, power=POWER)
    return dataclasses.replace(comparison, adjusted_p=adjusted_p, detectable=detectable,
                               needed=needed)


def _power_note(tested: Sequence[Comparison], level: float) -> str:
    if not tested:
        return "no comparison could be tested: no finished runs"
    survival = tested[0].test == LOGRANK
    paired = tested[0].test == WILCOXON
    detectable = [c.detectable for c in tested if c.detectable is not None]
    what = "hazard ratio" if survival else "|rank-biserial r|"
    reachable = [d for d in detectable if survival or d <= 1]
    if not survival and not reachable:
        size = (f"{min(c.result.n[0] for c in tested)} pairs of seeds" if paired
                else f"{min(min(c.result.n) for c in tested)} runs a cell")
        note = (f"with {POWER:.0%} power at α/m = {level:.3g} no effect is detectable at "
                f"this size ({size}: not even |rank-biserial r| = 1, by the normal "
                "approximation)")
        rejected = sum(c.significant for c in tested)
        if rejected:
            note += (f"; the exact test still rejects where nearly every "
                     f"{'pair' if paired else 'run'} goes one way, as {rejected} of these "
                     "comparisons do")
    elif reachable:
        reach = (f"{what} ≥ {min(reachable):.2f}" if min(reachable) == max(reachable)
                 else f"{what} ≥ {min(reachable):.2f} to {max(reachable):.2f}")
        note = (f"with {POWER:.0%} power at α/m = {level:.3g} these comparisons detect a "
                f"{reach}")
        if len(reachable) < len(detectable):
            note += f" ({len(detectable) - len(reachable)} of them no effect at this size)"
    else:
        note = "no run of either cell succeeded in any comparison, so nothing is detectable"
    with_effect = [c for c in tested if c.needed is not None]
    if with_effect:
        strongest = min(with_effect, key=lambda c: c.needed)
        unit = ("first successes in the two cells" if survival
                else "pairs of seeds" if paired else "runs per cell")
        shown = (f"hazard ratio {strongest.effect:.2f}" if survival
                 else f"r = {strongest.effect:.2f}")
        note += (f"; the strongest observed effect ({shown}, {strongest.label}) would need "
                 f"about {strongest.needed:.0f} {unit}")
    return note


def verdict_of(comparisons: Sequence[Comparison]) -> str:
    """The rule of a verdict: "agrees" when at least one comparison is significant (Holm-
    adjusted over the claim) the claim's way and none the other way, "disagrees" the
    reverse, "mixed" when both, else :data:`NOT_SHOWN`."""
    significant = [c for c in comparisons if c.result is not None and c.significant]
    yes = sum(c.for_claim is True for c in significant)
    no = sum(c.for_claim is False for c in significant)
    if yes and no:
        return "mixed"
    if yes:
        return "agrees"
    if no:
        return "disagrees"
    return NOT_SHOWN


def judge_claim(table: Table) -> Claim:
    """The claim of ``table`` (:data:`CLAIMS`) for its preset, with its comparisons."""
    found = holm_with_power(_comparisons(table))
    tested = [c for c in found if c.result is not None]
    level = SIGNIFICANCE / max(len(tested), 1)
    significant = [c for c in tested if c.significant]
    yes = sum(c.for_claim is True for c in significant)
    no = sum(c.for_claim is False for c in significant)
    verdict = verdict_of(found)
    detail = (f"{TESTS[table.number]}; of {len(tested)} comparisons tested "
              f"({len(found) - len(tested)} without runs), {yes} significant for the claim "
              f"and {no} against it at α = {SIGNIFICANCE:g}, Holm-adjusted")
    left_out = [c.scenario for c in table.columns if c not in _tested_columns(table)]
    if left_out:
        detail += (f"; tested on the paper's scenarios only: the columns of the scenario "
                   f"files {', '.join(left_out)} are shown, not tested")
    note = _power_note(tested, level) if verdict == NOT_SHOWN else ""
    return Claim(table.preset, CLAIMS[table.number], verdict, detail, tuple(found), note)


def check_claims(tables: Sequence[Table]) -> list[Claim]:
    """The paper's three claims, one per table and preset, from our tables; none from a
    table with none of the paper's scenarios (scenario files only), nor from a Table III or
    IV without every model (``reproduce --models``): the claims compare them."""
    every_model = {ModelRow(reward, evolution) for reward, evolution in MODELS}
    return [judge_claim(table) for table in tables if _tested_columns(table)
            and (table.number == 5 or every_model <= set(table.rows))]
