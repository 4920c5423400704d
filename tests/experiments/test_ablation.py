"""The ablation behind the evofql preset: its plan, its table, and the command."""

import json

import pytest

from evofql.analysis.ablation_table import ablation_markdown, ablation_results
from evofql.cli import main
from evofql.experiments.ablation import (
    AblationSettings,
    load_ablation_plan,
    plan_ablation,
    save_ablation_plan,
    variants,
)
from evofql.learners.fql.ingredients import INGREDIENTS
from evofql.learners.fql.presets import preset_config
from evofql.training.run_dir import ATTEMPT_FIELDS, RunDir

NAMES = [i.name for i in INGREDIENTS]


def _differs(a, b):
    return {k for k in a if a[k] != b[k]}


def test_each_ingredient_is_added_to_the_base_and_dropped_from_the_full(tmp_path):
    settings = AblationSettings(num_seeds=5)
    names = [v.name for v in variants(settings)]
    assert names == ["base", *[f"add-{n}" for n in NAMES], "full",
                     *[f"drop-{n}" for n in NAMES]]
    jobs = {job.key: job.config for job in plan_ablation(settings, tmp_path)}
    assert len(jobs) == 2 * (2 * len(NAMES) + 2) * 5
    base = jobs["runs/curve/base/seed-03"]
    full = jobs["runs/curve/full/seed-03"]
    assert base == preset_config("paper", seed=3, num_attempts=50).to_dict()
    chosen = jobs["runs/curve/drop-regions-5/seed-03"]  # the variant the preset is
    assert chosen == {**preset_config("evofql", seed=3, num_attempts=50).to_dict(),
                      "preset": "paper"}
    own_field = {"tuned-reward": {"r1"}, "translational": {"perception"},
                 "regions-5": {"perception"}, "fov-90": {"camera_fov_deg"},
                 "safety": {"safety_distance_m"}, "success-patience": {"evolution"}}
    for name in NAMES:
        assert _differs(jobs[f"runs/curve/add-{name}/seed-03"], base) == own_field[name]
        assert _differs(jobs[f"runs/curve/drop-{name}/seed-03"], full) == own_field[name]
    assert jobs["runs/s-curve/base/seed-00"]["scenario"] == "s-curve"


def test_a_subset_of_ingredients(tmp_path):
    settings = AblationSettings(ingredients=("safety", "translational"), num_seeds=1,
                                scenarios=("curve",))
    assert settings.ablated == ("translational", "safety")  # table order
    assert [v.name for v in variants(settings)] == [
        "base", "add-translational", "add-safety", "full", "drop-translational",
        "drop-safety"]
    assert len(plan_ablation(settings, tmp_path)) == 6


def test_bad_settings_are_refused(tmp_path):
    with pytest.raises(ValueError, match="curve, s-curve only, got maze"):
        AblationSettings(scenarios=("maze",))
    with pytest.raises(ValueError, match=r"unknown ingredients \['wider'\]"):
        AblationSettings(ingredients=("wider",))
    with pytest.raises(ValueError, match="seeds and attempts must be >= 1"):
        AblationSettings(num_seeds=0)
    save_ablation_plan(AblationSettings(num_seeds=2), tmp_path)
    save_ablation_plan(AblationSettings(num_seeds=2), tmp_path)  # the same: fine
    assert load_ablation_plan(tmp_path) == AblationSettings(num_seeds=2,
                                                            ingredients=tuple(NAMES))
    with pytest.raises(ValueError, match=r"ablation\.json: the directory holds an ablation "
                                         "with other settings"):
        save_ablation_plan(AblationSettings(num_seeds=3), tmp_path)
    with pytest.raises(FileNotFoundError, match="no ablation here"):
        load_ablation_plan(tmp_path / "elsewhere")


def _finish(job, outcomes, safety=0, children=0, spl=0.25):
    run = RunDir(job.run_dir)
    run.write_config(job.config, {})
    run.write_attempts([{**dict.fromkeys(ATTEMPT_FIELDS, 0), "attempt": i + 1,
                         "outcome": outcome, "num_safety_steps": safety}
                        for i, outcome in enumerate(outcomes)])
    run.finish({"num_attempts": len(outcomes), "spl": spl, "num_children_bred": children})


def test_the_table_censors_runs_that_never_succeed(tmp_path):
    settings = AblationSettings(scenarios=("curve",), num_seeds=3, num_attempts=4,
                                ingredients=("safety",))
    jobs = {job.key: job for job in plan_ablation(settings, tmp_path)}
    s, c, f = "success", "collision", "timeout"
    _finish(jobs["runs/curve/base/seed-00"], [c, s, c, s], children=1, spl=0.1)
    _finish(jobs["runs/curve/base/seed-01"], [c, c, c, c], children=2, spl=0.0)
    _finish(jobs["runs/curve/base/seed-02"], [c, c, f, f], children=0, spl=0.0)
    _finish(jobs["runs/curve/add-safety/seed-00"], [s, s, c, s], safety=3, spl=0.6)
    _finish(jobs["runs/curve/add-safety/seed-01"], [c, c, s, c], safety=5, spl=0.3)
    # seed 2 of add-safety is unfinished: a config but no marker
    RunDir(jobs["runs/curve/add-safety/seed-02"].run_dir).write_config(
        jobs["runs/curve/add-safety/seed-02"].config, {})
    rows = {r.variant.name: r for r in ablation_results(settings, list(jobs.values()))["curve"]}
    # base: first successes 2, never, never → S(2) = 2/3 > 0.5: median not reached
    assert rows["base"].cells(4) == ["base", "1/3", "> 4 [2, > 4]", "0 (0–2)", "0.033",
                                     "1.0", "0.0"]
    # add-safety: 1 and 3 → S(1) = 0.5: median 1; S(3) = 0, where both bounds are 0, so the
    # interval ends at 3 (the upper bound at 1: 0.5^e^(−1.96·√0.5/ln 2) = 0.91 > 0.5);
    # successes 3 and 1; safety steps 3 and 5 an attempt
    assert rows["add-safety"].cells(4)[:4] == ["add-safety", "2/2", "1 [1, 3]", "2 (1–3)"]
    assert rows["add-safety"].cells(4)[4:] == ["0.450", "0.0", "4.0"]
    assert rows["full"].cells(4)[1] == "no runs"
    document = ablation_markdown(settings, ablation_results(settings, list(jobs.values())))
    assert "Runs finished: 5 of 12 (INCOMPLETE" in document
    assert "| add-safety | 2/2 | 1 [1, 3] |" in document


def test_the_command_runs_resumes_and_writes_the_table(tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("MUJOCO_GL", "egl")
    out = tmp_path / "ablation"
    argv = ["ablate", "--out", str(out), "--seeds", "1", "--budget", "1", "--time-limit",
            "0.5", "--scenarios", "curve", "--ingredients", "safety", "--workers", "1",
            "--quiet"]
    assert main(argv) == 0
    table = (out / "ablation.md").read_text()
    assert "Runs finished: 4 of 4." in table
    for variant in ("base", "add-safety", "full", "drop-safety"):
        assert RunDir(out / f"runs/curve/{variant}/seed-00").is_finished()
    full = json.loads((out / "runs/curve/full/seed-00/config.json").read_text())
    assert full["safety_distance_m"] == 0.3 and full["preset"] == "paper"
    capsys.readouterr()
    assert main(argv) == 0  # everything finished: nothing runs again
    assert main(["ablate", "--out", str(out), "--table-only"]) == 0
    assert "| full | 0/1 | > 1 [> 1, > 1] |" in capsys.readouterr().out
    other = [("fov-90" if arg == "safety" else arg) for arg in argv]
    assert main(other) == 2
    assert "other settings" in capsys.readouterr().err
    # Exported, then seeded into a fresh directory: nothing is run again there.
    assert main(["export", str(out), str(tmp_path / "results" / "ablation")]) == 0
    fresh = tmp_path / "fresh"
    seeded = [("--out" if a == "--out" else str(fresh) if a == str(out) else a) for a in argv]
    capsys.readouterr()
    assert main([*seeded, "--from-results", str(tmp_path / "results" / "ablation")]) == 0
    assert "copied 4 finished runs" in capsys.readouterr().out
    assert not (fresh / "runs/curve/base/seed-00/trajectories").exists()  # not rerun


def test_the_effects_table_tests_each_ingredient_in_full_and_alone():
    from evofql.analysis.ablation_table import VariantResult, ingredient_effects
    from evofql.experiments.ablation import variants
    settings = AblationSettings(ingredients=("safety",), num_seeds=5, num_attempts=50)
    made = {  # variant → (first successes, successes per run)
        "base": ((None, None, None, 40, None), (0, 0, 0, 1, 0)),
        "full": ((1, 1, 2, 1, 2), (30, 31, 29, 35, 33)),
        "drop-safety": ((20, None, 30, None, 25), (2, 0, 3, 0, 1)),
    }
    rows = []
    for variant in variants(settings):
        firsts, successes = made.get(variant.name, ((), ()))
        rows.append(VariantResult(variant, len(firsts), firsts, successes,
                                  (0.0,) * len(firsts), (0,) * len(firsts),
                                  (0.0,) * len(firsts)))
    [row] = ingredient_effects(settings, rows)
    name, survival, counts, alone_survival, alone_counts = row
    assert name == "`safety`"
    ratio, p = survival.strip("*").split(", ")
    assert float(ratio) > 1 and float(p) < 0.05 and survival.startswith("**")
    r, p = counts.strip("*").split(", ")
    assert float(r) == 1.0 and float(p) < 0.05
    assert (alone_survival, alone_counts) == ("–", "–")  # add-safety has no run
