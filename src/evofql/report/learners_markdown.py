"""The learners section of ``docs/results.md``: PPO against the paper's method and our
navigator within 50 and within 500 attempts (:mod:`evofql.analysis.learners_table`), as
Markdown."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from evofql.analysis.learners_table import (
    HORIZONS,
    NAVIGATOR,
    cells,
    learners,
    navigator_comparisons,
    per_seed,
    prefix_matches,
    safety_routines,
)
from evofql.experiments.learner_runs import LearnerRun, runs_with_reproductions
from evofql.report.markdown_tables import comparisons_markdown


def per_seed_markdown(runs: Sequence[LearnerRun], scenarios: Sequence[str], horizon: int
                      ) -> list[str]:
    """A table of every run of at least ``horizon`` attempts, a column per seed: its
    successes within the horizon and, in brackets, the attempt of its first ('–': none);
    empty without such runs."""
    table = {(learner, scenario): per_seed(runs, learner, scenario, horizon)
             for learner in learners(runs) for scenario in scenarios}
    seeds = sorted({seed for found in table.values() for seed in found})
    if not seeds:
        return []
    parts = [f"Seed by seed within {horizon} attempts: successes (attempt of the first "
             "success; '–': none), a blank where that seed has no finished run that long.", "",
             "| learner | scenario | " + " | ".join(f"seed {seed}" for seed in seeds) + " |",
             "|---" * (len(seeds) + 2) + "|"]
    for (learner, scenario), found in table.items():
        if found:
            entries = [f"{found[seed][0]} ({found[seed][1] or '–'})" if seed in found else ""
                       for seed in seeds]
            parts.append(f"| `{learner}` | `{scenario}` | " + " | ".join(entries) + " |")
    return [*parts, ""]


def safety_line(routines: dict[str, tuple[float | None, ...]]) -> str:
    """The sonar safety routine each learner drove with, in one sentence."""
    def said(distances: tuple[float | None, ...]) -> str:
        return " and ".join("off" if d is None else f"on below {d:g} m" for d in distances)

    return ("The sonar safety routine (Section V's hybrid extension; PPO has none): "
            + "; ".join(f"`{learner}` {said(distances)}"
                        for learner, distances in sorted(routines.items())) + ".")


def learners_markdown(root: Path, reproductions: Sequence[Path] = (), *,
                      figure: str | None = None) -> list[str]:
    """The section's lines for the runs under ``root``, with the FQL runs of the exported
    ``reproductions`` (:func:`reproduction_runs`) on the scenarios the learner runs cover,
    and the picture of their first successes at ``figure`` (a path relative to the
    document), if given; none without finished learner runs."""
    runs, lenders, scenarios = runs_with_reproductions(root, reproductions)
    if not runs:
        return []
    budgets = sorted({r.budget for r in runs})
    parts = [f"## Learners within {' and '.join(map(str, HORIZONS))} attempts "
             f"(`results/{Path(root).name}`)", "",
             "Attempts to the first success: Kaplan–Meier median [95 % interval], a run "
             "without a success censored at the horizon ('> H': not reached), then seeds "
             "that succeeded / seeds. Successes: per run within the horizon, median "
             "[bootstrap 95 % interval]. Each cell from the longest runs that cover its "
             "horizon (`evofql.analysis.learners_table`); budgets present: "
             + ", ".join(map(str, budgets)) + "."
             + (" The `fql-<preset>` runs of 50 attempts are the reproduction's R1 evo from "
                "scratch (" + ", ".join(f"`results/{path.name}`" for path in lenders)
                + ")." if lenders else ""), ""]
    matching, compared = prefix_matches(runs)
    if compared:
        parts += [f"Bit for bit: {matching} of {compared} shorter runs have the same "
                  "attempts.csv as the first attempts of the longer run of their seed.", ""]
    parts += [safety_line(safety_routines(runs)), ""]
    if figure:
        parts += [f"![The share of runs with a first success by each attempt (Kaplan–Meier), "
                  f"per learner, within {' and within '.join(map(str, HORIZONS))} attempts]"
                  f"({figure})", ""]
    header = ["learner", "scenario"]
    for horizon in HORIZONS:
        header += [f"first success within {horizon}", f"successes within {horizon}"]
    parts += ["| " + " | ".join(header) + " |", "|---" * len(header) + "|"]
    for learner in learners(runs):
        for scenario in scenarios:
            row = [f"`{learner}`", f"`{scenario}`"]
            for horizon in HORIZONS:
                found = cells(runs, learner, scenario, horizon)
                row += ["–", "–"] if found is None else [found[0].text(), found[1].text()]
            if any(cell != "–" for cell in row[2:]):
                parts.append("| " + " | ".join(row) + " |")
    parts += ["", *per_seed_markdown(runs, scenarios, max(HORIZONS))]
    compared = navigator_comparisons(runs, scenarios)
    if compared:
        parts += ["", f"`{NAVIGATOR}` against the other learners, on the cells above: "
                  "the log-rank test of the attempts to the first success (a run without "
                  f"one censored at the horizon; HR > 1: `{NAVIGATOR}` succeeds sooner) and "
                  "the Mann–Whitney U test of the successes per run (r > 0: it has more), "
                  "two-sided, Holm-adjusted over all the rows together "
                  "(`learners_table.navigator_comparisons`). A cell of fewer seeds than "
                  "another is tested as it stands. Detectable and needed: as in the "
                  "claims' tables (normal approximations, rough guides at 10 runs a cell).",
                  "", *comparisons_markdown(compared)]
    return parts
