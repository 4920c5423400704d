"""Two actors against one robot: the comparison of ``results/actors`` by the rule its
``README.md`` states (written before the runs): successes per run, Wilcoxon signed-rank
paired by seed; attempts to the first success, log-rank; "not worse" when neither finds
the actors worse at α = 0.05."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from evofql.analysis.statistics import (
    AttemptsCell,
    CellStats,
    CountComparison,
    SurvivalComparison,
    detectable_paired_rank_biserial,
    first_success,
    logrank_test,
    successes_within,
    wilcoxon_signed_rank_test,
)
from evofql.training.run_dir import RunDir

CELLS = ("one", "two")
"""The folders of ``results/actors``: one robot, two actors."""
ALPHA = 0.05
POWER = 0.8


@dataclass(frozen=True)
class ActorsComparison:
    """The comparison's figures; ``a`` is two actors, ``b`` one robot."""

    seeds: tuple[int, ...]
    """The seeds that finished in both cells."""
    budget: int
    successes: dict[str, CellStats]
    first: dict[str, AttemptsCell]
    successes_test: CountComparison
    """Two actors against one robot, paired by seed."""
    first_test: SurvivalComparison
    detectable_r: float
    """The smallest |paired rank-biserial r| the Wilcoxon test detects (α, 80 % power)."""

    @property
    def worse(self) -> bool:
        """Whether either test finds two actors worse at p < α (the rule)."""
        return ((self.successes_test.p_value < ALPHA and self.successes_test.rank_biserial < 0)
                or (self.first_test.p_value < ALPHA and self.first_test.statistic < 0))

    @property
    def verdict(self) -> str:
        return "worse" if self.worse else "not worse"


def compare_actors(folder: Path) -> ActorsComparison | None:
    """The comparison of the finished runs in ``folder`` (``results/actors``); None when no
    seed finished in both cells."""
    runs = {cell: {int(p.name.removeprefix("seed-")): RunDir(p)
                   for p in sorted((folder / cell).glob("seed-*"))
                   if RunDir(p).is_finished()} for cell in CELLS}
    seeds = tuple(sorted(set(runs["one"]) & set(runs["two"])))
    if not seeds:
        return None
    rows = {cell: [runs[cell][s].read_attempts() for s in seeds] for cell in CELLS}
    budget = min(len(r) for cell in CELLS for r in rows[cell])
    counts = {cell: [successes_within(r, budget) for r in rows[cell]] for cell in CELLS}
    firsts = {cell: [first_success(r, budget) for r in rows[cell]] for cell in CELLS}
    return ActorsComparison(
        seeds=seeds, budget=budget,
        successes={cell: CellStats(tuple(counts[cell]), len(seeds),
                                   sum(c > 0 for c in counts[cell]), seeds) for cell in CELLS},
        first={cell: AttemptsCell(tuple(firsts[cell]), budget) for cell in CELLS},
        successes_test=wilcoxon_signed_rank_test(counts["two"], counts["one"]),
        first_test=logrank_test(firsts["two"], budget, firsts["one"], budget),
        detectable_r=detectable_paired_rank_biserial(len(seeds), alpha=ALPHA, power=POWER))
