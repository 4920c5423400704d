"""A benchmark's figures as files: ``DIR/benchmark.csv`` (one row per subject and group, the
numbers as they are) and ``DIR/benchmark.json`` (the same cells, with the plan's settings and
the subjects), both from :func:`evofql.analysis.benchmark.read_benchmark`, and
``DIR/README.md``, what the directory holds: committed into ``results/``, the directory is one
of other data that ``docs/results.md`` names by that line (:mod:`evofql.report.results_doc`).

Neither holds a time, nor a path but the subjects' run directories as given, so a benchmark
stopped and resumed ends with the same bytes as one that never stopped. Rates are shares
(0–1), SPL is 0–1, times are simulated seconds; an interval that does not exist (a median
time with too few successes) is empty in the CSV and null in the JSON.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from evofql.analysis.benchmark import MIN_SUCCESSES_FOR_INTERVAL, BenchmarkCell, BenchmarkResults
from evofql.analysis.statistics import BOOTSTRAP_RESAMPLES, BOOTSTRAP_SEED
from evofql.experiments.benchmark_plan import PLAN_FILE
from evofql.experiments.benchmark_run import CELLS
from evofql.training import files

CSV_FILE, JSON_FILE, README_FILE = "benchmark.csv", "benchmark.json", "README.md"
RATES = ("success", "collision", "timeout")
CSV_FIELDS = ("subject", "group", "num_layouts", "num_episodes",
              *(f"{what}_{part}" for what in RATES for part in ("rate", "low", "high")),
              "spl", "spl_low", "spl_high", "median_time_to_target_s", "time_low", "time_high")
"""Columns of ``benchmark.csv``: the subject's label, the group (a family, ``overall`` or a
scenario given), and the figures with their 95 % intervals (``_low``, ``_high``)."""
DIGITS = 6
"""Decimals kept of every figure: far below any difference an interval resolves."""


def _number(value: float | None) -> float | None:
    return None if value is None else round(value, DIGITS)


def _interval(interval: tuple[float, float] | None) -> tuple[float | None, float | None]:
    return (None, None) if interval is None else (_number(interval[0]), _number(interval[1]))


def cell_record(cell: BenchmarkCell) -> dict[str, Any]:
    """One cell as the row of ``benchmark.csv`` (None where empty)."""
    record: dict[str, Any] = {"subject": cell.subject.label, "group": cell.group,
                              "num_layouts": cell.num_layouts,
                              "num_episodes": cell.num_episodes}
    for what in RATES:
        share = getattr(cell, what)
        record |= {f"{what}_rate": _number(share.rate), f"{what}_low": _number(share.low),
                   f"{what}_high": _number(share.high)}
    record |= {"spl": _number(cell.spl)}
    record["spl_low"], record["spl_high"] = _interval(cell.spl_interval)
    record["median_time_to_target_s"] = _number(cell.median_time_s)
    record["time_low"], record["time_high"] = _interval(cell.time_interval)
    return record


def benchmark_document(results: BenchmarkResults) -> dict[str, Any]:
    """The document of ``benchmark.json``."""
    plan = results.plan.to_dict()
    return {"suite": plan["suite"], "per_family": plan["per_family"],
            "num_episodes": plan["num_episodes"], "seed": plan["seed"],
            "time_limit_s": plan["time_limit_s"], "scenarios": plan["scenarios"],
            "intervals": {"rates": "Wilson 95 %", "spl": "cluster bootstrap 95 %, layouts "
                          "resampled", "median_time_to_target": "cluster bootstrap 95 %, "
                          f"layouts resampled, with at least {MIN_SUCCESSES_FOR_INTERVAL} "
                          "successes", "resamples": BOOTSTRAP_RESAMPLES,
                          "bootstrap_seed": BOOTSTRAP_SEED},
            "groups": list(results.groups),
            "layouts": [layout.name for layout in results.layouts],
            "subjects": plan["subjects"],
            "cells": [cell_record(cell) for cell in results.cells]}


def readme_text(results: BenchmarkResults) -> str:
    """``README.md`` of a benchmark's directory: what it holds in its first line (the line
    ``docs/results.md`` shows of a directory of other committed data), then how to read it."""
    plan = results.plan
    return (f"# A navigation benchmark: {len(plan.subjects)} subjects on "
            f"{len(results.layouts)} layouts ({plan.suite} suite), {plan.num_episodes} "
            "episodes each (evofql benchmark)\n\n"
            f"Made by `evofql benchmark` ({PLAN_FILE} holds its arguments; rerun with them, it "
            f"resumes). The figures are in {CSV_FILE} and {JSON_FILE}, each subject's episodes "
            f"on each layout in {CELLS}/<subject>/<layout>/; `evofql benchmark --report DIR "
            "--markdown FILE` makes its page.\n")


def write_benchmark_files(root: Path, results: BenchmarkResults) -> list[Path]:
    """Write ``benchmark.csv``, ``benchmark.json`` and ``README.md`` (:func:`readme_text`)
    into ``root``; the paths written."""
    root = Path(root)
    rows = [{k: "" if v is None else v for k, v in cell_record(c).items()}
            for c in results.cells]
    files.write_atomic(root / CSV_FILE, files.csv_text(CSV_FIELDS, rows))
    files.write_atomic(root / JSON_FILE, json.dumps(benchmark_document(results), indent=1)
                       + "\n")
    files.write_atomic(root / README_FILE, readme_text(results))
    return [root / CSV_FILE, root / JSON_FILE, root / README_FILE]
