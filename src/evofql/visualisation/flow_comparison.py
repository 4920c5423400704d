"""The estimated and the true optical flow of one step side by side (like the paper's
Fig. 1b, twice): each over the camera frame, with the region densities of eq. (3) and the
regions' mean u, and the step's scores against the truth."""

from __future__ import annotations

import textwrap
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from evofql.evaluation.flow_snapshot import FlowSnapshot
from evofql.visualisation.perception import arrow_grid, draw_flow

ARROW_LENGTH_GRIDS = 1.2
"""The 95th percentile of the drawn motions is drawn this many arrow spacings long."""


def arrow_scale(flows: list[tuple[np.ndarray, np.ndarray | None]], width: int,
                grid_px: int) -> float:
    """One arrow scale for all panels, so that their arrows compare: the 95th percentile of
    the drawn motions becomes :data:`ARROW_LENGTH_GRIDS` arrow spacings long.

    Parameters
    ----------
    flows : list of (flow, valid or None)
        Each panel's flow (2, h, w) and where it is drawn.
    width : int
        Frame width in pixels.
    grid_px : int
        Arrow spacing in frame pixels.
    """
    speeds = []
    for flow, valid in flows:
        _, rows, cols = arrow_grid(flow.shape, width, grid_px)
        if valid is not None:
            shown = valid[rows, cols]
            rows, cols = rows[shown], cols[shown]
        speeds.append(np.hypot(flow[0, rows, cols], flow[1, rows, cols]).ravel())
    top = np.percentile(np.concatenate(speeds), 95) if sum(s.size for s in speeds) else 0.0
    return float(np.clip(ARROW_LENGTH_GRIDS * grid_px / top, 0.25, 20)) if top > 0 else 3.0


def describe(snapshot: FlowSnapshot) -> str:
    """The perception settings of a snapshot in words, for the figure's title."""
    s = snapshot.settings
    method = f"{s.flow_method} ({s.ego_motion} yaw)" if s.flow_method == "ego" else s.flow_method
    return f"flow {method}, {s.densities} densities"


def scores_line(snapshot: FlowSnapshot) -> str:
    """The step's scores against the truth, in one line (or why there are none)."""
    if snapshot.scores is None:
        return snapshot.no_truth_reason
    agree, counted = snapshot.sign_agreement
    sign = f"{agree}/{counted} regions" if counted else "no region moves enough"
    return (f"rel EPE {snapshot.scores.relative_epe:.2f}  ·  sign of mean u as the truth's: "
            f"{sign}")


def plot_flow_comparison(snapshot: FlowSnapshot, path: Path, *, grid_px: int = 12) -> Path:
    """Write the estimate and the truth of ``snapshot`` side by side (the estimate alone
    when there is no truth, saying why).

    Parameters
    ----------
    snapshot : FlowSnapshot
    path : Path
        PNG to write.
    grid_px : int
        Spacing of the arrows in frame pixels.

    Returns
    -------
    Path
    """
    frame, seen, truth = snapshot.frame, snapshot.seen, snapshot.truth
    width = frame.shape[1]
    panels = [(seen.flow, None)] + ([] if truth is None else [(truth.flow, truth.valid)])
    scale = arrow_scale(panels, width, grid_px)
    fig, axes = plt.subplots(1, len(panels), figsize=(5.2 * len(panels), 6.0), squeeze=False)
    scores = snapshot.scores
    draw_flow(axes[0, 0], frame, seen.flow, seen.densities, grid_px=grid_px, scale=scale,
              mean_u=None if scores is None else scores.mean_u)
    axes[0, 0].set_title("estimate")
    if truth is not None:
        draw_flow(axes[0, 1], frame, truth.flow, snapshot.truth_densities, grid_px=grid_px,
                  scale=scale, valid=truth.valid, mean_u=scores.true_mean_u)
        axes[0, 1].set_title("truth (depth buffer, camera poses)")
    width_chars = 70 * len(panels)
    fig.suptitle(textwrap.fill(f"step {snapshot.step} (a{snapshot.action + 1}): "
                               f"{describe(snapshot)}, arrows ×{scale:.2g}", width_chars)
                 + "\n" + textwrap.fill(scores_line(snapshot), width_chars), fontsize=10)
    footer = f"at the frame of step {snapshot.step - 1}; R = region density (eq. 3)"
    if truth is not None:
        footer += ", ū = mean u over the textured wall pixels (not dimmed)"
    fig.text(0.5, 0.01, textwrap.fill(footer, width_chars + 20), ha="center", fontsize=8)
    fig.tight_layout(rect=(0, 0.03, 1, 1))
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path
