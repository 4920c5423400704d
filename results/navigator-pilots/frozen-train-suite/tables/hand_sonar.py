"""Development (not evidence): hand-written tables over flow x sonar x bearing x mode (384 rules)."""
import json
import shutil
import sys
from pathlib import Path

from evofql.perception.fuzzy import rule_labels

src = Path(sys.argv[1])  # the first round's full, seed 1 (results/navigator-ablation/...)
root = Path(sys.argv[2])  # where the tables go
A1, A2, A3, A4 = range(4)

def seek(sonar, bearing):
    left, ahead, right = (c == "N" for c in sonar)
    if ahead:
        if left and right:
            return A4
        if left:
            return A3
        if right:
            return A2
        return A3 if bearing == "R" else A2
    if bearing == "L":
        return A1 if left else A2
    if bearing == "R":
        return A1 if right else A3
    return A1

def follow_right(sonar):
    left, ahead, right = (c == "N" for c in sonar)
    if ahead:
        return A4 if left else A2
    return A1 if right else A3

variants = {"hand-sonar-seek": lambda s, b, m: seek(s, b),
            "hand-sonar-follow": lambda s, b, m: seek(s, b) if m == "S" else follow_right(s)}
for name, policy in variants.items():
    out = root / name
    if out.exists():
        shutil.rmtree(out)
    shutil.copytree(src, out, ignore=shutil.ignore_patterns("trajectories", "starts", "checkpoint.json"))
    config = json.loads((out / "config.json").read_text())
    config["perception"].update(sonar_sets=3, sonar_near_m=0.3, sonar_far_m=0.8)
    (out / "config.json").write_text(json.dumps(config, indent=1))
    table = json.loads((out / "qtable.json").read_text())
    table["rules"] = rule_labels(3, 3, stall=True, sonar=True)
    q = []
    for rule in table["rules"]:
        flow, sonar, bearing, mode = rule.split("/")
        row = [0.0] * 4
        row[policy(sonar, bearing, mode)] = 1.0
        q.append(row)
    table["q"] = q
    (out / "qtable.json").write_text(json.dumps(table, indent=1))
    print(name, out)
