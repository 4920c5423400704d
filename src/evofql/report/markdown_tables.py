"""Tables III–V and the claims as Markdown (``DIR/tables/tables.md`` of a reproduction, and
the tables and verdicts of ``docs/results.md``, :mod:`evofql.report.results_doc`)."""

from __future__ import annotations

from collections.abc import Sequence

from evofql.analysis.claims import (
    LOGRANK,
    NO_CLAIMS,
    POWER,
    SIGNIFICANCE,
    Claim,
    Comparison,
)
from evofql.analysis.fidelity import fidelity_comparisons
from evofql.analysis.paper_agreement import NO_SUCCESS, paper_agreements
from evofql.analysis.tables import CELL_LEGEND, Table
from evofql.experiments.jobs import PAPER_FLOW_METHOD

COMPARISON_COLUMNS = ("comparison", "n", "statistic", "p", "Holm p", "effect",
                      f"detectable ({POWER:.0%} power)", "needed for the observed effect")
"""Columns of a claim's table of comparisons."""


def table_markdown(table: Table) -> str:
    """One table: a row per model, our cell and the paper's side by side per column."""
    header = ["Model"] + [f"{c.label} {side}" for c in table.columns
                          for side in ("ours", "paper")]
    lines = [f"### {table.title}", "", "| " + " | ".join(header) + " |",
             "|" + "---|" * len(header)]
    for row in table.rows:
        cells = [text for c in table.columns for text in (table.ours(row, c),
                                                          table.paper(row, c))]
        lines.append(f"| {row.label} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def comparisons_markdown(comparisons: Sequence[Comparison]) -> list[str]:
    """The lines of a table of ``comparisons``, one row each (:data:`COMPARISON_COLUMNS`)."""
    return ["| " + " | ".join(COMPARISON_COLUMNS) + " |",
            "|" + "---|" * len(COMPARISON_COLUMNS),
            *("| " + " | ".join(_comparison_cells(c)) + " |" for c in comparisons)]


def _comparison_cells(comparison: Comparison) -> list[str]:
    result = comparison.result
    if result is None:
        return [comparison.label, "no runs", "", "", "", "", "", ""]
    if comparison.test == LOGRANK:
        statistic = f"z = {result.statistic:.2f}"
        effect = ("HR —" if result.hazard_ratio is None else f"HR {result.hazard_ratio:.2f}")
        effect += f"; RMST {result.rmst_difference:+.1f} attempts"
        n = f"{result.n[0]} + {result.n[1]} runs, {result.num_events} successes"
        detectable = "—" if comparison.detectable is None else f"HR {comparison.detectable:.2f}"
        needed = "—" if comparison.needed is None else f"{comparison.needed:.0f} successes"
    else:
        statistic = (f"W⁺ = {result.statistic:g}" if result.paired
                     else f"U = {result.statistic:g}")
        effect = f"r = {result.rank_biserial:+.2f}"
        n = (f"{result.n[0]} pairs of seeds" if result.paired
             else f"{result.n[0]} + {result.n[1]} runs")
        detectable = (f"r beyond ±{comparison.detectable:.2f}" if comparison.detectable <= 1
                      else "no effect detectable at this size" if not comparison.significant
                      else "only an effect near the largest, as here")
        unit = "pairs" if result.paired else "runs per cell"
        needed = "—" if comparison.needed is None else f"{comparison.needed:.0f} {unit}"
    return [comparison.label, n, statistic, f"{result.p_value:.3g}",
            f"{comparison.adjusted_p:.3g}", effect, detectable, needed]


def claims_markdown(claims: Sequence[Claim], *, heading: str = "###") -> str:
    """Each claim's verdict, the test behind it and its comparisons, one table per claim;
    :data:`~evofql.analysis.claims.NO_CLAIMS` where there is none."""
    if not claims:
        return NO_CLAIMS + "\n"
    parts = [f"Tests are two-sided at α = {SIGNIFICANCE:g}, Holm-adjusted over the comparisons "
             "of one claim for one preset (`evofql.analysis.claims`). Effects: HR, Peto's "
             "hazard ratio of the first successes (> 1: the first cell succeeds sooner); "
             "RMST, the difference of the mean attempts to the first success restricted to "
             "the budget (< 0: the first cell is faster); r, the rank-biserial correlation "
             "(> 0: the first cell has more successes; matched-pairs for the Wilcoxon "
             "signed-rank test, which compares cells whose runs share their seeds, as evo and "
             "non evo do: a seed's two runs are one run until the first bred child). "
             f"Detectable: the smallest effect found with {POWER:.0%} power at α/m ('no effect "
             "detectable at this size' where even |r| = 1 is not), and the sample the observed "
             "effect would need (the normal approximations of Schoenfeld for the log-rank "
             "test, of Noether for Mann–Whitney and of the signed-rank statistic for "
             "Wilcoxon: rough guides at a few runs a cell, which an exact test at the extremes "
             "can beat).", ""]
    parts += ["A verdict (`evofql.analysis.claims.verdict_of`): **agrees** when at least one "
              "comparison is significant the claim's way and none the other way, "
              "**disagrees** the reverse, **mixed** when both, else not shown at this sample "
              "size; the same rule scenario by scenario, on that scenario's comparisons (their "
              "p-values adjusted with the whole claim's), says which scenarios an overall "
              "verdict rests on.", ""]
    for claim in claims:
        by_scenario = "; ".join(f"{column}: {verdict}" for column, verdict in claim.by_scenario())
        parts += [f"{heading} {claim.preset}: {claim.claim}: **{claim.verdict}**", "",
                  f"{claim.detail}.", "", f"By scenario: {by_scenario}.", ""]
        if claim.power_note:
            parts += [f"Power: {claim.power_note}.", ""]
        parts += [*comparisons_markdown(claim.comparisons), ""]
    return "\n".join(parts)


def claims_beside_markdown(*reproductions: tuple[str, Sequence[Claim]],
                           presets: Sequence[str], heading: str = "###") -> list[str]:
    """The verdicts of each claim for ``presets[k]`` in the reproduction ``reproductions[k]``
    (its name in ``results/`` and its claims), side by side, overall and scenario by
    scenario; empty where a reproduction has none of the claims."""
    columns = [{claim.claim: claim for claim in claims if claim.preset == preset}
               for (_, claims), preset in zip(reproductions, presets, strict=True)]
    if not all(columns):
        return []

    def verdicts(claim: Claim | None) -> str:
        if claim is None:
            return "not tested"
        by_scenario = "; ".join(f"{column}: {verdict}" for column, verdict in
                                claim.by_scenario())
        return f"**{claim.verdict}** ({by_scenario})"

    header = " | ".join(f"`{preset}` (`results/{name}`)"
                        for (name, _), preset in zip(reproductions, presets, strict=True))
    lines = [f"{heading} The claims on each perception", "",
             "Each claim's verdict for each preset in reproductions of the same design "
             "(scenarios, seeds, budgets), by the rule above: overall, and in brackets "
             "scenario by scenario.", "",
             f"| claim | {header} |", "|---" * (len(presets) + 1) + "|"]
    for text in columns[0]:
        cells = " | ".join(verdicts(column.get(text)) for column in columns)
        lines.append(f"| {text} | {cells} |")
    return [*lines, ""]


def tables_markdown(tables: Sequence[Table], claims: Sequence[Claim]) -> str:
    """The whole document: the legend, every table, then the claims tested and the fidelity
    rows against the preset's (:mod:`~evofql.analysis.fidelity`)."""
    parts = ["# Tables III–V reproduced", "", CELL_LEGEND, ""]
    parts += [table_markdown(t) for t in tables]
    if tables:
        parts += ["## The paper's claims against ours", "", claims_markdown(claims)]
        parts += fidelity_markdown(tables, heading="##")
    return "\n".join(parts).rstrip("\n") + "\n"


def fidelity_markdown(tables: Sequence[Table], *, heading: str = "###") -> list[str]:
    """The section of :func:`fidelity_comparisons` for every table with fidelity rows (Tables
    III and IV of preset ``paper``); empty where there are none."""
    parts = []
    for table in tables:
        if table.number not in (3, 4):
            continue
        comparisons = fidelity_comparisons(table)
        if not comparisons:
            continue
        significant = sum(c.significant for c in comparisons)
        tested = sum(c.result is not None for c in comparisons)
        parts += [f"{heading}# {table.title}: {PAPER_FLOW_METHOD} HS against the preset's "
                  "flow", "", f"{significant} of {tested} comparisons significant at "
                  f"α = {SIGNIFICANCE:g}, Holm-adjusted.", "",
                  *comparisons_markdown(comparisons), ""]
    if not parts:
        return []
    return [f"{heading} The paper's perception against the preset's (fidelity rows)", "",
            "Not a claim of the paper: how much the flow the package uses instead of the "
            "paper's single-scale Horn–Schunck matters to learning "
            "(`evofql.analysis.fidelity`); a fidelity row's seeds are the first of the "
            "preset's row (all of them once the row is complete). HR > 1 or r > 0: the "
            "paper's perception does better.", "", *parts]


REASONS = {
    "agrees": "",
    "flow": "the flow: with the paper's classic HS it agrees",
    "not the flow alone": "not the flow alone: with the paper's classic HS it does not agree "
                          "either; the simulator (MuJoCo here, CoppeliaSim in the paper), the "
                          "robot's model or settings the paper does not give may",
    "no classic row": "untested: no finished run of this cell with the paper's classic HS "
                      "(the fidelity rows are R1's of Tables III–IV; a `paper-classic` "
                      "reproduction runs every cell); the flow, the simulator or settings the "
                      "paper does not give may",
}
"""What a row of :func:`paper_numbers_markdown` says of a reason of
:mod:`evofql.analysis.paper_agreement`."""


def _classic_count(cells) -> str:
    """``; with the paper's classic HS, k of n`` over the cells that have a classic one."""
    classic = [cell for cell in cells if cell.classic is not None]
    if not classic:
        return ""
    agree = sum(bool(cell.classic_reproduced) for cell in classic)
    return f"; with the paper's classic HS, **{agree} of {len(classic)}**"


def paper_numbers_markdown(tables: Sequence[Table], *, heading: str = "###",
                           classic_tables: Sequence[Table] = (),
                           classic_name: str | None = None) -> list[str]:
    """Every value the paper gives for Tables III and V beside ours (preset ``paper``) and
    the paper's own perception's (``classic_tables``, of the reproduction ``classic_name``,
    else the fidelity rows), reproduced or not, and why it may differ; empty where the
    tables hold none of those cells."""
    cells = paper_agreements(tables, classic_tables)
    if not cells:
        return []
    reproduced = sum(cell.reproduced for cell in cells)
    classic_source = ("the fidelity row with the paper's own classic HS for R1 in Table III"
                      if classic_name is None else
                      f"the same cell of `results/{classic_name}`, preset `paper-classic`: the "
                      "paper's own classic HS (its finished runs; for R1 of Table III the "
                      "fidelity rows, the same runs)")
    lines = [f"{heading} The paper's numbers: reproduced or not", "",
             "Each value the paper's text gives for Tables III and V, against our cell of "
             f"preset `paper` and {classic_source} (`evofql.analysis.paper_agreement`). "
             "Reproduced: the paper's number "
             "of attempts lies within our 95 % interval of the Kaplan–Meier median (open "
             f"above where '> B'); the paper's '{NO_SUCCESS}' (no run succeeded) is "
             "reproduced when none of ours succeeded. The paper gives one number a cell and "
             "does not say over how many runs.", "",
             f"**{reproduced} of {len(cells)}** reproduced{_classic_count(cells)}.", "",
             "| Table | Cell | Paper | Ours | Classic HS | Reproduced | Why it may differ |",
             "|---|---|---|---|---|---|---|"]
    for cell in cells:
        classic = "–" if cell.classic is None else (
            f"{cell.classic.text()} ({'agrees' if cell.classic_reproduced else 'differs'})")
        lines.append(f"| {cell.table} | {cell.row.label}, {cell.column.label} | {cell.paper} "
                     f"| {cell.ours.text()} | {classic} | "
                     f"{'yes' if cell.reproduced else '**no**'} | {REASONS[cell.reason]} |")
    return [*lines, ""]
