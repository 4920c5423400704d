"""``evofql bench step``: the full control step of training, part by part.

One step of Fig. 2 as :class:`evofql.training.run.TrainingRun` does it: the environment
step (physics of one 0.1 s control period, the camera render, sonars, contacts and the R1
reward), the perception (gray, Horn–Schunck flow, densities, rule strengths) and the FQL
controller (act, then the TD update). DESIGN.md's target: ≤ 5 ms median on one core, i.e.
≥ 20× faster than real time at the 0.1 s control period.
"""

from __future__ import annotations

import time

import numpy as np

from evofql import robot
from evofql.bench.timing import print_parts
from evofql.control.fql import FQLController, FQLSettings
from evofql.env import NavigationEnv
from evofql.perception.pipeline import FlowPerception
from evofql.rewards import R1Reward, R1Settings


def register(subparsers) -> None:
    parser = subparsers.add_parser("step", help="time the full training control step")
    parser.add_argument("--scenario", default="curve", help="scenario name or file")
    parser.add_argument("--steps", type=int, default=400, help="control steps (>= 200)")
    parser.add_argument("--seed", type=int, default=0)
    parser.set_defaults(run=run)


def measure(scenario: str, steps: int, seed: int) -> dict[str, np.ndarray]:
    """Seconds per step of each part over ``steps`` learning steps (attempts restart)."""
    env = NavigationEnv(scenario, reward=R1Reward(R1Settings.tuned()))
    perception = FlowPerception()
    controller = FQLController(perception.num_rules, robot.NUM_ACTIONS,
                               settings=FQLSettings(), rng=np.random.default_rng(seed))
    parts = {name: np.empty(steps) for name in ("env step", "perception", "fql")}
    observation, _ = env.reset(seed=seed)
    phi = perception(observation["image"]).strengths  # also compiles the flow kernels
    for step in range(steps):
        t0 = time.perf_counter()
        action = controller.act(phi)
        t1 = time.perf_counter()
        observation, reward, terminated, truncated, _ = env.step(action)
        t2 = time.perf_counter()
        phi = perception(observation["image"]).strengths
        t3 = time.perf_counter()
        controller.learn(reward, phi, terminal=terminated)
        t4 = time.perf_counter()
        parts["env step"][step], parts["perception"][step] = t2 - t1, t3 - t2
        parts["fql"][step] = (t1 - t0) + (t4 - t3)
        if terminated or truncated:
            controller.end_attempt()
            observation, _ = env.reset(seed=seed)
            perception.reset()
            phi = perception(observation["image"]).strengths
    env.close()
    parts["total"] = sum(parts.values())
    return parts


def run(args) -> int:
    from rich.console import Console

    if args.steps < 200:
        raise ValueError(f"--steps must be at least 200, got {args.steps}")
    parts = measure(args.scenario, args.steps, args.seed)
    period = robot.DriveSettings().control_period_s
    console = Console()
    print_parts(f"training control step, {args.scenario}, {args.steps} steps", parts,
                console)
    total = float(np.median(parts["total"]))
    verdict = "meets" if total <= 5e-3 else "misses"
    console.print(f"median {total * 1e3:.2f} ms: {verdict} the 5 ms target; "
                  f"{period / total:.0f}x faster than real time at the {period} s period")
    return 0
