"""Learning in generated layouts themselves: a reproduction on generated layout files, read
into cells per preset and family, and its section of the benchmark page."""

import csv

import pytest

from evofql.analysis.layout_learning import ALL_FAMILIES, read_layout_learning
from evofql.cli import main
from evofql.report.layout_learning_markdown import layout_learning_markdown

LAYOUTS = (("corridor", 3), ("maze", 4), ("maze", 5))


@pytest.fixture(scope="module")
def exported(tmp_path_factory):
    """Three generated train layouts, one 3-attempt run of preset paper in each, exported."""
    root = tmp_path_factory.mktemp("layout-learning")
    files = []
    for family, seed in LAYOUTS:
        assert main(["generate", family, "--seed", str(seed), "--out",
                     str(root / "layouts")]) == 0
        files.append(str(root / "layouts" / f"{family}-{seed}.yaml"))
    assert main(["reproduce", "--table", "3", "--presets", "paper", "--models", "r1-evo",
                 "--seeds", "1", "--budget", "3", "--time-limit", "3", "--no-fidelity",
                 "--scenarios", *files, "--out", str(root / "runs"), "--workers", "1",
                 "--quiet"]) == 0
    assert main(["export", str(root / "runs"), str(root / "results" / "learning")]) == 0
    return root / "results" / "learning"


def test_the_cells_count_each_familys_runs_as_its_attempts_files_say(exported):
    learning = read_layout_learning(exported)
    assert learning.presets == ("paper",) and learning.families == ("corridor", "maze",
                                                                    ALL_FAMILIES)
    assert learning.layouts == ("corridor-3", "maze-4", "maze-5") and learning.planned == 3
    for family, names in (("corridor", ["corridor-3"]), ("maze", ["maze-4", "maze-5"]),
                          (ALL_FAMILIES, ["corridor-3", "maze-4", "maze-5"])):
        cell = learning.cell("paper", family)
        assert list(cell.layouts) == names
        outcomes = [[row["outcome"] for row in csv.DictReader(
            (exported / "runs" / "paper" / name / "r1-evo" / "seed-00" / "attempts.csv").open())]
            for name in names]
        assert cell.successes.values == tuple(float(o.count("success")) for o in outcomes)
        assert cell.attempts.first_successes == tuple(
            o.index("success") + 1 if "success" in o else None for o in outcomes)
        assert cell.attempts.budget == 3


def test_the_section_names_every_layout_and_the_commands_that_made_them(exported):
    learning = read_layout_learning(exported)
    text = "\n".join(layout_learning_markdown(learning, "learning"))
    assert "Runs finished: **3 of 3**." in text
    assert "--models r1-evo" in text and "evofql export DIR results/learning" in text
    assert "`corridor-3`, `maze-4`, `maze-5`" in text
    row = next(line for line in text.splitlines() if line.startswith("| paper |"))
    assert row.count("|") == 2 * 3 + 2
    assert learning.cell("paper", ALL_FAMILIES).attempts.text() in row


def test_a_reproduction_without_generated_layouts_is_refused(tmp_path):
    assert main(["reproduce", "--table", "3", "--presets", "paper", "--models", "r1-evo",
                 "--seeds", "1", "--budget", "1", "--time-limit", "1", "--no-fidelity",
                 "--scenarios", "curve", "--out", str(tmp_path / "runs"), "--workers", "1",
                 "--quiet"]) == 0
    with pytest.raises(ValueError, match="none of its scenarios is a generated layout"):
        read_layout_learning(tmp_path / "runs")
