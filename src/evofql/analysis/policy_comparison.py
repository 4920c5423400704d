"""``docs/results.md``'s comparison of every policy evaluated greedily: the baselines that
need no learning beside the learners after training.

The rows come from every ``evaluation.json`` committed under ``results/``
(:func:`evofql.evaluation.episodes.read_summary`):

- a baseline's (``evofql evaluate --policy NAME --scenario S --out results/baselines/…``):
  the ``policy`` it names (:data:`evofql.commands.evaluate.BASELINE_NAMES`);
- a trained run's (``evofql evaluate RUN_DIR``, kept by ``evofql export``): in a
  reproduction, its preset's R1 evo from scratch, the paper's proposed model; elsewhere (a
  directory of other runs such as ``results/ppo``), the policy its evaluation names
  (``ppo-features-greedy``…).

Each cell pools a row's evaluations on one scenario: the success rate (with its min–max over
runs, where there are several), the collision rate and the SPL, means over the evaluations,
and how many were pooled. The table says when the cells were not all made with the same
episodes, seed and jitter. An evaluation without the provenance of the code that made it
(written before evaluations recorded it, :func:`evofql.evaluation.episodes.write_evaluation`) is
left out, and the section says how many and where: its simulator may not be today's.
"""

from __future__ import annotations

import statistics
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

from evofql.evaluation.episodes import learning_text, read_summary, settings_text
from evofql.experiments.evaluations import pool_evaluations
from evofql.experiments.export import open_experiment
from evofql.experiments.jobs import SCENARIOS, variant_name
from evofql.experiments.scenario_files import TRANSFER_PREFIX
from evofql.training.run_dir import RunDir

MAIN_VARIANT = variant_name("r1", True)
"""The variant of the runs evaluated after training: R1 with evolution from scratch."""


@dataclass(frozen=True)
class Evaluated:
    """One ``evaluation.json``, with the row it belongs to."""

    row: str
    scenario: str
    document: dict


def _scenario_name(document: dict) -> str:
    """The evaluated scenario's name: a shipped one as it is, a file by its stem."""
    name = str(document["scenario"])
    return name if name in SCENARIOS else Path(name).stem


def collect(reproductions: Iterable[Path], others: Iterable[Path]) -> list[Evaluated]:
    """Every evaluation under the reproductions' main-model runs and under the directories
    of other data, in a stable order (with and without provenance)."""
    found = []
    for root in reproductions:
        evaluated = sorted(((Path(job.run_dir) / folder, job.place)
                            for job in open_experiment(root).jobs
                            if job.place is not None and job.place.variant == MAIN_VARIANT
                            and not job.place.group.startswith(TRANSFER_PREFIX)
                            for folder in RunDir.EVALUATION_FOLDERS), key=lambda found: found[0])
        for path, place in evaluated:
            document = read_summary(path)
            if document is not None:
                found.append(Evaluated(f"`{place.owner}` R1 evo, after training ({root.name})"
                                       + learning_text(document) + _rule(document), place.group,
                                       document))
    for root in others:
        for summary in sorted(Path(root).rglob("evaluation.json")):
            document = read_summary(summary.parent)
            if document is not None:
                found.append(Evaluated(f"`{document['policy']}` ({root.name})"
                                       + _rule(document), _scenario_name(document), document))
    return found


def _rule(document: dict) -> str:
    """What a row adds to its label for an evaluation with the target disc as its rule."""
    return ", target disc only" if document.get("success", "scenario") == "disc" else ""


def _cell(evaluations: list[dict]) -> str:
    pooled = pool_evaluations(evaluations)
    collisions = statistics.fmean(float(d["collision_rate"]) for d in evaluations)
    success = f"{pooled.mean_success_rate:.0%}"
    if pooled.num_runs > 1:
        success += (f" [{pooled.min_success_rate:.0%}–{pooled.max_success_rate:.0%}] of "
                    f"{pooled.num_runs} runs")
    return f"{success}; collisions {collisions:.0%}; SPL {pooled.mean_spl:.2f}"


def comparison_section(collected: list[Evaluated]) -> list[str]:
    """The section's lines; none when nothing with provenance was evaluated."""
    evaluated = [e for e in collected if e.document.get("provenance")]
    unknown = sorted({e.row for e in collected if not e.document.get("provenance")})
    if not evaluated:
        return []
    scenarios = [s for s in SCENARIOS if any(e.scenario == s for e in evaluated)]
    scenarios += sorted({e.scenario for e in evaluated} - set(scenarios))
    rows = list(dict.fromkeys(e.row for e in evaluated))
    settings = sorted({settings_text(e.document) for e in evaluated})
    parts = ["## Baselines and learners, evaluated greedily", "",
             "Every policy driven greedily (ε = 0) from jittered starts (`evofql evaluate`), "
             "frozen (no learning) unless its row says 'learning within each episode' "
             "(`--learning online`): the baselines that need no learning "
             "([baselines.md](baselines.md)) beside the learners' final policies. Each "
             "cell: the success rate (mean over the runs evaluated, with their min–max "
             "where there are several), the collision rate and SPL (means).", "",
             f"Every evaluation: {settings[0]}." if len(settings) == 1 else
             "The evaluations were not all made with the same settings ("
             + "; ".join(settings) + "): compare cells with care.", "",
             *([f"Left out, made before evaluations recorded their provenance: "
                f"{', '.join(unknown)}.", ""] if unknown else []),
             "| policy | " + " | ".join(f"`{s}`" for s in scenarios) + " |",
             "|---" * (len(scenarios) + 1) + "|"]
    for row in rows:
        cells = []
        for scenario in scenarios:
            found = [e.document for e in evaluated if e.row == row and e.scenario == scenario]
            cells.append(_cell(found) if found else "–")
        parts.append(f"| {row} | " + " | ".join(cells) + " |")
    commits = sorted({str(e.document["provenance"].get("git_commit") or "unknown")
                      for e in evaluated})
    return [*parts, "", f"Made by the code of commit {', '.join(commits)}.", ""]
