"""``evofql reproduce --scenarios FILE``: Tables III and IV on scenario files, beside the
paper's scenarios, from the plan to the exported results."""

import csv
import io
import json
from pathlib import Path

import pytest

from evofql.analysis.cells import ModelRow, ScenarioColumn
from evofql.analysis.claims import NO_CLAIMS, check_claims
from evofql.analysis.paper_values import NOT_GIVEN, NOT_IN_PAPER
from evofql.analysis.statistics import AttemptsCell
from evofql.analysis.tables import Table
from evofql.cli import main
from evofql.commands.reproduce import rich_table
from evofql.experiments.export import export_experiment, seed_from_results
from evofql.experiments.jobs import PlanSettings, plan_jobs
from evofql.experiments.scenario_files import SCENARIO_DIR, new_copies
from evofql.report.reproduction import reproduce
from evofql.report.results_doc import results_markdown
from evofql.training.files import write_atomic

REPOSITORY = Path(__file__).resolve().parents[2]
CORRIDOR = "tests/scenarios/short-corridor.yaml"
"""A small scenario file, given relative to the repository's root as a user would."""
TINY_FILE = PlanSettings(tables=(3, 4), presets=("tuned",), scenarios=(CORRIDOR,),
                         num_seeds=1, num_attempts=2, time_limit_s=3.0)
"""Four runs (R0 shared, R1 of tuned; evo and non evo) of two attempts of at most 3 s."""
R1_EVO_RUN = "runs/tuned/short-corridor/r1-evo/seed-00"


def test_a_files_runs_are_under_its_stem_and_made_on_its_copy(tmp_path):
    settings = PlanSettings(presets=("paper", "tuned"), scenarios=(
        "curve", "s-curve", "heldout/zigzag.yaml"), num_seeds=1, fidelity=True)
    jobs = {job.key: job for job in plan_jobs(settings, tmp_path)}
    copy = str(tmp_path.resolve() / SCENARIO_DIR / "zigzag.yaml")
    on_file = {key for key, job in jobs.items() if job.config["scenario"] == copy}
    assert on_file == {f"runs/{owner}/zigzag/{variant}/seed-00" for owner, variant in (
        ("r0", "r0-noevo"), ("r0", "r0-evo"), ("paper", "r1-noevo"), ("paper", "r1-evo"),
        ("tuned", "r1-noevo"), ("tuned", "r1-evo"), ("paper", "r1-noevo-classic-flow"),
        ("paper", "r1-evo-classic-flow"))}  # the fidelity rows too
    transfers = {key.split("/")[2] for key in jobs if "/transfer-" in key}
    assert transfers == {"transfer-curve-to-s-curve"}  # never from or to a file
    assert settings.to_dict()["scenarios"] == ["curve", "s-curve", "heldout/zigzag.yaml"]


@pytest.mark.parametrize(("scenarios", "message"), [
    (["nowhere/zigzag.yaml"], "nowhere/zigzag.yaml: no such scenario file"),
    (["bad.yaml"], "bad.yaml: not valid YAML"),
    (["a/zigzag.yaml", "heldout/zigzag.yaml"],
     "scenario files a/zigzag.yaml and heldout/zigzag.yaml have the same stem zigzag"),
    (["elsewhere/curve.yaml"], "scenario file elsewhere/curve.yaml: its stem curve is a "
                               "shipped scenario's name"),
])
def test_a_bad_file_is_refused_in_one_line_before_anything_is_written(
        tmp_path, monkeypatch, capsys, scenarios, message):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "bad.yaml").write_text("walls: [\n")
    status = main(["reproduce", "--out", "out", "--quick", "--quiet", "--table", "3",
                   "--scenarios", *scenarios])
    assert status == 2
    [line] = capsys.readouterr().err.splitlines()
    assert line.startswith(f"evofql: error: {message}"), line
    assert not (tmp_path / "out").exists()


def test_a_file_is_for_tables_three_and_four_only(tmp_path, capsys):
    assert main(["reproduce", "--out", str(tmp_path / "out"), "--table", "5", "--scenarios",
                 "curve", "heldout/zigzag.yaml"]) == 2
    assert "are for Tables III and IV" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


def test_the_copy_is_kept_and_a_file_edited_since_is_refused(tmp_path):
    given = tmp_path / "room.yaml"
    given.write_bytes((REPOSITORY / CORRIDOR).read_bytes())
    out = tmp_path / "out"
    copies = new_copies(["curve", str(given)], out)
    assert copies == {out / SCENARIO_DIR / "room.yaml": given.read_bytes()}
    for path, data in copies.items():
        write_atomic(path, data)
    assert new_copies([str(given)], out) == {}
    given.write_text(given.read_text().replace("time_limit_s: 10", "time_limit_s: 20"))
    with pytest.raises(ValueError, match=r"room\.yaml differs from .*the copy this "
                                         r"reproduction's runs were made on"):
        new_copies([str(given)], out)
    given.unlink()  # resumed where the file is not: the copy is what the runs read
    assert new_copies([str(given)], out) == {}


def test_the_claims_are_the_paper_scenarios_whatever_the_files_columns():
    r0, r1 = ModelRow("r0", False), ModelRow("r1", False)
    r0_evo, r1_evo = ModelRow("r0", True), ModelRow("r1", True)
    fast = AttemptsCell((1, 2, 1, 3, 2, 1, 2, 1), 50)
    slow = AttemptsCell((None,) * 7 + (40,), 50)
    curve, room = ScenarioColumn("curve"), ScenarioColumn("heldout/zigzag.yaml")
    paper_cells = {r0: slow, r1: fast, r0_evo: slow, r1_evo: slow}
    file_cells = {r0: fast, r1: slow, r0_evo: fast, r1_evo: slow}  # against the claim

    def table(columns):
        cells = {(row, curve): (cell,) for row, cell in paper_cells.items()}
        cells |= {(row, room): (cell,) for row, cell in file_cells.items()}
        return Table(3, "tuned", tuple(paper_cells), columns,
                     {key: cell for key, cell in cells.items() if key[1] in columns})

    [alone], [beside] = check_claims([table((curve,))]), check_claims([table((curve, room))])
    assert alone.verdict == beside.verdict == "agrees"
    assert alone.comparisons == beside.comparisons
    assert beside.detail == (alone.detail + "; tested on the paper's scenarios only: the "
                             "columns of the scenario files heldout/zigzag.yaml are shown, "
                             "not tested")
    assert check_claims([table((room,))]) == []  # no scenario of the paper: no claim
    assert table((curve, room)).paper(r1_evo, room) == NOT_IN_PAPER != NOT_GIVEN
    assert table((curve, room)).paper(r1_evo, curve) == NOT_GIVEN


@pytest.fixture(scope="module")
def file_reproduction(tmp_path_factory):
    """:data:`TINY_FILE` run from the repository's root, one run evaluated, exported."""
    out = tmp_path_factory.mktemp("heldout") / "out"
    with pytest.MonkeyPatch.context() as patch:
        patch.chdir(REPOSITORY)
        outcome = reproduce(TINY_FILE, out, workers=2)
    assert main(["evaluate", str(out / R1_EVO_RUN), "--episodes", "1"]) == 0
    results = out.parent / "results"
    export_experiment(out, results / "heldout")
    return out, outcome, results


def test_a_tiny_reproduction_on_a_file_tabulates_it_beside_not_in_the_paper(file_reproduction):
    out, outcome, _ = file_reproduction
    assert [r.status for r in outcome.results] == ["done"] * 4
    label = "short-corridor (tests/scenarios/short-corridor.yaml)"
    assert [[c.label for c in t.columns] for t in outcome.tables] == [[label], [label]]
    markdown = (out / "tables" / "tables.md").read_text()
    assert f"| Model | {label} ours | {label} paper |" in markdown
    assert f"| {NOT_IN_PAPER} |" in markdown and NO_CLAIMS in markdown
    assert outcome.claims == []  # the claims are about the paper's scenarios
    rows = list(csv.DictReader(io.StringIO((out / "tables" / "tables.csv").read_text())))
    assert {(r["column"], r["paper"]) for r in rows} == {(label, NOT_IN_PAPER)}
    assert rich_table(outcome.tables[0]).columns[1].header == f"{label}\nours"
    copy = out / SCENARIO_DIR / "short-corridor.yaml"
    assert copy.read_bytes() == (REPOSITORY / CORRIDOR).read_bytes()
    config = json.loads((out / R1_EVO_RUN / "config.json").read_text())
    assert config["scenario"] == str(copy.resolve())


def test_it_resumes_from_any_directory_and_its_report_draws_the_copy(
        file_reproduction, tmp_path, monkeypatch):
    from evofql.report.page import write_report

    out, _, _ = file_reproduction
    monkeypatch.chdir(tmp_path)  # where tests/scenarios/short-corridor.yaml is not
    again = reproduce(TINY_FILE, out, workers=1)
    assert [r.status for r in again.results] == ["skipped"] * 4
    page = write_report(out, max_videos=0).read_text(encoding="utf-8")
    assert "short-corridor (tests/scenarios/short-corridor.yaml)" in page
    assert "<h2>Successful attempts (Fig. 8)</h2>" in page


def test_its_export_and_results_document_name_no_path_of_this_machine(
        file_reproduction, tmp_path, monkeypatch):
    out, _, results = file_reproduction
    exported = results / "heldout"
    machine = str(out.parent)
    for path in exported.rglob("*"):
        if path.is_file():
            text = path.read_text()
            assert machine not in text and str(REPOSITORY) not in text, path
    run = exported / R1_EVO_RUN
    assert json.loads((run / "config.json").read_text())["scenario"] == (
        "scenarios/short-corridor.yaml")
    assert json.loads((run / "evaluation" / "evaluation.json").read_text())["scenario"] == (
        "scenarios/short-corridor.yaml")
    document = results_markdown(results)
    assert machine not in document and str(REPOSITORY) not in document
    assert NO_CLAIMS in document
    assert "Runs finished: **4 of 4**." in document
    assert f"--scenarios {CORRIDOR} --out DIR --from-results results/heldout" in document
    assert f"| R1 evo | > 2 [> 2, > 2] 0/1 | {NOT_IN_PAPER} |" in document
    assert "| Model | `short-corridor` |" in document  # the greedy evaluation, by stem
    monkeypatch.chdir(tmp_path)  # seeded where the file is not: the export's copy serves
    seeded = seed_from_results(exported, tmp_path / "seeded")
    assert (seeded.copied, seeded.finished, seeded.planned) == (4, 4, 4)
    assert (tmp_path / "seeded" / SCENARIO_DIR / "short-corridor.yaml").read_bytes() == (
        REPOSITORY / CORRIDOR).read_bytes()
    again = reproduce(TINY_FILE, tmp_path / "seeded", workers=1)
    assert [r.status for r in again.results] == ["skipped"] * 4


def test_a_file_given_by_an_absolute_path_is_named_by_its_copy_in_the_export(tmp_path):
    from evofql.experiments.reproduction import read_plan, save_plan

    given = tmp_path / "machine" / "room.yaml"
    given.parent.mkdir()
    given.write_bytes((REPOSITORY / CORRIDOR).read_bytes())
    settings = PlanSettings(tables=(3,), presets=("tuned",), scenarios=("curve", str(given)),
                            num_seeds=1, num_attempts=2)
    out = tmp_path / "out"
    save_plan(settings, out)
    for path, data in new_copies(settings.scenarios, out).items():
        write_atomic(path, data)
    target = tmp_path / "results" / "heldout"
    export_experiment(out, target)
    assert str(tmp_path) not in (target / "plan.json").read_text()
    assert read_plan(target / "plan.json").scenarios == ("curve", "scenarios/room.yaml")
    assert (target / SCENARIO_DIR / "room.yaml").read_bytes() == given.read_bytes()
    export_experiment(out, target)  # the same experiment again: not "another" one
    seeded = tmp_path / "seeded"
    seed_from_results(target, seeded)
    export_experiment(seeded, target)  # and from the directory seeded from the export
    assert "| Model | Scenario 1 (curve) ours" in results_markdown(target.parent)
    assert "room (scenarios/room.yaml)" in results_markdown(target.parent)
