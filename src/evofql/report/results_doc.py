"""``docs/results.md``, generated from the exported experiments in ``results/``
(:mod:`~evofql.experiments.export`) by ``evofql results results --markdown docs/results.md``.

Every experiment directory of ``results/`` (sorted by name) gets a section: a reproduction
(Tables III–V with the paper's values beside ours, each claim's verdict per preset with the
tests behind it, :mod:`~evofql.analysis.claims`) or an ablation (its table,
:mod:`~evofql.analysis.ablation_table`); each with the commands that produce and resume
it, how many of its planned runs are finished, the perception each preset's runs used, the
attempts and simulated time they add up to, the wall time they took
(:mod:`~evofql.experiments.wall_time`), and the provenance. Nothing in the document
depends on where ``results/`` lies or when it is generated, so the committed document can be
checked against the committed data.

A directory of learner runs (``attempts-<B>/<learner>/<scenario>/seed-<NN>``, e.g.
``results/learners``) gets the table of attempts within 50 and 500
(:mod:`~evofql.analysis.learners_table`). A reproduction of both ``paper`` and
``evofql`` also gets the navigator's targets (``evofql`` against ``paper``), judged on its data
(:mod:`~evofql.analysis.navigator_targets`).

A reproduction whose finished runs carry greedy evaluations (``evofql evaluate RUN_DIR``,
exported with the runs) also gets "Greedy evaluation after training": per preset, the models
evaluated by scenario (:func:`_evaluation_section`); without evaluations nothing changes.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path

from evofql.analysis import navigator_targets as targets
from evofql.analysis.ablation_table import ablation_markdown, ablation_results
from evofql.analysis.cells import ModelRow
from evofql.analysis.claims import check_claims
from evofql.analysis.learners_table import first_success_cells
from evofql.analysis.navigator_ablation import ablation_validation
from evofql.analysis.paper_agreement import CLASSIC_PRESET
from evofql.analysis.paper_agreement import PRESET as PAPER_PRESET
from evofql.analysis.policy_comparison import collect, comparison_section
from evofql.analysis.tables import CELL_LEGEND, Table, build_tables
from evofql.evaluation.episodes import ONLINE_TEXT, read_summary, settings_text
from evofql.experiments.evaluations import SUCCESS_CRITERION, pool_evaluations
from evofql.experiments.export import (
    ABLATION,
    EXPORT_FILE,
    NAVIGATOR_ABLATION,
    PLAN_FILES,
    Experiment,
    is_exported_finished,
    open_experiment,
)
from evofql.experiments.jobs import (
    FIDELITY_PRESET,
    MODEL_NAMES,
    PAPER_FLOW_METHOD,
    R0_SHARED_PRESETS,
    SCENARIOS,
    variant_name,
)
from evofql.experiments.learner_runs import has_learner_runs
from evofql.experiments.scenario_files import is_scenario_file, scenario_group
from evofql.experiments.wall_time import METHOD, job_groups, read_timing, wall_time_markdown
from evofql.report.learners_markdown import learners_markdown
from evofql.report.markdown_tables import (
    claims_beside_markdown,
    claims_markdown,
    fidelity_markdown,
    paper_numbers_markdown,
    table_markdown,
)
from evofql.report.navigator_ablation_markdown import navigator_ablation_markdown
from evofql.report.provenance_section import check_provenance, provenance_markdown
from evofql.training.run_dir import RunDir

COMMAND = "evofql results results --markdown docs/results.md"
"""The command that writes the committed document (from the repository's root)."""
EARLIER = "results-2026-12-earlier.md"
"""The measurements made before results were committed as data, beside this document."""
PERCEPTION_SHOWN = ("flow_method", "ego_motion", "densities", "num_regions")
"""The perception settings named per preset."""
FIGURES = "figures"
"""The directory beside the document that holds its figures (:func:`write_figures`)."""


def first_success_figure(name: str) -> str:
    """The path, relative to the document, of the first successes' figure of
    ``results/<name>`` (a reproduction's Table III, or learner runs)."""
    return f"{FIGURES}/{name}-first-success.png"


def experiment_dirs(results: Path) -> list[Path]:
    """The experiment directories of ``results``, sorted by name (other files ignored).

    Raises
    ------
    ValueError
        ``results`` is not a directory, or one of its directories is not an experiment.
    """
    results = Path(results)
    if not results.is_dir():
        raise ValueError(f"{results}: not a directory of exported results (evofql export)")
    found = sorted(path for path in results.iterdir()
                   if path.is_dir() and not _is_other_data(path))
    for path in found:
        open_experiment(path)  # a one-line error for a directory that is none
    return found


def _is_other_data(path: Path) -> bool:
    """A directory of runs that no plan made (e.g. ``results/ppo``): it has a README.md
    saying what it holds, and neither plan file."""

    return ((path / "README.md").is_file()
            and not any((path / name).exists() for name in PLAN_FILES.values()))


def _other_data_section(results: Path) -> list[str]:
    """One line per directory of other data: its name and its README's first line."""
    others = sorted(p for p in results.iterdir() if p.is_dir() and _is_other_data(p))
    if not others:
        return []
    lines = ["## Other committed data", ""]
    for path in others:
        first = (path / "README.md").read_text(encoding="utf-8").strip().splitlines()[0]
        lines.append(f"- `results/{path.name}/`: {first.lstrip('# ').strip()}")
    return [*lines, ""]


def _finished(experiment: Experiment) -> list:
    return [job for job in experiment.jobs if is_exported_finished(job, experiment.root)]


def _totals(experiment: Experiment, finished) -> str:

    attempts = steps = 0
    seconds = 0.0
    for job in finished:
        rows = RunDir(job.run_dir).read_attempts()
        attempts += len(rows)
        steps += sum(int(row["num_steps"]) for row in rows)
        seconds += sum(float(row["sim_time_s"]) for row in rows)
    return (f"The finished runs hold {attempts} attempts, {steps} control steps, "
            f"{seconds / 3600:.2f} h of simulated time.")


def _wall_time(finished) -> list[str]:
    """The wall time of the finished runs, by kind (:func:`~evofql.experiments.wall_time.
    job_groups`)."""

    table = wall_time_markdown({label: [read_timing(RunDir(job.run_dir)) for job in jobs]
                                for label, jobs in job_groups(finished).items()})
    if not table:
        return []
    return ["Wall time of the finished runs, from their " + METHOD + ", breaks where a "
            "run was stopped and resumed left out. Run-hours add up each run's own time: "
            "with W runs at a time the experiment took about run-hours / W, on the machine "
            "and under the load it ran with (which the notes state, where there are any):",
            "", *table, ""]


def _perception(finished) -> list[str]:
    """One line per directory of runs (a preset, or ``r0``: the R0 runs that the presets of
    :data:`~evofql.experiments.jobs.R0_SHARED_PRESETS` share), its fidelity rows' runs apart:
    the perception its finished runs recorded."""

    seen: dict[tuple[str, bool], set[str]] = {}
    for job in finished:
        perception = RunDir(job.run_dir).read_settings().get("perception", {})
        shown = ", ".join(f"{name} `{perception.get(name)}`" for name in PERCEPTION_SHOWN)
        seen.setdefault((job.place.owner, job.fidelity), set()).add(shown)
    shared = f"R0 runs shared by {' and '.join(R0_SHARED_PRESETS)}"

    def label(owner: str, fidelity: bool) -> str:
        if owner == "r0":
            return shared
        return f"`{owner}`" + (", fidelity rows (the paper's perception)" if fidelity else "")

    return [f"- {label(*owner)}: {'; '.join(sorted(lines))}"
            for owner, lines in sorted(seen.items())]


def _provenance(experiment: Experiment, finished) -> str:

    plan = json.loads(experiment.plan_file.read_text()).get("provenance")
    text = provenance_markdown(check_provenance(plan, {j.key: RunDir(j.run_dir)
                                                       for j in finished}))
    export = experiment.root / EXPORT_FILE
    if export.exists():
        exported = json.loads(export.read_text()).get("provenance") or {}
        text += (f"Exported with evofql {exported.get('evofql')}, commit "
                 f"{exported.get('git_commit') or 'unknown'}.\n")
    return text


def reproduce_flags(settings) -> str:
    """The flags of ``evofql reproduce`` that plan ``settings`` (a reproduction's)."""
    tables = sorted(settings.tables)
    flags = ["--table " + ("all" if tables == [3, 4, 5] else " / ".join(map(str, tables))),
             f"--seeds {settings.num_seeds}", f"--budget {settings.num_attempts}"]
    if settings.first_seed:
        flags.append(f"--first-seed {settings.first_seed}")
    if 5 in tables:
        flags.append(f"--transfer-budget {settings.num_transfer_attempts}")
    if settings.time_limit_s is not None:
        flags.append(f"--time-limit {settings.time_limit_s:g}")
    flags += ["--presets " + " ".join(settings.presets),
              "--scenarios " + " ".join(settings.scenarios)]
    if settings.models != MODEL_NAMES:
        flags.append("--models " + " ".join(settings.models))
    if FIDELITY_PRESET in settings.presets:
        flags.append("--fidelity" if settings.fidelity else "--no-fidelity")
    if settings.navigator is not None:
        flags.append(f"--navigator {settings.navigator}")
    return " ".join(flags)


def _ablation_flags(settings) -> str:
    flags = [f"--seeds {settings.num_seeds}", f"--budget {settings.num_attempts}",
             "--scenarios " + " ".join(settings.scenarios),
             "--ingredients " + " ".join(settings.ablated)]
    if settings.time_limit_s is not None:
        flags.append(f"--time-limit {settings.time_limit_s:g}")
    return " ".join(flags)


NOTES_FILE = "README.md"
"""An experiment directory's notes, written by hand, quoted at the head of its section."""


def _notes(experiment: Experiment) -> list[str]:
    """The lines of the experiment's :data:`NOTES_FILE` (its headings two levels down), or
    none."""
    path = experiment.root / NOTES_FILE
    if not path.is_file():
        return []
    lines = path.read_text(encoding="utf-8").strip().splitlines()
    return [f"##{line}" if line.startswith("#") else line for line in lines] + [""]


def _tables(experiment: Experiment) -> list[Table]:
    """A reproduction's Tables III–V over its exported finished runs."""
    return build_tables(experiment.settings, list(experiment.jobs), distinct=False,
                        finished=lambda job: is_exported_finished(job, experiment.root))


DESIGN_FIELDS = ("tables", "scenarios", "num_seeds", "first_seed", "num_attempts",
                 "num_transfer_attempts", "time_limit_s", "models")
"""The plan settings two reproductions share when one's cells stand beside the other's."""


def _peer(experiment: Experiment, reproductions: Sequence[Experiment], own: str,
          other: str) -> Experiment | None:
    """The first reproduction of preset ``other`` of the same design as ``experiment``
    (:data:`DESIGN_FIELDS`), where ``experiment`` reproduces preset ``own``; else None."""
    if own not in experiment.settings.presets:
        return None
    for peer in reproductions:
        if (other in peer.settings.presets and peer is not experiment
                and all(getattr(peer.settings, field) == getattr(experiment.settings, field)
                        for field in DESIGN_FIELDS)):
            return peer
    return None


def _reproduction_section(experiment: Experiment, built: dict[Path, list[Table]],
                          reproductions: Sequence[Experiment]) -> list[str]:
    """A reproduction's section from ``built``, the tables of every reproduction: a
    ``paper`` reproduction's paper's numbers take their classic column from its
    ``paper-classic`` peer (:func:`_peer`), and a ``paper-classic`` one sets its claims
    beside its ``paper`` peer's."""
    name, settings = experiment.root.name, experiment.settings
    tables = built[experiment.root]
    finished = _finished(experiment)
    flags = reproduce_flags(settings)
    done, planned = len(finished), len(experiment.jobs)
    parts = [f"## Reproduction `{name}`", "", *_notes(experiment),
             f"Runs finished: **{done} of {planned}**"
             + ("." if done == planned else " (INCOMPLETE: the tables and tests cover the "
                                           "finished runs only)."),
             _totals(experiment, finished), "", *_wall_time(finished),
             "Produced, resumed and exported by:", "", "```",
             f"evofql reproduce {flags} --out DIR --from-results results/{name}",
             f"evofql export DIR results/{name}", COMMAND, "```", "",
             "Perception of each preset's finished runs:", ""]
    parts += _perception(finished) or ["- no finished run"]
    parts += ["", _provenance(experiment, finished), "### Tables", "", CELL_LEGEND, "",
              "Table IV shows the solutions only: the distinct ones need the trajectories, "
              "which results/ does not keep (`evofql reproduce` counts them in DIR).", ""]
    if any(table.number == 3 for table in tables):
        parts += [f"![Table III as a picture: the share of runs with a first success by each "
                  f"attempt (Kaplan–Meier, censored at the budget), per preset and scenario]"
                  f"({first_success_figure(name)})", ""]
    parts += [table_markdown(table).replace("### ", "#### ", 1) for table in tables]
    claims = check_claims(tables)
    parts += ["### The paper's claims", "", claims_markdown(claims, heading="####")]
    paper = _peer(experiment, reproductions, CLASSIC_PRESET, PAPER_PRESET)
    if paper is not None:
        parts += claims_beside_markdown(
            (paper.root.name, check_claims(built[paper.root])), (name, claims),
            presets=(PAPER_PRESET, CLASSIC_PRESET), heading="####")
    parts += fidelity_markdown(tables)
    classic = _peer(experiment, reproductions, PAPER_PRESET, CLASSIC_PRESET)
    parts += (paper_numbers_markdown(tables) if classic is None else paper_numbers_markdown(
        tables, classic_name=classic.root.name, classic_tables=built[classic.root]))
    parts += _targets_section(experiment)
    parts += _evaluation_section(experiment, finished)
    return parts


def _targets_section(experiment: Experiment) -> list[str]:
    """The navigator's targets (:mod:`~evofql.analysis.navigator_targets`), where the plan
    holds both presets compared."""

    settings = experiment.settings
    if not {targets.NAVIGATOR, targets.REFERENCE} <= set(settings.presets):
        return []
    scenarios = [s for s in settings.scenarios if s in SCENARIOS]
    heldout = [scenario_group(s) for s in settings.scenarios if is_scenario_file(s)]
    judged = targets.judge_targets(
        list(experiment.jobs), lambda job: is_exported_finished(job, experiment.root),
        scenarios, heldout)
    return targets.targets_markdown(judged)


EVALUATION_LEGEND = (
    "Each cell: runs evaluated / runs finished: the success rate over the evaluated runs, "
    "mean [min–max]; their mean SPL; how many of them reach the target in at least "
    "{criterion:.0%} of the episodes.")
"""The legend of the greedy evaluation tables."""


def _variant_label(variant: str) -> str:
    """The table row's label (:attr:`~evofql.analysis.cells.ModelRow.label`) of a run
    directory's variant: ``r1-evo`` → ``R1 evo``, ``r1-evo-classic-flow`` → ``R1 evo,
    classic HS flow (the paper's perception)``."""

    rows = [ModelRow(reward, evolution, flow_method=flow) for reward in ("r0", "r1")
            for evolution in (False, True) for flow in (None, PAPER_FLOW_METHOD)]
    labels = {variant_name(row.reward, row.evolution, row.flow_method): row.label
              for row in rows}
    return labels.get(variant, variant)


def _group_label(group: str) -> str:
    """A scenario's name, or a transfer's target and source."""
    if not group.startswith("transfer-"):
        return f"`{group}`"
    source, target = group.removeprefix("transfer-").split("-to-")
    return f"`{target}` from `{source}`"


def _evaluation_cell(finished: int, documents: list[dict], settings: str | None) -> str:
    if not documents:
        return f"0/{finished}"
    pooled = pool_evaluations(documents)
    cell = (f"{pooled.num_runs}/{finished}: {pooled.mean_success_rate:.0%} "
            f"[{pooled.min_success_rate:.0%}–{pooled.max_success_rate:.0%}], "
            f"SPL {pooled.mean_spl:.2f}, {pooled.num_reaching}/{pooled.num_runs} ≥ "
            f"{SUCCESS_CRITERION:.0%}")
    return cell if settings is None else f"{cell} ({settings})"


def _settings(document: dict) -> str:
    """An evaluation's settings in words, less its learning (the rows name it)."""
    return settings_text({**document, "learning": "frozen"})


def _evaluation_section(experiment: Experiment, finished) -> list[str]:
    """"Greedy evaluation after training": per directory of runs (a preset, or the shared
    R0 runs) a table of its models evaluated (rows) by scenario (columns), from the
    evaluations that the finished runs carry (``evofql evaluate RUN_DIR``, exported with
    them); nothing when none carries one. The settings are given once when every evaluation
    has the same, else in each cell."""

    runs: dict[str, dict[tuple[str, tuple[str, bool]], list]] = {}
    for job in finished:
        owner, group, variant = job.place.owner, job.place.group, job.place.variant
        for folder, online in ((RunDir.EVALUATION, False), (RunDir.EVALUATION_ONLINE, True)):
            document = read_summary(RunDir(job.run_dir).file(folder))
            runs.setdefault(owner, {}).setdefault((group, (variant, online)), []).append(
                document)
    documents = [d for cells in runs.values() for docs in cells.values() for d in docs if d]
    if not documents:
        return []
    settings = sorted({_settings(d) for d in documents})
    uniform = len(settings) == 1
    parts = ["### Greedy evaluation after training", "",
             "The final Q-table of each finished run that was evaluated (`evofql evaluate "
             "RUN_DIR`, e.g. `evofql evaluate DIR/runs/*/*/r1-evo/seed-* --episodes 20 "
             "--workers 2`, before `evofql export`), frozen (ε = 0, no learning) and driven "
             "from jittered starts in the scenario it was trained on; the rows 'learning "
             "within each episode' drive it with ε = 0 and the updates of training on, from "
             "the trained table at every start (`--learning online`). "
             + EVALUATION_LEGEND.format(criterion=SUCCESS_CRITERION), "",
             f"Every evaluation: {settings[0]}." if uniform else
             "The evaluations were not all made with the same settings: each cell names "
             "its own.", ""]
    evaluated_owners = [o for o, cells in runs.items() if any(any(d) for d in cells.values())]
    owners = [p for p in experiment.settings.presets if p in evaluated_owners]
    owners += [o for o in evaluated_owners if o not in owners]
    for owner in owners:
        cells = runs[owner]
        evaluated = [key for key, docs in cells.items() if any(docs)]
        groups = list(dict.fromkeys(group for group, _ in evaluated))
        variants = list(dict.fromkeys(variant for _, variant in evaluated))
        title = (f"R0 runs shared by {' and '.join(R0_SHARED_PRESETS)}" if owner == "r0"
                 else f"`{owner}`")
        parts += [f"#### {title}", "",
                  "| Model | " + " | ".join(_group_label(g) for g in groups) + " |",
                  "|---" * (len(groups) + 1) + "|"]
        for variant, online in variants:
            row = []
            for group in groups:
                docs = cells.get((group, (variant, online)), [])
                found = [d for d in docs if d]
                row.append(_evaluation_cell(len(docs), found, None if uniform else "; ".join(
                    sorted({_settings(d) for d in found}))))
            label = _variant_label(variant) + (ONLINE_TEXT if online else "")
            parts.append(f"| {label} | " + " | ".join(row) + " |")
        parts.append("")
    return parts


def _ablation_section(experiment: Experiment) -> list[str]:
    name, settings = experiment.root.name, experiment.settings
    finished = _finished(experiment)
    table = ablation_markdown(settings, ablation_results(settings, list(experiment.jobs)))
    body = [("### " + line[3:]) if line.startswith("## ") else line
            for line in table.splitlines()[1:]]
    return [f"## Ablation `{name}`", "", *_notes(experiment), _totals(experiment, finished), "",
            "Produced and exported by:", "", "```",
            f"evofql ablate {_ablation_flags(settings)} --out DIR",
            f"evofql export DIR results/{name}", COMMAND, "```", "",
            _provenance(experiment, finished).rstrip("\n"), *body, ""]


def _navigator_flags(settings) -> str:
    defaults = type(settings)()
    flags = [f"--seeds {settings.num_seeds}", f"--first-seed {settings.first_seed}",
             f"--budget {settings.num_attempts}", "--ingredients " + " ".join(settings.ablated),
             " ".join(["--base-ingredients", *settings.base_ingredients])]
    if settings.validation_per_family != defaults.validation_per_family:
        flags.append(f"--validation-per-family {settings.validation_per_family}")
    if settings.validation_episodes != defaults.validation_episodes:
        flags.append(f"--validation-episodes {settings.validation_episodes}")
    if settings.time_limit_s is not None:
        flags.append(f"--time-limit {settings.time_limit_s:g}")
    return " ".join(flags)


def _navigator_ablation_section(experiment: Experiment) -> list[str]:
    name, settings = experiment.root.name, experiment.settings
    finished = _finished(experiment)
    page = navigator_ablation_markdown(ablation_validation(settings, experiment.root))
    body = [("### " + line[3:]) if line.startswith("## ") else line
            for line in page.splitlines()[1:]]
    return [f"## Navigator ablation `{name}`", "", *_notes(experiment),
            _totals(experiment, finished), "", "Produced and exported by:", "", "```",
            f"evofql ablate --study navigator {_navigator_flags(settings)} --out DIR",
            f"evofql export DIR results/{name}", COMMAND, "```", "",
            _provenance(experiment, finished).rstrip("\n"), *body, ""]


def write_figures(results: Path, markdown: Path) -> list[Path]:
    """Write the figures that the document ``markdown`` shows beside it: Table III of each
    reproduction and the first successes of each directory of learner runs (both
    :func:`first_success_figure`); the paths written."""
    from evofql.report.figures import plot_first_successes, plot_learners

    def target(relative: str) -> Path:
        path = Path(markdown).parent / relative
        path.parent.mkdir(parents=True, exist_ok=True)
        return path

    written, reproductions = [], []
    for path in experiment_dirs(results):
        experiment = open_experiment(path)
        if experiment.kind in (ABLATION, NAVIGATOR_ABLATION):
            continue
        reproductions.append(path)
        tables = build_tables(experiment.settings, list(experiment.jobs), distinct=False,
                              finished=lambda job, root=path: is_exported_finished(job, root))
        written.append(plot_first_successes(tables, target(first_success_figure(path.name))))
    for path in _other_dirs(Path(results)):
        if has_learner_runs(path):
            written.append(plot_learners(first_success_cells(path, reproductions),
                                         target(first_success_figure(path.name))))
    return [path for path in written if path is not None]


def _other_dirs(results: Path) -> list[Path]:
    return sorted(p for p in results.iterdir() if p.is_dir() and _is_other_data(p))


def results_markdown(results: Path) -> str:
    """The whole document from the experiments exported into ``results``."""
    parts = ["# Results", "",
             f"Generated by `{COMMAND}` from the data committed in `results/` "
             "(`evofql export`: per run its config, attempts, summary, evolution and final "
             "Q-table; no trajectories). Do not edit it by hand: rerun the command; a test "
             "checks that this file is what the command generates. Measurements of an "
             f"earlier package, made before results were committed as data, are in "
             f"[{EARLIER}]({EARLIER}).", ""]
    found = experiment_dirs(results)
    if not found:
        parts += ["No experiment has been committed to `results/` yet. Run one "
                  "(`evofql reproduce --out DIR`, `evofql ablate --out DIR`), export it "
                  "(`evofql export DIR results/NAME`) and rerun the command above.", ""]
    experiments = [open_experiment(path) for path in found]
    reproduced = [e for e in experiments if e.kind not in (ABLATION, NAVIGATOR_ABLATION)]
    built = {experiment.root: _tables(experiment) for experiment in reproduced}
    for experiment in experiments:
        if experiment.kind == ABLATION:
            parts += _ablation_section(experiment)
        elif experiment.kind == NAVIGATOR_ABLATION:
            parts += _navigator_ablation_section(experiment)
        else:
            parts += _reproduction_section(experiment, built, reproduced)
    reproductions = [experiment.root for experiment in reproduced]
    others = _other_dirs(Path(results))
    parts += comparison_section(collect(reproductions, others))
    for path in others:
        if has_learner_runs(path):
            parts += learners_markdown(path, reproductions, figure=first_success_figure(path.name))
    parts += _other_data_section(Path(results))
    return "\n".join(parts).rstrip("\n") + "\n"
