"""``docs/results.md``, generated from the exported experiments in ``results/``
(:mod:`~evofql.experiments.export`) by ``evofql results results --markdown docs/results.md``.

Every experiment directory of ``results/`` (sorted by name) gets a section: a reproduction
(Tables III–V with the paper's values beside ours, each claim's verdict per preset with the
tests behind it, :mod:`~evofql.experiments.claims`) or an ablation (its table,
:mod:`~evofql.experiments.ablation_table`); each with the commands that produce and resume
it, how many of its planned runs are finished, the perception each preset's runs used, the
attempts and simulated time they add up to, and the provenance. Nothing in the document
depends on where ``results/`` lies or when it is generated, so the committed document can be
checked against the committed data.
"""

from __future__ import annotations

import json
from pathlib import Path

from evofql.experiments.export import (
    ABLATION,
    EXPORT_FILE,
    Experiment,
    is_exported_finished,
    open_experiment,
)
from evofql.experiments.jobs import FIDELITY_PRESET

COMMAND = "evofql results results --markdown docs/results.md"
"""The command that writes the committed document (from the repository's root)."""
EARLIER = "results-2026-12-earlier.md"
"""The measurements made before results were committed as data, beside this document."""
PERCEPTION_SHOWN = ("flow_method", "ego_motion", "densities", "num_regions")
"""The perception settings named per preset."""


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
    from evofql.experiments.ablation import PLAN_FILE as ABLATION_PLAN
    from evofql.experiments.reproduction import PLAN_FILE

    return ((path / "README.md").is_file() and not (path / PLAN_FILE).exists()
            and not (path / ABLATION_PLAN).exists())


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
    from evofql.training.run_dir import RunDir

    attempts = steps = 0
    seconds = 0.0
    for job in finished:
        rows = RunDir(job.run_dir).read_attempts()
        attempts += len(rows)
        steps += sum(int(row["num_steps"]) for row in rows)
        seconds += sum(float(row["sim_time_s"]) for row in rows)
    return (f"The finished runs hold {attempts} attempts, {steps} control steps, "
            f"{seconds / 3600:.2f} h of simulated time.")


def _perception(finished) -> list[str]:
    """One line per directory of runs (a preset, or ``r0``: the R0 runs that the presets of
    :data:`~evofql.experiments.jobs.R0_SHARED_PRESETS` share), its fidelity rows' runs apart:
    the perception its finished runs recorded."""
    from evofql.experiments.jobs import R0_SHARED_PRESETS
    from evofql.training.run_dir import RunDir

    seen: dict[tuple[str, bool], set[str]] = {}
    for job in finished:
        perception = RunDir(job.run_dir).read_settings().get("perception", {})
        shown = ", ".join(f"{name} `{perception.get(name)}`" for name in PERCEPTION_SHOWN)
        seen.setdefault((job.key.split("/")[1], job.fidelity), set()).add(shown)
    shared = f"R0 runs shared by {' and '.join(R0_SHARED_PRESETS)}"

    def label(owner: str, fidelity: bool) -> str:
        if owner == "r0":
            return shared
        return f"`{owner}`" + (", fidelity rows (the paper's perception)" if fidelity else "")

    return [f"- {label(*owner)}: {'; '.join(sorted(lines))}"
            for owner, lines in sorted(seen.items())]


def _provenance(experiment: Experiment, finished) -> str:
    from evofql.report.provenance import check_provenance, provenance_markdown
    from evofql.training.run_dir import RunDir

    plan = json.loads(experiment.plan_file.read_text()).get("provenance")
    text = provenance_markdown(check_provenance(plan, {j.key: RunDir(j.run_dir)
                                                       for j in finished}))
    export = experiment.root / EXPORT_FILE
    if export.exists():
        exported = json.loads(export.read_text()).get("provenance") or {}
        text += (f"Exported with evofql {exported.get('evofql')}, commit "
                 f"{exported.get('git_commit') or 'unknown'}.\n")
    return text


def _reproduce_flags(settings) -> str:
    tables = sorted(settings.tables)
    flags = ["--table " + ("all" if tables == [3, 4, 5] else " / ".join(map(str, tables))),
             f"--seeds {settings.num_seeds}", f"--budget {settings.num_attempts}"]
    if 5 in tables:
        flags.append(f"--transfer-budget {settings.num_transfer_attempts}")
    if settings.time_limit_s is not None:
        flags.append(f"--time-limit {settings.time_limit_s:g}")
    flags += ["--presets " + " ".join(settings.presets),
              "--scenarios " + " ".join(settings.scenarios)]
    if FIDELITY_PRESET in settings.presets:
        flags.append("--fidelity" if settings.fidelity else "--no-fidelity")
    return " ".join(flags)


def _ablation_flags(settings) -> str:
    flags = [f"--seeds {settings.num_seeds}", f"--budget {settings.num_attempts}",
             "--scenarios " + " ".join(settings.scenarios),
             "--ingredients " + " ".join(settings.ablated)]
    if settings.time_limit_s is not None:
        flags.append(f"--time-limit {settings.time_limit_s:g}")
    return " ".join(flags)


def _reproduction_section(experiment: Experiment) -> list[str]:
    from evofql.experiments.claims import check_claims
    from evofql.experiments.markdown_tables import claims_markdown, table_markdown
    from evofql.experiments.tables import CELL_LEGEND, build_tables

    name, settings = experiment.root.name, experiment.settings
    finished = _finished(experiment)
    flags = _reproduce_flags(settings)
    tables = build_tables(settings, list(experiment.jobs), distinct=False,
                          finished=lambda job: is_exported_finished(job, experiment.root))
    done, planned = len(finished), len(experiment.jobs)
    parts = [f"## Reproduction `{name}`", "",
             f"Runs finished: **{done} of {planned}**"
             + ("." if done == planned else " (INCOMPLETE: the tables and tests cover the "
                                           "finished runs only)."),
             _totals(experiment, finished), "",
             "Produced, resumed and exported by:", "", "```",
             f"evofql reproduce {flags} --out DIR --from-results results/{name}",
             f"evofql export DIR results/{name}", COMMAND, "```", "",
             "Perception of each preset's finished runs:", ""]
    parts += _perception(finished) or ["- no finished run"]
    parts += ["", _provenance(experiment, finished), "### Tables", "", CELL_LEGEND, "",
              "Table IV shows the solutions only: the distinct ones need the trajectories, "
              "which results/ does not keep (`evofql reproduce` counts them in DIR).", ""]
    parts += [table_markdown(table).replace("### ", "#### ", 1) for table in tables]
    parts += ["### The paper's claims", "", claims_markdown(check_claims(tables),
                                                            heading="####")]
    return parts


def _ablation_section(experiment: Experiment) -> list[str]:
    from evofql.experiments.ablation_table import ablation_markdown, ablation_results

    name, settings = experiment.root.name, experiment.settings
    finished = _finished(experiment)
    table = ablation_markdown(settings, ablation_results(settings, list(experiment.jobs)))
    body = [("### " + line[3:]) if line.startswith("## ") else line
            for line in table.splitlines()[1:]]
    return [f"## Ablation `{name}`", "", _totals(experiment, finished), "",
            "Produced and exported by:", "", "```",
            f"evofql ablate {_ablation_flags(settings)} --out DIR",
            f"evofql export DIR results/{name}", COMMAND, "```", "",
            _provenance(experiment, finished).rstrip("\n"), *body, ""]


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
    for path in found:
        experiment = open_experiment(path)
        parts += (_ablation_section(experiment) if experiment.kind == ABLATION
                  else _reproduction_section(experiment))
    parts += _other_data_section(Path(results))
    return "\n".join(parts).rstrip("\n") + "\n"
