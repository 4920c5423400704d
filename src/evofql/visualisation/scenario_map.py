"""Top-down pictures of a scenario: walls, start, target, the sonar rays at a pose, and where
a greedy descent of the distance to the target gets stuck (:mod:`evofql.world.scenario_checks`)."""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.patches import Circle, Polygon

from evofql.world import robot
from evofql.world.robot import Pose
from evofql.world.scenario import Scenario
from evofql.world.scenario_checks import GreedyDescentMap

WALL_COLOURS = {"noise": "#6b5f4b", "checker": "#46535e", "flat": "#b0b0b0"}


def draw_scenario(ax, scenario: Scenario) -> None:
    """Draw walls (coloured by texture), the start pose and the target disc on ``ax``."""
    for wall in scenario.walls:
        ax.add_patch(Polygon(wall.corners(), closed=True, color=WALL_COLOURS[wall.texture]))
    target = scenario.target
    ax.add_patch(Circle(target.position, target.radius, color="#2ca02c", alpha=0.6))
    if scenario.success_rule == "fraction":
        reach = scenario.success_fraction * scenario.start.distance_to(target.position)
        ax.add_patch(Circle(target.position, reach, fill=False, ls="--", color="#2ca02c"))
    start = scenario.start
    ax.annotate("", xy=(start.x + 0.4 * np.cos(start.yaw), start.y + 0.4 * np.sin(start.yaw)),
                xytext=(start.x, start.y), arrowprops={"arrowstyle": "->", "color": "#d62728"})
    ax.plot(start.x, start.y, "o", color="#d62728", ms=5)
    xmin, xmax, ymin, ymax = scenario.bounds()
    ax.set_xlim(xmin, xmax)
    ax.set_ylim(ymin, ymax)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")


def draw_sonars(ax, pose: Pose, ranges: np.ndarray) -> None:
    """Draw the 16 sonar rays from ``pose``: solid to the hit, dotted to full range if none."""
    origins, directions = robot.sonar_world_rays(pose)
    for index, (origin, direction, reading) in enumerate(
        zip(origins, directions, ranges, strict=True)
    ):
        hit = reading < robot.NO_DETECTION
        length = reading if hit else robot.SONAR_RANGE_M
        end = origin + direction * length
        central = index in robot.CENTRAL_SONARS
        ax.plot([origin[0], end[0]], [origin[1], end[1]], ls="-" if hit else ":", lw=0.8,
                color="#ff7f0e" if central else "#1f77b4")
        if hit:
            ax.plot(*end, ".", ms=3, color="#ff7f0e" if central else "#1f77b4")


def draw_greedy_descent(ax, descent: GreedyDescentMap) -> None:
    """Shade the free space: light green where the greedy descent reaches the goal, light
    red where it sticks at a wall."""
    shade = np.full((*descent.free.shape, 4), 0.0)
    shade[descent.reaches_goal] = (0.17, 0.63, 0.17, 0.12)
    shade[descent.free & ~descent.reaches_goal] = (0.84, 0.15, 0.16, 0.18)
    x0, y0, cell = descent.origin[0], descent.origin[1], descent.grid_m
    nx, ny = descent.free.shape
    ax.imshow(shade.transpose(1, 0, 2), origin="lower", interpolation="nearest",
              extent=(x0 - cell / 2, x0 + (nx - 0.5) * cell, y0 - cell / 2,
                      y0 + (ny - 0.5) * cell))


def plot_scenario(scenario: Scenario, path: Path, *, pose: Pose | None = None,
                  sonar_ranges: np.ndarray | None = None,
                  descent: GreedyDescentMap | None = None) -> Path:
    """Write a top-down PNG of ``scenario``, with sonar rays when a pose and ranges are given
    and the greedy-descent shading when ``descent`` is."""
    fig, ax = plt.subplots(figsize=(6, 6), dpi=120)
    if descent is not None:
        draw_greedy_descent(ax, descent)
    draw_scenario(ax, scenario)
    if pose is not None and sonar_ranges is not None:
        draw_sonars(ax, pose, sonar_ranges)
    title = f"{scenario.name}: walls, start (red), target (green), sonars (orange = central)"
    if descent is not None:
        title += (f"\ngreedy descent reaches the goal from {descent.share:.0%} of the space "
                  "(green); stuck at walls (red)")
    ax.set_title(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return path
