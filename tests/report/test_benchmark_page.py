"""The benchmark's page is generated from a benchmark directory: from a tiny one here, and
the committed ``docs/benchmark.md`` checked against ``results/benchmark``."""

import csv
import re
import shutil
from pathlib import Path

import pytest

from evofql.cli import main
from evofql.report.benchmark_markdown import COMMAND, FIGURE, benchmark_page

REPOSITORY = Path(__file__).resolve().parents[2]
STRAIGHT = """\
name: straight
time_limit_s: 5
start: {x: 0, y: 0}
target: {x: 1.0, y: 0, radius: 0.3}
walls:
  - {from: [-0.5, -0.6], to: [1.6, -0.6]}
  - {from: [-0.5, 0.6], to: [1.6, 0.6]}
  - {from: [-0.5, -0.6], to: [-0.5, 0.6]}
  - {from: [1.6, -0.6], to: [1.6, 0.6]}
"""
"""A scenario whose target the forward baseline reaches in about 3.6 s."""


@pytest.fixture(scope="module")
def benchmark(tmp_path_factory):
    """Two baselines on one layout a family (2 s) and on ``straight``, one episode each."""
    root = tmp_path_factory.mktemp("benchmark")
    (root / "straight.yaml").write_text(STRAIGHT)
    out = root / "out"
    assert main(["benchmark", "--policy", "forward", "--policy", "braitenberg",
                 "--per-family", "1", "--episodes", "1", "--time-limit", "5",
                 "--scenario", str(root / "straight.yaml"), "--quiet", "--workers", "1",
                 "--out", str(out)]) == 0
    return out


def _percent(value):
    return f"{100 * float(value):.0f}"


def test_the_page_shows_the_benchmarks_numbers(benchmark, tmp_path, capsys):
    page = tmp_path / "docs" / "benchmark.md"
    assert main(["benchmark", "--report", str(benchmark), "--markdown", str(page)]) == 0
    document = page.read_text(encoding="utf-8")
    assert document.startswith("# Navigation benchmark\n") and COMMAND in document
    assert "Wilson" in document and "cluster bootstrap" in document
    rows = list(csv.DictReader((benchmark / "benchmark.csv").read_text().splitlines()))
    assert {row["group"] for row in rows} == {"corridor", "rooms", "pillars", "maze",
                                              "overall", "scenario straight"}
    for row in rows:
        line = next(line for line in document.splitlines()
                    if line.startswith(f"| {row['subject']} | **"))
        assert (f"{_percent(row['success_rate'])} % [{_percent(row['success_low'])}–"
                f"{_percent(row['success_high'])}]") in line
        assert f"SPL {float(row['spl']):.2f} [{float(row['spl_low']):.2f}–" in line
    straight = next(row for row in rows if row["subject"] == "forward (baseline)"
                    and row["group"] == "scenario straight")
    assert straight["success_rate"] == "1.0" and float(straight["spl"]) > 0.5
    assert "| forward (baseline) | 4 | " in document  # the overall table: 4 episodes
    assert f"]({FIGURE})" in document
    assert (page.parent / FIGURE).stat().st_size > 10_000
    # --check: what is there now is what the data give; an edit is found.
    capsys.readouterr()
    assert main(["benchmark", "--report", str(benchmark), "--markdown", str(page),
                 "--check"]) == 0
    page.write_text(document.replace("forward", "backward"), encoding="utf-8")
    assert main(["benchmark", "--report", str(benchmark), "--markdown", str(page),
                 "--check"]) == 1
    assert "differs from what" in capsys.readouterr().err


def test_the_page_does_not_depend_on_where_the_benchmark_lies(benchmark, tmp_path):
    moved = tmp_path / "elsewhere"
    shutil.copytree(benchmark, moved)
    assert benchmark_page(moved)[1] == benchmark_page(benchmark)[1]


def test_an_unfinished_benchmark_has_no_page(benchmark, tmp_path, capsys):
    partial = tmp_path / "partial"
    shutil.copytree(benchmark, partial)
    next((partial / "cells").rglob("cell.json")).unlink()
    assert main(["benchmark", "--report", str(partial), "--markdown",
                 str(tmp_path / "page.md")]) == 2
    assert re.search(r"1 of 10 cells are not done .*rerun the same evofql benchmark",
                     capsys.readouterr().err)


def test_the_committed_page_is_what_the_committed_benchmark_generates():
    """``docs/benchmark.md`` must be what ``results/benchmark`` generates. Skipped while the
    repository holds no ``results/benchmark``: the benchmark's data are committed later,
    with the page made from them by the command below; from then on this test holds them
    together."""
    committed = REPOSITORY / "results" / "benchmark"
    if not committed.is_dir():
        pytest.skip("the repository holds no results/benchmark yet")
    page = REPOSITORY / "docs" / "benchmark.md"
    learning = REPOSITORY / "results" / "layout-learning"
    assert page.read_text(encoding="utf-8") == benchmark_page(committed, learning)[1], (
        f"docs/benchmark.md is stale: run {COMMAND}")
    assert (page.parent / FIGURE).is_file(), f"{FIGURE} is missing: run {COMMAND}"
