"""A benchmark episode driven again and drawn (``evofql replay --benchmark``): it must end as
its cell recorded, or no video is kept."""

import shutil
from pathlib import Path

import pytest

from evofql.cli import main
from evofql.evaluation.replay import ReplayMismatch
from evofql.visualisation.benchmark_video import write_benchmark_video

ROOT = Path(__file__).resolve().parents[2]
SUBJECT, LAYOUT = "fql-evofql-r1-evo-curve-seed-0", "corridor-2000000"


@pytest.fixture
def benchmark(tmp_path, monkeypatch):
    """The committed benchmark's plan and one cell, in a copy; run from the repository (the
    plan names its runs relative to it)."""
    monkeypatch.chdir(ROOT)
    source, copy = ROOT / "results" / "benchmark", tmp_path / "benchmark"
    copy.mkdir()
    shutil.copy(source / "benchmark-plan.json", copy)
    shutil.copytree(source / "scenarios", copy / "scenarios")
    shutil.copytree(source / "cells" / SUBJECT / LAYOUT, copy / "cells" / SUBJECT / LAYOUT)
    return copy


def test_the_episode_ends_as_its_cell_recorded(benchmark, tmp_path, capsys):
    out = tmp_path / "episode.gif"
    assert main(["replay", "--benchmark", str(benchmark), "--subject", SUBJECT, "--layout",
                 LAYOUT, "--episode", "2", "--every", "1000", "--out", str(out)]) == 0
    recorded = (benchmark / "cells" / SUBJECT / LAYOUT / "episodes.csv").read_text()
    outcome, steps = recorded.splitlines()[2].split(",")[1:3]
    assert f"episode 2: {outcome} after {steps} steps, as its cell recorded" in (
        capsys.readouterr().out)
    assert out.stat().st_size > 0


def test_an_episode_that_ends_otherwise_is_refused(benchmark, tmp_path):
    episodes = benchmark / "cells" / SUBJECT / LAYOUT / "episodes.csv"
    lines = episodes.read_text().splitlines()
    fields = lines[1].split(",")
    fields[2] = str(int(fields[2]) + 1)
    episodes.write_text("\n".join([lines[0], ",".join(fields), *lines[2:]]) + "\n")
    out = tmp_path / "episode.gif"
    with pytest.raises(ReplayMismatch, match="episode 1 ended"):
        write_benchmark_video(benchmark, SUBJECT, LAYOUT, 1, out, every=1000)
    assert not out.exists()
    with pytest.raises(ValueError, match="no subject 'nobody'; its subjects are"):
        write_benchmark_video(benchmark, "nobody", LAYOUT, 1, out)
    with pytest.raises(ValueError, match=r"episode 3 is not there \(episodes 1-2\)"):
        write_benchmark_video(benchmark, SUBJECT, LAYOUT, 3, out)
    with pytest.raises(ValueError, match="only a trained FQL run's episode"):
        shutil.copytree(ROOT / "results/benchmark/cells/baseline-bug2" / LAYOUT,
                        benchmark / "cells/baseline-bug2" / LAYOUT)
        write_benchmark_video(benchmark, "baseline-bug2", LAYOUT, 1, out)
