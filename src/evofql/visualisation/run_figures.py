"""Pictures of a training run: trajectories over the map (like Fig. 8) and a learning curve."""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from evofql.training.run_dir import RunDir
from evofql.visualisation.scenario_map import draw_scenario
from evofql.world.scenario import Scenario

OUTCOME_COLOURS = {"success": "#2ca02c", "collision": "#d62728", "timeout": "#7f7f7f"}


def plot_trajectories(scenario: Scenario, run_dir: Path, path: Path, *,
                      only_successes: bool = False) -> Path:
    """Every attempt of the run in ``run_dir`` over the map, coloured by outcome."""
    run = RunDir(run_dir)
    rows = run.read_attempts()
    fig, ax = plt.subplots(figsize=(6, 6), dpi=120)
    draw_scenario(ax, scenario)
    for row in rows:
        if only_successes and row["outcome"] != "success":
            continue
        number = int(row["attempt"])
        xy = run.trajectory_xy(number)
        success = row["outcome"] == "success"
        ax.plot(xy[:, 0], xy[:, 1], lw=1.6 if success else 0.6, alpha=0.9 if success else 0.35,
                color=OUTCOME_COLOURS[row["outcome"]], zorder=3 if success else 2)
    handles = [plt.Line2D([], [], color=c, label=o) for o, c in OUTCOME_COLOURS.items()]
    ax.legend(handles=handles, loc="upper left", fontsize=8)
    counts = {o: sum(r["outcome"] == o for r in rows) for o in OUTCOME_COLOURS}
    ax.set_title(f"{scenario.name}: {len(rows)} attempts "
                 f"({counts['success']} success, {counts['collision']} collision, "
                 f"{counts['timeout']} timeout)", fontsize=9)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return path


def plot_learning_curve(run_dir: Path, path: Path) -> Path:
    """Smallest distance to the target per attempt, outcome markers, bred children marked."""
    rows = RunDir(run_dir).read_attempts()
    attempts = np.array([int(r["attempt"]) for r in rows])
    distance = np.array([float(r["min_target_distance_m"]) for r in rows])
    fig, ax = plt.subplots(figsize=(8, 3.8), dpi=120)
    ax.plot(attempts, distance, color="#1f77b4", lw=1, label="closest approach")
    ax.plot(attempts, np.minimum.accumulate(distance), color="#1f77b4", ls="--", lw=1,
            label="best so far")
    for outcome, colour in OUTCOME_COLOURS.items():
        mask = np.array([r["outcome"] == outcome for r in rows])
        ax.scatter(attempts[mask], distance[mask], s=14, color=colour, label=outcome, zorder=3)
    for r in rows:
        if r["evolved"] == "1":
            ax.axvline(int(r["attempt"]), color="#9467bd", lw=0.8, alpha=0.5)
    ax.plot([], [], color="#9467bd", lw=0.8, label="started from a bred child")
    ax.set_xlabel("attempt")
    ax.set_ylabel("closest distance to target (m)")
    ax.set_ylim(bottom=0)
    ax.legend(fontsize=7, ncol=6, loc="lower center", bbox_to_anchor=(0.5, 1.0), frameon=False)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return path
