"""The navigator's ablation: its plan, its decision rule worked by hand, and the command."""

import itertools
from dataclasses import replace

import pytest

from evofql.analysis.benchmark import BenchmarkCell, rate
from evofql.analysis.navigator_ablation import (
    AblationValidation,
    RunValidation,
    chosen_variant,
    comparisons,
    sign_flip_p,
)
from evofql.cli import main
from evofql.experiments import navigator_ablation
from evofql.experiments.benchmark_plan import OVERALL, Subject
from evofql.experiments.navigator_ablation import (
    PLAN_FILE,
    ROUND_1,
    NavigatorAblationSettings,
    load_navigator_plan,
    plan_runs,
    save_navigator_plan,
    validation_layouts,
    variants,
)
from evofql.learners.fql.presets import preset_config
from evofql.report.navigator_ablation_markdown import navigator_ablation_markdown
from evofql.report.results_doc import results_markdown
from evofql.training.run_dir import RunDir


def test_the_variants_drop_each_ingredient_from_the_full_combination(tmp_path):
    settings = replace(ROUND_1, num_seeds=2, first_seed=3)
    assert [v.name for v in variants(settings)] == [
        "base", "full", "drop-bearing-3", "drop-stall-mode", "drop-safety-ring",
        "drop-relative-score"]
    assert ROUND_1.seeds == range(1, 6)
    runs = {run.job.key: run for run in plan_runs(settings, tmp_path)}
    assert len(runs) == 12 and list(runs)[:2] == ["runs/layouts/base/seed-03",
                                                  "runs/layouts/full/seed-03"]
    base = runs["runs/layouts/base/seed-04"].job.config
    assert base == preset_config("evofql", layouts="corridor,rooms,pillars,maze",
                                 split="train", seed=4, num_attempts=300).to_dict()
    full = runs["runs/layouts/full/seed-04"].job.config
    assert full["perception"]["bearing_sets"] == 3
    assert full["perception"]["stall_window_s"] == 5.0
    assert full["evolution"]["score"] == "relative"
    assert full["safety_ring_m"] == 0.15 and "safety_ring_m" not in base
    dropped = runs["runs/layouts/drop-stall-mode/seed-04"].job.config
    assert "stall_window_s" not in dropped["perception"]
    assert dropped["perception"]["bearing_sets"] == 3
    assert runs["runs/layouts/full/seed-03"].validation_key == "validation/full/seed-03"
    layouts = validation_layouts(settings)
    assert len(layouts) == 40 and layouts[0].name == "corridor-1000000"


def test_the_second_round_ablates_sonar_and_a4_on_the_first_rounds_full(tmp_path):
    settings = NavigatorAblationSettings()
    assert settings.seeds == range(11, 16) and settings.num_attempts == 300
    assert [v.name for v in variants(settings)] == ["base", "full", "drop-sonar-3",
                                                   "drop-a1-a3"]
    runs = {run.job.key: run for run in plan_runs(settings, tmp_path)}
    assert len(runs) == 20
    first_full = plan_runs(replace(ROUND_1, first_seed=11), tmp_path)[1].job.config
    base = runs["runs/layouts/base/seed-11"].job.config
    assert base == first_full  # the second round's base is the first round's full
    full = runs["runs/layouts/full/seed-11"].job.config
    assert full["perception"]["sonar_sets"] == 3 and full["controller_actions"] == 3
    assert {k: v for k, v in full["perception"].items() if not k.startswith("sonar")} \
        == base["perception"]
    only_a3 = runs["runs/layouts/drop-sonar-3/seed-12"].job.config
    assert "sonar_sets" not in only_a3["perception"] and only_a3["controller_actions"] == 3
    # The first round's plan, written before base_ingredients, still reads as it was.
    document = ROUND_1.to_dict()
    assert "base_ingredients" not in document
    assert NavigatorAblationSettings.from_dict(document) == ROUND_1
    with pytest.raises(ValueError, match="both ablated and in the base"):
        NavigatorAblationSettings(ingredients=("bearing-3",))
    with pytest.raises(ValueError, match="needs an ingredient to ablate"):
        NavigatorAblationSettings(ingredients=())


def test_one_ablated_ingredient_is_full_against_base_alone(tmp_path):
    # The third round's shape: one ingredient on top of a base; drop-<it> would be base.
    settings = NavigatorAblationSettings(first_seed=21, ingredients=("progress-closest",))
    assert [v.name for v in variants(settings)] == ["base", "full"]
    runs = {run.job.key: run for run in plan_runs(settings, tmp_path)}
    assert len(runs) == 10
    base = runs["runs/layouts/base/seed-21"].job.config
    full = runs["runs/layouts/full/seed-21"].job.config
    assert full["r1"]["progress_from"] == "closest" and "progress_from" not in base["r1"]
    assert {k: v for k, v in full["r1"].items() if k != "progress_from"} == base["r1"]
    validation = _validation({"base": [0.50] * 5, "full": [0.52] * 5}, settings=settings)
    assert [(c.with_, c.without) for c in comparisons(validation)] == [("full", "base")]
    assert chosen_variant(validation).name == "base"  # 2 points: within the margin
    validation = _validation({"base": [0.50] * 5, "full": [0.55] * 5}, settings=settings)
    assert chosen_variant(validation).name == "full"


def test_a_confirmation_runs_base_and_full_alone_and_chooses_nothing(tmp_path, capsys):
    settings = NavigatorAblationSettings(
        first_seed=100, num_seeds=10, ingredients=("sonar-3", "a1-a3", "progress-closest"),
        only_variants=("full", "base"))
    assert [v.name for v in variants(settings)] == ["base", "full"]  # the table's order
    runs = plan_runs(settings, tmp_path)
    assert len(runs) == 20 and runs[0].job.key == "runs/layouts/base/seed-100"
    full = runs[1].job.config
    assert full["perception"]["sonar_sets"] == 3 and full["r1"]["progress_from"] == "closest"
    assert runs[0].job.config == plan_runs(replace(ROUND_1, first_seed=100),
                                           tmp_path)[1].job.config  # the first round's full
    document = settings.to_dict()
    assert document["only_variants"] == ["full", "base"]
    assert NavigatorAblationSettings.from_dict(document) == settings
    assert "only_variants" not in NavigatorAblationSettings().to_dict()  # older plans
    validation = _validation({"base": [0.1] * 5, "full": [0.9] * 5}, settings=settings)
    assert [(c.with_, c.without) for c in comparisons(validation)] == [("full", "base")]
    assert chosen_variant(validation) is None  # compared, not chosen between
    assert "None: a confirmation, which runs full, base only" in \
        navigator_ablation_markdown(validation)
    for names in (("full",), ("base", "full", "drop-fov-90")):
        with pytest.raises(ValueError, match="must be among base, full, drop-sonar-3"):
            replace(settings, only_variants=names)
    assert main(["ablate", "--out", str(tmp_path / "x"), "--variants", "base", "full"]) == 2
    assert "--variants and --validation-* go with --study navigator" in \
        capsys.readouterr().err


def test_bad_settings_are_refused_and_a_plan_is_kept(tmp_path, monkeypatch):
    with pytest.raises(ValueError, match=r"unknown ingredients \['fov-90'\]"):
        NavigatorAblationSettings(ingredients=("fov-90",))
    with pytest.raises(ValueError, match="must be >= 1"):
        NavigatorAblationSettings(validation_episodes=0)
    save_navigator_plan(NavigatorAblationSettings(num_seeds=2), tmp_path)
    started = (tmp_path / PLAN_FILE).read_text()
    monkeypatch.setattr(navigator_ablation, "provenance", lambda: {"git_commit": "later"})
    save_navigator_plan(NavigatorAblationSettings(num_seeds=2), tmp_path)  # a resume
    assert (tmp_path / PLAN_FILE).read_text() == started  # the start's provenance kept
    assert load_navigator_plan(tmp_path).num_seeds == 2
    with pytest.raises(ValueError, match="holds a navigator ablation with other settings"):
        save_navigator_plan(NavigatorAblationSettings(num_seeds=3), tmp_path)


def test_the_sign_flip_p_is_the_share_of_sign_assignments_as_far_from_zero():
    # 3 pairs, all positive: of the 8 assignments, only all-plus and all-minus reach |mean|.
    assert sign_flip_p([0.1, 0.2, 0.3]) == pytest.approx(2 / 8)
    # 0.1, 0.2, -0.05: the sum is 0.25; the assignments' |sums| are 0.25, 0.35, 0.15 and
    # 0.05, each twice: 4 of 8 reach 0.25.
    assert sign_flip_p([0.1, 0.2, -0.05]) == pytest.approx(4 / 8)
    assert sign_flip_p([0.0, 0.0]) == 1.0
    assert sign_flip_p([0.1] * 5) == pytest.approx(2 / 32)


def _validation(successes: dict[str, list[float]], spl: float = 0.5,
                settings: NavigatorAblationSettings = ROUND_1) -> AblationValidation:
    settings = replace(settings, num_seeds=len(next(iter(successes.values()))), first_seed=0)
    subject = Subject(label="x", name="x")
    runs = []
    for variant, seed in itertools.product(variants(settings), settings.seeds):
        share = successes[variant.name][seed]
        count = round(80 * share)
        cell = BenchmarkCell(subject, OVERALL, 40, 80, rate(count, 80), rate(80 - count, 80),
                             rate(0, 80), spl * share, (0.0, 1.0), None, None)
        runs.append(RunValidation(variant, seed, {OVERALL: cell}))
    return AblationValidation(settings, tuple(runs), len(runs))


def test_the_rule_takes_the_best_unless_a_simpler_variant_is_within_its_margin():
    rows = {"base": [0.10] * 5, "full": [0.50] * 5, "drop-bearing-3": [0.20] * 5,
            "drop-stall-mode": [0.4875] * 5, "drop-safety-ring": [0.3] * 5,
            "drop-relative-score": [0.45] * 5}
    # drop-stall-mode is 1.25 points below full, within 2.5, with fewer ingredients.
    assert chosen_variant(_validation(rows)).name == "drop-stall-mode"
    rows["drop-stall-mode"] = [0.45] * 5
    assert chosen_variant(_validation(rows)).name == "full"  # 5 points below: full
    rows["base"] = [0.50] * 5  # the base ties: no ingredient at all
    assert chosen_variant(_validation(rows)).name == "base"
    table = comparisons(_validation(rows))
    assert [(c.with_, c.without) for c in table] == [
        ("full", "drop-bearing-3"), ("full", "drop-stall-mode"),
        ("full", "drop-safety-ring"), ("full", "drop-relative-score"), ("full", "base")]
    assert table[0].mean_difference == pytest.approx(0.30)
    # Four comparisons at 2/32, one at 1: Holm multiplies the smallest by 5.
    assert table[0].p == pytest.approx(2 / 32) and table[0].p_holm == pytest.approx(10 / 32)
    assert table[4].p == 1.0


def test_no_choice_until_every_run_is_validated():
    validation = _validation({"base": [0.1], "full": [0.2], "drop-bearing-3": [0.1],
                              "drop-stall-mode": [0.1], "drop-safety-ring": [0.1],
                              "drop-relative-score": [0.1]})
    partial = AblationValidation(validation.settings, validation.runs[:-1],
                                 validation.num_planned)
    assert chosen_variant(partial) is None and chosen_variant(validation).name == "full"


def test_the_command_trains_validates_and_decides(tmp_path, capsys):
    out = tmp_path / "navigator"
    args = ["ablate", "--study", "navigator", "--out", str(out), "--seeds", "1",
            "--first-seed", "1", "--budget", "2", "--time-limit", "4", "--ingredients",
            "bearing-3", "--base-ingredients", "--validation-per-family", "1",
            "--validation-episodes", "1", "--workers", "1", "--quiet"]
    assert main(args) == 0
    page = (out / "ablation.md").read_text()
    assert "Runs trained: 2 of 2; trained and validated: 2 of 2." in page
    assert "Chosen: **`" in page and "dropped from it" not in page  # one ingredient
    # Training figures, counted from the runs' attempts and trajectories.
    training = page.split("## Training, run by run")[1].split("## Decision")[0]
    full = RunDir(out / "runs/layouts/full/seed-01")
    outcomes = [row["outcome"] for row in full.read_attempts()]
    steps = [s for a in (1, 2) for s in full.read_trajectory(a)]
    chosen = [s for s in steps if s["safety"] == "0"]
    a4 = sum(s["action"] == "4" for s in chosen) / len(chosen)
    routine = 1 - len(chosen) / len(steps)
    assert (f"| `full` seed 1 | {outcomes.count('success')} | {100 * a4:.0f} % | "
            f"{100 * routine:.0f} % |") in training
    assert training.count("| `") == 2  # base and full: no drop- of one
    cells = sorted(p.parent.name for p in (out / "validation/full/seed-01").glob("*/cell.json"))
    assert cells == ["corridor-1000000", "maze-1000000", "pillars-1000000", "rooms-1000000"]
    # Its runs on another suite, labelled by variant and seed (a confirmation's way).
    bench = tmp_path / "bench"
    assert main(["benchmark", "--ablation", str(out), "--at-attempts", "2", "3",
                 "--per-family", "1", "--episodes", "1", "--time-limit", "1", "--workers", "1",
                 "--quiet", "--out", str(bench)]) == 0
    assert sorted(p.name for p in (bench / "cells").iterdir()) == [
        "base-seed-1-before-attempt-2", "base-seed-1-before-attempt-3",
        "full-seed-1-before-attempt-2", "full-seed-1-before-attempt-3"]
    assert main(["benchmark", "--ablation", str(tmp_path), "--out", str(bench)]) == 2
    assert "no navigator ablation there" in capsys.readouterr().err
    assert main([*args[:5], "--table-only"]) == 0  # the table alone, from the plan
    assert main([*args[:5], "--workers", "1", "--quiet"]) == 0  # resumed by its plan alone
    assert (out / "ablation.md").read_text() == page
    # Exported as data, then copied back: nothing left to run, the same page.
    exported = tmp_path / "results" / "navigator"
    assert main(["export", str(out), str(exported)]) == 0
    assert (exported / "navigator-ablation.json").is_file()
    assert len(list(exported.glob("validation/*/seed-01/*/cell.json"))) == 8
    assert not list(exported.glob("runs/**/trajectories"))
    again = tmp_path / "again"
    assert main([*args[:4], str(again), *args[5:], "--from-results", str(exported)]) == 0
    assert (again / "ablation.md").read_text() == page
    # The results page shows it, generated from the export.
    document = results_markdown(tmp_path / "results")
    assert "## Navigator ablation `navigator`" in document
    assert "evofql ablate --study navigator --seeds 1 --first-seed 1 --budget 2" in document
    assert page.splitlines()[-1] in document  # the decision
    assert main(["ablate", "--out", str(out), "--study", "navigator", "--scenarios",
                 "curve"]) == 2
    assert "--scenarios goes with --study preset" in capsys.readouterr().err


def test_the_settings_come_from_a_file_and_by_key_under_the_flags(tmp_path, capsys):
    from evofql.cli import build_parser
    from evofql.commands.ablate import _navigator_settings, _preset_settings

    config = tmp_path / "plan.yaml"
    config.write_text("num_seeds: 3\nnum_attempts: 40\nvalidation_episodes: 1\n")
    parse = build_parser().parse_args
    args = parse(["ablate", "--study", "navigator", "--out", str(tmp_path), "--config",
                  str(config), "--set", "num_attempts=60", "--budget", "70"])
    settings = _navigator_settings(args)
    assert (settings.num_seeds, settings.num_attempts, settings.validation_episodes) == (3, 70, 1)
    save_navigator_plan(settings, tmp_path)  # an earlier round's plan, with other defaults
    alone = parse(["ablate", "--study", "navigator", "--out", str(tmp_path)])
    assert _navigator_settings(alone).to_dict() == settings.to_dict()
    flagged = parse(["ablate", "--study", "navigator", "--out", str(tmp_path), "--seeds", "2"])
    assert _navigator_settings(flagged).num_seeds == 2  # flags given: the flags' settings
    args = parse(["ablate", "--out", str(tmp_path), "--set", "scenarios=[curve]"])
    assert _preset_settings(args).scenarios == ("curve",)
    assert main(["ablate", "--out", str(tmp_path), "--set", "num_seed=3"]) == 2
    assert "unknown ablation setting num_seed (valid:" in capsys.readouterr().err
