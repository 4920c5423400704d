"""Development (not evidence): the hand-written tables of the frozen look, one action a rule.

    python hand_tables.py RUN_DIR OUT_DIR

RUN_DIR is the first round's ``full`` seed 1 (results/navigator-ablation/runs/layouts/full/
seed-01); each table is a copy of it with its ``qtable.json`` replaced (and, for the sonar
ones, ``perception.sonar_sets`` 3 added to its ``config.json``):

- ``hand-seek``, ``hand-follow``: the first round's 48 rules (flow x bearing x mode), obstacles
  seen as dense flow regions;
- ``hand-sonar-seek``, ``hand-sonar-follow``: 384 rules (flow x sonar x bearing x mode),
  obstacles seen as near sonar groups, the flow's pattern ignored.

Seek turns toward the target's bearing unless that side is blocked, drives on when the
target is ahead and the way is clear, and turns away from what blocks the way ahead; follow
seeks in seek mode and follows a wall on its right in follow mode.
"""

import json
import shutil
import sys
from pathlib import Path

from evofql.perception.fuzzy import rule_labels

A1, A2, A3, A4 = range(4)


def seek(blocked: str, bearing: str, turn_when_ahead: int) -> int:
    """``blocked``: three flags, left / ahead / right (``"D"`` dense or ``"N"`` near)."""
    left, ahead, right = (c in "DN" for c in blocked)
    if ahead:
        if left and right:
            return A4
        if left:
            return A3
        if right:
            return A2
        return {"L": A2, "R": A3}.get(bearing, turn_when_ahead)
    if bearing == "L":
        return A1 if left else A2
    if bearing == "R":
        return A1 if right else A3
    return A1


def follow_right(blocked: str) -> int:
    left, ahead, right = (c in "DN" for c in blocked)
    if ahead:
        return A4 if left else A2
    return A1 if right else A3


def write_table(source: Path, out: Path, sonar: bool, follow: bool) -> None:
    if out.exists():
        shutil.rmtree(out)
    shutil.copytree(source, out, ignore=shutil.ignore_patterns(
        "trajectories", "starts", "checkpoint.json"))
    table = json.loads((out / "qtable.json").read_text())
    if sonar:
        config = json.loads((out / "config.json").read_text())
        config["perception"].update(sonar_sets=3, sonar_near_m=0.3, sonar_far_m=0.8)
        (out / "config.json").write_text(json.dumps(config, indent=1))
        table["rules"] = rule_labels(3, 3, stall=True, sonar=True)
    q = []
    for rule in table["rules"]:
        parts = rule.split("/")
        blocked, bearing, mode = parts[-3], parts[-2], parts[-1]
        action = (follow_right(blocked) if follow and mode == "F"
                  else seek(blocked, bearing, A2 if sonar else A3))
        q.append([1.0 if a == action else 0.0 for a in range(4)])
    table["q"] = q
    (out / "qtable.json").write_text(json.dumps(table, indent=1))


if __name__ == "__main__":
    source, root = Path(sys.argv[1]), Path(sys.argv[2])
    for sonar in (False, True):
        for follow in (False, True):
            name = "hand-" + ("sonar-" if sonar else "") + ("follow" if follow else "seek")
            write_table(source, root / name, sonar, follow)
            print(name, root / name)
