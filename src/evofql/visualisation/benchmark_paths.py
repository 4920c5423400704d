"""Where every subject of a benchmark drove: one top-down panel per layout, its walls, start
and target drawn as :func:`~evofql.visualisation.scenario_map.draw_scenario` draws them, and
each subject's episodes as lines of its colour, ending in a marker (a green dot where the
episode reached the target, a red cross at a collision, a grey square at the time limit)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from evofql.visualisation.scenario_map import draw_scenario
from evofql.world.scenario import Scenario

OUTCOME_MARKERS = {"success": ("o", "#2ca02c"), "collision": ("x", "#d62728"),
                   "timeout": ("s", "#7f7f7f")}
"""The marker and colour at the end of an episode's path, by outcome (a cross, not a dot, at
a collision: the start is a red dot)."""
COLUMNS = 4
"""Panels per row."""


@dataclass(frozen=True)
class PathsPanel:
    """One layout and every subject's episodes on it."""

    scenario: Scenario
    paths: tuple[tuple[np.ndarray, ...], ...]
    """Per subject (in the legend's order), each episode's (n, 2) positions, metres."""
    outcomes: tuple[tuple[str, ...], ...]
    """Per subject, each episode's outcome (:data:`OUTCOME_MARKERS`)."""


def plot_benchmark_paths(panels: Sequence[PathsPanel], subjects: Sequence[str],
                         path: Path) -> Path:
    """Write a PNG of ``panels`` (:data:`COLUMNS` a row), the subjects' labels in the legend;
    return ``path``."""
    if not panels:
        raise ValueError("no layout to draw")
    rows = math.ceil(len(panels) / COLUMNS)
    columns = min(COLUMNS, len(panels))
    figure = Figure(figsize=(3.4 * columns, 3.4 * rows + 0.4 + 0.25 * len(subjects)),
                    layout="constrained")
    axes = figure.subplots(rows, columns, squeeze=False)
    colours = [f"C{index % 10}" for index in range(len(subjects))]
    for ax, panel in zip(axes.flat, panels, strict=False):
        draw_scenario(ax, panel.scenario)
        for colour, episodes, outcomes in zip(colours, panel.paths, panel.outcomes,
                                              strict=True):
            for points, outcome in zip(episodes, outcomes, strict=True):
                ax.plot(points[:, 0], points[:, 1], color=colour, lw=0.9, alpha=0.8)
                marker, end = OUTCOME_MARKERS[outcome]
                ax.plot(*points[-1], marker, ms=4, color=end)
        ax.set_title(panel.scenario.name, fontsize=9)
        ax.tick_params(labelsize=7)
        ax.set_xlabel("x (m)", fontsize=7)
        ax.set_ylabel("y (m)", fontsize=7)
    for ax in list(axes.flat)[len(panels):]:
        ax.set_axis_off()
    handles = [Line2D([], [], color=colour, lw=2, label=label)
               for colour, label in zip(colours, subjects, strict=True)]
    handles += [Line2D([], [], ls="", marker=marker, color=end, label=f"ends: {outcome}")
                for outcome, (marker, end) in OUTCOME_MARKERS.items()]
    figure.legend(handles=handles, loc="outside lower center", ncols=2, fontsize=8,
                  frameon=False)
    FigureCanvasAgg(figure)
    figure.savefig(path, dpi=90)
    return path
