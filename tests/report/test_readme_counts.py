"""The README quotes no result by hand: its Results section has no figure, and the counts of
runs its Status gives are those of the committed data."""

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
README = (ROOT / "README.md").read_text()


def _section(title: str) -> str:
    start = README.index(f"## {title}\n")
    end = README.find("\n## ", start + 1)
    return README[start:] if end < 0 else README[start:end]


def _finished(directory: str) -> int:
    return sum(1 for _ in (ROOT / "results" / directory).rglob("finished.json"))


def test_the_results_section_quotes_no_figure():
    results = _section("Results")
    prose = re.sub(r"\(docs/[\w./-]+\)|`[^`]*`|docs/[\w./-]+|Tables? III–V|eq\. \(\d+\)",
                   "", results.split("### Speed and scale")[0])
    assert re.findall(r".{20}\d.{20}", prose) == []


def test_the_status_counts_are_the_committed_runs():
    status = " ".join(_section("Status").split())
    assert f"complete ({_finished('ablation')} runs, `results/ablation`)" in status
    assert f"complete: {_finished('tables')} runs in `results/tables`" in status
    assert f"The {_finished('learners/attempts-500')} 500-attempt runs" in status
    assert f"is complete: {_finished('paper-classic')} runs in `results/paper-classic`" in status


def test_the_presets_section_counts_the_screen_s_runs():
    assert f"screen of {_finished('ablation')} runs" in " ".join(README.split())
