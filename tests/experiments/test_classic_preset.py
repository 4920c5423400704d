"""Preset ``paper-classic``: its R1 runs from scratch are the fidelity rows of ``paper`` (the
same settings, so the same runs), and ``--from-results`` takes them from an export of
another plan."""

import json
from pathlib import Path

from evofql.cli import main
from evofql.experiments.export import is_exported_finished
from evofql.experiments.jobs import PlanSettings, plan_jobs, run_key
from evofql.experiments.reproduction import read_plan
from evofql.learners.fql.presets import preset_config
from evofql.training.run_dir import RunDir

REPOSITORY = Path(__file__).resolve().parents[2]


def test_the_classic_presets_r1_runs_are_papers_fidelity_rows(tmp_path):
    both = {job.key: job for job in plan_jobs(PlanSettings(
        presets=("paper-classic", "paper"), num_seeds=1, fidelity=True), tmp_path)}
    alone = {job.key: job for job in plan_jobs(PlanSettings(
        presets=("paper-classic",), num_seeds=1), tmp_path)}
    fidelity = {key for key in both if key.endswith("-classic-flow/seed-00")}
    assert len(fidelity) == 6 and fidelity <= set(alone)
    for key in fidelity:
        assert both[key].fidelity and alone[key].fidelity and both[key].config == alone[
            key].config
        config = both[key].config
        assert config["preset"] == "paper" and config["perception"]["flow_method"] == "classic"
        classic = preset_config("paper-classic", **{k: config[k] for k in (
            "scenario", "reward", "seed", "num_attempts", "time_limit_s")}).to_dict()
        classic["evolution"] = config["evolution"]  # evo or not: the row's
        assert {k for k in classic if classic[k] != config[k]} == {"preset"}
    own = {key.split("/")[1] for key in alone}
    assert own == {"paper", "paper-classic"}  # R0 and Table V its own; R1 paper's rows
    assert not any(key.startswith("runs/paper-classic/") and "/r1-" in key
                   and "/transfer-" not in key for key in alone)
    transfer = alone["runs/paper-classic/transfer-curve-to-s-curve/r1-evo/seed-00"]
    assert transfer.depends_on == run_key("paper-classic", "curve", "r1", True, 0) == (
        "runs/paper/curve/r1-evo-classic-flow/seed-00")
    assert transfer.config["preset"] == "paper-classic"
    assert len(both) == 32 and len(alone) == 6 + 6 + 4  # R0, R1 (shared), Table V


def test_the_classic_preset_takes_the_fidelity_rows_from_an_export_of_paper(tmp_path, capsys):
    tiny = ["--table", "3", "--seeds", "1", "--budget", "2", "--time-limit", "2",
            "--scenarios", "curve", "--workers", "1", "--quiet"]
    assert main(["reproduce", *tiny, "--presets", "paper", "--models", "r1-evo", "--fidelity",
                 "--out", str(tmp_path / "paper")]) == 0
    assert main(["export", str(tmp_path / "paper"), str(tmp_path / "results")]) == 0
    capsys.readouterr()
    assert main(["reproduce", *tiny, "--presets", "paper-classic", "--models", "r0-evo",
                 "r1-evo", "--from-results", str(tmp_path / "results"),
                 "--out", str(tmp_path / "classic")]) == 0
    out = capsys.readouterr().out
    assert "copied 1 finished runs" in out and "1 runs done, 1 skipped" in out
    shared = "runs/paper/curve/r1-evo-classic-flow/seed-00"
    assert (RunDir(tmp_path / "classic" / shared).read_attempts()
            == RunDir(tmp_path / "paper" / shared).read_attempts())
    assert not (tmp_path / "classic" / "runs" / "paper" / "curve" / "r1-evo").exists()
    assert RunDir(tmp_path / "classic" / "runs" / "paper-classic" / "curve" / "r0-evo"
                  / "seed-00").is_finished()
    tables = (tmp_path / "classic" / "tables" / "tables.md").read_text()
    assert "preset 'paper-classic'" in tables or "`paper-classic`" in tables


def test_the_readmes_counts_of_the_classic_reproduction_are_its_plans():
    """README: the default reproduction of ``paper-classic`` takes 60 runs from
    ``results/tables`` (its fidelity rows, finished there) and makes the other 100, which
    need the MuJoCo that reproduction was started under."""
    jobs = plan_jobs(PlanSettings(presets=("paper-classic",)), REPOSITORY / "results" / "tables")
    taken = [job for job in jobs if is_exported_finished(job, REPOSITORY / "results" / "tables")]
    readme = " ".join((REPOSITORY / "README.md").read_text().split())
    assert (f"takes those {len(taken)} from the committed reproduction and makes the other "
            f"{len(jobs) - len(taken)};") in readme
    assert all(job.fidelity for job in taken) and len(taken) == 60
    started = read_plan(REPOSITORY / "results" / "tables" / "plan.json")
    mujoco = json.loads((REPOSITORY / "results" / "tables" / "plan.json").read_text())[
        "provenance"]["mujoco"]
    assert f"`results/tables` was started under MuJoCo {mujoco}," in readme
    assert started.fidelity
