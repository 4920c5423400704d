"""``evofql bench step``: the full control step of training, part by part, on the real loop.

The steps are those of :func:`evofql.rollout.rollout` driving a learning
:class:`~evofql.agents.FQLAgent`, exactly as ``evofql train`` runs them: the environment
step (physics of one 0.1 s control period, the camera render, sonars, contacts and the R1
reward), the perception (gray, optical flow, densities, rule strengths) and the FQL
controller (act, then the TD update). The parts are timed by thin wrappers around the env
and the agent's perception; "total" is the wall time from one step to the next, the loop's
own overhead included.

Beside them, a bare 256² render of the same scene is timed in the same run, and the total is
printed as a ratio of it: the cost of everything that is not drawing the frame, in units
that do not depend on how fast the machine is (issue target: ≤ 1.6×). DESIGN.md's absolute
target: ≤ 5 ms median on one core, i.e. ≥ 20× faster than real time at the 0.1 s period.
"""

from __future__ import annotations

import time

import gymnasium as gym
import numpy as np

from evofql import robot
from evofql.agents import FQLAgent
from evofql.bench.timing import print_parts
from evofql.env import NavigationEnv
from evofql.rewards import R1Reward, R1Settings
from evofql.rollout import Callback, Step, rollout


def register(subparsers) -> None:
    parser = subparsers.add_parser("step", help="time the full training control step")
    parser.add_argument("--scenario", default="curve", help="scenario name or file")
    parser.add_argument("--steps", type=int, default=400, help="control steps (>= 200)")
    parser.add_argument("--seed", type=int, default=0)
    parser.set_defaults(run=run)


class _TimedEnv(gym.Wrapper):
    """Records the seconds of every ``step``."""

    def __init__(self, env: gym.Env):
        super().__init__(env)
        self.seconds: list[float] = []

    def step(self, action):
        t0 = time.perf_counter()
        outcome = self.env.step(action)
        self.seconds.append(time.perf_counter() - t0)
        return outcome


class _TimedCall:
    """Wraps a callable (the agent's perception) and records the seconds of every call."""

    def __init__(self, function):
        self.function = function
        self.seconds: list[float] = []

    def __getattr__(self, name):
        return getattr(self.function, name)

    def __call__(self, *args, **kwargs):
        t0 = time.perf_counter()
        outcome = self.function(*args, **kwargs)
        self.seconds.append(time.perf_counter() - t0)
        return outcome


class _StepClock(Callback):
    """Per step: the wall time since the last step, and the env step's and the perception's
    share of it; stops the rollout after ``steps`` steps."""

    def __init__(self, steps: int, env: _TimedEnv, perception: _TimedCall):
        self.steps, self.env, self.perception = steps, env, perception
        self.parts: dict[str, list[float]] = {"env step": [], "perception": [], "total": []}
        self._last = 0.0

    def on_attempt_start(self, attempt, observation, info) -> None:
        self._last = time.perf_counter()

    def on_step(self, step: Step) -> bool:
        now = time.perf_counter()
        self.parts["total"].append(now - self._last)
        self.parts["env step"].append(self.env.seconds[-1])
        self.parts["perception"].append(self.perception.seconds[-1])
        self._last = now
        return len(self.parts["total"]) < self.steps


def bare_render_seconds(env: NavigationEnv, repeats: int) -> np.ndarray:
    """Seconds of ``repeats`` camera renders of the env's current scene and nothing else."""
    seconds = np.empty(repeats)
    for k in range(repeats):
        t0 = time.perf_counter()
        env.backend.camera_frame()
        seconds[k] = time.perf_counter() - t0
    return seconds


def measure(scenario: str, steps: int, seed: int) -> dict[str, np.ndarray]:
    """Seconds per step of each part over ``steps`` learning steps (attempts restart), and
    of a bare render."""
    inner = NavigationEnv(scenario, reward=R1Reward(R1Settings.tuned()))
    env = _TimedEnv(inner)
    agent = FQLAgent(rng=np.random.default_rng(seed))
    agent.reset(*inner.reset(seed=seed))  # compiles the flow kernels before timing
    agent.perception.flow = _TimedCall(agent.perception.flow)
    clock = _StepClock(steps, env, agent.perception.flow)
    rollout(env, agent, num_attempts=10**6, seed=seed, callbacks=[clock])
    render = bare_render_seconds(inner, steps)
    env.close()
    parts = {name: np.asarray(seconds) for name, seconds in clock.parts.items()}
    parts["fql + loop"] = parts["total"] - parts["env step"] - parts["perception"]
    return {name: parts[name] for name in ("env step", "perception", "fql + loop", "total")
            } | {"bare render": render}


def run(args) -> int:
    from rich.console import Console

    if args.steps < 200:
        raise ValueError(f"--steps must be at least 200, got {args.steps}")
    parts = measure(args.scenario, args.steps, args.seed)
    period = robot.DriveSettings().control_period_s
    console = Console()
    print_parts(f"training control step (evofql.rollout), {args.scenario}, {args.steps} steps",
                parts, console)
    total = float(np.median(parts["total"]))
    render = float(np.median(parts["bare render"]))
    verdict = "meets" if total <= 5e-3 else "misses"
    console.print(f"median {total * 1e3:.2f} ms: {verdict} the 5 ms target; "
                  f"{period / total:.0f}x faster than real time at the {period} s period; "
                  f"{total / render:.2f}x one bare 256² render ({render * 1e3:.2f} ms)")
    return 0
