"""Figures docs/navigator.md quotes from the committed runs, checked against them: a changed
run file, or a doc edited by hand, fails here."""

import csv
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
DOC = " ".join((ROOT / "docs" / "navigator.md").read_text().split())


def _runs(experiment: str, preset: str, scenario: str) -> list[Path]:
    return sorted((ROOT / "results" / experiment / "runs" / preset / scenario / "r1-evo")
                  .glob("seed-*"))


def _outcomes(path: Path) -> list[str]:
    with open(path, newline="") as handle:
        return [row["outcome"] for row in csv.DictReader(handle)]


def _span(values: list[int]) -> str:
    return f"{min(values)}–{max(values)}"


def test_the_s_curve_runs_succeed_late_in_training_and_fail_frozen():
    runs = _runs("tables", "evofql", "s-curve")
    last = [_outcomes(run / "attempts.csv")[-10:].count("success") for run in runs]
    assert f"`s-curve`: {_span(last)} of the last 10 attempts in every seed" in DOC
    frozen = [_outcomes(run / "evaluation" / "episodes.csv") for run in runs]
    collide = sum(all(o == "collision" for o in episodes) for episodes in frozen)
    none = sum("success" not in episodes for episodes in frozen)
    assert (f"collides in every episode for {collide} of the {len(runs)} seeds and reaches "
            f"the target in none for a fifth") in DOC and none == collide + 1


def test_the_held_out_successes_per_run():
    per_run = {scenario: [_outcomes(run / "attempts.csv").count("success")
                          for run in _runs("heldout", "evofql", scenario)]
               for scenario in ("zigzag", "pillars")}
    paper = [_outcomes(run / "attempts.csv").count("success")
             for scenario in per_run for run in _runs("heldout", "paper", scenario)]
    assert (f"{_span(per_run['zigzag'])} of the 50 attempts a run on `zigzag` and "
            f"{_span(per_run['pillars'])} on `pillars`") in DOC
    assert f"`paper` {_span(paper)})" in DOC
    shipped = [_outcomes(run / "attempts.csv").count("success")
               for scenario in ("curve", "s-curve") for run in _runs("tables", "evofql", scenario)]
    assert f"against {_span(shipped)} on `curve` and `s-curve`" in DOC
