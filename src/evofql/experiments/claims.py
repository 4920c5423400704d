"""The paper's three claims (Sections IV–V), checked on our tables.

1. R1 learns in fewer attempts than R0 (Table III);
2. the evolutionary layer finds more solutions (Table IV);
3. starting from the previous scenario's model does not help (Table V).

Each comparison of two cells agrees, disagrees or shows no difference; a claim's verdict
sums them up per preset.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from evofql.experiments.cells import Column, ModelRow
from evofql.experiments.statistics import CellStats
from evofql.experiments.tables import Table


@dataclass(frozen=True)
class Claim:
    """One of the paper's claims, checked on one preset's tables."""

    preset: str
    claim: str
    verdict: str
    """"agrees", "disagrees", "mixed" or "no evidence"."""
    detail: str


def _attempts_better(a: CellStats, b: CellStats) -> bool | None:
    """Whether ``a`` learns sooner than ``b`` (more seeds succeed, or as many and a smaller
    median); None when neither differs or neither succeeded."""
    if not a.seeds or not b.seeds:
        return None
    if a.share != b.share:
        return a.share > b.share
    if a.succeeded == 0 or a.median == b.median:
        return None
    return a.median < b.median


def _verdict(preset: str, claim: str, outcomes: Sequence[bool | None], what: str) -> Claim:
    yes, no = outcomes.count(True), outcomes.count(False)
    ties = len(outcomes) - yes - no
    if yes == no == 0:
        verdict = "no evidence"
    elif yes and not no:
        verdict = "agrees"
    elif no and not yes:
        verdict = "disagrees"
    else:
        verdict = "mixed"
    return Claim(preset, claim, verdict, f"of {len(outcomes)} {what}: {yes} agree, {no} "
                                          f"disagree, {ties} show no difference")


def _first(table: Table, row: ModelRow, column: Column) -> CellStats:
    return table.cells[(row, column)][0]


def check_claims(tables: Sequence[Table]) -> list[Claim]:
    """The paper's three claims, one per table and preset, from our tables."""
    claims = []
    for table in tables:
        outcomes: list[bool | None] = []
        if table.number == 3:
            for evolution in (False, True):
                for column in table.columns:
                    outcomes.append(_attempts_better(
                        _first(table, ModelRow("r1", evolution), column),
                        _first(table, ModelRow("r0", evolution), column)))
            claims.append(_verdict(table.preset, "R1 learns in fewer attempts than R0 "
                                   "(Table III)", outcomes, "scenario × evo comparisons"))
        elif table.number == 4:
            for reward in ("r0", "r1"):
                for column in table.columns:
                    evo = _first(table, ModelRow(reward, True), column)
                    plain = _first(table, ModelRow(reward, False), column)
                    if not evo.seeds or not plain.seeds or evo.median == plain.median:
                        outcomes.append(None)
                    else:
                        outcomes.append(evo.median > plain.median)
            claims.append(_verdict(table.preset, "evolution finds more solutions (Table IV)",
                                   outcomes, "scenario × reward comparisons"))
        elif table.number == 5:
            for evolution in (False, True):
                for column in table.columns:
                    moved = _first(table, ModelRow("r1", evolution), column)
                    scratch = _first(table, ModelRow("r1", evolution, scratch_baseline=True),
                                     column)
                    if not moved.seeds or not scratch.seeds:
                        outcomes.append(None)
                    else:  # no difference also means that the transfer did not help
                        outcomes.append(_attempts_better(moved, scratch) is not True)
            claims.append(_verdict(table.preset, "starting from the previous scenario's model "
                                   "does not help (Table V)", outcomes,
                                   "transfer × evo comparisons"))
    return claims
