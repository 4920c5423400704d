"""Figures the READMEs of results/ quote, recomputed from the committed files beside them: a
changed run file, or a README edited by hand, fails here. (results/navigator-ablation and
results/navigator-pilots are checked by their own tests.)"""

import csv
import json
import re
from collections import defaultdict
from pathlib import Path

from evofql.evaluation.episodes import DEFAULT_JITTER
from evofql.world.layouts import FAMILIES, SPLITS, layout_name, suite_layouts

ROOT = Path(__file__).resolve().parents[2]
RESULTS = ROOT / "results"
RUN_FILES = {"config.json", "attempts.csv", "summary.json", "evolution.csv", "qtable.json",
             "finished.json"}
WORDS = {2: "two", 3: "three", 4: "four", 5: "five", 6: "six"}


def _readme(directory: str) -> str:
    return " ".join((RESULTS / directory / "README.md").read_text(encoding="utf-8").split())


def _json(path: Path) -> dict:
    return json.loads(path.read_text(encoding="utf-8"))


def _rows(path: Path) -> list[dict]:
    with open(path, newline="", encoding="utf-8") as handle:
        return list(csv.DictReader(handle))


def _config(run: Path) -> dict:
    return _json(run / "config.json")


def _commit(run: Path) -> str | None:
    return _config(run)["provenance"]["git_commit"]


def _seed(run: Path) -> int:
    return int(run.name.rsplit("seed-", 1)[1])


def _span(values) -> str:
    return f"{min(values)}–{max(values)}"


def _listing(items: list[str]) -> str:
    return items[0] if len(items) == 1 else f"{', '.join(items[:-1])} and {items[-1]}"


def _single(values):
    values = set(values)
    assert len(values) == 1, values
    return values.pop()


def _runs(experiment: str) -> list[Path]:
    return sorted(path.parent for path in (RESULTS / experiment / "runs").rglob("config.json"))


def test_ablation_its_size_its_commits_and_its_shortest_paths():
    doc = _readme("ablation")
    runs = _runs("ablation")
    scenarios = sorted({run.parts[-3] for run in runs})
    variants = {run.parts[-2] for run in runs}
    seeds = {_seed(run) for run in runs}
    attempts = _single(len(_rows(run / "attempts.csv")) for run in runs)
    assert len(runs) == len(scenarios) * len(variants) * len(seeds)
    assert attempts == _json(RESULTS / "ablation" / "ablation.json")["num_attempts"]
    assert (f"complete: {len(variants)} variants × {len(scenarios)} scenarios × {len(seeds)} "
            f"seeds × {attempts} attempts") in doc

    known = [run for run in runs if _commit(run)]
    assert {run.parts[-3] for run in known} == {"s-curve"}
    assert (f"to 189eae2 (the last {len(known)}, on `s-curve`: those whose `git_commit` is "
            "known)") in doc
    assert f"the `git_commit` of each of those {len(known)} runs names" in doc
    assert f'"unknown" is that of the {len(runs) - len(known)} runs made before' in doc

    # the 8-connected ℓ of that time: one per scenario, longer than the any-angle ℓ of the
    # later runs of results/tables
    for scenario in scenarios:
        old = _single(_json(run / "summary.json")["shortest_path_m"]
                      for run in runs if run.parts[-3] == scenario)
        new = _single(_json(run / "summary.json")["shortest_path_m"]
                      for run in _runs("tables") if run.parts[-3] == scenario)
        assert old > new
    assert "every summary's SPL uses the 8-connected ℓ of that time" in doc


def test_actors_seeds_cells_and_budget():
    doc = _readme("actors")
    cells = {cell: {_seed(run): run for run in (RESULTS / "actors" / cell).glob("seed-*")}
             for cell in ("one", "two")}
    assert cells["one"].keys() == cells["two"].keys()
    seeds = sorted(cells["one"])
    assert seeds == list(range(seeds[0], seeds[-1] + 1))
    runs = [run for cell in cells.values() for run in cell.values()]
    configs = [_config(run) for run in runs]
    preset = _single(config["preset"] for config in configs)
    scenario = _single(config["scenario"] for config in configs)
    budget = _single(config["num_attempts"] for config in configs)
    assert _single(config["reward"] for config in configs) == "r1"
    assert all(config["evolution"]["enabled"] for config in configs)
    assert {len(_rows(run / "attempts.csv")) for run in runs} == {budget}
    assert budget == _json(RESULTS / "tables" / "plan.json")["num_attempts"]
    assert (f"Preset `{preset}`, scenario `{scenario}`, {budget} attempts (the tables' budget)"
            in doc)
    assert f"Seeds {_span(seeds)}: fresh, used by no other experiment" in doc
    assert f"With {len(seeds)} seeds only a large difference" in doc
    assert f"Successes in the {budget} attempts" in doc
    assert f"censored at {budget}" in doc

    actors = _single(_config(run).get("actors") for run in cells["two"].values())
    assert {_config(run).get("actors", 1) or 1 for run in cells["one"].values()} == {1}
    assert f"`two` (`--actors {actors}`," in doc
    updates = _single(_config(run).get("actor_updates", "sum") for run in cells["two"].values())
    assert f"update rule was then `{updates}`" in doc
    for run in runs:
        assert {"attempts.csv", "evolution.csv", "summary.json", "config.json"} <= {
            path.name for path in run.iterdir()}
    # the two runs of a seed share their first attempt exactly
    for seed in seeds:
        assert (_rows(cells["one"][seed] / "attempts.csv")[0]
                == _rows(cells["two"][seed] / "attempts.csv")[0])
    # fresh: no other run in results/ has one of these seeds
    others = {_json(path).get("seed") for path in RESULTS.rglob("config.json")
              if "actors" not in path.relative_to(RESULTS).parts[:1]}
    assert others.isdisjoint(seeds)


def test_baselines_policies_scenarios_and_episodes():
    text = (RESULTS / "baselines" / "README.md").read_text(encoding="utf-8")
    doc = " ".join(text.split())
    scenarios = re.search(r"for s in ([^;]+); do", text).group(1).split()
    policies = re.search(r"for p in ([^;]+); do", text).group(1).split()
    directories = {path.parent for path in (RESULTS / "baselines").glob("*/evaluation.json")}
    assert {f"{p}-{Path(s).stem}" for p in policies for s in scenarios} == {
        path.name for path in directories}
    evaluations = [_json(path / "evaluation.json") for path in directories]
    for path, evaluation in zip(directories, evaluations, strict=True):
        assert path.name == f"{evaluation['policy']}-{Path(evaluation['scenario']).stem}"
        assert len(_rows(path / "episodes.csv")) == evaluation["num_episodes"]
    episodes = _single(e["num_episodes"] for e in evaluations)
    seed = _single(e["seed"] for e in evaluations)
    xy = _single(e["jitter_xy_m"] for e in evaluations)
    yaw = _single(e["jitter_yaw_deg"] for e in evaluations)
    assert (xy, yaw) == (DEFAULT_JITTER.xy_m, DEFAULT_JITTER.yaw_deg)
    assert f"--episodes {episodes} --out" in doc
    assert (f"{episodes} episodes each, seed {seed}, starts within {xy:g} m and ±{yaw:g}° "
            "(the evaluation's default jitter)") in doc


def test_benchmark_subjects_layouts_episodes_and_commit():
    doc = _readme("benchmark")
    root = RESULTS / "benchmark"
    plan = _json(root / "benchmark-plan.json")
    subjects = sorted(path for path in (root / "cells").iterdir() if path.is_dir())
    assert len(subjects) == len(plan["subjects"])
    layouts = _single(frozenset(path.name for path in subject.iterdir()) for subject in subjects)
    assert len(layouts) == plan["per_family"] * len(FAMILIES) + len(plan["scenarios"])
    cells = [_json(path) for path in (root / "cells").glob("*/*/cell.json")]
    assert len(cells) == len(subjects) * len(layouts)
    assert {cell["num_episodes"] for cell in cells} == {plan["num_episodes"]}
    assert (f"# A navigation benchmark: {len(subjects)} subjects on {len(layouts)} layouts "
            f"({plan['suite']} suite), {plan['num_episodes']} episodes each") in doc
    commit = _single(cell["provenance"]["git_commit"] for cell in cells)
    assert (f"on the code of commit {commit[:7]} (each `cell.json` names the commit whose "
            "code wrote it)") in doc
    shipped = _json(RESULTS / "tables" / "plan.json")["scenarios"]
    trained = {subject["run_dir"] for subject in plan["subjects"] if subject["run_dir"]}
    assert trained == {f"results/tables/runs/{preset}/{scenario}/r1-evo/seed-00"
                       for preset in ("paper", "evofql") for scenario in shipped}
    assert ("The trained subjects are seed 0 of the R1-evo runs of `results/tables` for "
            "`paper` and `evofql` on each shipped scenario: one seed per cell") in doc


def test_confirmation_seeds_budget_scenarios_and_commit():
    doc = _readme("confirmation")
    plan = _json(RESULTS / "confirmation" / "plan.json")
    runs = _runs("confirmation")
    assert {run.parts[-2] for run in runs} == {"r1-evo"}
    seeds = sorted({_seed(run) for run in runs})
    assert seeds == list(range(plan["first_seed"], plan["first_seed"] + plan["num_seeds"]))
    assert (f"seeds {_span(seeds)} (`--first-seed {seeds[0]}`), R1 with the evolutionary "
            "correction") in doc
    budget = _single(len(_rows(run / "attempts.csv")) for run in runs)
    assert budget == plan["num_attempts"]
    assert {run.parts[-3] for run in runs} == set(plan["scenarios"])
    scenarios = _listing([f"`{scenario}`" for scenario in plan["scenarios"]])
    assert f"{budget} attempts, on {scenarios}." in doc

    ablation = _runs("ablation")
    ablation_seeds = sorted({_seed(run) for run in ablation})
    ablation_scenarios = sorted({run.parts[-3] for run in ablation})
    assert (f"the ablation of `results/ablation` on seeds {_span(ablation_seeds)} of "
            f"{_listing([f'`{s}`' for s in ablation_scenarios])}, and those runs are also "
            f"seeds {_span(ablation_seeds)} of `results/tables`") in doc
    # "those runs are also seeds 0–4 of results/tables": each compared preset's tables run of
    # those seeds is, attempt for attempt, one of the ablation's runs
    by_cell = defaultdict(set)
    for run in ablation:
        by_cell[run.parts[-3], run.name].add((run / "attempts.csv").read_bytes())
    for preset in plan["presets"]:
        for scenario, name in by_cell:
            table_run = RESULTS / "tables" / "runs" / preset / scenario / "r1-evo" / name
            assert (table_run / "attempts.csv").read_bytes() in by_cell[scenario, name]
    assert set(seeds).isdisjoint({_seed(run) for run in [*ablation, *_runs("tables")]})
    assert "none of these seeds was used there" in doc

    commit = plan["provenance"]["git_commit"]
    assert {_commit(run) for run in runs} == {commit}
    assert f"on the code of commit {commit[:7]} (the plan's provenance)" in doc


def test_controls_settings_commits_and_outcomes():
    doc = _readme("controls")
    runs = sorted((RESULTS / "controls").glob("curve-paper-nolearning-seed*"))
    configs = {run: _config(run) for run in runs}
    seeds = sorted(config["seed"] for config in configs.values())
    budget = _single(config["num_attempts"] for config in configs.values())
    for run, config in configs.items():
        assert (config["scenario"], config["preset"]) == ("curve", "paper")
        assert config["fql"]["learning_rate"] == 0 and not config["evolution"]["enabled"]
        assert {path.name for path in run.iterdir()} == RUN_FILES
        assert len(_rows(run / "attempts.csv")) == budget
    assert (f"with learning rate 0 and no evolution, seeds {seeds[0]}-{seeds[-1]}, "
            f"{budget} attempts") in doc
    assert f"--attempts {budget} --out DIR` (S = {seeds[0]}…{seeds[-1]})" in doc

    by_commit: dict[str, list[int]] = defaultdict(list)
    for config in sorted(configs.values(), key=lambda c: c["seed"]):
        by_commit[config["provenance"]["git_commit"][:7]].append(config["seed"])
    parts = [f"{commit} (seed {s[0]})" if len(s) == 1 else f"{commit} (seeds {_span(s)})"
             for commit, s in by_commit.items()]
    assert f"on the package of commits {_listing(parts)}, the commit each run's" in doc

    rows = [row for run in runs for row in _rows(run / "attempts.csv")]
    assert all(row["outcome"] != "success" for row in rows)
    summaries = [_json(run / "summary.json") for run in runs]
    best = [summary["best_distance_m"] for summary in summaries]
    assert best == [min(float(row["min_target_distance_m"]) for row in _rows(run / "attempts.csv"))
                    for run in runs]
    path = _single(summary["shortest_path_m"] for summary in summaries)
    assert (f"All {len(rows)} attempts failed; the closest approaches to the target were "
            f"{min(best):.2f}–{max(best):.2f} m from it, on a {path:.2f} m shortest path") in doc

    base = sorted((RESULTS / "ablation" / "runs" / "curve" / "base").glob("seed-*"))
    assert [_seed(run) for run in base] == seeds
    for run in base:  # the same settings, with learning
        config, control = _config(run), configs[runs[seeds.index(_seed(run))]]
        for key in ("provenance", "fql", "evolution"):
            config.pop(key), control.pop(key)
        assert config == control
    succeeded = sum(_json(run / "summary.json")["num_successes"] > 0 for run in base)
    assert f"reached the target in {succeeded} of {len(base)} seeds" in doc


def test_heldout_runs_by_model_and_commit():
    doc = _readme("heldout")
    runs = _runs("heldout")
    judged = [run for run in runs if run.parts[-2] == "r1-evo"]
    others = [run for run in runs if run.parts[-2] != "r1-evo"]
    assert all(run.parts[-2].startswith("r0") or "noevo" in run.parts[-2] for run in others)
    first = _single(_commit(run) for run in judged)
    second = _single(_commit(run) for run in others)
    assert first == _json(RESULTS / "heldout" / "plan.json")["provenance"]["git_commit"]
    assert (f"The judged model's {len(judged)} runs (R1 evo) ran first, one at a time "
            f"(`--workers 1`)") in doc
    assert (f"on the code of {first[:7]}. The other {len(others)} (R0, and the models without "
            "evolution)") in doc
    beside = [run for run in (RESULTS / "learners" / "attempts-500").glob("*/*/seed-*")
              if _commit(run) == second]
    assert (f"at first beside the {len(beside)} 500-attempt runs of `results/learners` whose "
            f"provenance also names {second[:7]}, on the code of {second[:7]}") in doc
    checked = RESULTS / "heldout" / "runs" / "evofql" / "pillars" / "r1-evo" / "seed-00"
    assert {"attempts.csv", "evolution.csv", "qtable.json"} <= {p.name for p in checked.iterdir()}
    assert "as this export's `runs/evofql/pillars/r1-evo/seed-00`" in doc


def test_layout_learning_presets_layouts_and_commits():
    doc = _readme("layout-learning")
    root = RESULTS / "layout-learning"
    plan = _json(root / "plan.json")
    runs = _runs("layout-learning")
    presets = {run.parts[-4] for run in runs}
    layouts = {run.parts[-3] for run in runs}
    assert presets == {"paper", "evofql"} and len(runs) == len(presets) * len(layouts)
    assert {run.parts[-2] for run in runs} == {"r1-evo"}
    configs = [_config(run) for run in runs]
    budget = _single(config["num_attempts"] for config in configs)
    seed = _single(config["seed"] for config in configs)
    assert all(config["evolution"]["enabled"] and config["reward"] == "r1" for config in configs)
    assert {len(_rows(run / "attempts.csv")) for run in runs} == {budget}
    assert (f"each of `paper` and `evofql` learns from scratch for {budget} attempts (R1 with "
            f"the evolutionary correction, seed {seed}) in each of {len(layouts)} layouts of "
            "the test split") in doc
    per_family = len(layouts) // len(FAMILIES)
    assert layouts == {layout_name(family, s) for family, s in suite_layouts("test", per_family)}
    assert (f"the first {WORDS[per_family]} seeds of each family (`evofql generate FAMILY "
            f"--seed {SPLITS['test'].start} --count {per_family}`") in doc
    files = {path.stem for path in (root / "scenarios").glob("*.yaml")}
    assert files == layouts
    assert f"gives these {len(files)} files byte for byte" in doc

    planned = plan["provenance"]["git_commit"]
    same = [run for run in runs if _commit(run) == planned]
    (rerun,) = [run for run in runs if _commit(run) != planned]
    shown = f"{planned[:7]}…{'-dirty' if planned.endswith('-dirty') else ''}"
    assert (f"(the provenance of the plan and of {len(same)} of the {len(runs)} runs says "
            f"`{shown}`)") in doc
    assert f"One run (`{rerun.parts[-4]}`, `{rerun.parts[-3]}`) was made twice" in doc
    assert f"rerunning the command on the code of {_commit(rerun)[:7]} (its provenance)" in doc


def test_learners_seeds_budgets_and_shared_attempts():
    doc = _readme("learners")
    runs = sorted((RESULTS / "learners").glob("attempts-*/*/*/seed-*"))
    seeds = sorted({_seed(run) for run in runs})
    assert f"per seed `$s` ({_span(seeds)}) and scenario `$S`" in doc
    cells = defaultdict(set)
    for run in runs:
        budget = int(run.parts[-4].removeprefix("attempts-"))
        cells[budget, run.parts[-3], run.parts[-2]].add(_seed(run))
        assert _config(run)["num_attempts"] == budget == len(_rows(run / "attempts.csv"))
        assert (f"--out attempts-{budget}/{run.parts[-3]}/$S/seed-0$s" in doc
                and f"--attempts {budget} --out attempts-{budget}/{run.parts[-3]}/" in doc)
    assert all(found == set(seeds) for found in cells.values())
    long = sorted({scenario for budget, _, scenario in cells if budget == 500})
    assert f"# 500 attempts, {_listing(long)}: PPO as above" in doc

    ppo = [_config(run) for run in runs if run.parts[-3].startswith("ppo-")]
    assert _single(config["preset"] for config in ppo) == "evofql"
    fov = _single(config["camera_fov_deg"] for config in ppo)
    assert f"(its reward, perception and {fov:g}° camera;" in doc
    evaluated = [_json(run / "evaluation" / "evaluation.json") for run in runs
                 if run.parts[-4] == "attempts-50"]
    assert len(evaluated) == sum(run.parts[-4] == "attempts-50" for run in runs)
    episodes = _single(evaluation["num_episodes"] for evaluation in evaluated)
    assert f"evofql evaluate attempts-50/ppo-*/*/seed-* --episodes {episodes}" in doc

    shared = _json(RESULTS / "tables" / "plan.json")["num_attempts"]
    for run in runs:
        if run.parts[-3].startswith("fql-"):
            table = (RESULTS / "tables" / "runs" / run.parts[-3].removeprefix("fql-")
                     / run.parts[-2] / "r1-evo" / run.name)
            assert (_rows(run / "attempts.csv")[:shared] == _rows(table / "attempts.csv"))
    assert (f"The FQL runs' first {shared} attempts are those of the reproduction's R1-evo "
            "runs of the same seeds (`results/tables`)") in doc


def test_ppo_directories_hold_the_files_named():
    doc = _readme("ppo")
    runs = sorted(path for path in (RESULTS / "ppo").iterdir() if path.is_dir())
    base = {"config.json", "attempts.csv", "summary.json", "finished.json"}
    evaluated = []
    for run in runs:
        names = {path.name for path in run.iterdir()}
        assert names - base <= {"evaluation"} and base <= names
        if "evaluation" in names:
            evaluated.append(f"`{run.name}`")
    assert ("Each directory is one run's `config.json`, `attempts.csv`, `summary.json` and "
            f"`finished.json` (no trajectories); {_listing(evaluated)} also hold their greedy "
            "evaluation (`evaluation/`") in doc


def test_speed_names_every_committed_file():
    doc = _readme("speed")
    named = re.findall(r"([\w-]+)`", re.search(r"\(`evofql bench ([^)]*)\)", doc).group(1))
    assert sorted(named) == sorted(path.stem for path in (RESULTS / "speed").glob("*.json"))


def test_paper_classic_its_flow_its_mujoco_and_the_paused_runs():
    from evofql.perception.pipeline import CLASSIC_ALPHA, CLASSIC_NUM_ITER

    text = _readme("paper-classic")
    plan = _json(RESULTS / "paper-classic" / "plan.json")
    assert "on the full 256² frame, α" in text and f"{plan['num_seeds']} seeds," in text
    assert f"α = {CLASSIC_ALPHA:g}, {CLASSIC_NUM_ITER} Jacobi iterations" in text
    mujoco = _json(RESULTS / "tables" / "plan.json")["provenance"]["mujoco"]
    own = RESULTS / "paper-classic" / "runs" / "paper-classic"  # not the fidelity rows
    made = [run for run in _runs("paper-classic") if run.is_relative_to(own)]
    assert made and {_config(run)["provenance"]["mujoco"] for run in made} == {mujoco}
    assert f"({mujoco}, installed beside the pinned one)" in text
    step_ms = {run.relative_to(own).as_posix(): 1000 * _json(run / "timing.json")["wall_time_s"]
               / _json(run / "timing.json")["num_steps"] for run in made}
    paused = {"curve/r0-evo/seed-00", "curve/r0-noevo/seed-00", "s-curve/r0-noevo/seed-00"}
    others = sorted(ms for key, ms in step_ms.items() if key not in paused)
    median = others[len(others) // 2]
    assert all(step_ms[key] > 10 * median for key in paused)
    assert ("the seed-0 runs of `curve` R0 (evo and non evo) and of `s-curve` R0 non evo"
            in text and "more than ten times the median time a control step of the others"
            in text)
