"""The plan of runs behind the tables, and the order they run in."""

import concurrent.futures as cf
import json
from dataclasses import replace
from pathlib import Path

import pytest

from evofql.cli import build_parser
from evofql.commands.reproduce import settings_from_args
from evofql.experiments.executor import run_jobs
from evofql.experiments.jobs import PlanSettings, fidelity_by_default, plan_jobs, run_key
from evofql.experiments.reproduction import PLAN_FILE, read_plan

COMMITTED_EXPERIMENT = Path(__file__).resolve().parents[2] / "results" / "tables"


def test_both_presets_share_the_r0_runs(tmp_path):
    jobs = plan_jobs(PlanSettings(presets=("paper", "tuned"), scenarios=("curve",),
                                  tables=(3,), num_seeds=2), tmp_path)
    r0 = [job for job in jobs if job.config["reward"] == "r0"]
    r1 = [job for job in jobs if job.config["reward"] == "r1"]
    assert len(r0) == 2 * 2  # evo and non evo, two seeds, once for both presets
    assert len(r1) == 2 * 2 * 2  # and for each preset
    assert all(job.key.startswith("runs/r0/curve/") for job in r0)
    assert {job.config["preset"] for job in r1} == {"paper", "tuned"}


def test_table_five_waits_for_its_source(tmp_path):
    jobs = plan_jobs(PlanSettings(presets=("tuned",), scenarios=("curve", "s-curve"),
                                  tables=(5,), num_seeds=1), tmp_path)
    transfer = [job for job in jobs if job.depends_on]
    keys = {job.key for job in jobs}
    assert len(transfer) == 2 and all(job.depends_on in keys for job in transfer)
    for job in transfer:
        assert job.config["init_qtable"].endswith(f"{job.depends_on}/qtable.json")
        assert job.config["scenario"] == "s-curve"


def test_the_evofql_preset_has_its_own_r0_runs(tmp_path):
    # evofql changes the perception and the camera, so R0 under it is not paper's R0
    jobs = plan_jobs(PlanSettings(presets=("paper", "evofql"), scenarios=("curve",),
                                  tables=(3,), num_seeds=1), tmp_path)
    r0 = {job.key: job.config for job in jobs if job.config["reward"] == "r0"}
    assert sorted(r0) == ["runs/evofql/curve/r0-evo/seed-00", "runs/evofql/curve/r0-noevo/seed-00",
                          "runs/r0/curve/r0-evo/seed-00", "runs/r0/curve/r0-noevo/seed-00"]
    assert r0["runs/evofql/curve/r0-evo/seed-00"]["preset"] == "evofql"
    assert r0["runs/evofql/curve/r0-evo/seed-00"]["perception"]["densities"] == "translational"
    assert r0["runs/r0/curve/r0-evo/seed-00"]["perception"]["densities"] == "total"


FIDELITY_PLAN = PlanSettings(presets=("paper", "tuned"), scenarios=("curve", "s-curve"),
                             num_seeds=2, fidelity=True)


def test_the_fidelity_runs_are_paper_r1_runs_with_the_classic_flow(tmp_path):
    jobs = plan_jobs(FIDELITY_PLAN, tmp_path)
    by_key = {job.key: job for job in jobs}
    fidelity = [job for job in jobs if job.fidelity]
    assert len(fidelity) == 2 * 2 * 2  # scenarios × evo and non evo × seeds
    assert {job.key for job in fidelity} == {
        run_key("paper", scenario, "r1", evolution, seed, "classic")
        for scenario in ("curve", "s-curve") for evolution in (False, True) for seed in (0, 1)}
    assert "runs/paper/curve/r1-evo-classic-flow/seed-01" in by_key
    for job in fidelity:
        main = by_key[run_key("paper", job.config["scenario"], "r1",
                              job.config["evolution"]["enabled"], job.seed)]
        assert job.config["perception"]["flow_method"] == "classic"
        assert main.config["perception"]["flow_method"] == "ego"
        assert job.config == main.config | {
            "perception": main.config["perception"] | {"flow_method": "classic"}}
        assert job.run_dir != main.run_dir and job.depends_on is None
    assert not any(job.fidelity for job in plan_jobs(replace(FIDELITY_PLAN, fidelity=False),
                                                       tmp_path))


def test_fidelity_runs_only_for_the_paper_preset_and_tables_three_and_four(tmp_path):
    assert not any(job.fidelity for job in plan_jobs(replace(FIDELITY_PLAN, tables=(5,)),
                                                       tmp_path))
    with pytest.raises(ValueError, match="fidelity rows are preset paper's"):
        PlanSettings(presets=("tuned",), fidelity=True)
    assert fidelity_by_default(("tuned", "paper"))  # paper runs the ego-motion pyramid
    assert not fidelity_by_default(("tuned", "evofql"))


def _reproduce_settings(*flags):
    return settings_from_args(build_parser().parse_args(["reproduce", *flags]))


def test_reproduce_adds_the_fidelity_rows_unless_told_or_resuming_a_plan_without(tmp_path):
    out = ["--out", str(tmp_path)]
    assert _reproduce_settings(*out).fidelity
    assert _reproduce_settings(*out, "--quick").fidelity
    assert not _reproduce_settings(*out, "--no-fidelity").fidelity
    assert not _reproduce_settings(*out, "--presets", "tuned").fidelity
    old = PlanSettings().to_dict()
    del old["fidelity"]  # a plan.json made before the fidelity rows
    (tmp_path / PLAN_FILE).write_text(json.dumps(old))
    assert not _reproduce_settings(*out).fidelity
    assert _reproduce_settings(*out, "--fidelity").fidelity


def test_jobs_run_main_model_first_then_seed_major_with_the_fidelity_runs_last(tmp_path):
    jobs = plan_jobs(FIDELITY_PLAN, tmp_path)
    executor = RecordingExecutor()
    results = run_jobs(jobs, executor, 1)
    assert [r.status for r in results] == ["done"] * len(jobs)
    by_dir = {job.run_dir: job for job in jobs}
    order = [by_dir[run_dir] for run_dir in executor.run_dirs]
    assert sorted(order, key=lambda job: job.key) == sorted(jobs, key=lambda job: job.key)
    main = [job for job in order if not job.fidelity]
    assert order[len(main):] == [job for job in order if job.fidelity]
    first = [job for job in main if job.is_main_model]
    assert first and main[:len(first)] == first
    assert all(job.config["reward"] == "r1" and job.config["evolution"]["enabled"]
               and job.config["init_qtable"] is None for job in first)
    others = main[len(first):]
    assert any(job.config["reward"] == "r1" and job.config["evolution"]["enabled"]
               for job in others)  # Table V's evo runs are not the main model's
    for group in (first, others):
        assert [job.seed for job in group] == sorted(job.seed for job in group)
    assert [job.seed for job in order[len(main):]] == [0] * 4 + [1] * 4
    position = {job.key: n for n, job in enumerate(order)}
    assert all(position[job.depends_on] < position[job.key] for job in jobs if job.depends_on)


class RecordingExecutor(cf.Executor):
    """Runs nothing: records the run directory of each job submitted, which is then done."""

    def __init__(self):
        self.run_dirs = []

    def submit(self, fn, /, config, run_dir):
        self.run_dirs.append(run_dir)
        future = cf.Future()
        future.set_result({"status": "done"})
        return future


def test_the_default_plan_is_the_committed_full_experiment(tmp_path):
    """``evofql reproduce --table all`` with no other flags reruns what ``results/tables``
    holds (issue 12: the numbers describe the package users get)."""
    committed = read_plan(COMMITTED_EXPERIMENT / PLAN_FILE)
    assert _reproduce_settings("--out", str(tmp_path)) == committed
    assert committed.num_seeds >= 10 and set(committed.presets) == {"paper", "tuned", "evofql"}


def test_reproduce_takes_its_plan_settings_from_a_file_and_by_key_under_its_flags(tmp_path,
                                                                                 capsys):
    from evofql.cli import main

    out = ["--out", str(tmp_path / "out")]
    config = tmp_path / "plan.yaml"
    config.write_text("num_seeds: 3\npresets: [paper]\ntables: [3]\nfidelity: false\n")
    settings = _reproduce_settings(*out, "--config", str(config))
    assert (settings.num_seeds, settings.presets, settings.tables) == (3, ("paper",), (3,))
    assert not settings.fidelity
    settings = _reproduce_settings(*out, "--config", str(config), "--set", "num_seeds=4",
                                   "--set", "num_attempts=7", "--seeds", "2", "--table", "all")
    assert (settings.num_seeds, settings.num_attempts, settings.tables) == (2, 7, (3, 4, 5))
    plan = PlanSettings(num_seeds=2, num_attempts=9, presets=("tuned",), scenarios=("curve",))
    (tmp_path / "plan.json").write_text(json.dumps({**plan.to_dict(), "provenance": {}}))
    assert _reproduce_settings(*out, "--config", str(tmp_path / "plan.json")) == plan
    assert main(["reproduce", *out, "--set", "num_seed=3"]) == 2
    assert "unknown plan setting num_seed (valid: fidelity, first_seed" in capsys.readouterr().err
    assert main(["reproduce", *out, "--set", "num_seeds=0"]) == 2
    assert "plan settings: the numbers of seeds" in capsys.readouterr().err
