"""An episode of a benchmark as a video: a trained FQL subject's episode on one layout of a
benchmark directory (``evofql benchmark --out DIR``), driven again and drawn frame by frame
as :mod:`~evofql.visualisation.attempt_video` draws a training attempt.

A benchmark cell stores no trajectory, only its episodes' rows and paths; everything an
episode depends on is in the plan: the subject's final table, the layout, and the cell's seed
(:func:`~evofql.experiments.benchmark_plan.layout_seed`), from which every episode's start is
drawn (:func:`~evofql.environment.rollout.attempt_seed`). The episodes before the one asked
for are driven first, undrawn, so that the agent's tie-breaking draws are where they were;
the episode drawn must end as its row of ``episodes.csv`` says (outcome and steps), or
:class:`~evofql.evaluation.replay.ReplayMismatch` is raised and no video is kept.
"""

from __future__ import annotations

import itertools
from pathlib import Path

from evofql.environment.rollout import rollout
from evofql.environment.settings import make_env
from evofql.evaluation.episodes import EPISODES_FILE, evaluation_scenario
from evofql.evaluation.replay import ReplayMismatch
from evofql.experiments.benchmark_plan import layout_seed, read_plan
from evofql.experiments.benchmark_run import cell_dir, cell_policy
from evofql.learners.fql.agent import FQLAgent
from evofql.sim.factory import make_backend
from evofql.training import files
from evofql.visualisation.attempt_frame import FrameState, FrameView
from evofql.visualisation.frames import AttemptFrames
from evofql.visualisation.video import VideoWriter


def write_benchmark_video(root: Path, subject_name: str, layout_name: str, episode: int,
                          out: Path, *, fps: float | None = None, every: int = 1,
                          width_px: int | None = None) -> tuple[str, int, int]:
    """Drive ``episode`` (1-based) of subject ``subject_name`` on layout ``layout_name`` of
    the benchmark in ``root`` again and write it to ``out``; its outcome, steps and frames.

    Raises
    ------
    ValueError
        No such subject, layout or episode (one line naming those there are), or a subject
        that is not a trained FQL run (a baseline or a PPO model has no fuzzy rules to draw).
    evofql.evaluation.replay.ReplayMismatch
        The episode driven again does not end as recorded.
    """
    if every < 1:
        raise ValueError(f"--every must be >= 1, got {every}")
    root = Path(root)
    plan = read_plan(root)
    subject = next((s for s in plan.subjects if s.name == subject_name), None)
    if subject is None:
        raise ValueError(f"{root}: no subject {subject_name!r}; its subjects are "
                         f"{', '.join(s.name for s in plan.subjects)}")
    layouts = plan.layouts(root)
    layout = next((lay for lay in layouts if lay.name == layout_name), None)
    if layout is None:
        raise ValueError(f"{root}: no layout {layout_name!r}; e.g. "
                         f"{', '.join(lay.name for lay in layouts[:4])}")
    cell = cell_dir(root, subject, layout)
    rows = files.read_table(cell / EPISODES_FILE, "episodes file", {})
    if not 1 <= episode <= len(rows):
        raise ValueError(f"{cell}: episode {episode} is not there (episodes 1-{len(rows)})")
    seed = layout_seed(plan.seed, layout.name)
    scenario = evaluation_scenario(layout.load(plan.time_limit_s))
    policy, settings = cell_policy(subject, seed)
    if not isinstance(policy, FQLAgent):
        raise ValueError(f"{subject.label}: only a trained FQL run's episode can be drawn "
                         "(its rules and flow); the cell's paths.csv has every subject's path")
    env = make_env(settings, make_backend("mujoco", scenario,
                                          camera_fov_deg=settings.camera_fov_deg),
                   scenario=scenario)
    view = FrameView(scenario, policy.perception.settings, settings.collision_distance_m)
    try:
        if episode > 1:
            rollout(env, policy, num_attempts=episode - 1, seed=seed)
        frame_numbers = itertools.count()
        with VideoWriter(out, fps=fps or 1.0 / settings.drive.control_period_s,
                         width_px=width_px) as video:
            def add(state: FrameState) -> None:
                video.add(view.draw(state))

            frames = AttemptFrames(policy, add, caption=f"{layout.name}, {subject.label}",
                                   due=lambda: next(frame_numbers) % every == 0)
            result = rollout(env, policy, num_attempts=1, first_attempt=episode, seed=seed,
                             callbacks=[frames])[0]
    finally:
        view.close()
        env.close()
    recorded = rows[episode - 1]
    if (result.outcome, result.num_steps) != (recorded["outcome"], int(recorded["num_steps"])):
        Path(out).unlink(missing_ok=True)
        raise ReplayMismatch(f"{cell / EPISODES_FILE}: episode {episode} ended "
                             f"{recorded['outcome']} after {recorded['num_steps']} steps; "
                             f"driven again, {result.outcome} after {result.num_steps}")
    return result.outcome, result.num_steps, video.num_frames
