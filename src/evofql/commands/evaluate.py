"""``evofql evaluate RUN_DIR``: the run's final Q-table (or a PPO run's model), frozen and
greedy, from jittered starts.

Example::

    evofql evaluate runs/demo/train --episodes 20

Writes ``RUN_DIR/evaluation/episodes.csv`` (one row per episode) and ``evaluation.json``
(success rate, collision rate, SPL, time to target, and what was evaluated); see
:mod:`evofql.evaluation`.
"""

from __future__ import annotations

from pathlib import Path

from evofql.sim.factory import add_backend_arguments


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "evaluate", help="evaluate a trained run's final Q-table greedily (no learning)")
    parser.add_argument("run_dir", type=Path, help="a training run's directory (--out of train)")
    parser.add_argument("--episodes", type=int, default=20, help="episodes (default: 20)")
    parser.add_argument("--seed", type=int, default=0,
                        help="seed of the episodes' starts and tie-breaks (default: 0)")
    parser.add_argument("--jitter-xy", type=float, default=None, metavar="METRES",
                        help="start positions within this radius (default: the scenario's "
                             "start.jitter, else 0.1)")
    parser.add_argument("--jitter-yaw", type=float, default=None, metavar="DEGREES",
                        help="start headings within ± this (default: the scenario's, else 10)")
    parser.add_argument("--out", type=Path, default=None,
                        help="where to write the results (default: RUN_DIR/evaluation)")
    add_backend_arguments(parser)
    parser.set_defaults(run=run)


def run(args) -> int:
    import numpy as np

    from evofql import robot
    from evofql.agents import FQLAgent
    from evofql.evaluation import evaluate_policy, evaluation_scenario, write_evaluation
    from evofql.learners.ppo_config import is_ppo_settings
    from evofql.scenario import StartJitter
    from evofql.sim.factory import backend_from_args
    from evofql.training.config import TrainConfig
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
        config = TrainConfig.from_dict(settings)
        num_rules = 2 ** config.perception.num_regions
        q = run_dir.load_qtable(num_rules=num_rules, num_actions=robot.NUM_ACTIONS)
        agent = FQLAgent(perception=config.perception, fql=config.fql,
                         rng=np.random.default_rng(args.seed), q=q,
                         safety_distance_m=config.safety_distance_m, greedy=True,
                         drive=config.drive, camera_fov_deg=config.camera_fov_deg)
        label = "fql-greedy"
    jitter = None
    if args.jitter_xy is not None or args.jitter_yaw is not None:
        base = evaluation_scenario(training_scenario(config)).jitter
        jitter = StartJitter(
            xy_m=args.jitter_xy if args.jitter_xy is not None else base.xy_m,
            yaw_deg=args.jitter_yaw if args.jitter_yaw is not None else base.yaw_deg)
    scenario = evaluation_scenario(training_scenario(config), jitter)
    backend = backend_from_args(args, scenario, camera_fov_deg=config.camera_fov_deg)
    env = make_env(config, backend, scenario=scenario)
    try:
        rows, summary = evaluate_policy(env, agent, num_episodes=args.episodes, seed=args.seed)
    finally:
        env.close()
    out = args.out or run_dir.file(RunDir.EVALUATION)
    write_evaluation(out, rows, summary, {"policy": label,
                                          "run_dir": str(args.run_dir),
                                          "scenario": config.scenario})
    time = ("no success" if summary.median_time_to_target_s is None
            else f"median time to target {summary.median_time_to_target_s:.1f} s")
    print(f"{summary.num_episodes} greedy episodes on {scenario.name} (starts within "
          f"{summary.jitter_xy_m:g} m, ±{summary.jitter_yaw_deg:g}°): success "
          f"{summary.success_rate:.0%}, collision {summary.collision_rate:.0%}, "
          f"SPL {summary.spl:.2f}, {time}")
    print(f"wrote {out / 'episodes.csv'} and {out / 'evaluation.json'}")
    return 0
