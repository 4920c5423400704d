"""The section of ``docs/benchmark.md`` on learning in the unknown layout itself: per preset
and layout family, the attempts to the first success and the successes per run
(:mod:`evofql.analysis.layout_learning`), and how the runs were made; where the experiment
has a trained navigator, its row and its target in the paper's setting."""

from __future__ import annotations

from evofql.analysis.layout_learning import (
    ALL_FAMILIES,
    FIRST_ATTEMPT_SHARE,
    LayoutLearning,
    paper_setting_target,
)
from evofql.experiments.export import open_experiment
from evofql.experiments.trained_navigator import NAVIGATOR_OWNER
from evofql.report.results_doc import reproduce_flags


def learning_command(learning: LayoutLearning, name: str) -> str:
    """The commands that made and exported the experiment, as ``results/NAME``."""
    settings = open_experiment(learning.root).settings
    return (f"evofql reproduce {reproduce_flags(settings)} --out DIR\n"
            f"evofql export DIR results/{name}")


def layout_learning_markdown(learning: LayoutLearning, name: str) -> list[str]:
    """The section's lines; ``name`` is the experiment's directory under ``results/``."""
    finished = sum(len(learning.cell(p, ALL_FAMILIES).runs) for p in learning.rows)
    lines = [
        "## Learning in the layout itself: the paper's own setting", "",
        "The paper's robot learns in the layout it is judged in, with no map. Here each "
        f"preset learns from scratch for {learning.budget} attempts (R1 with the evolutionary "
        "correction, the paper's proposed model, one seed) in each of the generated test "
        "layouts below, one run per layout: the test split is read here only to judge, as "
        "in the benchmark above. A family's layouts stand where a table's seeds stand. "
        "First success: the Kaplan–Meier median of the attempts to the first success "
        "[95 % interval], a run without a success censored at the budget ('> B': not "
        "reached), then layouts with a success / layouts. Successes: per run, the median "
        "[bootstrap 95 % interval] and layouts with a success / layouts.", "",
        *_navigator_lines(learning),
        f"Runs finished: **{finished} of {learning.planned}**"
        + ("" if finished == learning.planned
           else " (INCOMPLETE: the cells cover the finished runs only)") + ".", "",
        "```", learning_command(learning, name), "```", "",
        "| Preset | " + " | ".join(
            f"{family} first success | {family} successes" for family in learning.families)
        + " |",
        "|---" * (2 * len(learning.families) + 1) + "|"]
    for row in learning.rows:
        cells = [learning.cell(row, family) for family in learning.families]
        label = f"{row} (trained, learning on)" if row == NAVIGATOR_OWNER else row
        lines.append(f"| {label} | " + " | ".join(
            f"{cell.attempts.text()} | {cell.successes.text()}" for cell in cells) + " |")
    lines += ["", "The layouts: " + ", ".join(f"`{layout}`" for layout in learning.layouts)
              + f" (`results/{name}/scenarios/`).", ""]
    if learning.navigator is not None:
        target = paper_setting_target(learning)
        lines += [f"The navigator's target here, {target.name}: **{target.verdict}** "
                  f"({target.detail}).", ""]
    return lines


def _navigator_lines(learning: LayoutLearning) -> list[str]:
    """What the trained navigator's row is, where the experiment has one."""
    if learning.navigator is None:
        return []
    return [f"The row `{NAVIGATOR_OWNER}` starts instead from the final Q-table of a navigator "
            f"trained elsewhere (`{learning.navigator}`, copied into "
            f"`navigator/`), with that run's settings, and learns on in each layout as the "
            "presets do: the paper's setting with prior experience of other layouts. Its "
            f"target: a first success in attempt 1 on at least {FIRST_ATTEMPT_SHARE:.0%} of "
            "the layouts, where `paper` needs more (log-rank test of the first success over "
            "the layouts, `evofql.analysis.layout_learning`).", ""]
