"""The learning curves of a benchmark (:mod:`evofql.analysis.training_cost`): each run's
success rate on the suite by the attempts it had trained, with Wilson's 95 % interval, and
the target rate as a dashed line."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from evofql.analysis.benchmark_targets import SUCCESS_OVERALL
from evofql.analysis.training_cost import LearningCurve


def plot_learning_curves(curves: Sequence[LearningCurve], suite: str, path: Path) -> Path:
    """Write a PNG of ``curves`` to ``path``; return it."""
    if not curves:
        raise ValueError("no learning curve to draw")
    figure = Figure(figsize=(7.5, 4.2 + 0.22 * len(curves)), layout="constrained")
    ax = figure.subplots()
    for index, curve in enumerate(curves):
        x = [p.attempts_before for p in curve.points]
        y = [100 * p.success.rate for p in curve.points]
        low = [100 * (p.success.rate - p.success.low) for p in curve.points]
        high = [100 * (p.success.high - p.success.rate) for p in curve.points]
        ax.errorbar(x, y, yerr=[low, high], color=f"C{index % 10}", marker="o", ms=3,
                    lw=1.2, capsize=2, label=curve.label)
    ax.axhline(100 * SUCCESS_OVERALL, color="grey", ls="--", lw=1,
               label=f"target {100 * SUCCESS_OVERALL:.0f} %")
    ax.set_xlabel("attempts trained")
    ax.set_ylabel(f"success on the {suite} suite (%)")
    ax.set_ylim(0, 100)
    ax.grid(alpha=0.3)
    figure.legend(loc="outside lower center", fontsize=7, frameon=False)
    FigureCanvasAgg(figure)
    path.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(path, dpi=90)
    return path
