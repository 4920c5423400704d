"""Figures of the report: learning curves with seed bands, the first successes of Table III
and of the learners (Kaplan–Meier), successful trajectories (Fig. 8), failure modes (Fig.
9), reward responses (Figs. 5–6), memberships (Fig. 3), a flow field (Fig. 1b). Each
function writes one PNG and returns its path; figures are drawn on the Agg canvas directly
(no pyplot state), except where an existing plot function is reused.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from evofql.analysis.cells import ModelRow, ScenarioColumn, scenario_name
from evofql.analysis.failure_modes import FailureExample
from evofql.analysis.statistics import AttemptsCell
from evofql.analysis.tables import Table, success_trajectories
from evofql.environment.navigation_env import NavigationEnv
from evofql.evaluation.flow_snapshot import scripted_snapshot
from evofql.experiments.jobs import MODELS, Job, is_finished, run_key
from evofql.experiments.scenario_files import run_scenario, scenario_group
from evofql.perception.pipeline import PerceptionSettings
from evofql.training.run_dir import RunDir
from evofql.visualisation.flow_comparison import plot_flow_comparison
from evofql.visualisation.scenario_map import draw_scenario
from evofql.world.scenario import load_scenario

MODEL_COLOURS = {("r0", False): "#ff7f0e", ("r1", False): "#1f77b4", ("r0", True): "#d62728",
                 ("r1", True): "#2ca02c"}
MAX_TRAJECTORIES = 12
"""Successful attempts drawn per scenario in the Fig. 8 panels."""


def _save(figure: Figure, path: Path) -> Path:
    FigureCanvasAgg(figure)
    figure.savefig(path, dpi=100)
    return path


def _finished(jobs: dict[str, Job], preset: str, scenario: str, reward: str, evolution: bool,
              seeds: Sequence[int], finished: Callable[[Job], bool] = is_finished) -> list[Job]:
    keys = [run_key(preset, scenario_group(scenario), reward, evolution, s) for s in seeds]
    return [jobs[k] for k in keys if k in jobs and finished(jobs[k])]


def plot_learning_curves(jobs: dict[str, Job], preset: str, scenarios: Sequence[str],
                         seeds: Sequence[int], path: Path, *,
                         finished: Callable[[Job], bool] = is_finished) -> Path:
    """Closest approach to the target so far, per attempt: median over seeds and the band
    from the 25th to the 75th percentile, one line per model, one panel per scenario."""
    figure = Figure(figsize=(5 * len(scenarios), 3.6), layout="constrained")
    axes = figure.subplots(1, len(scenarios), squeeze=False)[0]
    for ax, scenario in zip(axes, scenarios, strict=True):
        for reward, evolution in MODELS:
            runs = _finished(jobs, preset, scenario, reward, evolution, seeds, finished)
            curves = [np.minimum.accumulate([float(r["min_target_distance_m"])
                                             for r in RunDir(j.run_dir).read_attempts()])
                      for j in runs]
            if not curves:
                continue
            length = min(len(c) for c in curves)
            stack = np.array([c[:length] for c in curves])
            attempts = np.arange(1, length + 1)
            colour = MODEL_COLOURS[(reward, evolution)]
            low, mid, high = np.percentile(stack, [25, 50, 75], axis=0)
            ax.plot(attempts, mid, color=colour, marker="o" if length < 20 else None, ms=3,
                    label=f"{ModelRow(reward, evolution).label} ({len(curves)} seeds)")
            ax.fill_between(attempts, low, high, color=colour, alpha=0.2, lw=0)
        ax.set_title(f"{ScenarioColumn(scenario).label}, preset '{preset}'",
                     fontsize=9)
        ax.set_xlabel("attempt")
        ax.set_ylabel("closest approach so far (m)")
        ax.set_ylim(bottom=0)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    return _save(figure, path)


def plot_successes(jobs: dict[str, Job], preset: str, scenarios: Sequence[str],
                   seeds: Sequence[int], path: Path, *, root: Path) -> Path:
    """Fig. 8: successful attempts over each map, coloured by model (at most
    :data:`MAX_TRAJECTORIES` per scenario, in model then seed order); a scenario file's map
    is the copy in ``root``, the experiment's directory, that its runs were made on."""
    figure = Figure(figsize=(4.5 * len(scenarios), 4.8), layout="constrained")
    axes = figure.subplots(1, len(scenarios), squeeze=False)[0]
    for ax, scenario in zip(axes, scenarios, strict=True):
        draw_scenario(ax, load_scenario(run_scenario(root, scenario)))
        drawn = 0
        for reward, evolution in MODELS:
            for job in _finished(jobs, preset, scenario, reward, evolution, seeds):
                for xy in success_trajectories(Path(job.run_dir),
                                               RunDir(job.run_dir).read_attempts()):
                    if drawn >= MAX_TRAJECTORIES:
                        break
                    ax.plot(xy[:, 0], xy[:, 1], lw=1.2, color=MODEL_COLOURS[(reward, evolution)])
                    drawn += 1
        for (reward, evolution), colour in MODEL_COLOURS.items():
            ax.plot([], [], color=colour, label=ModelRow(reward, evolution).label)
        ax.legend(fontsize=7, loc="upper left")
        ax.set_title(f"{scenario_name(scenario)}: {drawn} successful attempts drawn"
                     if drawn else f"{scenario_name(scenario)}: no successful attempt",
                     fontsize=9)
    return _save(figure, path)


def plot_failures(examples: Sequence[FailureExample], kind: str, path: Path) -> Path | None:
    """Fig. 9: the examples of one failure mode over their maps; None if there are none."""
    chosen = [e for e in examples if e.kind == kind][:3]
    if not chosen:
        return None
    figure = Figure(figsize=(4.5 * len(chosen), 4.8), layout="constrained")
    axes = figure.subplots(1, len(chosen), squeeze=False)[0]
    for ax, example in zip(axes, chosen, strict=True):
        draw_scenario(ax, load_scenario(example.scenario))
        ax.plot(example.xy[:, 0], example.xy[:, 1], color="#d62728", lw=1.4)
        ax.plot(*example.xy[-1], "x", color="black", ms=9, mew=2)
        ax.set_title(f"{example.run_dir.parent.name}/{example.run_dir.name}, attempt "
                     f"{example.attempt}\n{example.detail}", fontsize=8)
    figure.suptitle(kind)
    return _save(figure, path)


def plot_flow_field(path: Path, *, scenario: str = "curve", action: int = 1,
                    steps: int = 3) -> Path:
    """Fig. 1b: the flow the robot sees after ``steps`` periods of ``action`` (a2, left),
    rendered by the MuJoCo backend, beside the true image motion (as ``evofql view-flow``)."""
    env = NavigationEnv(scenario)
    try:
        snapshot = scripted_snapshot(env, [action] * steps, steps, PerceptionSettings())
    finally:
        env.close()
    return plot_flow_comparison(snapshot, path)


def _first_success_step(ax, cell: AttemptsCell, label: str, **style) -> None:
    """1 − S(t) of ``cell``'s Kaplan–Meier estimate as a step line up to its budget, its
    label with the seeds that succeeded."""
    km = cell.km
    share = [0.0, *(1.0 - s for s in km.survival)]
    ax.step([0, *km.times, cell.budget], [*share, share[-1]], where="post",
            label=f"{label} ({cell.succeeded}/{cell.seeds})", **style)


def _first_success_axes(ax, title: str, budget: int) -> None:
    ax.set_title(title, fontsize=9)
    ax.set_xlabel("attempt")
    ax.set_xlim(0, budget)
    ax.set_ylim(0, 1.02)
    ax.grid(alpha=0.3)
    if ax.get_lines():
        ax.legend(fontsize=6, loc="best")


def plot_learners(cells: Mapping[tuple[int, str], Sequence[tuple[str, AttemptsCell]]],
                  path: Path) -> Path | None:
    """The learners' first successes (:func:`~evofql.analysis.learners_table.
    first_success_cells`): per horizon (a row of panels) and scenario (a panel), the share
    of runs that have succeeded by each attempt, one line per learner, its colour the same in
    every panel (PPO dashed); None without any cell."""
    horizons = sorted({h for (h, _), found in cells.items() if found})
    scenarios = list(dict.fromkeys(s for (_, s) in cells))
    if not horizons:
        return None
    figure = Figure(figsize=(4.2 * len(scenarios), 3.0 * len(horizons)), layout="constrained")
    learners = list(dict.fromkeys(name for found in cells.values() for name, _ in found))
    grid = figure.subplots(len(horizons), len(scenarios), squeeze=False, sharey="row")
    for axes, horizon in zip(grid, horizons, strict=True):
        for ax, scenario in zip(axes, scenarios, strict=True):
            found = cells.get((horizon, scenario), ())
            for learner, cell in found:
                _first_success_step(ax, cell, learner, lw=1.6,
                                    color=f"C{learners.index(learner)}",
                                    ls="--" if learner.startswith("ppo") else "-")
            _first_success_axes(ax, f"{scenario}, within {horizon} attempts", horizon)
            if not found:
                ax.text(0.5, 0.5, f"no runs of {horizon} attempts", ha="center",
                        transform=ax.transAxes, fontsize=8, color="#777")
        axes[0].set_ylabel("runs with a first success")
    return _save(figure, path)


def plot_first_successes(tables: Sequence[Table], path: Path) -> Path | None:
    """Table III as a picture: per preset (a row of panels) and scenario (a panel), the
    share of runs that have succeeded by each attempt, 1 − S(t) of the Kaplan–Meier estimate
    that the table's medians come from (a run without a success counts until the budget:
    censored, not dropped), one line per model (without evolution the wider), the fidelity
    rows dashed. None when ``tables`` has no Table III."""
    tables = [table for table in tables if table.number == 3]
    if not tables:
        return None
    columns = tables[0].columns
    figure = Figure(figsize=(4.2 * len(columns), 3.0 * len(tables)), layout="constrained")
    grid = figure.subplots(len(tables), len(columns), squeeze=False, sharey=True)
    for axes, table in zip(grid, tables, strict=True):
        for ax, column in zip(axes, table.columns, strict=True):
            for row in table.rows:
                cell = table.cells[(row, column)][0]
                if not cell.seeds:
                    continue
                _first_success_step(ax, cell, row.label.replace(" (the paper's perception)", ""),
                                    lw=1.2 if row.evolution else 2.2,
                                    color=MODEL_COLOURS[(row.reward, row.evolution)],
                                    ls="--" if row.flow_method else "-")
            _first_success_axes(ax, f"{column.label}, preset '{table.preset}'",
                                max(table.cells[(r, column)][0].budget for r in table.rows))
        axes[0].set_ylabel("runs with a first success")
    return _save(figure, path)
