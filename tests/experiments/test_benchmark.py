"""``evofql benchmark``: subjects labelled from their configs, paired starts, a plan that
refuses another, and a stopped benchmark that resumes to the same bytes."""

import csv
import json
import shutil

import pytest

from evofql.cli import main
from evofql.commands.benchmark import SUITES
from evofql.experiments import benchmark_run
from evofql.learners.fql.presets import preset_config
from evofql.learners.fql.run import TrainingRun
from evofql.world.layouts import FAMILIES, SPLITS, layout_name

TINY = ["--per-family", "1", "--episodes", "1", "--time-limit", "2", "--quiet",
        "--workers", "1"]
"""One layout a family, one episode of at most 2 s each."""


@pytest.fixture(scope="module")
def trained(tmp_path_factory):
    """A finished run of preset evofql (its safety routine on), one attempt of at most 2 s."""
    directory = tmp_path_factory.mktemp("trained") / "run"
    TrainingRun(preset_config("evofql", num_attempts=1, time_limit_s=2.0), directory).run()
    return directory


@pytest.fixture(scope="module")
def benchmark(trained, tmp_path_factory):
    """The run and the forward baseline benchmarked, never stopped."""
    out = tmp_path_factory.mktemp("benchmark") / "whole"
    assert main(["benchmark", str(trained), "--policy", "forward", *TINY, "--out", str(out)]) == 0
    return out


def _files(root):
    return {str(path.relative_to(root)): path.read_bytes()
            for path in sorted(root.rglob("*")) if path.is_file()}


def _episodes(path):
    with open(path, newline="") as file:
        return list(csv.DictReader(file))


def test_the_benchmark_writes_a_cell_per_subject_and_layout(benchmark):
    plan = json.loads((benchmark / "benchmark-plan.json").read_text())
    labels = [subject["label"] for subject in plan["subjects"]]
    assert labels == ["fql evofql r1-evo, curve, seed 0", "forward (baseline)"]
    cells = sorted(p.parent.relative_to(benchmark / "cells").as_posix()
                   for p in (benchmark / "cells").rglob("cell.json"))
    assert len(cells) == 2 * len(FAMILIES)
    rows = list(csv.DictReader((benchmark / "benchmark.csv").read_text().splitlines()))
    assert [(r["subject"], r["group"]) for r in rows] == [
        (label, group) for label in labels for group in (*FAMILIES, "overall")]
    overall = rows[len(FAMILIES)]
    assert overall["num_layouts"] == str(len(FAMILIES)) and overall["num_episodes"] == "4"
    rates = sum(float(overall[f"{what}_rate"]) for what in ("success", "collision", "timeout"))
    assert rates == pytest.approx(1.0)
    document = json.loads((benchmark / "benchmark.json").read_text())
    assert document["groups"] == [*FAMILIES, "overall"] and len(document["cells"]) == len(rows)
    # The run in its own settings, its safety routine recorded; a baseline without one.
    run_cell, baseline_cell = (json.loads((benchmark / "cells" / name / cells[0].split("/")[1]
                                           / "cell.json").read_text())
                               for name in ("fql-evofql-r1-evo-curve-seed-0",
                                            "baseline-forward"))
    assert run_cell["safety_distance_m"] == 0.3 and baseline_cell["safety_distance_m"] is None
    assert run_cell["time_limit_s"] == 2.0


def test_every_subject_meets_the_same_starts(benchmark):
    starts = {}
    for path in (benchmark / "cells").rglob("episodes.csv"):
        subject, layout = path.parent.parent.name, path.parent.name
        (row,) = _episodes(path)
        starts.setdefault(layout, {})[subject] = (row["start_x"], row["start_y"],
                                                  row["start_yaw"])
    assert len(starts) == len(FAMILIES)
    for by_subject in starts.values():
        assert len(set(by_subject.values())) == 1  # paired: one start for both subjects
    paths = _episodes(next((benchmark / "cells").rglob("paths.csv")))
    assert paths[0]["point"] == "0" and len(paths) >= 2  # the start, then every second


def test_a_stopped_benchmark_resumes_to_the_same_files(trained, benchmark, tmp_path,
                                                       monkeypatch, capsys):
    out = tmp_path / "stopped"
    command = ["benchmark", str(trained), "--policy", "forward", *TINY, "--out", str(out)]
    real, calls = benchmark_run.run_cell, []

    def stopped_at_the_fourth(*args):
        calls.append(args)
        if len(calls) == 4:
            raise KeyboardInterrupt
        return real(*args)

    monkeypatch.setattr(benchmark_run, "run_cell", stopped_at_the_fourth)
    assert main(command) == 130
    assert "resume with the same command" in capsys.readouterr().err
    assert not (out / "benchmark.csv").exists()
    monkeypatch.setattr(benchmark_run, "run_cell", real)
    assert main(command) == 0
    assert "5 done, 3 done before" in capsys.readouterr().out
    assert _files(out) == _files(benchmark)
    # A cell killed after its paths, before its summary, is driven again.
    cell = next((out / "cells").rglob("cell.json"))
    cell.unlink()
    (out / "benchmark.json").unlink()
    assert main(command) == 0
    assert "1 done, 7 done before" in capsys.readouterr().out
    assert _files(out) == _files(benchmark)


def test_another_plan_in_the_same_directory_is_refused(trained, benchmark, tmp_path, capsys):
    out = tmp_path / "copy"
    shutil.copytree(benchmark, out)
    before = _files(out)
    assert main(["benchmark", str(trained), "--policy", "forward", *TINY[:2], "--episodes", "2",
                 *TINY[4:], "--out", str(out)]) == 2
    error = capsys.readouterr().err.strip()
    assert error.count("\n") == 0 and "(num_episodes differs from its benchmark-plan.json)" in error
    assert _files(out) == before


def test_a_rerun_with_other_subjects_adds_them(trained, benchmark, tmp_path, capsys):
    """A subject added later (PPO trained after the navigator, say) is driven on the same
    starts, the first subjects' cells are kept: the files are those of a benchmark of all of
    them at once."""
    grown = tmp_path / "grown"
    shutil.copytree(benchmark, grown)
    first = _files(grown)
    assert main(["benchmark", "--policy", "braitenberg", *TINY, "--out", str(grown)]) == 0
    assert f"{len(FAMILIES)} done, {2 * len(FAMILIES)} done before" in capsys.readouterr().out
    after = _files(grown)
    assert {k: v for k, v in after.items() if k in first and k.startswith("cells/")} == {
        k: v for k, v in first.items() if k.startswith("cells/")}
    at_once = tmp_path / "at-once"
    assert main(["benchmark", str(trained), "--policy", "forward", "--policy", "braitenberg",
                 *TINY, "--out", str(at_once)]) == 0
    assert after == _files(at_once)
    assert main(["benchmark", str(trained), *TINY, "--out", str(grown)]) == 0  # nothing new
    assert "0 done, 12 done before" in capsys.readouterr().out
    assert _files(grown) == after


def test_two_subjects_of_one_label_are_refused(trained, tmp_path, capsys):
    assert main(["benchmark", str(trained), str(trained), *TINY,
                 "--out", str(tmp_path / "twice")]) == 2
    error = capsys.readouterr().err
    assert "two subjects have the label 'fql evofql r1-evo, curve, seed 0'" in error
    assert not (tmp_path / "twice").exists()


def test_an_unfinished_run_is_no_subject(trained, tmp_path, capsys):
    run = tmp_path / "unfinished"
    shutil.copytree(trained, run)
    (run / "finished.json").unlink()
    assert main(["benchmark", str(run), *TINY, "--out", str(tmp_path / "out")]) == 2
    assert "not finished" in capsys.readouterr().err


def test_a_scenario_given_is_a_group_of_its_own(tmp_path, capsys):
    out = tmp_path / "files"
    assert main(["benchmark", "--policy", "forward", "--scenario", "curve", *TINY[:1], "0",
                 *TINY[2:], "--out", str(out)]) == 0
    rows = list(csv.DictReader((out / "benchmark.csv").read_text().splitlines()))
    assert [r["group"] for r in rows] == ["scenario curve"]  # no suite: no family, no overall
    assert (out / "cells" / "baseline-forward" / "scenario-curve" / "paths.csv").is_file()
    assert main(["benchmark", "--policy", "forward", "--scenario", "maze", *TINY[:1], "0",
                 *TINY[2:], "--out", str(out)]) == 2  # the shipped maze, not the family
    assert "scenarios differs" in capsys.readouterr().err


def test_two_workers_write_what_one_writes(trained, benchmark, tmp_path):
    out = tmp_path / "pool"
    assert main(["benchmark", str(trained), "--policy", "forward", *TINY[:-1], "2",
                 "--out", str(out)]) == 0

    def figures(root):  # every file but the summaries' provenance, which each process reads
        return {name: data for name, data in _files(root).items()
                if not name.endswith("cell.json") and name != "benchmark-plan.json"}

    assert figures(out) == figures(benchmark)


def test_a_dask_cluster_drives_the_cells_alike(benchmark, tmp_path, dask_command_line):
    """A worker started the usual way (two threads), each cell in a process of its own; a
    cell depends on its subject, layout and plan only, so the baseline's cells are those of
    the benchmark with the run beside it."""
    address = dask_command_line.scheduler()
    dask_command_line.worker(nthreads=2)
    dask_command_line.wait_for_workers(1)
    out = tmp_path / "dask"
    assert main(["benchmark", "--policy", "forward", *TINY, "--scheduler", address,
                 "--out", str(out)]) == 0

    def cells(root):
        return {name: data for name, data in _files(root / "cells" / "baseline-forward").items()
                if not name.endswith("cell.json")}

    assert len(cells(out)) == 2 * len(FAMILIES) and cells(out) == cells(benchmark)


def test_the_suites_offered_are_the_splits():
    assert tuple(SPLITS) == SUITES


def test_cells_of_two_versions_of_a_layout_are_refused(benchmark, tmp_path, capsys):
    out = tmp_path / "changed"
    shutil.copytree(benchmark, out)
    rooms = layout_name("rooms", SPLITS["test"].start)
    cell = out / "cells" / "baseline-forward" / rooms / "cell.json"
    document = json.loads(cell.read_text())
    cell.write_text(json.dumps({**document, "layout_digest": "another"}))
    assert main(["benchmark", "--report", str(out), "--markdown", str(tmp_path / "p.md")]) == 2
    assert f"layout {rooms} is not the same in all its cells" in capsys.readouterr().err


def test_the_benchmark_s_settings_come_from_a_file_and_by_key_under_the_flags(tmp_path):
    from evofql.cli import build_parser
    from evofql.commands.benchmark import _plan

    config = tmp_path / "benchmark.yaml"
    config.write_text("suite: validation\nper_family: 3\nnum_episodes: 4\n")
    args = build_parser().parse_args(["benchmark", "--policy", "bug2", "--config",
                                      str(config), "--set", "per_family=5", "--episodes", "1"])
    plan = _plan(args)
    assert (plan.suite, plan.per_family, plan.num_episodes, plan.seed) == (
        "validation", 5, 1, 0)
    args = build_parser().parse_args(["benchmark", "--policy", "bug2", "--set",
                                      "subjects=[]"])
    with pytest.raises(ValueError, match="unknown benchmark setting subjects"):
        _plan(args)
