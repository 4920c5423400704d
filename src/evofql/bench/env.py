"""``evofql bench env``: one control step of the embedded simulator, part by part.

Times the physics of one 0.1 s control period (20 MuJoCo substeps), the camera render, and
the sonar and contact readout, over the same steps of a scripted drive through a scenario,
and reports each part's median and 10–90 % spread, and the real-time factor of the whole
simulator step at the control period (docs/design.md, "What the benchmarks must show": the
simulator part of a step should stay ≤ 3.5 ms median on one core).
"""

from __future__ import annotations

import time

import numpy as np

from evofql.bench.timing import print_parts
from evofql.sim.backend import apply_action
from evofql.sim.mujoco_backend import MujocoBackend
from evofql.world.robot import DriveSettings
from evofql.world.scenario import load_scenario


def register(subparsers) -> None:
    parser = subparsers.add_parser("env", help="time one simulator control step")
    parser.add_argument("--scenario", default="curve", help="scenario name or file")
    parser.add_argument("--steps", type=int, default=300, help="control steps (>= 200)")
    parser.set_defaults(run=run)


def measure(scenario_name: str, steps: int) -> dict[str, np.ndarray]:
    """Seconds per step of each part, for ``steps`` steps of a weaving drive."""

    backend = MujocoBackend(load_scenario(scenario_name))
    drive = DriveSettings()
    backend.camera_frame()  # create the GL context outside the timing
    parts = {name: np.empty(steps) for name in ("physics", "render", "sensors")}
    # Weave gently so the robot stays off the walls: forward, left, forward, right.
    pattern = (0, 1, 0, 2)
    for step in range(steps):
        if step % 150 == 0:
            backend.reset()
        t0 = time.perf_counter()
        apply_action(backend, pattern[step % len(pattern)], drive)
        t1 = time.perf_counter()
        backend.camera_frame()
        t2 = time.perf_counter()
        backend.sonar_ranges()
        backend.body_contact()
        backend.pose()
        t3 = time.perf_counter()
        parts["physics"][step], parts["render"][step], parts["sensors"][step] = (
            t1 - t0, t2 - t1, t3 - t2)
    backend.close()
    parts["total"] = parts["physics"] + parts["render"] + parts["sensors"]
    return parts


def run(args) -> int:
    from rich.console import Console

    if args.steps < 200:
        raise ValueError(f"--steps must be at least 200, got {args.steps}")
    parts = measure(args.scenario, args.steps)
    period = DriveSettings().control_period_s
    console = Console()
    print_parts(f"simulator control step, {args.scenario}, {args.steps} steps", parts,
                console)
    total = float(np.median(parts["total"]))
    console.print(f"real-time factor at the {period} s control period: {period / total:.0f}x")
    return 0
