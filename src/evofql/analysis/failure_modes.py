"""The failure modes of Fig. 9 (Section V), found in the attempts of the runs.

The paper describes two ways the robot fails, without a rule for telling them apart; ours,
applied to each collision's trajectory file, with d_l the run's own collision distance
(``collision_distance_m`` in its ``config.json``):

- (a) *overshoot into a wall*: a new object makes a side region dense, the robot turns away
  too far and ends facing a wall whose flow is thin, and hits it face-on. Heuristic: the
  collision was seen by the central sonars (last d_min ≤ d_l); in
  the :data:`WINDOW_STEPS` steps before it the heading turned by at least
  :data:`MIN_TURN_DEG`; at the start of that window a side region was the densest; at the
  collision the centre region was "thin" (density ≤ :data:`THIN_DENSITY`).
- (b) *side scrape*: the 60° camera misses a wall near the side of the robot, which drives
  along it until its body touches. Heuristic: a collision that the central sonars did not
  see (last d_min > d_l), i.e. ended by body contact.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from evofql.learners.fql.config import read_train_config
from evofql.training.run_dir import RunDir

WINDOW_STEPS = 30
"""Steps (3 s at the 0.1 s control period) before the collision that are looked at."""
MIN_TURN_DEG = 45.0
"""Net heading change within the window that counts as an overshooting turn."""
THIN_DENSITY = 0.55
"""Centre density at or below which the centre is fully "thin" (Fig. 3's breakpoint)."""
OVERSHOOT, SIDE_SCRAPE = "overshoot into a wall (Fig. 9a)", "side scrape (Fig. 9b)"


@dataclass(frozen=True)
class FailureExample:
    """One collision attempt classified as one of Fig. 9's failure modes."""

    kind: str
    scenario: str
    run_dir: Path
    attempt: int
    xy: np.ndarray
    """(steps, 2) positions of the attempt."""
    detail: str


def classify_collision(steps: list[dict[str, str]], collision_distance_m: float
                       ) -> tuple[str, str] | None:
    """(kind, detail) of a collision's trajectory rows, or None if neither mode fits.

    ``collision_distance_m`` is d_l of the run (Table II)."""
    if not steps:
        return None
    last_d_min = float(steps[-1]["d_min_central_m"])
    if last_d_min > collision_distance_m:
        seen = "nothing" if last_d_min >= 999 else f"{last_d_min:.2f} m"
        return SIDE_SCRAPE, f"body contact; the central sonars saw {seen}"
    window = steps[-WINDOW_STEPS:]
    yaw = np.unwrap([float(s["yaw"]) for s in window])
    turn = float(np.degrees(abs(yaw[-1] - yaw[0])))
    first = [float(d) for d in window[0]["densities"].split()]
    last = [float(d) for d in window[-1]["densities"].split()]
    centre = len(first) // 2
    side_densest = int(np.argmax(first)) != centre
    if turn >= MIN_TURN_DEG and side_densest and last[centre] <= THIN_DENSITY:
        return OVERSHOOT, (f"turned {turn:.0f}° in the last {len(window) / 10:.1f} s, "
                           f"hit face-on with the centre thin ({last[centre]:.2f})")
    return None


def find_failure_examples(runs: Iterable[tuple[str, Path]], *, per_kind: int = 3
                          ) -> list[FailureExample]:
    """Up to ``per_kind`` examples of each mode and scenario in ``runs`` (scenario, run dir)."""

    found: list[FailureExample] = []
    for scenario, run_dir in runs:
        run = RunDir(run_dir)
        config = read_train_config(run)
        if config is None:
            continue
        d_l = config.collision_distance_m
        for row in run.read_attempts():
            if row["outcome"] != "collision":
                continue
            counts = {k: sum(e.kind == k and e.scenario == scenario for e in found)
                      for k in (OVERSHOOT, SIDE_SCRAPE)}
            if min(counts.values()) >= per_kind:
                break
            number = int(row["attempt"])
            steps = run.read_trajectory(number)
            kind_detail = classify_collision(steps, d_l)
            if kind_detail is None or counts[kind_detail[0]] >= per_kind:
                continue
            xy = np.array([[float(s["x"]), float(s["y"])] for s in steps])
            found.append(FailureExample(kind_detail[0], scenario, Path(run_dir), number, xy,
                                        kind_detail[1]))
    return found
