"""Figures docs/baselines.md quotes from the committed evaluations (`results/baselines`, the
learners' greedy evaluations in `results/tables` and `results/learners`), checked against
them: a changed evaluation file, or a doc edited by hand, fails here. The table of every
baseline on every scenario is generated into docs/results.md, which its own test checks."""

import csv
import json
import re
import statistics
from pathlib import Path

from doc_anchors import heading_anchors

ROOT = Path(__file__).resolve().parents[2]
RESULTS = ROOT / "results"
BASELINES = RESULTS / "baselines"
DOC = " ".join((ROOT / "docs" / "baselines.md").read_text().split())
CORRIDORS = ("curve", "s-curve")
PRESETS = ("paper", "tuned", "evofql")


def _json(path: Path) -> dict:
    return json.loads(path.read_text())


def _episodes(policy: str, scenario: str) -> list[dict[str, str]]:
    with open(BASELINES / f"{policy}-{scenario}" / "episodes.csv", newline="") as handle:
        return list(csv.DictReader(handle))


def _evaluation(policy: str, scenario: str) -> dict:
    return _json(BASELINES / f"{policy}-{scenario}" / "evaluation.json")


def _count(policy: str, scenario: str, outcome: str) -> int:
    return [e["outcome"] for e in _episodes(policy, scenario)].count(outcome)


def _median(episodes: list[dict[str, str]], column: str) -> float:
    return statistics.median(float(e[column]) for e in episodes)


def _percent(rate: float) -> str:
    return f"{round(100 * rate)} %"


def _shipped() -> list[str]:
    from evofql.experiments.jobs import SCENARIOS
    return list(SCENARIOS)


def _fql_runs(preset: str, scenario: str) -> list[Path]:
    return sorted((RESULTS / "tables" / "runs" / preset / scenario / "r1-evo").glob("seed-*"))


def _ppo_runs(observation: str, scenario: str) -> list[Path]:
    return sorted((RESULTS / "learners" / "attempts-50" / f"ppo-{observation}" / scenario)
                  .glob("seed-*"))


def _greedy(runs: list[Path], evaluation: str = "evaluation", rate: str = "success_rate"
            ) -> float:
    """The mean over the runs of their evaluations' rate, as the generated table gives it."""
    return statistics.mean(_json(run / evaluation / "evaluation.json")[rate] for run in runs)


def test_every_evaluation_is_the_command_of_the_page():
    loops = re.findall(r"for p in ([\w -]+?); do", DOC)
    policies = [p for loop in loops for p in loop.split()]
    scenarios = re.findall(r"for s in ([\w./ -]+?); do", DOC)
    assert len(set(scenarios)) == 1
    names = [Path(s).stem for s in scenarios[0].split()]
    assert sorted(p.name for p in BASELINES.iterdir() if p.is_dir()) == sorted(
        f"{p}-{s}" for p in policies for s in names)
    settings = {(e["num_episodes"], e["seed"], e["jitter_xy_m"], e["jitter_yaw_deg"])
                for e in (_evaluation(p, s) for p in policies for s in names)}
    ((episodes, seed, xy, yaw),) = settings
    assert all(len(_episodes(p, s)) == episodes for p in policies for s in names)
    assert f"## Results, {episodes} episodes each" in DOC
    assert f"SPL (over all {episodes} episodes, 0 for a failed one)" in DOC
    assert f"### Command and results, {episodes} episodes each" in DOC
    assert f"seed {seed}; starts within {xy:g} m and ±{yaw:g}°, the evaluation's default" in DOC
    assert f"(seed {seed}, starts within {xy:g} m and ±{yaw:g}°, MuJoCo)" in DOC


def test_the_learners_rows_and_their_safety_routines():
    scenarios = _shipped()
    fql = {len(_fql_runs(p, s)) for p in PRESETS for s in scenarios}
    ppo = {len(_ppo_runs(o, s)) for o in ("features", "image") for s in scenarios}
    (n_fql,), (n_ppo,) = fql, ppo
    episodes = {_json(run / "evaluation" / "evaluation.json")["num_episodes"]
                for p in PRESETS for s in scenarios for run in _fql_runs(p, s)}
    (n_episodes,) = episodes
    assert (f"(the full reproduction's R1-evo runs, {n_fql} seeds, each final table frozen, "
            f"`evofql evaluate DIR/runs/*/*/r1-evo/seed-* --episodes {n_episodes}`") in DOC
    assert (f"(`results/learners`: on the flow features, {n_ppo} seeds on every shipped "
            "scenario; on the image, the same)") in DOC
    distances = {p: {_json(run / "config.json").get("safety_distance_m")
                     for s in scenarios for run in _fql_runs(p, s)} for p in PRESETS}
    (evofql,) = distances["evofql"]
    assert evofql > 0 and distances["paper"] == distances["tuned"] == {None}
    configs = [_json(run / "config.json") for o in ("features", "image") for s in scenarios
               for run in _ppo_runs(o, s)]
    assert {c["learner"] for c in configs} == {"ppo"}
    assert {c["preset"] for c in configs} == {"evofql"}
    assert not any("safety_distance_m" in c for c in configs)
    assert (f"FQL `evofql` with the sonar safety routine below {evofql:g} m, `paper` and "
            "`tuned` without it; PPO, in `evofql`'s environment, without it") in DOC


def _learner_rates(scenario: str) -> dict[str, float]:
    rates = {}
    for preset in PRESETS:
        runs = _fql_runs(preset, scenario)
        rates[preset] = _greedy(runs)
        if (runs[0] / "evaluation-online").is_dir():
            rates[f"{preset} online"] = _greedy(runs, "evaluation-online")
    for observation in ("features", "image"):
        rates[f"ppo-{observation}"] = _greedy(_ppo_runs(observation, scenario))
    return rates


def test_braitenberg_beats_every_learner_on_the_corridors():
    for scenario in CORRIDORS:
        assert _evaluation("braitenberg", scenario)["success_rate"] == 1
        assert max(_learner_rates(scenario).values()) < 1
    online = _learner_rates("s-curve")
    assert online["evofql"] < online["evofql online"] < 1
    assert ("**Braitenberg beats every learner on the corridors.** It reaches the target of "
            "`curve` and of `s-curve` in every episode") in DOC
    assert ("With its table learning within each episode, `evofql` does better on `s-curve`, "
            "still below the reactive controller") in DOC


def test_nothing_blind_reaches_the_maze():
    assert _evaluation("bug2", "maze")["success_rate"] == 1
    assert _evaluation("braitenberg", "maze")["success_rate"] == 0
    assert all(_json(run / "evaluation" / "evaluation.json")["success_rate"] == 0
               for o in ("features", "image") for run in _ppo_runs(o, "maze"))
    frozen = max(_greedy(_fql_runs(p, "maze")) for p in PRESETS)
    disc = max(_greedy(_fql_runs(p, "maze"), "evaluation-disc") for p in PRESETS)
    assert (f"the learners' frozen tables (`evofql`'s with its safety routine) in at most "
            f"{_percent(frozen)} of the episodes (the maze's own rule, 10 % of the initial "
            f"distance), at most {_percent(disc)} for the target disc itself") in DOC
    assert "(Bug2, which does know," in DOC
    assert "Braitenberg and PPO (features and image, without the safety routine) in no episode" \
        in DOC


def test_braitenberg_on_the_corridors():
    from evofql.world.scenario_checks import A1_SPEED_M_S
    curve, s_curve = (_evaluation("braitenberg", s) for s in CORRIDORS)
    episodes = _episodes("braitenberg", "curve")
    successes = _count("braitenberg", "curve", "success")
    assert successes == len(episodes) == _count("braitenberg", "s-curve", "success")
    a1_s = _median(episodes, "shortest_path_m") / A1_SPEED_M_S
    assert (f"reaches it in {successes} of {len(episodes)} episodes on `curve` (SPL "
            f"{curve['spl']:.2f}, median {curve['median_time_to_target_s']:.1f} s; the shortest "
            f"path at a1's speed takes {a1_s:.1f} s) and on `s-curve` (SPL {s_curve['spl']:.2f}, "
            f"{s_curve['median_time_to_target_s']:.1f} s)") in DOC
    assert {round(curve["spl"], 1), round(s_curve["spl"], 1)} == {0.8}
    assert "must be compared with 100 % and SPL ≈ 0.8" in DOC


def test_braitenberg_away_from_the_corridors():
    zigzag = _episodes("braitenberg", "zigzag")
    assert _count("braitenberg", "zigzag", "timeout") == len(zigzag)
    (limit,) = {float(e["sim_time_s"]) for e in zigzag}
    assert (f"every episode times out after {limit:g} s ({_median(zigzag, 'path_length_m'):.1f} m "
            "driven, median") in DOC
    rooms = ("maze", "pillars")
    driven = [_median(_episodes("braitenberg", s), "path_length_m") for s in rooms]
    closest = [_median(_episodes("braitenberg", s), "min_target_distance_m") for s in rooms]
    collide = [_evaluation("braitenberg", s)["collision_rate"] for s in rooms]
    assert all(_evaluation("braitenberg", s)["success_rate"] == 0 for s in rooms)
    assert (f"({min(driven):.0f}–{max(driven):.0f} m driven, closest approach "
            f"{min(closest):.1f}–{max(closest):.1f} m, median) and hits a wall in "
            f"{round(100 * min(collide))}–{_percent(max(collide))} of the episodes") in DOC


def test_flow_balance():
    curve = _evaluation("flow-balance", "curve")
    won = [e for e in _episodes("flow-balance", "curve") if e["outcome"] == "success"]
    assert (f"({_percent(curve['success_rate'])}, SPL {curve['spl']:.2f}: its successful "
            f"episodes' median path {_median(won, 'path_length_m'):.2f} m against their shortest "
            f"{_median(won, 'shortest_path_m'):.2f} m)") in DOC
    for scenario in ("s-curve", "zigzag", "pillars"):
        assert _evaluation("flow-balance", scenario)["collision_rate"] == 1
    after = {s: _median(_episodes("flow-balance", s), "path_length_m")
             for s in ("s-curve", "zigzag")}
    maze = _evaluation("flow-balance", "maze")
    assert maze["success_rate"] == 0
    assert (f"it collides in every episode on `s-curve` (after {after['s-curve']:.1f} m, median), "
            f"`zigzag` (after {after['zigzag']:.1f} m) and `pillars`, and in "
            f"{_percent(maze['collision_rate'])} of them in the maze") in DOC


def test_the_floors_and_ppo_on_the_image():
    scenarios = [p.name.removeprefix("forward-") for p in BASELINES.glob("forward-*")]
    assert all(_evaluation("forward", s)["collision_rate"] == 1 for s in scenarios)
    random = [e for s in scenarios for e in _episodes("random", s)]
    assert {e["outcome"] for e in random} == {"collision"}
    times = [_median(_episodes("forward", s), "sim_time_s") for s in CORRIDORS]
    assert (f"corridors, median {times[0]:.1f} s / {times[1]:.1f} s), `random` in every one of "
            f"the {len(random)}") in DOC
    runs = {s: _ppo_runs("image", s) for s in _shipped()}
    assert all(_json(run / "evaluation" / "evaluation.json")["success_rate"] == 0
               for found in runs.values() for run in found)
    assert all(abs(_json(run / "evaluation" / "evaluation.json")["collision_rate"]
                   + _json(run / "evaluation" / "evaluation.json")["timeout_rate"] - 1) < 1e-9
               for found in runs.values() for run in found)
    (seeds,) = {len(found) for found in runs.values()}
    collide = [_greedy(found, rate="collision_rate") for found in runs.values()]
    assert (f"(0 % on every shipped scenario, {seeds} seeds): it collides less "
            f"({round(100 * min(collide))}–{_percent(max(collide))} of its episodes) only "
            "because the rest time out") in DOC


def test_where_the_goal_seeking_baselines_fail():
    maze = _episodes("potential-field", "maze")
    assert (f"In the maze {_count('potential-field', 'maze', 'collision')} of {len(maze)} "
            "episodes end on a wall") in DOC
    everywhere = [s for s in ("curve", "s-curve", "zigzag", "pillars")
                  if _evaluation("potential-field", s)["success_rate"] == 1]
    assert everywhere == ["curve", "s-curve", "zigzag", "pillars"]
    assert "100 % on `curve`, `s-curve`, `zigzag` and `pillars`" in DOC

    paths = [_median(_episodes(p, "s-curve"), "path_length_m") for p in ("bug2", "potential-field")]
    assert f"(median path {paths[0]:.1f} m against {paths[1]:.1f} m for the potential field)" in DOC
    s_curve = _episodes("bug2", "s-curve")
    late = [e for e in s_curve if e["outcome"] == "timeout"]
    assert (f"{len(late)} of {len(s_curve)} pass {_median(late, 'min_target_distance_m'):.2f} m "
            "(median) from the target's centre") in DOC
    zigzag = _episodes("bug2", "zigzag")
    first = zigzag[0]
    assert first["episode"] == "1" and first["outcome"] == "success"
    assert (f"and {_count('bug2', 'zigzag', 'timeout')} of {len(zigzag)} time out; in episode 1 "
            f"(a success, after {float(first['sim_time_s']):.1f} s)") in DOC
    pillars = _episodes("bug2", "pillars")
    assert f"`pillars` {_count('bug2', 'pillars', 'timeout')} of {len(pillars)} time out" in DOC
    assert (f"{_count('bug2', 'pillars', 'collision')} of {len(pillars)} episodes on `pillars` "
            "collide") in DOC



def test_the_links_to_sections_land():
    links = re.findall(r"\]\(([\w.-]*\.md)?#([^)]+)\)", DOC)
    assert {page for page, _ in links} >= {"results.md", ""}
    for page, anchor in links:
        assert anchor in heading_anchors(ROOT / "docs" / (page or "baselines.md")), (page, anchor)
