"""Figures docs/design.md, docs/scenarios.md and docs/layouts.md quote from the committed
runs or from measurements of the shipped scenarios, recomputed here: a changed run file or
scenario, or a page edited by hand, fails here. (docs/coppeliasim.md quotes no result.)"""

import json
import math
from pathlib import Path

from evofql.experiments.jobs import PlanSettings
from evofql.world.layouts import split_of
from evofql.world.scenario import load_scenario
from evofql.world.scenario_checks import A1_SPEED_M_S, check_reach, straight_run_m

ROOT = Path(__file__).resolve().parents[2]
RESULTS = ROOT / "results"


def _doc(name: str) -> str:
    return " ".join((ROOT / "docs" / name).read_text(encoding="utf-8").split())


def _json(path: Path) -> dict:
    return json.loads(path.read_text(encoding="utf-8"))


def _single(values):
    values = set(values)
    assert len(values) == 1, values
    return values.pop()


def _percent(share: float) -> str:
    return f"{100 * share:.0f} %"


def _summaries(experiment: str, scenario: str) -> list[dict]:
    return [_json(path) for path in (RESULTS / experiment / "runs").rglob("summary.json")
            if _json(path.parent / "config.json")["scenario"] == scenario]


def test_design_the_seeds_of_a_cell_and_the_plan_defaults():
    doc = _doc("design.md")
    cells = {path.parent for path in (RESULTS / "tables" / "runs").glob("*/*/*/seed-*")}
    seeds = _single(len(list(cell.glob("seed-*"))) for cell in cells)
    assert f"how each preset does on the current code, over {seeds} seeds, is in" in doc
    plan = PlanSettings()
    assert (f"{plan.num_attempts} attempts a run for Tables III and IV, "
            f"{plan.num_transfer_attempts} for Table V, {plan.num_seeds} seeds a cell") in doc


def test_scenarios_the_reach_figures_of_the_shipped_files():
    doc = _doc("scenarios.md")
    runs = {}
    for name, row in (("curve", "`curve`"), ("s-curve", "`s-curve`"), ("maze", "`maze` (new)")):
        scenario = load_scenario(name)
        report = check_reach(scenario)
        run = straight_run_m(scenario)
        runs[name] = run
        assert (f"| {row} | {report.shortest_path_m:.2f} m | {report.drive_time_s:.0f} s | "
                f"{_percent(report.time_share)} | {_percent(report.greedy_share)} | "
                f"{run:.2f} m") in doc
        assert report.time_limit_s == 120
    assert "time limit 120 s in all three" in doc

    maze = load_scenario("maze")
    report = check_reach(maze)
    # head-on: shrinking the body by 0.1 m a side lengthens the run by about 0.1 m
    assert abs(straight_run_m(maze, margin_m=-0.1) - runs["maze"] - 0.1) < 0.03
    assert f"| {runs['maze']:.2f} m, head-on |" in doc
    assert f"meets the east boundary head-on after {runs['maze']:.2f} m" in doc
    assert (f"It keeps both rules ({_percent(report.time_share)}, "
            f"{_percent(report.greedy_share)})") in doc
    initial = math.hypot(maze.target.x - maze.start.x, maze.target.y - maze.start.y)
    goal = maze.success_fraction * initial
    assert (f"within {_percent(maze.success_fraction)} of the initial distance ({goal:.2f} m)"
            in doc)


def test_scenarios_the_8_connected_lengths_are_those_of_the_ablations_runs():
    doc = _doc("scenarios.md")
    lengths, shares, longer = [], [], []
    for name in ("curve", "s-curve"):
        old = _single(summary["shortest_path_m"] for summary in _summaries("ablation", name))
        scenario = load_scenario(name)
        lengths.append(f"{old:.2f} m")
        shares.append(_percent(old / A1_SPEED_M_S / scenario.time_limit_s))
        longer.append(100 * (old / check_reach(scenario).shortest_path_m - 1))
    assert (f"On `curve` and `s-curve` it was {lengths[0]} and {lengths[1]}, {shares[0]} and "
            f"{shares[1]} of the limit: the `shortest_path_m` of every run in "
            "`results/ablation`") in doc
    assert all(6 <= percent <= 7 for percent in longer)
    assert "the 8-connected grid path, 6–7 % longer" in doc


def test_layouts_the_layout_learning_runs_are_in_test_layouts():
    doc = _doc("layouts.md")
    plan = _json(RESULTS / "layout-learning" / "plan.json")
    seeds = [int(Path(name).stem.rsplit("-", 1)[1]) for name in plan["scenarios"]]
    assert {split_of(seed) for seed in seeds} == {"test"}
    assert _json(RESULTS / "benchmark" / "benchmark-plan.json")["suite"] == "test"
    assert ("the runs of `results/layout-learning` learn from scratch in test layouts and are "
            "judged there") in doc
