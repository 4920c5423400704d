"""Pictures of the perception: the flow field over the camera frame with the region
densities (like the paper's Fig. 1b), and the membership functions (Fig. 3)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from evofql.perception.fuzzy import THIN_FULL, THIN_ZERO, thin_membership
from evofql.perception.regions import strip_bounds


def plot_flow_overlay(
    frame: np.ndarray,
    flow: np.ndarray,
    densities: np.ndarray,
    path: Path,
    *,
    grid_px: int = 12,
) -> Path:
    """Write the frame with the flow as arrows on a grid, the strips and their densities.

    Parameters
    ----------
    frame : ndarray, uint8, shape (H, W, 3)
        Camera frame (the later of the two frames the flow was computed from).
    flow : ndarray, shape (2, h, w)
        (u, v) in frame pixels on a grid that may be coarser than the frame by a factor.
    densities : ndarray, shape (n,)
        Region densities (eq. (3)), left to right.
    path : Path
        PNG to write.
    grid_px : int
        Spacing of the arrows in frame pixels.

    Returns
    -------
    Path
    """
    fig, ax = plt.subplots(figsize=(6, 6.4))
    draw_flow(ax, frame, flow, densities, grid_px=grid_px, scale=3.0)
    ax.set_title("optical flow (arrows ×3) and region densities, eq. (3)")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def arrow_grid(flow_shape: tuple[int, ...], width: int, grid_px: int
               ) -> tuple[float, np.ndarray, np.ndarray]:
    """Where the arrows go: the flow grid's coarseness, and the rows and columns (of the
    flow grid) of the arrows, ``grid_px`` frame pixels apart."""
    factor = width / flow_shape[-1]
    step = max(1, round(grid_px / factor))
    rows, cols = np.mgrid[step // 2 : flow_shape[-2] : step, step // 2 : flow_shape[-1] : step]
    return factor, rows, cols


def draw_flow(
    ax,
    frame: np.ndarray,
    flow: np.ndarray,
    densities: np.ndarray,
    *,
    grid_px: int = 12,
    scale: float = 3.0,
    valid: np.ndarray | None = None,
    mean_u: np.ndarray | None = None,
) -> None:
    """Draw the frame, the flow as arrows, the strips of eq. (3) and their densities.

    Parameters
    ----------
    ax : matplotlib Axes
    frame : ndarray, uint8, shape (H, W, 3)
    flow : ndarray, shape (2, h, w)
        (u, v) in frame pixels on a grid that may be coarser than the frame.
    densities : ndarray, shape (n,)
        Region densities, left to right.
    grid_px : int
        Spacing of the arrows in frame pixels.
    scale : float
        Arrows are drawn ``scale`` times as long as the motion.
    valid : ndarray, bool, shape (h, w), optional
        Where the flow means something; elsewhere the frame is dimmed and no arrow drawn.
    mean_u : ndarray, shape (n,), optional
        A mean u per region (px per frame) to print under its density.
    """
    height, width = frame.shape[:2]
    factor, rows, cols = arrow_grid(flow.shape, width, grid_px)
    ax.imshow(frame)
    if valid is not None:
        shade = np.zeros((*valid.shape, 4))
        shade[..., 3] = np.where(valid, 0.0, 0.6)
        ax.imshow(shade, extent=(-0.5, width - 0.5, height - 0.5, -0.5),
                  interpolation="nearest")
        shown = valid[rows, cols]
        rows, cols = rows[shown], cols[shown]
    ax.quiver(
        (cols + 0.5) * factor - 0.5,
        (rows + 0.5) * factor - 0.5,
        flow[0, rows, cols],
        flow[1, rows, cols],
        color="yellow",
        angles="xy",
        scale_units="xy",
        scale=1 / scale,
        width=0.004,
    )
    bounds = strip_bounds(width, len(densities))
    for edge in bounds[1:-1]:
        ax.axvline(edge - 0.5, color="white", ls="--", lw=1)
    for k, density in enumerate(densities):
        label = f"R{k + 1} = {density:.2f}"
        if mean_u is not None:
            label += "\nū = –" if not np.isfinite(mean_u[k]) else f"\nū = {mean_u[k]:+.1f} px"
        ax.text(
            (bounds[k] + bounds[k + 1]) / 2,
            height * 0.06,
            label,
            ha="center",
            va="top",
            color="white",
            bbox={"facecolor": "black", "alpha": 0.6, "pad": 2},
        )
    ax.set_xlim(-0.5, width - 0.5)
    ax.set_ylim(height - 0.5, -0.5)
    ax.set_axis_off()


def plot_memberships(
    path: Path,
    *,
    thin_full: float = THIN_FULL,
    thin_zero: float = THIN_ZERO,
    shape: str = "linear",
) -> Path:
    """Write the "thin" and "dense" membership functions over the density (Fig. 3)."""
    x = np.linspace(0, 1, 401)
    thin = thin_membership(x, thin_full=thin_full, thin_zero=thin_zero, shape=shape)
    fig, ax = plt.subplots(figsize=(5, 3))
    ax.plot(x, thin, label="thin (T)")
    ax.plot(x, 1 - thin, label="dense (D)")
    ax.set_xlabel("normalised flow density R_i (eq. 3)")
    ax.set_ylabel("membership")
    ax.set_title(f"input memberships ({shape}, breakpoints {thin_full}, {thin_zero})")
    ax.legend()
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path
