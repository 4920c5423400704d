"""Learning curves on a benchmark and the training cost to a success rate.

A benchmark of a FQL run's tables as its attempts began (``evofql benchmark RUN_DIR
--at-attempts N ...``, :attr:`~evofql.experiments.benchmark_plan.Subject.attempt`) drives
each table frozen (ε = 0, no learning) on the suite, typically the ``validation`` split's,
so that a point of the curve is what the run would do if it stopped training there. Per run
(the subjects of one run directory, by attempt), each point is the success rate over the
suite with Wilson's interval (:mod:`evofql.analysis.benchmark`), and the **cost** to a
success rate of :data:`~evofql.analysis.benchmark_targets.SUCCESS_OVERALL` is the first
point that reaches it: the attempts before it, their control steps and their wall time on
the machine that ran them (:attr:`~evofql.experiments.benchmark_plan.Subject.trained_s`, one
run a core: core-hours). A run whose points never reach it is reported with its best point
(the cost is then more than its last point's, censored, not missing).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from evofql.analysis.benchmark import BenchmarkResults, Rate
from evofql.analysis.benchmark_targets import SUCCESS_OVERALL
from evofql.experiments.benchmark_plan import OVERALL, Subject


@dataclass(frozen=True)
class CurvePoint:
    """A run's table as attempt :attr:`attempt` began, judged on the suite."""

    attempt: int
    steps: int
    seconds: float | None
    success: Rate
    spl: float

    @property
    def attempts_before(self) -> int:
        return self.attempt - 1


@dataclass(frozen=True)
class LearningCurve:
    """One run's points, by attempt."""

    label: str
    """The run's subjects' label, less the attempt."""
    points: tuple[CurvePoint, ...]

    def reached(self, share: float = SUCCESS_OVERALL) -> CurvePoint | None:
        """The first point whose success rate is at least ``share``; None if none is."""
        return next((p for p in self.points if p.success.rate >= share), None)

    def best(self) -> CurvePoint:
        return max(self.points, key=lambda p: (p.success.rate, -p.attempt))


def learning_curves(results: BenchmarkResults) -> list[LearningCurve]:
    """The curves of the benchmark's subjects with an attempt, one per run directory, in
    the plan's order; over the suite (its overall group), else the first group."""
    group = OVERALL if OVERALL in results.groups else results.groups[0]
    runs: dict[str, list[Subject]] = {}
    for subject in results.plan.subjects:
        if subject.attempt is not None:
            runs.setdefault(str(Path(subject.run_dir)), []).append(subject)
    curves = []
    for subjects in runs.values():
        points = []
        for subject in sorted(subjects, key=lambda s: s.attempt):
            cell = results.cell(subject, group)
            points.append(CurvePoint(subject.attempt, subject.trained_steps,
                                     subject.trained_s, cell.success, cell.spl))
        label = subjects[0].label.rsplit(", before attempt", 1)[0]
        curves.append(LearningCurve(label, tuple(points)))
    return curves


def _hours(seconds: float | None) -> str:
    return "–" if seconds is None else f"{seconds / 3600:.2f}"


def training_cost_markdown(curves: list[LearningCurve], suite: str, figure: str | None
                           ) -> list[str]:
    """The page's section: each run's points, and its cost to :data:`SUCCESS_OVERALL`."""
    target = f"{100 * SUCCESS_OVERALL:.0f} %"
    lines = ["## Learning curves and the training cost", "",
             f"Each run's tables as the attempts named began, driven frozen (ε = 0, no "
             f"learning) on the `{suite}` suite: the success rate over its layouts by the "
             f"attempts before the table (`evofql.analysis.training_cost`). The cost to "
             f"{target}: the attempts, control steps and wall time (one run a core: "
             f"core-hours, breaks left out) before the first table that reaches it; a run "
             f"that never does is shown with its best table, its cost more than its last "
             f"point's.", "",
             f"| run | success by attempts trained | to {target}: attempts | steps | "
             "core-hours |", "|---|---|---|---|---|"]
    for curve in curves:
        points = ", ".join(f"{p.attempts_before}: {100 * p.success.rate:.0f} %"
                           for p in curve.points)
        reached = curve.reached()
        if reached is None:
            last, best = curve.points[-1], curve.best()
            cost = (f"> {last.attempts_before} (best {100 * best.success.rate:.0f} % "
                    f"[{100 * best.success.low:.0f}–{100 * best.success.high:.0f}] after "
                    f"{best.attempts_before})", f"> {last.steps}", f"> {_hours(last.seconds)}")
        else:
            cost = (str(reached.attempts_before), str(reached.steps), _hours(reached.seconds))
        lines.append(f"| {curve.label} | {points} | " + " | ".join(cost) + " |")
    if figure is not None:
        lines += ["", f"![Each run's success rate on the {suite} suite by the attempts it "
                      f"had trained]({figure})"]
    return [*lines, ""]
