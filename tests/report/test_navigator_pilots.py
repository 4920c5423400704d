"""The figures docs/navigator.md and the safety routine's docstring quote from the navigator's
pilot runs are those of the committed data (results/navigator-pilots)."""

import csv
from pathlib import Path

import evofql.learners.fql.safety as safety

ROOT = Path(__file__).resolve().parents[2]
PILOTS = ROOT / "results" / "navigator-pilots"
BEARING, PLAIN = "bearing-3+relative-score", "relative-score"
RING = ("bearing-3+safety-ring+relative-score", "bearing-3+stall-mode+safety-ring+relative-score")


def _rows(name: str, file: str = "attempts.csv") -> list[dict[str, str]]:
    with open(PILOTS / name / file, newline="") as handle:
        return list(csv.DictReader(handle))


def _text(text: str) -> str:
    return " ".join(text.split())


def test_the_quoted_figures_are_the_pilots():
    last = _rows(BEARING, "last-steps.csv")
    collisions = [r for r in last if r["outcome"] == "collision"]
    unseen = [r for r in collisions if float(r["d_min_central_m"]) > 0.3]
    quoted = (f"{round(100 * len(collisions) / len(last))} % of {len(last)} attempts ended in "
              f"a collision, {len(unseen)} of them with every central sonar")
    doc = _text((ROOT / "docs" / "navigator.md").read_text())
    assert quoted in doc and quoted in _text(safety.__doc__)
    assert f"(stopped at {len(_rows(BEARING))} and {len(_rows(PLAIN))})" in doc
    ring = [_rows(name) for name in RING]
    assert (f"`safety-ring` ({len(ring[0])} attempts) and with `stall-mode` too "
            f"({len(ring[1])})") in doc
    collided = [sum(r["outcome"] == "collision" for r in rows) for rows in ring]
    assert f"{collided[0]} and {collided[1]} collisions" in doc
