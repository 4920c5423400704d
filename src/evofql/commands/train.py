"""``evofql train``: one training run of the evolutionary FQL controller.

Example::

    evofql train --scenario curve --reward r1 --evo --seed 0 --attempts 50 --out runs/curve

Ctrl-C or a kill leaves the checkpoint of the last finished attempt; the same command with
``--resume`` continues the run and ends with the same results as one that never stopped. A
write that fails (a full disk) stops the run with one line; the checkpoint before it is
intact, and ``--resume`` continues from it.
"""

from __future__ import annotations

import dataclasses
import sys
from pathlib import Path

from evofql.sim.factory import add_backend_arguments

PRESETS = ("paper", "tuned", "evofql")
"""The presets of :data:`evofql.training.config.PRESETS`, here without importing the training
code (it loads the perception), so that the command line starts fast."""


def register(subparsers) -> None:
    parser = subparsers.add_parser("train", help="train the FQL controller in a scenario")
    add_train_arguments(parser)
    parser.add_argument("--out", type=Path, required=True, help="run directory")
    parser.add_argument("--resume", action="store_true",
                        help="continue the run in --out from its checkpoint")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    parser.add_argument("--live", type=Path, default=None, metavar="DIR",
                        help="keep DIR/live.png a picture of the current attempt")
    parser.add_argument("--live-every", type=float, default=5.0, metavar="SECONDS",
                        help="refresh --live's picture at most this often (default: 5)")
    learner = parser.add_argument_group("the learner (PPO needs: pip install 'evofql[rl]')")
    learner.add_argument("--learner", choices=("fql", "ppo"), default="fql",
                         help="the paper's evolutionary FQL (default) or Stable-Baselines3 "
                              "PPO, with the same attempts, reward and files")
    learner.add_argument("--ppo-observation", choices=("features", "image"),
                         default="features",
                         help="PPO's input: flow densities + central sonars (MLP, default) "
                              "or the gray camera frame at 64² (CNN)")
    learner.add_argument("--ppo-reward-scale", type=float, default=1.0, metavar="FACTOR",
                         help="PPO learns from reward x FACTOR (default 1; 1e5 = units of α)")
    add_backend_arguments(parser)
    parser.set_defaults(run=run)


def add_train_arguments(parser) -> None:
    """The flags that make a :class:`~evofql.training.config.TrainConfig`."""
    parser.add_argument("--scenario", default="curve",
                        help="curve, s-curve, maze, or a scenario file (default: curve)")
    parser.add_argument("--reward", choices=("r0", "r1"), default="r1",
                        help="R1 of Table II (default) or the fixed R0 of [31]")
    parser.add_argument("--preset", choices=PRESETS, default="tuned",
                        help="'paper': Table II as written; 'tuned' (default): d_max capped "
                             "at 1 m and the progress term x500 (DESIGN.md); 'evofql': our "
                             "navigator (docs/navigator.md)")
    evo = parser.add_mutually_exclusive_group()
    evo.add_argument("--evo", dest="evo", action="store_true", default=True,
                     help="with the evolutionary correction of eq. (7) (default)")
    evo.add_argument("--no-evo", dest="evo", action="store_false",
                     help="without the evolutionary correction")
    parser.add_argument("--seed", type=int, default=0, help="root seed (default: 0)")
    parser.add_argument("--attempts", type=int, default=50,
                        help="attempts (episodes) in the run (default: 50)")
    parser.add_argument("--time-limit", type=float, default=None, metavar="SECONDS",
                        help="simulated seconds per attempt (default: the scenario's, 120)")
    parser.add_argument("--init-qtable", type=Path, default=None,
                        help="start from this Q-table file (transfer, Table V)")
    tuning = parser.add_argument_group("settings (defaults: the preset's)")
    tuning.add_argument("--learning-rate", type=float, help="ε of eq. (6) (0.2)")
    tuning.add_argument("--discount", type=float, help="γ of eq. (4) (0.9)")
    tuning.add_argument("--exploration", type=float, help="ε-greedy probability (0.1)")
    tuning.add_argument("--d-max-cap", type=float,
                        help="cap on R1's d_max in m (paper: none; tuned: 1.0); 0 = no cap")
    tuning.add_argument("--progress-gain", type=float,
                        help="gain on R1's progress term (paper: 1; tuned: 500)")
    tuning.add_argument("--patience", type=int,
                        help="attempts without a better score before evolution breeds (3)")
    seeing = parser.add_argument_group("perception (evofql.perception.pipeline)")
    seeing.add_argument("--flow", choices=("ego", "pyramid", "classic"),
                        help="optical flow: 'ego' (default) HS started from the robot's own "
                             "turn; 'pyramid' HS coarse-to-fine; 'classic' single-scale HS "
                             "at 256x256, as the paper ran")
    seeing.add_argument("--densities", choices=("total", "translational"),
                        help="eq. (3) over the whole flow (default) or over the flow minus "
                             "the robot's own rotation (dense = near)")
    seeing.add_argument("--ego-motion", choices=("measured", "commanded"),
                        help="the turn the ego flow starts from: the measured yaw change "
                             "(default; odometry) or the one the action commands")
    extensions = parser.add_argument_group("the paper's proposed extensions (Section V)")
    extensions.add_argument("--regions", type=int,
                            help="image regions n (3 in the paper; 5 proposed)")
    extensions.add_argument("--fov", type=float, default=None, metavar="DEGREES",
                            help="camera field of view (60 in the paper; wider proposed; "
                                 "default: the preset's)")
    extensions.add_argument("--safety-distance", type=float, default=None, metavar="METRES",
                            help="below this central sonar reading, run the escape routine "
                                 "(a4) instead of the controller (off in the paper; "
                                 "default: the preset's)")


def config_from_args(args):
    """The :class:`~evofql.training.config.TrainConfig` that the flags describe."""
    from evofql.training.config import preset_config

    config = preset_config(
        args.preset, scenario=str(args.scenario), reward=args.reward, seed=args.seed,
        num_attempts=args.attempts, backend=args.backend,
        init_qtable=str(args.init_qtable) if args.init_qtable else None,
        time_limit_s=args.time_limit,
        **{k: v for k, v in (("camera_fov_deg", args.fov),
                             ("safety_distance_m", args.safety_distance)) if v is not None},
    )
    replace = dataclasses.replace
    fql = {k: v for k, v in (("learning_rate", args.learning_rate),
                             ("discount", args.discount),
                             ("exploration", args.exploration)) if v is not None}
    r1 = {}
    if args.d_max_cap is not None:
        r1["d_max_cap"] = args.d_max_cap if args.d_max_cap > 0 else None
    if args.progress_gain is not None:
        r1["progress_gain"] = args.progress_gain
    evolution = {"enabled": args.evo}
    if args.patience is not None:
        evolution["patience"] = args.patience
    perception = {k: v for k, v in (("num_regions", args.regions),
                                    ("flow_method", args.flow),
                                    ("densities", args.densities),
                                    ("ego_motion", args.ego_motion)) if v is not None}
    return replace(
        config, fql=replace(config.fql, **fql), r1=replace(config.r1, **r1),
        evolution=replace(config.evolution, **evolution),
        perception=replace(config.perception, **perception),
    )


def report_finished_run(scenario, out: Path, summary, *, learned: str, files: str) -> None:
    """Draw a finished run's figures and print its summary and where its files are
    (``learned``: what the learner did, e.g. children bred; ``files``: its own files)."""
    from evofql.plots.training import plot_learning_curve, plot_trajectories

    figures = [plot_trajectories(scenario, out, out / "trajectories.png"),
               plot_learning_curve(out, out / "learning-curve.png")]
    first = summary.first_success if summary.first_success is not None else "none"
    print(f"{summary.num_attempts} attempts: {summary.num_successes} successes, first "
          f"success at attempt {first}, closest approach {summary.best_distance_m:.2f} m, "
          f"SPL {summary.spl:.2f} (shortest path {summary.shortest_path_m:.2f} m), {learned}")
    print(f"results in {out}: attempts.csv, summary.json, {files}, trajectories/, "
          f"config.json; figures: {', '.join(str(f) for f in figures)}")


def open_run(make_run, backend):
    """``make_run()``, the training run on ``backend``; a directory or checkpoint it refuses
    releases the simulator before the error goes on."""
    try:
        return make_run()
    except BaseException:
        backend.close()
        raise


def run_attempts(training, label: str, args, watchers=()):
    """Do ``training``'s remaining attempts with a progress bar (and ``watchers``); return its
    summary, or the exit status when the run stopped: 130 interrupted (Ctrl-C), 2 a write
    failed. Either way the last checkpoint is intact and ``--resume`` continues."""
    from evofql.training.progress import attempt_progress

    try:
        with attempt_progress(label, training.config.num_attempts, training.rows,
                              disable=args.quiet) as progress:
            return training.run([progress, *watchers])
    except KeyboardInterrupt:
        print(f"\nstopped after attempt {training.num_attempts_done}; the checkpoint is in "
              f"{args.out}; continue with the same command and --resume")
        return 130
    except OSError as error:  # a write that failed, e.g. a full disk (files.write_atomic)
        print(f"evofql: error: {error.strerror or error}; the last checkpoint is intact: free "
              "some space, then continue with the same command and --resume", file=sys.stderr)
        return 2
    finally:
        for watcher in watchers:
            watcher.close()


def run(args) -> int:
    if args.learner == "ppo":
        from evofql.learners.ppo_cli import run_ppo

        return run_ppo(args, config_from_args(args))
    from evofql.sim.factory import backend_from_args
    from evofql.training.run import TrainingRun, training_scenario

    config = config_from_args(args)
    scenario = training_scenario(config)
    backend = backend_from_args(args, scenario, camera_fov_deg=config.camera_fov_deg)
    training = open_run(lambda: TrainingRun(config, args.out, resume=args.resume,
                                            backend=backend), backend)
    label = f"{scenario.name} {config.reward} " \
            f"{'evo' if config.evolution.enabled else 'non-evo'} {config.preset} seed {config.seed}"
    watchers = []
    if args.live is not None:
        from evofql.training.live import LiveView

        watchers.append(LiveView(training.agent, config, args.live,
                                 interval_s=args.live_every, caption=label))
    summary = run_attempts(training, label, args, watchers)
    if isinstance(summary, int):
        return summary
    report_finished_run(scenario, args.out, summary,
                        learned=f"{summary.num_children_bred} children bred",
                        files="evolution.csv, qtable.json")
    print(f"evaluate the final table greedily with: evofql evaluate {args.out}")
    return 0
