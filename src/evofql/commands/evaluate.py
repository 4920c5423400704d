"""``evofql evaluate``: a frozen policy from jittered starts, with the navigation metrics.

Two forms:

- ``evofql evaluate RUN_DIR``: the run's final Q-table (or a PPO run's saved model), greedy
  (no learning), in the run's scenario, drive and camera;
- ``evofql evaluate --policy NAME --scenario S``: a baseline that needs no learning
  (:data:`evofql.agents.baselines.BASELINES`: ``flow-balance``, ``braitenberg``, ``random``,
  ``forward``) in scenario S (a shipped name or a file), with the default drive and camera.

Examples::

    evofql evaluate runs/demo/train --episodes 20
    evofql evaluate --policy flow-balance --scenario curve --episodes 20

Writes ``episodes.csv`` (one row per episode) and ``evaluation.json`` (success rate,
collision rate, SPL, time to target, and what was evaluated; see :mod:`evofql.evaluation`)
into ``--out``; by default ``RUN_DIR/evaluation``, or for a baseline
``evaluations/<policy>-<scenario name>`` under the current directory.
"""

from __future__ import annotations

from pathlib import Path

from evofql.sim.factory import add_backend_arguments

BASELINE_NAMES = ("flow-balance", "braitenberg", "random", "forward")
"""The choices of ``--policy`` (:data:`evofql.agents.baselines.BASELINES`, kept here so that
the parser does not import the agents)."""


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "evaluate", help="evaluate a trained run's final Q-table greedily (no learning), "
                         "or a baseline policy that needs none")
    parser.add_argument("run_dir", type=Path, nargs="?", default=None,
                        help="a training run's directory (--out of train); or give --policy")
    parser.add_argument("--policy", choices=BASELINE_NAMES, default=None,
                        help="evaluate this baseline instead of a trained run (with --scenario)")
    parser.add_argument("--scenario", default=None,
                        help="the baseline's scenario: a shipped name or a scenario file")
    parser.add_argument("--episodes", type=int, default=20, help="episodes (default: 20)")
    parser.add_argument("--seed", type=int, default=0,
                        help="seed of the episodes' starts, tie-breaks and random draws "
                             "(default: 0)")
    parser.add_argument("--jitter-xy", type=float, default=None, metavar="METRES",
                        help="start positions within this radius (default: the scenario's "
                             "start.jitter, else 0.1)")
    parser.add_argument("--jitter-yaw", type=float, default=None, metavar="DEGREES",
                        help="start headings within ± this (default: the scenario's, else 10)")
    parser.add_argument("--out", type=Path, default=None,
                        help="where to write the results (default: RUN_DIR/evaluation, or "
                             "evaluations/POLICY-SCENARIO for a baseline)")
    add_backend_arguments(parser)
    parser.set_defaults(run=run)


def _check_form(args) -> None:
    if args.run_dir is not None and args.policy is not None:
        raise ValueError("evaluate takes either RUN_DIR or --policy, not both")
    if args.run_dir is None and args.policy is None:
        raise ValueError("evaluate needs RUN_DIR (a trained run) or --policy (a baseline)")
    if args.policy is not None and args.scenario is None:
        raise ValueError(f"--policy {args.policy} needs --scenario (curve, s-curve, maze or "
                         "a scenario file)")
    if args.run_dir is not None and args.scenario is not None:
        raise ValueError("--scenario goes with --policy; a trained run is evaluated in its "
                         "own scenario")


def _jitter(args, scenario):
    """The jitter the flags ask for, or None for the scenario's own (or the default)."""
    from evofql.evaluation import evaluation_scenario
    from evofql.scenario import StartJitter

    if args.jitter_xy is None and args.jitter_yaw is None:
        return None
    base = evaluation_scenario(scenario).jitter
    return StartJitter(xy_m=args.jitter_xy if args.jitter_xy is not None else base.xy_m,
                       yaw_deg=args.jitter_yaw if args.jitter_yaw is not None else base.yaw_deg)


def _trained_run(args):
    """The env, the greedy FQL agent, the out dir and the ``about`` of a trained run."""
    import numpy as np

    from evofql import robot
    from evofql.agents import FQLAgent
    from evofql.evaluation import evaluation_scenario
    from evofql.learners.ppo_config import is_ppo_settings
    from evofql.sim.factory import backend_from_args
    from evofql.training.run import make_env, training_scenario
    from evofql.training.run_dir import RunDir

    run_dir = RunDir(args.run_dir)
    settings = run_dir.read_settings()
    if settings is None:
        raise ValueError(f"{args.run_dir}: no config.json; is it the --out of 'evofql train'?")
    if is_ppo_settings(settings):
        from evofql.learners.ppo_config import PPOConfig
        from evofql.learners.ppo_run import greedy_ppo_agent

        ppo_config = PPOConfig.from_dict(settings)
        config, agent = ppo_config.env_config(), greedy_ppo_agent(run_dir, ppo_config)
        label = f"ppo-{ppo_config.observation}-greedy"
    else:
        config = run_dir.read_config()
        num_rules = 2 ** config.perception.num_regions
        q = run_dir.load_qtable(num_rules=num_rules, num_actions=robot.NUM_ACTIONS)
        agent = FQLAgent(perception=config.perception, fql=config.fql,
                         rng=np.random.default_rng(args.seed), q=q,
                         safety_distance_m=config.safety_distance_m, greedy=True,
                         drive=config.drive, camera_fov_deg=config.camera_fov_deg)
        label = "fql-greedy"
    own = training_scenario(config)
    scenario = evaluation_scenario(own, _jitter(args, own))
    backend = backend_from_args(args, scenario, camera_fov_deg=config.camera_fov_deg)
    env = make_env(config, backend, scenario=scenario)
    about = {"policy": label, "run_dir": str(args.run_dir),
             "scenario": config.scenario}
    return env, agent, args.out or run_dir.file(RunDir.EVALUATION), about


def _baseline(args):
    """The env, the baseline policy, the out dir and the ``about`` of ``--policy``."""
    from evofql.agents.baselines import make_baseline
    from evofql.env import NavigationEnv
    from evofql.evaluation import evaluation_scenario
    from evofql.scenario import load_scenario
    from evofql.sim.factory import backend_from_args

    own = load_scenario(args.scenario)
    scenario = evaluation_scenario(own, _jitter(args, own))
    policy = make_baseline(args.policy, seed=args.seed)
    env = NavigationEnv(scenario, backend=backend_from_args(args, scenario))
    out = args.out or Path("evaluations") / f"{args.policy}-{scenario.name}"
    return env, policy, out, {"policy": args.policy, "scenario": args.scenario}


def run(args) -> int:
    from evofql.evaluation import evaluate_policy, write_evaluation

    _check_form(args)
    env, policy, out, about = _trained_run(args) if args.run_dir else _baseline(args)
    try:
        rows, summary = evaluate_policy(env, policy, num_episodes=args.episodes,
                                        seed=args.seed)
    finally:
        env.close()
    write_evaluation(out, rows, summary, about)
    time = ("no success" if summary.median_time_to_target_s is None
            else f"median time to target {summary.median_time_to_target_s:.1f} s")
    kind = "greedy" if args.run_dir else args.policy
    print(f"{summary.num_episodes} {kind} episodes on {env.unwrapped.scenario.name} (starts "
          f"within {summary.jitter_xy_m:g} m, ±{summary.jitter_yaw_deg:g}°): success "
          f"{summary.success_rate:.0%}, collision {summary.collision_rate:.0%}, "
          f"SPL {summary.spl:.2f}, {time}")
    print(f"wrote {out / 'episodes.csv'} and {out / 'evaluation.json'}")
    return 0
