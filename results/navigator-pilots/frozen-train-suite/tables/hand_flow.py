"""Development (not evidence): hand-written tables over the first round's 48 rules (flow x bearing x mode)."""
import json
import shutil
import sys
from pathlib import Path

src = Path(sys.argv[1])  # the first round's full, seed 1 (results/navigator-ablation/...)
root = Path(sys.argv[2])  # where the tables go
A1, A2, A3, A4 = range(4)

def seek(flow, bearing):
    left, centre, right = (c == "D" for c in flow)
    if centre:
        if left and right:
            return A4
        if left:
            return A3
        if right:
            return A2
        return A2 if bearing == "L" else A3
    if bearing == "L":
        return A1 if left else A2
    if bearing == "R":
        return A1 if right else A3
    return A1

def follow_right(flow, bearing):
    left, centre, right = (c == "D" for c in flow)
    if centre:
        return A4 if left else A2
    return A1 if right else A3

variants = {"hand-seek": lambda f, b, m: seek(f, b),
            "hand-follow": lambda f, b, m: seek(f, b) if m == "S" else follow_right(f, b)}
for name, policy in variants.items():
    out = root / name
    if out.exists():
        shutil.rmtree(out)
    shutil.copytree(src, out)
    table = json.loads((out / "qtable.json").read_text())
    q = []
    for rule in table["rules"]:
        flow, bearing, mode = rule.split("/")
        row = [0.0] * 4
        row[policy(flow, bearing, mode)] = 1.0
        q.append(row)
    table["q"] = q
    (out / "qtable.json").write_text(json.dumps(table, indent=1))
    print(name, out)
