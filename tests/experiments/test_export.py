"""Results as data: the export of a reproduction, tables from the copy, resuming from it."""

import csv
import io
import json
import shutil
from pathlib import Path

import pytest

from evofql.analysis.tables import build_tables
from evofql.cli import main
from evofql.experiments.export import (
    EXPORT_FILE,
    export_experiment,
    is_exported_finished,
    open_experiment,
    portable_config,
    seed_from_results,
)
from evofql.experiments.jobs import is_finished, plan_jobs
from evofql.experiments.reproduction import read_plan
from evofql.report.csv_tables import tables_csv
from evofql.report.reproduction import reproduce
from evofql.training.action_counts import (
    ACTION_COUNT_FIELDS,
    ACTIONS_FILE,
    read_action_counts,
)
from evofql.training.run_dir import RunDir

RUN_FILES = {"config.json", "attempts.csv", "summary.json", "evolution.csv", "qtable.json",
             "timing.json", "actions.csv", "finished.json"}
TRANSFER = "runs/tuned/transfer-curve-to-s-curve/r1-evo/seed-00"


@pytest.fixture(scope="module")
def exported(tiny_reproduction, tmp_path_factory):
    out, _ = tiny_reproduction
    target = tmp_path_factory.mktemp("results") / "tables"
    return out, target, export_experiment(out, target)


def test_export_copies_the_compact_files_of_every_finished_run(exported):
    _, target, counts = exported
    assert (counts.copied, counts.finished, counts.planned) == (10, 10, 10)
    runs = {p.parent for p in target.rglob("finished.json")}
    assert len(runs) == 10
    for run in runs:
        assert {p.name for p in run.iterdir()} <= RUN_FILES
        assert {"config.json", "attempts.csv", "summary.json", "qtable.json"} <= {
            p.name for p in run.iterdir()}
    assert not list(target.rglob("trajectories")) and not list(target.rglob("starts"))
    assert {p.name for p in target.iterdir()} == {"plan.json", "runs", EXPORT_FILE}
    assert json.loads((target / EXPORT_FILE).read_text())["num_finished"] == 10


def test_the_export_counts_each_attempts_actions_from_its_trajectories(exported, tmp_path):
    out, target, _ = exported
    source, copy = RunDir(out / TRANSFER), RunDir(target / TRANSFER)
    counts = list(csv.DictReader(io.StringIO((copy.path / ACTIONS_FILE).read_text())))
    attempts = source.read_attempts()
    assert [int(row["attempt"]) for row in counts] == list(range(1, len(attempts) + 1))
    for row, attempt in zip(counts, attempts, strict=True):
        steps = source.read_trajectory(int(attempt["attempt"]))
        assert sum(int(row[name]) for name in ACTION_COUNT_FIELDS[1:]) == len(steps) == int(
            attempt["num_steps"])
        for k in range(4):
            assert int(row[f"a{k + 1}"]) == sum(
                s["action"] == str(k + 1) and s["safety"] == "0" for s in steps)
            assert int(row[f"routine_a{k + 1}"]) == sum(
                s["action"] == str(k + 1) and s["safety"] == "1" for s in steps)
    assert read_action_counts(copy) == read_action_counts(source)  # the file, the trajectories
    again = tmp_path / "again"
    export_experiment(target, again)  # an export of the export keeps the file
    curve = "runs/tuned/curve/r1-evo/seed-00"
    assert (again / curve / ACTIONS_FILE).read_bytes() == (target / curve / ACTIONS_FILE
                                                           ).read_bytes()


def test_the_export_names_no_path_of_this_machine(exported):
    out, target, _ = exported
    for path in target.rglob("*"):
        if path.is_file():
            text = path.read_text()
            assert str(out.resolve()) not in text and str(target.resolve()) not in text, path
    config = json.loads((target / TRANSFER / "config.json").read_text())
    assert config["init_qtable"] == "runs/tuned/curve/r1-evo/seed-00/qtable.json"


def test_tables_from_the_export_equal_those_of_the_runs(exported, tiny_settings):
    out, target, _ = exported
    original = build_tables(tiny_settings, plan_jobs(tiny_settings, out), distinct=False)
    copied = build_tables(tiny_settings, plan_jobs(tiny_settings, target), distinct=False,
                          finished=lambda job: is_exported_finished(job, target))
    assert tables_csv(copied) == tables_csv(original)
    assert all(not is_finished(job) for job in plan_jobs(tiny_settings, target)
               if job.depends_on)  # the absolute init_qtable differs: hence the predicate


def test_reproduce_resumes_from_the_export(exported, tiny_settings, tmp_path):
    _, target, _ = exported
    partial = tmp_path / "partial"
    shutil.copytree(target, partial)
    shutil.rmtree(partial / TRANSFER)  # a Table V run not exported yet
    out = tmp_path / "out"
    seeded = seed_from_results(partial, out)
    assert (seeded.copied, seeded.finished, seeded.planned) == (9, 9, 10)
    again = reproduce(tiny_settings, out, workers=1)
    assert {r.job.key: r.status for r in again.results if r.status != "skipped"} == {
        TRANSFER: "done"}  # it started from the seeded source's Q-table
    assert seed_from_results(partial, out).copied == 0  # nothing left to copy


def test_export_refuses_mixing_experiments(exported, tmp_path):
    out, target, _ = exported
    other = tmp_path / "other"
    other.mkdir()
    plan = json.loads((out / "plan.json").read_text())
    (other / "plan.json").write_text(json.dumps({**plan, "num_seeds": 3}))
    with pytest.raises(ValueError, match="holds an export of another reproduction"):
        export_experiment(other, target)
    with pytest.raises(ValueError, match="holds another reproduction"):
        seed_from_results(target, other)
    with pytest.raises(ValueError, match=r"not an experiment directory: .* found none"):
        open_experiment(tmp_path / "nothing")


def test_portable_config_refuses_a_start_outside_the_experiment(tmp_path):
    assert portable_config({"init_qtable": None}, tmp_path) == {"init_qtable": None}
    inside = str(tmp_path.resolve() / "runs" / "q.json")
    assert portable_config({"init_qtable": inside}, tmp_path) == {"init_qtable": "runs/q.json"}
    with pytest.raises(ValueError, match="outside the experiment directory"):
        portable_config({"init_qtable": str(Path("/elsewhere/q.json"))}, tmp_path)


def test_the_report_is_written_from_an_exported_copy(exported):
    from evofql.report.page import write_report

    out, target, _ = exported
    page = write_report(target, max_videos=0).read_text(encoding="utf-8")
    planned = len(plan_jobs(read_plan(out / "plan.json"), out))
    # Every run counts as finished in the copy, Table V's included (their start is relative).
    assert f"{planned} of {planned} runs finished" in page
    assert "an exported copy" in page and "Table III" in page
    assert "<h2>Successful attempts (Fig. 8)</h2>" not in page


def test_the_export_keeps_the_evaluations_and_seeds_them_back(tiny_reproduction, tmp_path):
    out = tmp_path / "reproduction"
    shutil.copytree(tiny_reproduction[0], out)  # evaluated here, not in the shared one
    evaluated = ["runs/tuned/curve/r1-evo/seed-00", "runs/tuned/s-curve/r1-evo/seed-00"]
    assert main(["evaluate", *(str(out / key) for key in evaluated), "--episodes", "2"]) == 0
    assert main(["evaluate", str(out / evaluated[0]), "--episodes", "1", "--success",
                 "disc"]) == 0
    target = tmp_path / "results" / "tables"
    export_experiment(out, target)
    assert {str(p.parent.relative_to(target)) for p in target.rglob("evaluation.json")
            } == {f"{key}/evaluation" for key in evaluated} | {
                f"{evaluated[0]}/evaluation-disc"}
    disc = json.loads((target / evaluated[0] / "evaluation-disc" / "evaluation.json")
                      .read_text())
    assert disc["success"] == "disc" and disc["run_dir"] == evaluated[0]
    for key in evaluated:
        exported = target / key / "evaluation"
        assert (exported / "episodes.csv").read_bytes() == (
            out / key / "evaluation" / "episodes.csv").read_bytes()
        summary = json.loads((exported / "evaluation.json").read_text())
        assert summary["run_dir"] == key and summary["num_episodes"] == 2
        text = (exported / "evaluation.json").read_text()
        assert str(tmp_path) not in text and str(tmp_path.resolve()) not in text
    seeded = tmp_path / "seeded"
    seed_from_results(target, seeded)
    for key in evaluated:
        for name in ("episodes.csv", "evaluation.json"):
            assert (seeded / key / "evaluation" / name).read_bytes() == (
                target / key / "evaluation" / name).read_bytes()
    assert (seeded / evaluated[0] / "evaluation-disc" / "evaluation.json").exists()
    assert not (seeded / "runs/tuned/curve/r1-noevo/seed-00/evaluation").exists()
    before = (seeded / evaluated[0] / "evaluation" / "evaluation.json").stat().st_mtime_ns
    assert main(["evaluate", str(seeded / evaluated[0]), "--episodes", "2"]) == 0
    assert (seeded / evaluated[0] / "evaluation" / "evaluation.json").stat().st_mtime_ns == (
        before)  # evaluated before: the seeded evaluation counts
