"""The page of the navigator's ablation (``DIR/ablation.md`` of ``evofql ablate --study
navigator``): what was run, each variant's frozen validation figures, the paired comparisons
and the decision (:mod:`evofql.analysis.navigator_ablation`)."""

from __future__ import annotations

import numpy as np

from evofql.analysis.navigator_ablation import (
    SIMPLER_WITHIN,
    TRAINING_BLOCK,
    AblationValidation,
    chosen_variant,
    comparisons,
)
from evofql.experiments.navigator_ablation import BASE_PRESET, variants
from evofql.learners.fql.ingredients import ingredient
from evofql.world.layouts import FAMILIES


def _with_base(names: tuple[str, ...]) -> str:
    """The base's own ingredients in words (every variant has them; none is ablated)."""
    if not names:
        return ""
    return (", with " + ", ".join(f"`{name}`" for name in names)
            + " in every variant, not ablated")


def _share(values: list[float]) -> str:
    """Mean (min–max) of shares, in per cent."""
    return (f"{100 * np.mean(values):.1f} % ({100 * min(values):.0f}–{100 * max(values):.0f})"
            if values else "")


def _points(value: float) -> str:
    return f"{100 * value:+.1f}"


def _percent(share: float | None) -> str:
    return "" if share is None else f"{100 * share:.0f} %"


def _training_lines(validation: AblationValidation) -> list[str]:
    """The table of the finished runs' training figures (not the screen's measure)."""
    lines = ["", "## Training, run by run (not the measure)", "",
             f"Successes in each block of {TRAINING_BLOCK} training attempts, in order "
             "(ε-greedy exploration, learning on, a new layout of the train split every "
             "attempt: where a learning curve would show); and in the last block, the share "
             "of the steps whose action the controller chose that were a4 (back, then turn "
             "right on the spot), and the share of all steps the safety routine took over "
             "(from the run's `actions.csv`).", ""]
    header = ["run", f"successes per {TRAINING_BLOCK} attempts", "a4 (controller)",
              "safety routine"]
    lines += ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for run in validation.training:
        lines.append("| " + " | ".join([
            f"`{run.variant.name}` seed {run.seed}",
            ", ".join(map(str, run.block_successes)), _percent(run.last_block_a4),
            _percent(run.last_block_routine)]) + " |")
    return lines


def navigator_ablation_markdown(validation: AblationValidation) -> str:
    """The whole page, from the runs validated so far."""
    settings = validation.settings
    done, planned = len(validation.runs), validation.num_planned
    lines = [
        "# Ablation of the navigator for unseen layouts", "",
        f"Base: preset `{BASE_PRESET}` learning across the generated layouts (every attempt in "
        f"a new layout of the train split, families {', '.join(FAMILIES)})"
        f"{_with_base(settings.base_ingredients)}; the full "
        "combination adds every ingredient"
        f"{', and each is dropped from it (`drop-…`)' if len(settings.ablated) > 1 else ''}"
        ". Seeds "
        f"{settings.seeds.start}–{settings.seeds.stop - 1}, {settings.num_attempts} attempts "
        "a run. Each run is judged frozen (ε = 0, no learning) on the validation suite: "
        f"{settings.validation_per_family} layouts of each family of the validation split, "
        f"{settings.validation_episodes} episodes each, the same starts for every run. Runs "
        f"trained: {validation.num_trained} of {planned}; trained and validated: {done} of "
        f"{planned}"
        f"{'' if validation.complete else ' (INCOMPLETE: the tables cover those only)'}.", "",
        "Ingredients: " + "; ".join(f"`{name}`: {ingredient(name).description}"
                                    for name in settings.ablated) + ".", "",
        "## Validation success by variant", "",
        "Success: the share of the suite's episodes that reached the target, mean over the "
        "seeds (min–max of the runs); by family the same; SPL: mean over the seeds.", "",
    ]
    header = ["variant", "runs", "success", *FAMILIES, "SPL"]
    lines += ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for variant in variants(settings):
        runs = list(validation.of(variant.name).values())
        by_family = [_share([r.cells[f].success.rate for r in runs if f in r.cells])
                     for f in FAMILIES]
        spl = f"{np.mean([r.spl for r in runs]):.3f}" if runs else ""
        lines.append("| " + " | ".join([f"`{variant.name}`", str(len(runs)),
                                        _share([r.success for r in runs]), *by_family,
                                        spl]) + " |")
    lines += ["", "## Paired comparisons", "",
              "Per seed, the success of the first variant minus the second's (points); the "
              "mean over the seeds both have; the exact two-sided sign-flip permutation p of "
              "that mean, and Holm-adjusted over the table (with 5 seeds no p can be below "
              "0.0625: the screen decides on the estimates, by the rule below).", ""]
    header = ["comparison", "seeds", "per seed", "mean", "p", "p (Holm)", "SPL, mean"]
    lines += ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for c in comparisons(validation):
        if not c.seeds:
            lines.append(f"| `{c.with_}` − `{c.without}` | 0 | | | | | |")
            continue
        lines.append("| " + " | ".join([
            f"`{c.with_}` − `{c.without}`", str(len(c.seeds)),
            ", ".join(_points(d) for d in c.differences), _points(c.mean_difference),
            f"{c.p:.3g}", f"{c.p_holm:.3g}", f"{c.mean_spl_difference:+.3f}"]) + " |")
    lines += _training_lines(validation)
    if not settings.chooses:
        lines += ["", "## Decision", "",
                  f"None: a confirmation, which runs {', '.join(settings.only_variants)} "
                  "only, to compare them, not to choose between them."]
        return "\n".join(lines) + "\n"
    chosen = chosen_variant(validation)
    lines += ["", "## Decision", "",
              "The rule, written before the runs: the variant of the highest mean validation "
              "success is chosen, unless one with fewer ingredients comes within "
              f"{100 * SIMPLER_WITHIN:g} points of it (then the one with the fewest, the "
              "higher success among those); SPL breaks a tie. Only variants that were run can "
              "be chosen.", ""]
    if chosen is None:
        lines.append(f"Not decided: {planned - done} of {planned} runs still lack their "
                     "validation.")
    else:
        overall = np.mean([r.success for r in validation.of(chosen.name).values()])
        lines.append(f"Chosen: **`{chosen.name}`** (ingredients: "
                     f"{', '.join(chosen.ingredients) or 'none'}; mean validation success "
                     f"{100 * overall:.1f} % over the suite).")
    return "\n".join(lines) + "\n"
