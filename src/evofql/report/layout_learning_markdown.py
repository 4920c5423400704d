"""The section of ``docs/benchmark.md`` on learning in the unknown layout itself: per preset
and layout family, the attempts to the first success and the successes per run
(:mod:`evofql.analysis.layout_learning`), and how the runs were made."""

from __future__ import annotations

from evofql.analysis.layout_learning import ALL_FAMILIES, LayoutLearning
from evofql.experiments.export import open_experiment
from evofql.report.results_doc import reproduce_flags


def learning_command(learning: LayoutLearning, name: str) -> str:
    """The commands that made and exported the experiment, as ``results/NAME``."""
    settings = open_experiment(learning.root).settings
    return (f"evofql reproduce {reproduce_flags(settings)} --out DIR\n"
            f"evofql export DIR results/{name}")


def layout_learning_markdown(learning: LayoutLearning, name: str) -> list[str]:
    """The section's lines; ``name`` is the experiment's directory under ``results/``."""
    finished = sum(len(learning.cell(p, ALL_FAMILIES).layouts) for p in learning.presets)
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
        f"Runs finished: **{finished} of {learning.planned}**"
        + ("" if finished == learning.planned
           else " (INCOMPLETE: the cells cover the finished runs only)") + ".", "",
        "```", learning_command(learning, name), "```", "",
        "| Preset | " + " | ".join(
            f"{family} first success | {family} successes" for family in learning.families)
        + " |",
        "|---" * (2 * len(learning.families) + 1) + "|"]
    for preset in learning.presets:
        cells = [learning.cell(preset, family) for family in learning.families]
        lines.append(f"| {preset} | " + " | ".join(
            f"{cell.attempts.text()} | {cell.successes.text()}" for cell in cells) + " |")
    lines += ["", "The layouts: " + ", ".join(f"`{layout}`" for layout in learning.layouts)
              + f" (`results/{name}/scenarios/`).", ""]
    return lines
