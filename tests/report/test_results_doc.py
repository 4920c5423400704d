"""docs/results.md is generated from results/: from a fabricated results tree here, and the
committed pair checked whenever the repository holds results/."""

import json
import re
import shutil
from pathlib import Path

import numpy as np
import pytest

from evofql.cli import main
from evofql.experiments.ablation import AblationSettings, plan_ablation, save_ablation_plan
from evofql.experiments.export import export_experiment
from evofql.experiments.jobs import PlanSettings, plan_jobs
from evofql.experiments.reproduction import save_plan
from evofql.report.results_doc import COMMAND, _variant_label, results_markdown
from evofql.training.run_dir import ATTEMPT_FIELDS, RunDir

REPOSITORY = Path(__file__).resolve().parents[2]
PLAN = PlanSettings(presets=("tuned",), scenarios=("curve", "s-curve"), num_seeds=6,
                    num_attempts=10, num_transfer_attempts=10)
ABLATION = AblationSettings(scenarios=("curve",), num_seeds=2, num_attempts=4,
                            ingredients=("safety",))


def _fabricate(job, outcomes):
    """A finished run of ``job`` whose attempts end as ``outcomes`` (no simulation)."""
    rows = [{name: 0 for name in ATTEMPT_FIELDS} | {"attempt": i, "outcome": outcome,
                                                    "num_steps": 100, "sim_time_s": 10.0}
            for i, outcome in enumerate(outcomes, start=1)]
    run = RunDir(job.run_dir)
    run.write_config(job.config, {"evofql": "test"})
    run.write_attempts(rows)
    run.save_qtable(np.zeros((8, 4)))
    successes = outcomes.count("success")
    run.finish({"num_attempts": len(outcomes), "num_successes": successes, "spl": 0.1,
                "num_children_bred": 1})


def _outcomes(job, budget):
    """R1 succeeds from its first attempt, with evolution often; R0 never."""
    seed = int(job.key[-2:])
    if "/r0-" in job.key:
        return ["collision"] * budget
    first = 1 + seed % 2
    every = 1 if "-evo" in job.key else 3
    return ["success" if i >= first and (i - first) % every == 0 else "collision"
            for i in range(1, budget + 1)]


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    """results/ with an exported reproduction ("tables") and ablation ("ablation")."""
    work = tmp_path_factory.mktemp("work")
    save_plan(PLAN, work / "tables")
    for job in plan_jobs(PLAN, work / "tables"):
        _fabricate(job, _outcomes(job, job.num_attempts))
    save_ablation_plan(ABLATION, work / "ablation")
    for job in plan_ablation(ABLATION, work / "ablation"):
        _fabricate(job, ["collision", "success", "success", "timeout"])
    root = work / "results"
    export_experiment(work / "tables", root / "tables")
    export_experiment(work / "ablation", root / "ablation")
    return root


def test_the_document_covers_every_experiment_with_verdicts(results):
    document = results_markdown(results)
    assert document.startswith("# Results\n")
    assert "## Ablation `ablation`" in document and "## Reproduction `tables`" in document
    assert document.index("## Ablation") < document.index("## Reproduction")  # by name
    assert "Runs finished: **60 of 60**." in document
    assert "#### tuned: R1 needs fewer attempts than R0 (Table III): **agrees**" in document
    # R1 evo has more successes than R1 non evo in every one of the 6 seeds, on both
    # scenarios; paired by seed that is p = 2/64 each, 0.125 after Holm over the 4 tests:
    # not shown with 6 seeds (as independent samples it was).
    assert ("#### tuned: evolution finds more solutions (Table IV): **not shown at this "
            "sample size**") in document
    assert "6 pairs of seeds | W⁺ = 21 | 0.0312 | 0.125 |" in document
    assert ("#### tuned: starting from the previous scenario's model does not help "
            "(Table V): **not shown at this sample size**") in document
    assert "Power: with 80% power" in document
    # the paper's value beside ours; KM: S = 1/2 after attempt 1, so the median is 1
    assert "| R1 evo | 1 [1, 2] 6/6 | not given | 1 [1, 2] 6/6 | 12 |" in document
    assert "| R0 non evo | > 10 [> 10, > 10] 0/6 |" in document
    assert "evofql reproduce --table all --seeds 6 --budget 10 --transfer-budget 10" in document
    assert "evofql ablate --seeds 2 --budget 4 --scenarios curve --ingredients safety" in (
        document)
    assert "| full | 2/2 |" in document


def test_the_document_does_not_depend_on_where_results_lie(results, tmp_path):
    moved = tmp_path / "elsewhere" / "results"
    shutil.copytree(results, moved)
    document = results_markdown(moved)
    assert document == results_markdown(results)
    assert str(tmp_path) not in document and str(results) not in document


def test_an_unfinished_experiment_says_so(results, tmp_path):
    partial = tmp_path / "results"
    shutil.copytree(results, partial)
    shutil.rmtree(partial / "tables" / "runs" / "tuned" / "curve" / "r1-evo" / "seed-00")
    document = results_markdown(partial)
    assert "Runs finished: **59 of 60** (INCOMPLETE" in document
    row = next(line for line in document.splitlines() if line.startswith("| R1 evo | "))
    assert row.startswith("| R1 evo | 2 [") and "] 5/6 |" not in row and "] 5/5 |" in row


def test_results_command_writes_and_checks_the_document(results, tmp_path, capsys):
    doc = tmp_path / "docs" / "results.md"
    assert main(["results", str(results), "--markdown", str(doc)]) == 0
    assert doc.read_text() == results_markdown(results)
    # the figure the document shows is written beside it; the ablation has none
    assert "](figures/tables-first-success.png)" in doc.read_text()
    assert [p.name for p in (doc.parent / "figures").iterdir()] == ["tables-first-success.png"]
    assert (doc.parent / "figures" / "tables-first-success.png").read_bytes()[:8] == (
        b"\x89PNG\r\n\x1a\n")
    assert main(["results", str(results), "--markdown", str(doc), "--check"]) == 0
    doc.write_text(doc.read_text() + "edited by hand\n")
    assert main(["results", str(results), "--markdown", str(doc), "--check"]) == 1
    assert "differs from what" in capsys.readouterr().err


def test_a_directory_that_is_no_experiment_is_refused(tmp_path, capsys):
    (tmp_path / "results" / "stray").mkdir(parents=True)
    assert main(["results", str(tmp_path / "results"), "--markdown",
                 str(tmp_path / "r.md")]) == 2
    assert "stray: not an experiment directory" in capsys.readouterr().err
    empty = tmp_path / "empty"
    empty.mkdir()
    assert "No experiment has been committed" in results_markdown(empty)


def test_the_committed_document_is_what_the_committed_results_generate():
    committed = REPOSITORY / "results"
    if not committed.is_dir():
        pytest.skip("the repository holds no results/ yet")
    assert (REPOSITORY / "docs" / "results.md").read_text(encoding="utf-8") == (
        results_markdown(committed)), ("docs/results.md is stale: run evofql results results "
                                       "--markdown docs/results.md")
    for plan in committed.rglob("*.json"):
        json.loads(plan.read_text())  # every committed JSON file is readable


def test_the_committed_documents_figures_are_there():
    document = REPOSITORY / "docs" / "results.md"
    if not (REPOSITORY / "results").is_dir():
        pytest.skip("the repository holds no results/ yet")
    links = re.findall(r"\]\((figures/[^)]+\.png)\)", document.read_text(encoding="utf-8"))
    assert links, "docs/results.md shows no figure"
    for link in links:
        assert (document.parent / link).is_file(), f"{link}: rerun {COMMAND}"


def test_an_exported_ablation_seeds_a_fresh_directory(results, tmp_path):
    from evofql.analysis.ablation_table import ablation_results
    from evofql.experiments.export import seed_from_results

    seeded = seed_from_results(results / "ablation", tmp_path / "ablation")
    assert (seeded.copied, seeded.finished, seeded.planned) == (8, 8, 8)
    rows = ablation_results(ABLATION, plan_ablation(ABLATION, tmp_path / "ablation"))
    assert [row.num_finished for row in rows["curve"]] == [2, 2, 2, 2]


def test_an_exported_reproduction_with_fidelity_rows_shows_them_apart(tmp_path):
    plan = PlanSettings(presets=("paper",), scenarios=("curve",), tables=(3, 4), num_seeds=2,
                        num_attempts=4, fidelity=True)
    save_plan(plan, tmp_path / "work")
    for job in plan_jobs(plan, tmp_path / "work"):
        _fabricate(job, _outcomes(job, job.num_attempts))
    export_experiment(tmp_path / "work", tmp_path / "results" / "fidelity")
    document = results_markdown(tmp_path / "results")
    assert "Runs finished: **12 of 12**." in document  # 4 R0, 4 R1 and 4 fidelity runs
    assert "evofql reproduce --table 3 / 4 --seeds 2 --budget 4 --presets paper " \
           "--scenarios curve --fidelity --out DIR" in document
    assert "- `paper`: flow_method `ego`" in document
    assert "- `paper`, fidelity rows (the paper's perception): flow_method `classic`" in document
    assert "| R1 evo, classic HS flow (the paper's perception) | 1 [1, 2] 2/2 | not given |" \
        in document
    claims, fidelity = document.split("### The paper's claims")[1].split(
        "### The paper's perception against the preset's (fidelity rows)")
    assert "classic" not in claims
    # the fabricated classic runs succeed as the preset's own: nothing to tell apart
    assert ("| Scenario 1 (curve), R1 evo: classic HS against the preset's flow | 2 + 2 runs, "
            "4 successes | z = 0.00 | 1 | 1 | HR 1.00;") in fidelity
    from evofql.report.page import write_report

    page = write_report(tmp_path / "results" / "fidelity", max_videos=0).read_text()
    assert "<h2>The paper’s perception against the preset’s (fidelity rows)</h2>" in page
    assert ("<li>Table 3, Scenario 1 (curve), R1 evo: classic HS against the preset&#x27;s "
            "flow: HR 1.00, log-rank p 1, Holm p 1</li>") in page


def test_a_paper_classic_reproduction_stands_beside_the_paper_one_of_its_design(tmp_path):
    """Its cells fill the classic column of the paper's numbers (R0 too), its claims are set
    beside ``paper``'s; a ``paper-classic`` reproduction of another design is beside nothing."""
    design = dict(scenarios=("s-curve",), tables=(3, 4), num_seeds=2, num_attempts=4)
    plans = {"tables": PlanSettings(presets=("paper",), **design),
             "paper-classic": PlanSettings(presets=("paper-classic",), **design),
             "other-classic": PlanSettings(presets=("paper-classic",), first_seed=10,
                                           **design)}
    for name, plan in plans.items():
        save_plan(plan, tmp_path / name)
        for job in plan_jobs(plan, tmp_path / name):
            _fabricate(job, _outcomes(job, job.num_attempts))
        export_experiment(tmp_path / name, tmp_path / "results" / name)
    document = results_markdown(tmp_path / "results")
    sections = dict(part.split("\n", 1) for part in document.split("## Reproduction ")[1:])
    numbers = sections["`tables`"].split("### The paper's numbers: reproduced or not")[1]
    assert "the same cell of `results/paper-classic`, preset `paper-classic`" in numbers
    assert ("**2 of 3** reproduced; with the paper's classic HS, **2 of 3**." in numbers)
    # The paper's R0 non evo on s-curve: 14 attempts, beyond a budget of 4 (the fabricated
    # R0 runs never succeed); its R1 evo: 12, where the fabricated R1 runs succeed at once.
    assert ("| 3 | R0 non evo, Scenario 2 (s-curve) | 14 | > 4 [> 4, > 4] 0/2 | "
            "> 4 [> 4, > 4] 0/2 (agrees) | yes |") in numbers
    assert ("| 3 | R1 evo, Scenario 2 (s-curve) | 12 | 1 [1, 2] 2/2 | 1 [1, 2] 2/2 (differs) | "
            "**no** | not the flow alone:") in numbers
    beside = "#### The claims on each perception"
    assert beside in sections["`paper-classic`"] and beside not in sections["`other-classic`"]
    table = sections["`paper-classic`"].split(beside)[1]
    assert "| claim | `paper` (`results/tables`) | `paper-classic` (`results/paper-classic`) |" \
        in table
    assert re.search(r"\| R1 needs fewer attempts than R0 \(Table III\) \| \*\*[a-z ]+\*\* "
                     r"\(Scenario 2 \(s-curve\): [a-z ]+\) \| \*\*[a-z ]+\*\*", table)
    assert beside not in sections["`tables`"]


def _evaluate(results, key, rates, *, episodes=20, folder="evaluation"):
    """Fabricated evaluations of the exported runs ``key`` % seed, one success rate each."""
    from evofql.evaluation.episodes import write_summary
    for seed, rate in enumerate(rates):
        run = results / "tables" / (key % seed)
        write_summary(run / folder, {
            "num_episodes": episodes, "success_rate": rate, "collision_rate": 1 - rate,
            "timeout_rate": 0.0, "spl": rate / 2, "median_time_to_target_s": None,
            "mean_time_to_target_s": None, "seed": 0, "jitter_xy_m": 0.1,
            "jitter_yaw_deg": 10.0, "policy": "fql-greedy", "run_dir": key % seed,
            "scenario": "curve", "learning": "online" if "online" in folder else "frozen"})


def test_the_greedy_evaluations_get_a_table_per_preset(results, tmp_path):
    assert "Greedy evaluation" not in results_markdown(results)  # none: no section
    evaluated = tmp_path / "results"
    shutil.copytree(results, evaluated)
    _evaluate(evaluated, "runs/tuned/curve/r1-evo/seed-%02d", [1.0, 0.9, 0.8, 0.5, 0.95, 0.85])
    _evaluate(evaluated, "runs/tuned/s-curve/r1-evo/seed-%02d", [0.2, 0.6])
    _evaluate(evaluated, "runs/tuned/transfer-curve-to-s-curve/r1-noevo/seed-%02d", [1.0])
    document = results_markdown(evaluated)
    section = document[document.index("### Greedy evaluation after training"):]
    assert "Every evaluation: 20 episodes, seed 0, starts within 0.1 m and ±10°." in section
    assert "#### `tuned`" in section and "R0 runs shared" not in section
    assert "| Model | `curve` | `s-curve` | `s-curve` from `curve` |" in section
    assert ("| R1 evo | 6/6: 83% [50%–100%], SPL 0.42, 5/6 ≥ 80% | "
            "2/6: 40% [20%–60%], SPL 0.20, 0/2 ≥ 80% | 0/6 |") in section
    assert "| R1 non evo | 0/6 | 0/6 | 1/6: 100% [100%–100%], SPL 0.50, 1/1 ≥ 80% |" in (
        section)
    assert "| R0 " not in section  # a model with no evaluation has no row
    assert "learning within each episode |" not in section  # no online evaluation: no row
    _evaluate(evaluated, "runs/tuned/curve/r1-evo/seed-%02d", [1.0, 1.0],
              folder="evaluation-online")
    online = results_markdown(evaluated).split("### Greedy evaluation after training")[1]
    assert ("| R1 evo, learning within each episode | 2/6: 100% [100%–100%], SPL 0.50, "
            "2/2 ≥ 80% | 0/6 | 0/6 |") in online
    assert "Every evaluation: 20 episodes, seed 0" in online  # the rows name the learning
    assert _variant_label("r1-evo-classic-flow") == ("R1 evo, classic HS flow (the paper's "
                                                     "perception)")
    # Evaluations made otherwise: each cell says how.
    _evaluate(evaluated, "runs/tuned/s-curve/r1-evo/seed-%02d", [0.2], episodes=5)
    section = results_markdown(evaluated).split("### Greedy evaluation after training")[1]
    assert "not all made with the same settings" in section
    assert ("2/6: 40% [20%–60%], SPL 0.20, 0/2 ≥ 80% (20 episodes, seed 0, starts within "
            "0.1 m and ±10°; 5 episodes, seed 0, starts within 0.1 m and ±10°) |") in section


def test_an_experiments_notes_head_its_section(results, tmp_path):
    noted = tmp_path / "results"
    shutil.copytree(results, noted)
    (noted / "tables" / "README.md").write_text("# Why\nThe runs of seed 1 were redone.\n")
    document = results_markdown(noted)
    section = document[document.index("## Reproduction `tables`"):]
    assert section.index("### Why\nThe runs of seed 1 were redone.") < section.index(
        "Runs finished")
    assert "Other committed data" not in document  # notes do not make it other data


def test_learner_runs_get_their_table_with_the_reproductions_fql_runs_beside(results,
                                                                              tmp_path):
    copied = tmp_path / "results"
    shutil.copytree(results, copied)
    learners = copied / "learners"
    learners.mkdir()
    (learners / "README.md").write_text("# Learner runs\n")
    reproduction = RunDir(copied / "tables" / "runs/tuned/curve/r1-evo/seed-00")
    rows = reproduction.read_attempts()
    more = [{**rows[0], "attempt": attempt, "outcome": "collision"} for attempt in range(11, 51)]
    longer = RunDir(learners / "attempts-50/fql-tuned/curve/seed-00")  # its first 10 the same
    longer.write_attempts(rows + more)
    longer.finish({"num_attempts": 50})
    ppo = RunDir(learners / "attempts-50/ppo-features/curve/seed-00")
    ppo.write_attempts([{**row, "outcome": "collision"} for row in rows] + more)
    ppo.finish({"num_attempts": 50})
    section = results_markdown(copied).split("## Learners within 50 and 500 attempts")[1]
    assert "Bit for bit: 1 of 1 shorter runs" in section
    assert "| `ppo-features` | `curve` | > 50 [> 50, > 50] 0/1 |" in section
    assert "| `fql-tuned` | `curve` | 1 [1, 1] 1/1 |" in section  # seed 0 succeeds at once
    table = [line for line in section.splitlines() if line.startswith("| `")]
    assert [line.split(" | ")[:2] for line in table] == [
        ["| `ppo-features`", "`curve`"], ["| `fql-tuned`", "`curve`"]]  # s-curve: no learner
    assert "](figures/learners-first-success.png)" in section
    from evofql.analysis.learners_table import first_success_cells
    from evofql.report.results_doc import write_figures
    cells = first_success_cells(learners, [copied / "tables"])
    assert [(learner, cell.first_successes) for learner, cell in cells[(50, "curve")]] == [
        ("ppo-features", (None,)), ("fql-tuned", (1,))]
    assert cells[(500, "curve")] == []  # no run of 500 attempts
    written = write_figures(copied, tmp_path / "docs" / "results.md")
    assert sorted(p.name for p in written) == [
        "learners-first-success.png", "tables-first-success.png"]


def test_no_significant_comparison_is_called_undetectable():
    """A comparison the test rejected is not labelled "no effect detectable" by the power
    formula's normal approximation, which undersells an exact test at these sizes."""
    rows = [line.split(" | ") for line in
            (REPOSITORY / "docs" / "results.md").read_text(encoding="utf-8").splitlines()
            if line.startswith("| ") and (" | W⁺ = " in line or " | U = " in line)]
    assert rows, "docs/results.md has no table of comparisons"
    for cells in rows:
        holm_p, detectable = float(cells[4]), cells[6]
        if holm_p < 0.05:
            assert detectable != "no effect detectable at this size", cells[0]
