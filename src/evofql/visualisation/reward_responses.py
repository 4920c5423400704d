"""Reward responses of R1 (Section III.A, Figs. 5 and 6), for any :class:`R1Settings`.

- Fig. 5, condition 2 (the robot moved away from the obstacles): the reward against the
  progress to the target pdt − dt at a fixed dt, a straight line of slope g α / dt.
- Fig. 6, condition 3 (the robot moved closer to an obstacle): red, the reward against d_max
  at a fixed d_min, a straight line of slope −α / d_min; blue, against d_min at a fixed
  d_max, of the form −n/x with n = α d_max.

Rewards are drawn in units of α. Both presets can be drawn (:meth:`R1Settings.paper`,
:meth:`R1Settings.tuned`); the paper's d_max = 999 ("nothing detected") is marked on the
red curve, capped where the settings cap it. Figures are made with the Agg canvas directly,
so no global matplotlib state is touched.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from evofql.environment.rewards import COLLISION_DISTANCE_M, R1Settings, r1
from evofql.world.robot import NO_DETECTION, SONAR_RANGE_M, WHEEL_RADIUS_M, DriveSettings

_DRIVE = DriveSettings()
STEP_PROGRESS_M = _DRIVE.forward_rad_s * WHEEL_RADIUS_M * _DRIVE.control_period_s
"""Progress of one a1 step straight at the target (2 rad/s × 0.0975 m × 0.1 s = 1.95 cm)."""
FIXED_TARGET_DISTANCE_M = 2.0
"""dt held fixed in both figures."""
FIXED_D_MIN_M = 0.5
"""d_min held fixed on Fig. 6's red curve (pd_min is just above it: condition 3)."""
FIXED_D_MAX_M = SONAR_RANGE_M
"""d_max held fixed on Fig. 6's blue curve."""


def _r1(
    settings: R1Settings, d_min: float, pd_min: float, d_max: float, dt: float, pdt: float
) -> float:
    return r1(d_min, pd_min, d_max, dt, pdt, alpha=settings.reward_unit,
              d_max_cap=settings.d_max_cap, progress_gain=settings.progress_gain)


def _save(figure: Figure, path: Path) -> Path:
    FigureCanvasAgg(figure)
    figure.savefig(path, dpi=120)
    return path


def plot_condition2(settings: R1Settings, path: Path) -> Path:
    """Fig. 5: R1 on condition 2 against pdt − dt (dt fixed), written as a PNG to ``path``."""
    dt = FIXED_TARGET_DISTANCE_M
    progress = np.linspace(-2 * STEP_PROGRESS_M, 2 * STEP_PROGRESS_M, 81)
    # d_min = pd_min = 0.6 m: condition 2 (d_min >= pd_min), clear of d_l.
    rewards = [_r1(settings, 0.6, 0.6, 1.0, dt, dt + p) / settings.reward_unit for p in progress]
    figure = Figure(figsize=(6.0, 4.0), layout="constrained")
    axes = figure.add_subplot()
    axes.plot(progress * 100, rewards, color="tab:green")
    axes.axhline(1.0, color="0.6", linewidth=0.8, linestyle="--", label="α (no progress)")
    axes.axvline(
        STEP_PROGRESS_M * 100,
        color="0.6",
        linewidth=0.8,
        linestyle=":",
        label="one a1 step toward the target",
    )
    axes.set_xlabel("progress to the target pdt − dt (cm)")
    axes.set_ylabel("reward / α")
    axes.set_title(f"Fig. 5: R1, condition 2 (dt = {dt:g} m, gain {settings.progress_gain:g})")
    axes.legend(loc="upper left", fontsize="small")
    axes.grid(alpha=0.3)
    return _save(figure, path)


def plot_condition3(settings: R1Settings, path: Path) -> Path:
    """Fig. 6: R1 on condition 3 against d_max (red) and d_min (blue), written to ``path``."""
    dt = FIXED_TARGET_DISTANCE_M
    pdt = dt + STEP_PROGRESS_M
    figure = Figure(figsize=(10.0, 4.0), layout="constrained")
    red, blue = figure.subplots(1, 2)

    d_min = FIXED_D_MIN_M
    d_max = np.linspace(d_min, SONAR_RANGE_M, 60)
    rewards = [_r1(settings, d_min, d_min + 0.01, m, dt, pdt) / settings.reward_unit for m in d_max]
    red.plot(d_max, rewards, color="tab:red")
    nothing = _r1(settings, d_min, d_min + 0.01, NO_DETECTION, dt, pdt) / settings.reward_unit
    capped = "" if settings.d_max_cap is None else f", capped at {settings.d_max_cap:g} m"
    red.text(
        0.03,
        0.05,
        f"d_max = 999 (nothing detected{capped}): {nothing:.5g} α",
        transform=red.transAxes,
        fontsize="small",
    )
    red.set_xlabel("d_max (m)")
    red.set_ylabel("reward / α")
    red.set_title(f"d_min fixed at {d_min:g} m")
    red.grid(alpha=0.3)

    d_max_fixed = FIXED_D_MAX_M
    d_min_values = np.linspace(COLLISION_DISTANCE_M + 0.01, d_max_fixed, 80)
    rewards = [
        _r1(settings, m, m + 0.01, d_max_fixed, dt, pdt) / settings.reward_unit
        for m in d_min_values
    ]
    blue.plot(d_min_values, rewards, color="tab:blue")
    blue.set_xlabel("d_min (m)")
    blue.set_ylabel("reward / α")
    blue.set_title(f"d_max fixed at {d_max_fixed:g} m")
    blue.grid(alpha=0.3)

    figure.suptitle(
        f"Fig. 6: R1, condition 3 (pd_min = d_min + 1 cm, pdt − dt = {STEP_PROGRESS_M * 100:g} cm"
        f", dt = {dt:g} m)"
    )
    return _save(figure, path)


def write_reward_plots(out_dir: Path, settings: R1Settings, *, name: str = "r1") -> list[Path]:
    """Write Figs. 5 and 6 for ``settings`` as ``{name}-fig5.png`` and ``{name}-fig6.png``.

    Parameters
    ----------
    out_dir : Path
        Folder to write into; created if missing.
    settings : R1Settings
        The reward to draw (e.g. ``R1Settings.paper()`` with ``name="paper"``).
    name : str
        Prefix of the file names.

    Returns
    -------
    paths : list of Path
        The two files written.
    """
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    return [
        plot_condition2(settings, out_dir / f"{name}-fig5.png"),
        plot_condition3(settings, out_dir / f"{name}-fig6.png"),
    ]
