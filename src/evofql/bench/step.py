"""``evofql bench step``: the full control step of training, part by part, on the real loop.

The steps are those of :func:`evofql.environment.rollout.rollout` driving a learning
:class:`~evofql.learners.fql.agent.FQLAgent`, exactly as ``evofql train`` runs them: the environment
step (physics of one 0.1 s control period, the camera render, sonars, contacts and the R1
reward), the perception (gray, optical flow, densities, rule strengths) and the FQL
controller (act, then the TD update). The parts are timed by thin wrappers around the env
and the agent's perception; "total" is the wall time from one step to the next, the loop's
own overhead included.

Beside them, a bare 256² render is timed in the same run, of the same scenes: every
``--pair-every`` steps (default 50) the clock stops, the robot is put back into the states
those steps reached, one after the other, and only the camera render is timed (what a frame
costs depends on what the camera sees, so the renders are of the steps' own states); then
the simulation is restored to where it was (its integration state, and ``mj_forward``), so
the rollout goes on exactly as without the pauses. The total is printed
as a ratio of it: the cost of everything that is not drawing the frame, in units that do not
depend on how fast the machine is (an earlier target, ≤ 1.6×, is out of reach without
changing the method's numbers: it would leave the perception a tenth of a render; the ratio
is tracked, not chased). Each block of steps gives its own ratio (median total over median
bare render of that block), measured within seconds of each other; the median of the
blocks' ratios is the one to report. Rendering all the states after the rollout instead
(``--pair-every`` at least ``--steps``) pairs the two over the whole run, and the load of a
shared machine drifts in between, which widens the spread of the ratio. The absolute target
(docs/design.md, "What the benchmarks must show"): ≤ 5 ms median on one core, i.e. ≥ 20×
faster than real time at the 0.1 s period.

Every part is timed twice: wall time (what a run waits for) and CPU time of the process
(``time.process_time``; what it costs, whoever else runs on the machine). On a loaded
machine the wall times of each part grow by the time slices other processes take, and the
medians of the parts no longer add up to that of the total; the CPU times stay close to
those of an idle machine, so the CPU ratio is the one to compare between runs there.

The figures, generated from ``--json``'s file, are in ``docs/speed.md``. The physics step is
not a way to a cheaper step: at 0.01 s instead of 0.005 s it costs about half, but a fixed
sequence of 200 actions on the curve then drifts millimetres and degrees from the current
trajectory within 10 steps and centimetres within 50.
"""

from __future__ import annotations

import json
import time
from pathlib import Path

import gymnasium as gym
import numpy as np

from evofql.bench.timing import print_parts, summary_ms
from evofql.environment.navigation_env import NavigationEnv
from evofql.environment.rewards import R1Reward, R1Settings
from evofql.environment.rollout import Callback, Step, rollout
from evofql.learners.fql.agent import FQLAgent
from evofql.perception.pipeline import PerceptionSettings
from evofql.sim.mujoco_backend import MujocoBackend, mujoco
from evofql.training.files import write_atomic
from evofql.world import robot


def register(subparsers) -> None:
    parser = subparsers.add_parser("step", help="time the full training control step")
    parser.add_argument("--scenario", default="curve", help="scenario name or file")
    parser.add_argument("--steps", type=int, default=400, help="control steps (>= 200)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--downsample", type=int, default=PerceptionSettings().downsample,
                        help="the perception's flow grid factor (default: the pipeline's)")
    parser.add_argument("--pair-every", type=int, default=PAIR_EVERY, metavar="STEPS",
                        help=f"time the bare renders of every STEPS steps right after them "
                             f"(default {PAIR_EVERY}; >= --steps: all after the rollout)")
    parser.add_argument("--json", type=Path, default=None, metavar="PATH",
                        help="also write the figures as JSON to PATH (e.g. results/speed/"
                             "step.json, which docs/speed.md is generated from)")
    parser.set_defaults(run=run)


CLOCKS = ("wall", "cpu")
"""The two clocks of every part: ``time.perf_counter`` and ``time.process_time``."""

PAIR_EVERY = 50
"""Steps between two pauses for bare renders: a block of steps and its renders are timed
within seconds of each other."""


def _now() -> np.ndarray:
    return np.array((time.perf_counter(), time.process_time()))


class _TimedEnv(gym.Wrapper):
    """Records the (wall, CPU) seconds of every ``step``."""

    def __init__(self, env: gym.Env):
        super().__init__(env)
        self.seconds: list[np.ndarray] = []

    def step(self, action):
        t0 = _now()
        outcome = self.env.step(action)
        self.seconds.append(_now() - t0)
        return outcome


class _TimedCall:
    """Wraps a callable (the agent's perception) and records the (wall, CPU) seconds of
    every call."""

    def __init__(self, function):
        self.function = function
        self.seconds: list[np.ndarray] = []

    def __getattr__(self, name):
        return getattr(self.function, name)

    def __call__(self, *args, **kwargs):
        t0 = _now()
        outcome = self.function(*args, **kwargs)
        self.seconds.append(_now() - t0)
        return outcome


class StepClock(Callback):
    """Per step: the (wall, CPU) time since the last step, and the env step's and the
    perception's share of it; every ``pair_every`` steps, and after the last, the bare
    renders of the states those steps reached (:func:`bare_render_seconds`), off the clock;
    stops the rollout after ``steps`` steps."""

    def __init__(self, steps: int, env: _TimedEnv, perception: _TimedCall, pair_every: int):
        self.steps, self.env, self.perception = steps, env, perception
        self.pair_every = pair_every
        self.parts: dict[str, list[np.ndarray]] = {"env step": [], "perception": [],
                                                   "total": [], "bare render": []}
        self.states: list[np.ndarray] = []
        """The MuJoCo positions (qpos) each step reached, for the bare renders."""
        self._last = _now()

    def on_attempt_start(self, attempt, observation, info) -> None:
        self._last = _now()

    def on_step(self, step: Step) -> bool:
        now = _now()
        self.parts["total"].append(now - self._last)
        self.parts["env step"].append(self.env.seconds[-1])
        self.parts["perception"].append(self.perception.seconds[-1])
        self.states.append(self.env.unwrapped.backend.data.qpos.copy())
        done = len(self.states) >= self.steps
        if done or len(self.states) % self.pair_every == 0:
            unrendered = self.states[len(self.parts["bare render"]):]
            self.parts["bare render"].extend(
                bare_render_seconds(self.env.unwrapped.backend, unrendered))
        self._last = _now()  # the copy and the renders are not the loop's
        return not done


def bare_render_seconds(backend: MujocoBackend, states: list[np.ndarray]) -> np.ndarray:
    """(wall, CPU) seconds, shape (len(states), 2), of a camera render of each of ``states``
    (MuJoCo qpos), back to back, with nothing else timed; the simulation is then put back
    into the state it was in, bit for bit."""
    model, data = backend.model, backend.data
    spec = mujoco.mjtState.mjSTATE_INTEGRATION
    current = np.empty(mujoco.mj_stateSize(model, spec))
    mujoco.mj_getState(model, data, current, spec)
    seconds = np.empty((len(states), 2))
    for k, qpos in enumerate(states):
        data.qpos[:] = qpos
        mujoco.mj_forward(model, data)
        t0 = _now()
        backend.camera_frame()
        seconds[k] = _now() - t0
    mujoco.mj_setState(model, data, current, spec)
    mujoco.mj_forward(model, data)
    return seconds


def block_ratios(total: np.ndarray, render: np.ndarray, block: int) -> np.ndarray:
    """Per block of ``block`` steps (the last may be shorter): the median total over the
    median bare render of that block's steps."""
    starts = range(0, len(total), block)
    return np.array([np.median(total[k:k + block]) / np.median(render[k:k + block])
                     for k in starts])


def timed_rollout(scenario: str, steps: int, seed: int,
                  perception: PerceptionSettings | None = None,
                  pair_every: int = PAIR_EVERY) -> StepClock:
    """``steps`` learning steps (attempts restart) of FQL on ``scenario``, clocked by a
    :class:`StepClock`; the agent perceives with ``perception`` (default: the pipeline's
    defaults)."""
    inner = NavigationEnv(scenario, reward=R1Reward(R1Settings.tuned()))
    env = _TimedEnv(inner)
    agent = FQLAgent(perception=perception, rng=np.random.default_rng(seed))
    agent.reset(*inner.reset(seed=seed))  # compiles the flow kernels before timing
    agent.perception.flow = _TimedCall(agent.perception.flow)
    clock = StepClock(steps, env, agent.perception.flow, pair_every)
    rollout(env, agent, num_attempts=10**6, seed=seed, callbacks=[clock])
    env.close()
    return clock


def measure(scenario: str, steps: int, seed: int,
            perception: PerceptionSettings | None = None,
            pair_every: int = PAIR_EVERY) -> dict[str, dict[str, np.ndarray]]:
    """Seconds per step of each part over ``steps`` learning steps, and of a bare render of
    each step's state, by clock: ``{"wall": {part: seconds}, "cpu": {part: seconds}}``
    (see :func:`timed_rollout`)."""
    clock = timed_rollout(scenario, steps, seed, perception, pair_every)
    parts = {name: np.asarray(seconds) for name, seconds in clock.parts.items()}
    parts["fql + loop"] = parts["total"] - parts["env step"] - parts["perception"]
    order = ("env step", "perception", "fql + loop", "total", "bare render")
    return {name: {part: parts[part][:, k] for part in order} for k, name in enumerate(CLOCKS)}


def run(args) -> int:
    from rich.console import Console

    if args.steps < 200:
        raise ValueError(f"--steps must be at least 200, got {args.steps}")
    if args.pair_every < 1:
        raise ValueError(f"--pair-every must be at least 1, got {args.pair_every}")
    perception = PerceptionSettings(downsample=args.downsample)
    by_clock = measure(args.scenario, args.steps, args.seed, perception, args.pair_every)
    period = robot.DriveSettings().control_period_s
    console = Console()
    document = {"scenario": args.scenario, "steps": args.steps, "downsample": args.downsample,
                "pair_every": args.pair_every, "clocks": {}}
    for name, parts in by_clock.items():
        print_parts(f"training control step (evofql.environment.rollout), {args.scenario}, "
                    f"{args.steps} steps, flow grid 1/{args.downsample}, {name} time", parts,
                    console)
    for name, parts in by_clock.items():
        total = float(np.median(parts["total"]))
        render = float(np.median(parts["bare render"]))
        ratios = block_ratios(parts["total"], parts["bare render"], args.pair_every)
        document["clocks"][name] = {
            "parts_ms": {part: dict(zip(("median", "p10", "p90"), summary_ms(seconds),
                                        strict=True)) for part, seconds in parts.items()},
            "ratio_to_render": total / render, "block_ratio_median": float(np.median(ratios)),
            "block_ratio_min": float(ratios.min()), "block_ratio_max": float(ratios.max()),
            "blocks": len(ratios)}
        verdict = "meets" if total <= 5e-3 else "misses"
        console.print(f"{name}: median {total * 1e3:.2f} ms: {verdict} the 5 ms target; "
                      f"{period / total:.0f}x faster than real time at the {period} s period; "
                      f"{total / render:.2f}x one bare 256² render ({render * 1e3:.2f} ms); "
                      f"paired by blocks of {args.pair_every} steps: median "
                      f"{np.median(ratios):.2f}x ({ratios.min():.2f}–{ratios.max():.2f}x, "
                      f"{len(ratios)} block{'s' * (len(ratios) != 1)})")
    if args.json is not None:
        write_atomic(args.json, json.dumps(document, indent=1) + "\n")
    return 0
