"""The page of a benchmark (``docs/benchmark.md``), generated from its directory by ``evofql
benchmark --report DIR --markdown FILE``: what was driven and how (the method, written here so
that the page explains itself), the subjects, the table of every subject by group, the overall
figures, with ``--navigator PATTERN`` the navigator's targets judged on the benchmark
(:mod:`evofql.analysis.benchmark_targets`), the figure of the paths
(``figures/benchmark-paths.png`` beside the page), and, with ``--learning``, the section on
learning in generated layouts themselves.

Nothing on the page depends on where the benchmark's directory lies or when the page is
made, so the committed page can be checked against the committed data.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from evofql.analysis.benchmark import (
    MIN_SUCCESSES_FOR_INTERVAL,
    BenchmarkCell,
    BenchmarkResults,
    Rate,
    read_benchmark,
)
from evofql.analysis.benchmark_targets import (
    bug2_arm,
    judge_benchmark_targets,
    navigator_arm,
    ppo_arms,
    targets_markdown,
)
from evofql.analysis.layout_learning import (
    LayoutLearning,
    paper_setting_target,
    read_layout_learning,
)
from evofql.analysis.statistics import BOOTSTRAP_RESAMPLES
from evofql.analysis.training_cost import learning_curves, training_cost_markdown
from evofql.environment.rewards import COLLISION_DISTANCE_M
from evofql.evaluation.episodes import DEFAULT_JITTER
from evofql.evaluation.paths import PATH_EVERY
from evofql.experiments.benchmark_plan import (
    OVERALL,
    BenchmarkLayout,
    Subject,
    read_provenance,
)
from evofql.experiments.benchmark_run import cell_dir, read_paths
from evofql.learners.fql.ingredients import SAFETY_DISTANCE_M, SAFETY_RING_M
from evofql.report.layout_learning_markdown import layout_learning_markdown
from evofql.training.files import read_qtable
from evofql.training.run_dir import RunDir
from evofql.visualisation.benchmark_paths import PathsPanel, plot_benchmark_paths
from evofql.visualisation.learning_curves import plot_learning_curves
from evofql.visualisation.qtable_map import greedy_actions, plot_qtable, rule_grid
from evofql.world.layouts import FAMILIES

COMMITTED = "results/benchmark"
"""The committed benchmark's directory, from the repository's root."""
COMMAND = (f"evofql benchmark --report {COMMITTED} --learning results/layout-learning "
           "--markdown docs/benchmark.md")
"""The command that writes the committed page (from the repository's root)."""
FIGURE = "figures/benchmark-paths.png"
"""The figure of the paths, relative to the page."""
CURVES_FIGURE = "figures/benchmark-learning-curves.png"
"""The figure of the learning curves (a benchmark with ``--at-attempts``), beside the page."""
TABLE_FIGURE = "figures/benchmark-navigator-table.png"
"""The figure of the navigator's first seed's table (a benchmark with ``--navigator``)."""
FIGURE_PER_FAMILY = 4
"""Layouts of each family in the figure: the first four of the suite's, 16 in all."""


def _percent(value: float) -> str:
    return f"{100 * value:.0f}"


def _rate(share: Rate) -> str:
    """``62 % [48–74]``: the rate and its Wilson interval, in per cent."""
    return f"{_percent(share.rate)} % [{_percent(share.low)}–{_percent(share.high)}]"


def _spl(cell: BenchmarkCell) -> str:
    low, high = cell.spl_interval
    return f"{cell.spl:.2f} [{low:.2f}–{high:.2f}]"


def _time(cell: BenchmarkCell) -> str:
    if cell.median_time_s is None:
        return "no success"
    if cell.time_interval is None:
        return f"{cell.median_time_s:.1f} s"
    low, high = cell.time_interval
    return f"{cell.median_time_s:.1f} s [{low:.1f}–{high:.1f}]"


def _group_cell(cell: BenchmarkCell) -> str:
    return (f"**{_rate(cell.success)}**<br>SPL {_spl(cell)}<br>collisions "
            f"{_percent(cell.collision.rate)} %, timeouts {_percent(cell.timeout.rate)} %")


def _group_label(results: BenchmarkResults, group: str) -> str:
    count = sum(1 for layout in results.layouts
                if layout.group == group or (group == OVERALL and layout.generated))
    return f"{group} ({count} layout{'s' * (count != 1)})"


def _subject_settings(subject: Subject) -> str:
    if subject.policy is not None:
        return (f"baseline `{subject.policy}` (`evofql.baselines.registry`), the default "
                "drive and camera, no safety routine")
    safety = ("off" if subject.safety_distance_m is None
              else f"on below {subject.safety_distance_m:g} m")
    return (f"`{subject.run_dir}`: {subject.learner}, preset `{subject.preset}`, "
            f"{subject.variant}, trained in {subject.trained_in}, seed {subject.seed}; its "
            f"own perception, drive and camera; sonar safety routine {safety}")


def _command(results: BenchmarkResults, source: str) -> str:
    """The ``evofql benchmark`` command of the benchmark's plan, into ``source``."""
    plan = results.plan
    words = ["evofql benchmark"]
    words += [subject.run_dir for subject in plan.subjects if subject.run_dir is not None]
    for subject in plan.subjects:
        if subject.policy is None:
            continue
        if subject.safety_distance_m is None:
            words.append(f"--policy {subject.policy}")
        else:
            words += [f"--guarded-policy {subject.policy}",
                      *([] if subject.safety_distance_m == SAFETY_DISTANCE_M
                        else [f"--guard-distance-m {subject.safety_distance_m:g}"]),
                      *([] if subject.safety_ring_m == SAFETY_RING_M else
                        [f"--guard-ring-m {subject.safety_ring_m or 'none'}"])]
    words += [f"--suite {plan.suite}", f"--per-family {plan.per_family}",
              f"--episodes {plan.num_episodes}", f"--seed {plan.seed}"]
    words += [f"--scenario {scenario}" for scenario in plan.scenarios]
    if plan.time_limit_s is not None:
        words.append(f"--time-limit {plan.time_limit_s:g}")
    return " ".join([*words, f"--out {source}"])


def _method(results: BenchmarkResults) -> list[str]:
    plan = results.plan
    suite = len([layout for layout in results.layouts if layout.generated])
    given = [layout.group for layout in results.layouts if not layout.generated]
    time_limit = ("each layout's own (120 s for a generated one)" if plan.time_limit_s is None
                  else f"{plan.time_limit_s:g} s of simulated time on every layout")
    lines = [
        "## Method", "",
        f"- **Suite.** The fixed `{plan.suite}` suite of the layout generator "
        f"(`evofql.world.layouts`): {plan.per_family} layout{'s' * (plan.per_family != 1)} "
        "of each family "
        f"({', '.join(FAMILIES)}), {suite} in all, each generated from its seed alone, the "
        "same every time. The seeds of the splits (train, validation, test) do not overlap, "
        "so a subject trained on the train split meets none of these layouts in training."
        + (f" Beside the suite: {', '.join(f'`{g}`' for g in given)}, each a column of its "
           "own and not part of the overall figures." if given else ""),
        f"- **Episodes.** {plan.num_episodes} per subject and layout, each from a start "
        "drawn within the layout's `start.jitter` (a layout without one: within "
        f"{DEFAULT_JITTER.xy_m:g} m and ±{DEFAULT_JITTER.yaw_deg:g}° of its start), until "
        f"the target, a collision or the time limit, {time_limit}. The starts are seeded from "
        f"the benchmark's seed ({plan.seed}) and the layout's name only, so every subject "
        "meets the same starts on a layout: the comparison is paired.",
        "- **Subjects.** A trained run drives its final Q-table greedily and frozen (ε = 0, "
        "no learning), or a PPO run its saved model greedily, each with the perception, "
        "drive, camera and sonar safety routine of its own config; a baseline drives with "
        "the default drive and camera. Every subject runs in MuJoCo.",
        "- **Metrics.** Success, collision and timeout: the share of the episodes that "
        "reached the target, hit a wall (a central sonar at or below d_l = "
        f"{COLLISION_DISTANCE_M:g} m for every subject, or a contact of the body), or ran "
        "out of time. SPL (Anderson et al. 2018): the mean over the episodes of "
        "Sᵢ ℓᵢ / max(pᵢ, ℓᵢ), with ℓᵢ the any-angle shortest path around the walls from "
        "episode i's own start to the goal (`evofql.world.metrics.shortest_path_length`) "
        "and pᵢ the path driven. Time to target: the median simulated time of the "
        "successful episodes.",
        "- **Intervals (95 %).** Rates: Wilson's score interval (Wilson 1927) over the "
        "episodes. SPL and the median time: a percentile cluster bootstrap (Efron 1979), "
        f"{BOOTSTRAP_RESAMPLES} resamples of the layouts with replacement, each layout "
        "drawn with all its episodes (they share its walls, so they are not independent); "
        "seeded, so the same data give the same interval. A median time gets an interval "
        f"from {MIN_SUCCESSES_FOR_INTERVAL} successes on.",
        "- **Table.** Each cell by family: the success rate in bold with its interval, the "
        "SPL with its interval, the collision and timeout rates; the overall figures, each "
        "with its interval, follow it.", ""]
    return lines


def benchmark_markdown(results: BenchmarkResults, provenance: dict, *,
                       figure: str | None = FIGURE,
                       learning: LayoutLearning | None = None,
                       navigator: Sequence[str] = (), command: str = COMMAND,
                       source: str = COMMITTED) -> str:
    """The page of ``results``; ``provenance`` is the plan's (the code that started the
    benchmark); ``figure``, the path of the paths' figure relative to the page, None for
    none; ``learning``, an experiment of learning in generated layouts to tabulate after
    the benchmark (its section, :mod:`evofql.report.layout_learning_markdown`);
    ``navigator``, patterns of the subjects whose targets to judge (none: no such section);
    ``command``, the command that writes the page, and ``source``, the benchmark's
    directory as that command names it (the committed page's by default)."""
    plan = results.plan
    committed = command == COMMAND
    parts = ["# Navigation benchmark", "",
             f"Generated by `{command}` from the benchmark "
             f"{'committed ' if committed else ''}in `{source}` (`evofql benchmark`: per "
             "subject and layout its episodes and their paths). Do not edit it by hand: rerun "
             "the command; " + ("a test checks that this file is what the command generates."
                                if committed else "with `--check` it says whether this file "
                                "is still what the benchmark generates."), "",
             *_method(results),
             "Produced and made into this page by:", "", "```", _command(results, source),
             command, "```", "",
             f"Started with evofql {provenance.get('evofql', 'unknown')}, commit "
             f"{provenance.get('git_commit') or 'unknown'}.", "",
             "A trained FQL subject's episode, driven again and drawn (its camera, flow, "
             "rules, sonars and path), checked against its cell: `evofql replay --benchmark "
             "DIR --subject NAME --layout NAME --episode K --out FILE` (NAME: the "
             "directories of `DIR/cells/<subject>/<layout>/`).", "",
             "## Subjects", "", "| Subject | What it is |", "|---|---|"]
    parts += [f"| {s.label} | {_subject_settings(s)} |" for s in plan.subjects]
    parts += ["", "## Success, SPL, collisions and timeouts by family", "",
              "| Subject | " + " | ".join(_group_label(results, g) for g in results.groups)
              + " |", "|---" * (len(results.groups) + 1) + "|"]
    for subject in plan.subjects:
        parts.append(f"| {subject.label} | " + " | ".join(
            _group_cell(results.cell(subject, group)) for group in results.groups) + " |")
    summary = OVERALL if OVERALL in results.groups else results.groups[0]
    parts += ["", f"## {'Overall' if summary == OVERALL else summary}: every figure", "",
              "| Subject | episodes | success | collision | timeout | SPL | time to target |",
              "|---|---|---|---|---|---|---|"]
    for subject in plan.subjects:
        cell = results.cell(subject, summary)
        parts.append(f"| {subject.label} | {cell.num_episodes} | {_rate(cell.success)} | "
                     f"{_rate(cell.collision)} | {_rate(cell.timeout)} | {_spl(cell)} | "
                     f"{_time(cell)} |")
    if navigator:
        arm, targets = judge_benchmark_targets(results, navigator)
        if learning is not None and learning.navigator is not None:
            targets.append(paper_setting_target(learning))
        parts += ["", *targets_markdown(arm, targets), "", *_table_markdown(arm.subjects[0])]
    curves = learning_curves(results)
    if curves:
        parts += ["", *training_cost_markdown(curves, plan.suite, CURVES_FIGURE)]
    if figure is not None:
        parts += ["", "## Paths", "",
                  f"{_figure_text(results, navigator)} on {len(figure_layouts(results))} "
                  "layouts of "
                  f"the suite (the first {FIGURE_PER_FAMILY} of each family), the robot's "
                  f"position every {PATH_EVERY} control steps (1 s); a marker ends each "
                  "episode: a green dot at the target, a red cross at a collision, a grey "
                  "square at the time limit.", "",
                  f"![Every subject's paths on the suite's layouts]({figure})"]
    if learning is not None:
        parts += ["", *layout_learning_markdown(learning, learning.root.name)]
    return "\n".join(parts).rstrip("\n") + "\n"


def figure_layouts(results: BenchmarkResults) -> list[BenchmarkLayout]:
    """The layouts the figure shows: the first :data:`FIGURE_PER_FAMILY` of each family."""
    return [layout for family in FAMILIES
            for layout in [lay for lay in results.layouts if lay.family == family]
            [:FIGURE_PER_FAMILY]]


def figure_subjects(results: BenchmarkResults, navigator: Sequence[str] = ()
                    ) -> tuple[Subject, ...]:
    """The subjects the figure draws: every one; with ``navigator`` patterns (the targets'
    arm, :func:`~evofql.analysis.benchmark_targets.navigator_arm`), its first seed's beside
    Bug2 (alone and behind the safety routine, where the benchmark has them) and the first
    seed of each PPO arm, so that the paths stay readable beside a confirmation's many
    runs."""
    if not navigator:
        return results.plan.subjects
    arm = navigator_arm(results, navigator)
    others = [a for a in (bug2_arm(results), bug2_arm(results, guarded=True)) if a]
    others += ppo_arms(results, arm)
    return (arm.subjects[0], *(a.subjects[0] for a in others))


def navigator_table(subject: Subject) -> Path | None:
    """The file of the final table that the navigator's ``subject`` drove with (its run's
    ``qtable.json``, the run's directory as the benchmark was given it), None where it is not
    here (a benchmark of runs that are not kept)."""
    if subject.run_dir is None:
        return None
    path = Path(subject.run_dir) / RunDir.QTABLE
    return path if path.is_file() else None


def _table_markdown(subject: Subject) -> list[str]:
    """The section of the navigator's controller: its first seed's table, drawn."""
    parts = ["## The navigator's controller", ""]
    path = navigator_table(subject)
    if path is None:
        return [*parts, f"The table of {subject.label} is not here to draw "
                f"(`{subject.run_dir}/{RunDir.QTABLE}`)."]
    rules, _, q = read_qtable(path)
    grid = rule_grid(rules)
    panels = [what for what, values in (("bearing set", grid.bearing), ("seek / follow mode",
                                                                       grid.mode))
              if values != ("",)]
    layout = (f"a panel per {' and '.join(panels)}, " if panels else "") + (
        "the flow's rules down" + ("" if grid.sonar == ("",) else
                                   " and the front sonars' patterns across"))
    preferred = int((greedy_actions(q) >= 0).sum())
    return [*parts, f"The final table of {subject.label} (`{subject.run_dir}`), as the benchmark "
            f"drove it, frozen: each rule's greedy action, {layout}; "
            f"{preferred} of its {len(rules)} rules hold a preference (the others are grey). "
            f"Drawn by `evofql view-table {subject.run_dir} --out FILE`.", "",
            f"![The navigator's greedy action in each of its rules]({TABLE_FIGURE})"]


def _figure_text(results: BenchmarkResults, navigator: Sequence[str]) -> str:
    """Whose episodes the figure draws, in words."""
    if not navigator:
        return "Every subject's episodes"
    shown = figure_subjects(results, navigator)
    return (f"The episodes of the navigator's first seed ({shown[0].label}) and of "
            + (", ".join(s.label for s in shown[1:]) or "no baseline or PPO arm")
            + " (the first seed of each arm)")


def write_benchmark_figure(root: Path, results: BenchmarkResults, path: Path,
                           navigator: Sequence[str] = ()) -> Path | None:
    """Write the figure of the paths of the benchmark in ``root`` (of
    :func:`figure_subjects`); None (nothing written) when its suite has no layout."""
    layouts = figure_layouts(results)
    if not layouts:
        return None
    subjects = figure_subjects(results, navigator)
    panels = [PathsPanel(
        layout.load(results.plan.time_limit_s),
        tuple(tuple(read_paths(cell_dir(root, s, layout))) for s in subjects),
        tuple(results.episodes[s.name, layout.name].outcomes for s in subjects))
        for layout in layouts]
    path.parent.mkdir(parents=True, exist_ok=True)
    return plot_benchmark_paths(panels, [s.label for s in subjects], path)


def benchmark_page(root: Path, learning: Path | None = None, navigator: Sequence[str] = (),
                   *, command: str = COMMAND, source: str = COMMITTED
                   ) -> tuple[BenchmarkResults, str]:
    """The figures of the benchmark in ``root`` and its page (with the section of the
    experiment of learning in generated layouts in ``learning``, if given, and the targets
    of the subjects matching ``navigator``), written by ``command`` from ``source``
    (:func:`benchmark_markdown`)."""
    results = read_benchmark(root)
    figure = FIGURE if figure_layouts(results) else None
    return results, benchmark_markdown(
        results, read_provenance(root), figure=figure,
        learning=None if learning is None else read_layout_learning(learning),
        navigator=navigator, command=command, source=source)


def write_benchmark_page(root: Path, markdown: Path, learning: Path | None = None,
                         navigator: Sequence[str] = (), *, command: str = COMMAND,
                         source: str = COMMITTED) -> list[Path]:
    """Write the page of the benchmark in ``root`` (``learning``'s section, ``navigator``'s
    targets; ``command`` and ``source`` as for :func:`benchmark_markdown`) to ``markdown``
    and its figure beside it (:data:`FIGURE`); the paths written."""
    results, document = benchmark_page(root, learning, navigator, command=command,
                                       source=source)
    markdown = Path(markdown)
    markdown.parent.mkdir(parents=True, exist_ok=True)
    markdown.write_text(document, encoding="utf-8")
    figure = write_benchmark_figure(root, results, markdown.parent / FIGURE, navigator)
    curves = learning_curves(results)
    written = [markdown] + ([figure] if figure is not None else [])
    table = navigator_table(navigator_arm(results, navigator).subjects[0]) if navigator else None
    if table is not None:
        rules, actions, q = read_qtable(table)
        (markdown.parent / TABLE_FIGURE).parent.mkdir(parents=True, exist_ok=True)
        written.append(plot_qtable(rules, actions, q, markdown.parent / TABLE_FIGURE,
                                   str(table.parent)))
    if curves:
        written.append(plot_learning_curves(curves, results.plan.suite,
                                            markdown.parent / CURVES_FIGURE))
    return written
