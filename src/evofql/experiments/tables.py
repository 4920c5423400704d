"""Tables III, IV and V of Section IV over seeds, beside the paper's values.

Per cell, over the seeds whose run finished:

- Table III (attempts to the first success; scenario 3: the first attempt within 10 % of
  the initial distance, the ``maze`` scenario's own success rule): the median over the seeds
  that succeeded within the budget, its bootstrap 95 % interval, and the share of seeds that
  succeeded; "N/A" where no seed did (the paper's own notation).
- Table IV (solutions within the budget): the median number of successful attempts per
  run and of *distinct* ones (:mod:`~evofql.experiments.frechet`), each with its interval,
  over every seed (zero included), and the share of seeds with at least one.
- Table V (transfer, R1): as Table III, on runs started from the previous scenario's final
  Q-table; beside them, for comparison, R1 from scratch on the same scenario (Table III's
  runs, marked as ours: the paper's Table V has no such rows).

The interval is the percentile bootstrap of the median: :data:`BOOTSTRAP_RESAMPLES`
resamples of the seeds with replacement, from ``numpy.random.default_rng(BOOTSTRAP_SEED)``,
so the same runs always give the same table.
"""

from __future__ import annotations

import csv
import io
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from evofql.experiments.frechet import count_distinct
from evofql.experiments.jobs import (
    MODELS,
    Job,
    PlanSettings,
    is_finished,
    run_key,
    transfer_group,
)
from evofql.training.run_dir import RunDir

BOOTSTRAP_RESAMPLES = 2000
BOOTSTRAP_SEED = 0
NOT_GIVEN = "not given"
"""A cell the paper's text does not give (missing from the extracted tables)."""
SCENARIO_LABELS = {"curve": "Scenario 1", "s-curve": "Scenario 2", "maze": "Scenario 3"}
TRANSFER_LABELS = {("curve", "s-curve"): "Scenario 1 to 2", ("s-curve", "maze"): "Scenario 2 to 3"}
TITLES = {3: "Table III: attempts to reach a solution",
          4: "Table IV: solutions within the budget (ability to continue learning)",
          5: "Table V: attempts to reach a solution from a model trained in the previous "
             "scenario (R1)"}


def model_label(reward: str, evolution: bool) -> str:
    return f"{reward.upper()} {'evo' if evolution else 'non evo'}"


SCRATCH_SUFFIX = ", from scratch (ours)"
PAPER_VALUES: dict[int, dict[tuple[str, str], str]] = {
    3: {("R0 non evo", "Scenario 1"): NOT_GIVEN, ("R0 non evo", "Scenario 2"): "14",
        ("R0 non evo", "Scenario 3"): "N/A",
        ("R1 non evo", "Scenario 1"): NOT_GIVEN, ("R1 non evo", "Scenario 2"): NOT_GIVEN,
        ("R1 non evo", "Scenario 3"): "N/A",
        ("R0 evo", "Scenario 1"): NOT_GIVEN, ("R0 evo", "Scenario 2"): "28",
        ("R0 evo", "Scenario 3"): "15",
        ("R1 evo", "Scenario 1"): NOT_GIVEN, ("R1 evo", "Scenario 2"): "12",
        ("R1 evo", "Scenario 3"): "N/A"},
    4: {},
    5: {("R1 non evo", "Scenario 1 to 2"): NOT_GIVEN, ("R1 non evo", "Scenario 2 to 3"): "N/A",
        ("R1 evo", "Scenario 1 to 2"): "46", ("R1 evo", "Scenario 2 to 3"): "N/A"},
}
"""The paper's Tables III–V as its text gives them. The extracted tables lack some cells
(Table III's whole Scenario 1 column and R1 non evo on scenario 2; all of Table IV; R1 non
evo 1 → 2 in Table V): those are :data:`NOT_GIVEN`, never guessed. The text says that only
R0 evo came within 10 % in scenario 3, that the evolutionary models found more solutions,
and that transfer took more attempts on scenario 2 and none reached scenario 3."""


@dataclass(frozen=True)
class CellStats:
    """One statistic of one cell over seeds."""

    values: tuple[float, ...]
    """The numbers the median is taken over (Table III: the seeds that succeeded)."""
    seeds: int
    """Seeds whose run finished."""
    succeeded: int
    """Seeds that reached at least one solution within the budget."""

    @property
    def median(self) -> float | None:
        return float(np.median(self.values)) if self.values else None

    @property
    def interval(self) -> tuple[float, float] | None:
        return bootstrap_median_interval(self.values) if self.values else None

    def text(self) -> str:
        """``12 [8, 15] 3/5`` (median [95 % interval], seeds succeeded / seeds), or N/A."""
        share = f"{self.succeeded}/{self.seeds}"
        if self.median is None or self.succeeded == 0:
            return f"N/A {share}" if self.seeds else "no runs"
        low, high = self.interval
        return f"{_number(self.median)} [{_number(low)}, {_number(high)}] {share}"


def _number(value: float) -> str:
    return f"{value:.0f}" if float(value).is_integer() else f"{value:.1f}"


def bootstrap_median_interval(values: Sequence[float], *, resamples: int = BOOTSTRAP_RESAMPLES,
                              seed: int = BOOTSTRAP_SEED) -> tuple[float, float]:
    """Percentile bootstrap 95 % interval of the median of ``values``."""
    data = np.asarray(values, dtype=float)
    rng = np.random.default_rng(seed)
    medians = np.median(rng.choice(data, size=(resamples, len(data)), replace=True), axis=1)
    low, high = np.percentile(medians, [2.5, 97.5])
    return float(low), float(high)


def first_success(rows: Sequence[dict[str, str]], budget: int) -> int | None:
    """1-based attempt of the first success among the first ``budget`` attempts."""
    for row in rows[:budget]:
        if row["outcome"] == "success":
            return int(row["attempt"])
    return None


def success_trajectories(run_dir: Path, rows: Sequence[dict[str, str]]) -> list[np.ndarray]:
    """(steps, 2) positions of every successful attempt of a run, in attempt order."""
    run = RunDir(run_dir)
    return [run.trajectory_xy(int(r["attempt"])) for r in rows if r["outcome"] == "success"]


def attempts_cell(runs: Sequence[tuple[Job, list[dict[str, str]]]]) -> CellStats:
    """Table III / V: attempts to the first success over the finished runs of a cell."""
    firsts = [first_success(rows, job.num_attempts) for job, rows in runs]
    hits = tuple(float(f) for f in firsts if f is not None)
    return CellStats(hits, len(runs), len(hits))


def solutions_cells(runs: Sequence[tuple[Job, list[dict[str, str]]]]
                    ) -> tuple[CellStats, CellStats]:
    """Table IV: (solutions, distinct solutions) per run within the budget."""
    solutions, distinct = [], []
    for job, rows in runs:
        within = rows[:job.num_attempts]
        solutions.append(float(sum(r["outcome"] == "success" for r in within)))
        distinct.append(float(count_distinct(success_trajectories(Path(job.run_dir), within))))
    succeeded = sum(s > 0 for s in solutions)
    return (CellStats(tuple(solutions), len(runs), succeeded),
            CellStats(tuple(distinct), len(runs), succeeded))


@dataclass(frozen=True)
class Table:
    """One of Tables III–V for one preset: rows × columns of cells, and the paper's values."""

    number: int
    preset: str
    rows: tuple[str, ...]
    columns: tuple[str, ...]
    cells: dict[tuple[str, str], tuple[CellStats, ...]]
    """(row, column) → (the statistic,) or, for Table IV, (solutions, distinct solutions)."""

    @property
    def title(self) -> str:
        return f"{TITLES[self.number]}, preset '{self.preset}'"

    def paper(self, row: str, column: str) -> str:
        if row.endswith(SCRATCH_SUFFIX):
            return "(not in Table V)"
        return PAPER_VALUES[self.number].get((row, column.split(" (")[0]), NOT_GIVEN)

    def ours(self, row: str, column: str) -> str:
        stats = self.cells[(row, column)]
        if self.number == 4:
            return f"{stats[0].text()}; distinct {stats[1].text()}"
        return stats[0].text()


def _finished_runs(jobs: dict[str, Job], keys: Sequence[str]
                   ) -> list[tuple[Job, list[dict[str, str]]]]:
    return [(jobs[k], RunDir(jobs[k].run_dir).read_attempts()) for k in keys
            if k in jobs and is_finished(jobs[k])]


def build_tables(settings: PlanSettings, jobs: Sequence[Job]) -> list[Table]:
    """Every table of ``settings``, one per preset, from the finished runs of ``jobs``."""
    by_key = {job.key: job for job in jobs}
    seeds = range(settings.num_seeds)
    tables = []
    for preset in settings.presets:
        def keys(group: str, reward: str, evolution: bool, preset: str = preset) -> list[str]:
            return [run_key(preset, group, reward, evolution, s) for s in seeds]

        columns = tuple(f"{SCENARIO_LABELS[s]} ({s})" for s in settings.scenarios)
        rows = tuple(model_label(r, e) for r, e in MODELS)
        for number in (3, 4):
            if number not in settings.tables:
                continue
            cells = {}
            for reward, evolution in MODELS:
                for scenario, column in zip(settings.scenarios, columns, strict=True):
                    runs = _finished_runs(by_key, keys(scenario, reward, evolution))
                    cells[(model_label(reward, evolution), column)] = (
                        (attempts_cell(runs),) if number == 3 else solutions_cells(runs))
            tables.append(Table(number, preset, rows, columns, cells))
        transfers = settings.transfers()
        if transfers:
            columns = tuple(TRANSFER_LABELS[t] for t in transfers)
            rows, cells = [], {}
            for evolution in (False, True):
                label = model_label("r1", evolution)
                rows += [label, label + SCRATCH_SUFFIX]
                for (source, target), column in zip(transfers, columns, strict=True):
                    moved = _finished_runs(by_key, keys(transfer_group(source, target), "r1",
                                                        evolution))
                    cells[(label, column)] = (attempts_cell(moved),)
                    scratch = _finished_runs(by_key, keys(target, "r1", evolution))
                    cells[(label + SCRATCH_SUFFIX, column)] = (attempts_cell(scratch),)
            tables.append(Table(5, preset, tuple(rows), columns, cells))
    return tables


CSV_FIELDS = ("table", "preset", "model", "column", "metric", "seeds", "succeeded", "share",
              "median", "ci_low", "ci_high", "ours", "paper")


def tables_csv(tables: Sequence[Table]) -> str:
    """All tables in one long CSV: one line per cell and statistic."""
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=CSV_FIELDS, lineterminator="\n")
    writer.writeheader()
    for table in tables:
        metrics = ("solutions", "distinct solutions") if table.number == 4 else (
            "attempts to first success",)
        for row in table.rows:
            for column in table.columns:
                for metric, stats in zip(metrics, table.cells[(row, column)], strict=True):
                    interval = stats.interval if stats.succeeded else None
                    writer.writerow({
                        "table": table.number, "preset": table.preset, "model": row,
                        "column": column, "metric": metric, "seeds": stats.seeds,
                        "succeeded": stats.succeeded,
                        "share": f"{stats.succeeded / stats.seeds:.3f}" if stats.seeds else "",
                        "median": "" if interval is None else f"{stats.median:g}",
                        "ci_low": "" if interval is None else f"{interval[0]:g}",
                        "ci_high": "" if interval is None else f"{interval[1]:g}",
                        "ours": stats.text(), "paper": table.paper(row, column)})
    return buffer.getvalue()


CELL_LEGEND = ("Cells: median [bootstrap 95 % interval] and seeds that succeeded / seeds "
               "finished; N/A: no seed succeeded within the budget. Paper: the value its text "
               f"gives, '{NOT_GIVEN}' where the extracted table lacks it.")


def table_markdown(table: Table) -> str:
    header = ["Model"] + [f"{c} {side}" for c in table.columns for side in ("ours", "paper")]
    lines = [f"### {table.title}", "", "| " + " | ".join(header) + " |",
             "|" + "---|" * len(header)]
    for row in table.rows:
        cells = [text for c in table.columns for text in (table.ours(row, c),
                                                          table.paper(row, c))]
        lines.append(f"| {row} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def tables_markdown(tables: Sequence[Table], claims: Sequence[Claim]) -> str:
    parts = ["# Tables III–V reproduced", "", CELL_LEGEND, ""]
    parts += [table_markdown(t) for t in tables]
    if claims:
        parts += ["## The paper's claims against ours", ""]
        parts += [f"- **{c.preset}**: {c.claim}: **{c.verdict}** ({c.detail})" for c in claims]
    return "\n".join(parts) + "\n"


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
    share_a, share_b = a.succeeded / a.seeds, b.succeeded / b.seeds
    if share_a != share_b:
        return share_a > share_b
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


def check_claims(tables: Sequence[Table]) -> list[Claim]:
    """The paper's three claims (Sections IV–V), per preset, from our tables."""
    claims = []
    for table in tables:
        outcomes: list[bool | None] = []
        if table.number == 3:
            for evolution in ("non evo", "evo"):
                for column in table.columns:
                    outcomes.append(_attempts_better(table.cells[(f"R1 {evolution}", column)][0],
                                                     table.cells[(f"R0 {evolution}", column)][0]))
            claims.append(_verdict(table.preset, "R1 learns in fewer attempts than R0 "
                                   "(Table III)", outcomes, "scenario × evo comparisons"))
        elif table.number == 4:
            for reward in ("R0", "R1"):
                for column in table.columns:
                    evo = table.cells[(f"{reward} evo", column)][0]
                    plain = table.cells[(f"{reward} non evo", column)][0]
                    if not evo.seeds or not plain.seeds or evo.median == plain.median:
                        outcomes.append(None)
                    else:
                        outcomes.append(evo.median > plain.median)
            claims.append(_verdict(table.preset, "evolution finds more solutions (Table IV)",
                                   outcomes, "scenario × reward comparisons"))
        elif table.number == 5:
            for row in ("R1 non evo", "R1 evo"):
                for column in table.columns:
                    moved = table.cells[(row, column)][0]
                    scratch = table.cells[(row + SCRATCH_SUFFIX, column)][0]
                    if not moved.seeds or not scratch.seeds:
                        outcomes.append(None)
                    else:  # no difference also means that the transfer did not help
                        outcomes.append(_attempts_better(moved, scratch) is not True)
            claims.append(_verdict(table.preset, "starting from the previous scenario's model "
                                   "does not help (Table V)", outcomes,
                                   "transfer × evo comparisons"))
    return claims
