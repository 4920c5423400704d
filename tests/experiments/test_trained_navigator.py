"""``evofql reproduce --navigator RUN``: a navigator trained elsewhere, in the paper's own
setting beside the presets from scratch, from the plan to the exported experiment, its
cells and its target."""

import json
import re
import shutil
from pathlib import Path

import pytest

from evofql.analysis.layout_learning import (
    ALL_FAMILIES,
    FIRST_ATTEMPT_SHARE,
    MET_BY_SHARE,
    LayoutLearning,
    LayoutLearningCell,
    paper_setting_target,
    read_layout_learning,
)
from evofql.analysis.navigator_targets import MET, MISSED, NOT_MEASURED, SIGNIFICANCE
from evofql.analysis.statistics import AttemptsCell, CellStats
from evofql.cli import build_parser, main
from evofql.commands.reproduce import settings_from_args
from evofql.experiments.export import export_experiment
from evofql.experiments.jobs import PlanSettings
from evofql.experiments.reproduction import covers, read_plan
from evofql.experiments.trained_navigator import NAVIGATOR_OWNER, new_copies
from evofql.report.layout_learning_markdown import layout_learning_markdown
from evofql.report.results_doc import results_markdown
from evofql.training.run_dir import RunDir

REPOSITORY = Path(__file__).resolve().parents[2]
LAYOUTS = (("corridor", 3), ("maze", 4))
TINY = ["--table", "3", "--presets", "paper", "--models", "r1-evo", "--seeds", "1",
        "--budget", "2", "--time-limit", "3", "--no-fidelity", "--workers", "1", "--quiet"]


@pytest.fixture(scope="module")
def grown(tmp_path_factory):
    """Two generated layouts; a navigator of 24 rules trained for 3 attempts on drawn
    corridors; a reproduction of preset ``paper`` on the layouts, exported; then the same
    reproduction seeded from the export and given the navigator, exported over it."""
    root = tmp_path_factory.mktemp("trained-navigator")
    files = [f"layouts/{family}-{seed}.yaml" for family, seed in LAYOUTS]
    for family, seed in LAYOUTS:  # given relative, as the plan records them
        assert main(["generate", family, "--seed", str(seed), "--out",
                     str(root / "layouts")]) == 0
    navigator = root / "navigator-run"
    assert main(["train", "--preset", "paper", "--layouts", "corridor",
                 "--perception.bearing-sets", "3", "--attempts", "3", "--time-limit", "3",
                 "--seed", "5", "--out", str(navigator), "--quiet"]) == 0
    results = root / "results" / "learning"
    with pytest.MonkeyPatch.context() as patch:
        patch.chdir(root)
        assert main(["reproduce", *TINY, "--scenarios", *files, "--out", "first"]) == 0
        assert main(["export", "first", str(results)]) == 0
        assert main(["reproduce", *TINY, "--scenarios", *files, "--navigator",
                     str(navigator), "--from-results", str(results), "--out", "second"]) == 0
        assert main(["export", "second", str(results)]) == 0
    return root, navigator, files, results


def test_the_navigators_runs_start_from_its_table_with_its_settings(grown):
    root, navigator, _, _ = grown
    trained = RunDir(navigator).read_settings()
    copy = root / "second" / "navigator"
    assert (copy / "qtable.json").read_bytes() == (navigator / "qtable.json").read_bytes()
    for family, seed in LAYOUTS:
        run = RunDir(root / "second" / "runs" / NAVIGATOR_OWNER / f"{family}-{seed}" / "r1-evo"
                     / "seed-00")
        assert run.is_finished()
        config = run.read_settings()
        assert config["init_qtable"] == str((copy / "qtable.json").resolve())
        assert config["scenario"] == str(
            (root / "second" / "scenarios" / f"{family}-{seed}.yaml").resolve())
        assert (config.get("layouts"), config["num_attempts"], config["seed"]) == (None, 2, 0)
        differing = {k for k in trained if trained[k] != config.get(k)}
        assert differing == {"scenario", "layouts", "split", "num_attempts", "seed",
                             "init_qtable"}  # one layout, not drawn ones
        assert len(run.read_attempts()) == 2
    # the presets' runs came from the export: not made again
    assert not (root / "second" / "runs" / "paper" / "corridor-3" / "r1-evo" / "seed-00"
                / "checkpoint.json").exists()


def test_the_export_holds_the_grown_plan_and_names_no_path_of_this_machine(grown):
    root, _, files, results = grown
    plan = read_plan(results / "plan.json")
    assert plan.navigator == "navigator" and plan.scenarios == tuple(files)
    assert (results / "navigator" / "config.json").is_file()
    for path in results.rglob("*.json"):
        assert str(root) not in path.read_text(), path
    config = RunDir(results / "runs" / NAVIGATOR_OWNER / "maze-4" / "r1-evo" / "seed-00"
                    ).read_settings()
    assert config["init_qtable"] == "navigator/qtable.json"
    assert json.loads((results / "export.json").read_text())["num_finished"] == 4


def test_the_navigator_is_a_row_of_the_cells_and_its_target_is_judged(grown):
    _, _, _, results = grown
    learning = read_layout_learning(results)
    assert learning.rows == ("paper", NAVIGATOR_OWNER) and learning.planned == 4
    cell = learning.cell(NAVIGATOR_OWNER, ALL_FAMILIES)
    assert cell.runs == (("corridor-3", 0), ("maze-4", 0))
    outcomes = [[r["outcome"] for r in RunDir(
        results / "runs" / NAVIGATOR_OWNER / name / "r1-evo" / "seed-00").read_attempts()]
        for name, _ in cell.runs]
    assert cell.attempts.first_successes == tuple(
        o.index("success") + 1 if "success" in o else None for o in outcomes)
    text = "\n".join(layout_learning_markdown(learning, "learning"))
    assert "Runs finished: **4 of 4**." in text and "--navigator navigator" in text
    assert "| navigator (trained, learning on) |" in text
    target = paper_setting_target(learning)
    assert f"**{target.verdict}** ({target.detail})" in text
    assert target.verdict in (MET, MISSED, MET_BY_SHARE)


def test_resuming_with_the_same_command_makes_nothing_again(grown, capsys, monkeypatch):
    root, navigator, files, _ = grown
    monkeypatch.chdir(root)
    capsys.readouterr()
    assert main(["reproduce", *TINY[:-1], "--scenarios", *files, "--navigator",
                 str(navigator), "--out", "second"]) == 0
    assert "0 runs done, 4 skipped" in capsys.readouterr().out


def test_another_navigator_or_an_edited_one_is_refused(grown, tmp_path, capsys,
                                                       monkeypatch):
    root, navigator, files, _ = grown
    monkeypatch.chdir(root)
    other = _copy(navigator, tmp_path / "other")
    assert main(["reproduce", *TINY, "--scenarios", *files, "--navigator", str(other),
                 "--out", "second"]) == 2
    assert "holds a reproduction with other settings" in capsys.readouterr().err
    edited = json.loads((other / "qtable.json").read_text())
    edited["q"][0][0] += 1.0
    (other / "qtable.json").write_text(json.dumps(edited))
    with pytest.raises(ValueError, match=r"its qtable\.json differs from .*the copy this "
                                         r"reproduction's runs were made from"):
        new_copies(str(other), root / "second")
    with pytest.raises(ValueError, match="holds another reproduction's navigator"):
        export_experiment(root / "second", _with_navigator(tmp_path / "into", other))


def _copy(run, directory):
    shutil.copytree(run, directory)
    return directory


def _with_navigator(directory, run):
    """A directory holding another navigator's copy."""
    (directory / "navigator").mkdir(parents=True)
    for name in ("config.json", "qtable.json"):
        shutil.copyfile(run / name, directory / "navigator" / name)
    return directory


def test_a_run_that_cannot_be_the_navigator_is_refused_in_one_line(grown, tmp_path, capsys,
                                                                    monkeypatch):
    root, navigator, files, _ = grown
    monkeypatch.chdir(root)
    unfinished, misfit = (_copy(navigator, tmp_path / name) for name in ("unfinished", "misfit"))
    (unfinished / "finished.json").unlink()
    table = json.loads((misfit / "qtable.json").read_text())
    (misfit / "qtable.json").write_text(json.dumps({**table, "q": table["q"][:8]}))
    for run, message in ((unfinished, "not a finished FQL training run"),
                         (misfit, r"Q-table of shape \(8, 4\), but this run needs \(24, 4\)")):
        out = tmp_path / f"out-{run.name}"
        assert main(["reproduce", *TINY, "--scenarios", *files, "--navigator", str(run),
                     "--out", str(out)]) == 2
        [line] = capsys.readouterr().err.splitlines()
        assert line.startswith(f"evofql: error: --navigator {run}"), line
        assert re.search(message, line), line
        assert not out.exists()
    with pytest.raises(ValueError, match="runs in Tables III and IV's scenarios"):
        PlanSettings(tables=(5,), navigator=str(navigator))


def _learning(navigator_firsts, paper_firsts, budget=50) -> LayoutLearning:
    runs = tuple((f"layout-{i}", 0) for i in range(len(navigator_firsts)))

    def cell(owner, firsts):
        counts = tuple(0.0 if f is None else 1.0 for f in firsts)
        return LayoutLearningCell(owner, ALL_FAMILIES, runs, AttemptsCell(tuple(firsts), budget),
                                  CellStats(counts, len(counts), int(sum(counts))))
    return LayoutLearning(root=None, presets=("paper",), navigator="run",
                          families=(ALL_FAMILIES,), layouts=tuple(r[0] for r in runs),
                          budget=budget, planned=2 * len(runs),
                          cells=(cell("paper", paper_firsts),
                                 cell(NAVIGATOR_OWNER, navigator_firsts)))


@pytest.mark.parametrize(("navigator", "paper", "verdict"), [
    ((1,) * 18 + (2, None), (None,) * 10 + (30,) * 10, MET),  # 90 %, far sooner
    ((1,) * 17 + (2, 2, None), (None,) * 20, MISSED),  # 85 %: short of the share
    ((1,) * 18 + (3, 3), (1,) * 16 + (2,) * 4, MET_BY_SHARE),  # paper as quick: no test
])
def test_the_paper_setting_target_needs_the_share_and_the_log_rank_test(navigator, paper,
                                                                          verdict):
    target = paper_setting_target(_learning(navigator, paper))
    assert target.verdict == verdict, target.detail
    first = sum(f == 1 for f in navigator)
    assert target.detail.startswith(f"first success in attempt 1 on {first} of 20 layouts")


def test_the_paper_setting_target_is_not_measured_without_a_navigator():
    learning = _learning((1,) * 3, (None,) * 3)
    bare = LayoutLearning(**{**learning.__dict__, "navigator": None})
    assert paper_setting_target(bare).verdict == NOT_MEASURED


def test_the_docs_command_adds_the_navigator_to_the_committed_layout_learning():
    """docs/navigator.md's command for the paper's setting plans the committed experiment of
    learning in the test layouts with a navigator added, so that it makes only the
    navigator's runs; its rule's figures are the code's."""
    doc = " ".join((REPOSITORY / "docs" / "navigator.md").read_text().split())
    [command] = re.findall(r"`(evofql reproduce --table 3 [^`]*--navigator RUN[^`]*)`", doc)
    words = []
    for word in command.split()[2:]:
        families = re.fullmatch(r"test/\{([a-z,]+)\}-200000\{0\.\.4\}\.yaml", word)
        words += ([f"test/{f}-200000{i}.yaml" for f in families[1].split(",") for i in
                   range(5)] if families else [word])
    args = build_parser().parse_args(["reproduce", *words])
    planned = settings_from_args(args)
    committed = read_plan(REPOSITORY / "results" / "layout-learning" / "plan.json")
    assert planned.navigator == "RUN" and covers(planned, committed)
    assert args.from_results == Path("results/layout-learning")
    assert f"≥ {FIRST_ATTEMPT_SHARE:.0%}".replace("%", " %") + " of the layouts" in doc
    assert f"(α = {SIGNIFICANCE:g})" in doc


def test_the_benchmark_page_adds_the_target_to_the_navigators_targets(grown, tmp_path):
    _, _, _, results = grown
    page = tmp_path / "benchmark.md"
    assert main(["benchmark", "--report", str(REPOSITORY / "results" / "benchmark"),
                 "--learning", str(results), "--navigator", "fql-evofql-r1-evo-*",
                 "--markdown", str(page)]) == 0
    document = page.read_text(encoding="utf-8")
    target = paper_setting_target(read_layout_learning(results))
    targets = document[document.index("## The navigator's targets"):]
    assert f"| {target.name} | **{target.verdict}** | {target.detail} |" in targets


def test_the_results_page_lists_the_navigators_runs_beside_the_presets(grown):
    _, _, _, results = grown
    document = results_markdown(results.parent)
    assert "--navigator navigator" in document
    assert "- `navigator`: " in document  # its perception, as its runs recorded it
