import csv
import io
import json
from pathlib import Path

from evofql.analysis.cells import ModelRow, ScenarioColumn, TransferColumn
from evofql.experiments.executor import make_executor, run_jobs
from evofql.experiments.jobs import Job, job_config, plan_jobs
from evofql.report.csv_tables import tables_csv
from evofql.report.reproduction import reproduce


def test_tiny_reproduction_gives_every_table_with_its_rows_and_columns(tiny_reproduction):
    out, outcome = tiny_reproduction
    assert [r.status for r in outcome.results] == ["done"] * 10
    assert [(t.number, t.preset) for t in outcome.tables] == [(3, "tuned"), (4, "tuned"),
                                                               (5, "tuned")]
    table3, table4, table5 = outcome.tables
    assert table4.rows == table3.rows and table4.columns == table3.columns
    assert [r.label for r in table3.rows] == ["R0 non evo", "R1 non evo", "R0 evo", "R1 evo"]
    assert table3.columns == (ScenarioColumn("curve"), ScenarioColumn("s-curve"))
    assert table5.columns == (TransferColumn("curve", "s-curve"),)
    assert [r.label for r in table5.rows] == ["R1 non evo", "R1 non evo, from scratch (ours)",
                                              "R1 evo", "R1 evo, from scratch (ours)"]
    assert table3.paper(ModelRow("r1", True), ScenarioColumn("s-curve")) == "12"
    for table in outcome.tables:
        for row in table.rows:
            for column in table.columns:
                assert table.ours(row, column).split()[-1].endswith("/1")
    rows = list(csv.DictReader(io.StringIO((out / "tables" / "tables.csv").read_text())))
    assert len(rows) == 4 * 2 + 4 * 2 * 2 + 4 * 1
    assert {r["seeds"] for r in rows} == {"1"}
    markdown = (out / "tables" / "tables.md").read_text()
    assert "Table III" in markdown and "Table V" in markdown and "R1 evo" in markdown
    # Table V started from the Q-table of the R1 run on scenario 1.
    moved = json.loads((out / "runs/tuned/transfer-curve-to-s-curve/r1-evo/seed-00/config.json")
                       .read_text())
    assert moved["init_qtable"] == str(out.resolve() / "runs/tuned/curve/r1-evo/seed-00"
                                       / "qtable.json")


def test_restart_skips_finished_runs(tiny_reproduction, tiny_settings):
    out, first = tiny_reproduction
    attempts = Path(first.results[0].job.run_dir) / "attempts.csv"
    before = attempts.stat().st_mtime_ns
    again = reproduce(tiny_settings, out, workers=2)
    assert [r.status for r in again.results] == ["skipped"] * 10
    assert attempts.stat().st_mtime_ns == before
    assert tables_csv(again.tables) == tables_csv(first.tables)


def test_interrupted_run_is_resumed(tmp_path, tiny_settings):
    jobs = plan_jobs(tiny_settings, tmp_path)[:1]
    run_dir = Path(jobs[0].run_dir)
    run_dir.mkdir(parents=True)
    (run_dir / "config.json").write_text("{}")  # stopped before its first attempt ended
    with make_executor(1) as (executor, slots):
        [result] = run_jobs(jobs, executor, slots)
    assert result.status == "done"
    assert len((run_dir / "attempts.csv").read_text().splitlines()) == 2


def test_a_failing_job_is_reported_and_the_others_finish(tmp_path):
    good = Job("good", job_config("tuned", "curve", "r1", True, 0, 1, 2.0),
               str(tmp_path / "good"))
    bad = Job("bad", job_config("tuned", "curve", "r1", True, 0, 1, 2.0)
              | {"scenario": "no-such-scenario"}, str(tmp_path / "bad"))
    after_bad = Job("after-bad", good.config, str(tmp_path / "after-bad"), depends_on="bad")
    with make_executor(2) as (executor, slots):
        results = run_jobs([bad, good, after_bad], executor, slots)
    assert [r.status for r in results] == ["failed", "done", "failed"]
    assert "no-such-scenario" in results[0].error
    assert "Traceback" in (tmp_path / "bad" / "error.txt").read_text()
    assert "bad failed" in results[2].error and not (tmp_path / "after-bad").exists()
    assert (tmp_path / "good" / "attempts.csv").exists()
