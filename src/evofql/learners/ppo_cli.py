"""``evofql train --learner ppo``: a PPO run with the same scenario, reward, preset, seed and
attempt budget as the FQL run the other flags describe.

Example::

    evofql train --learner ppo --ppo-observation features --scenario curve --seed 0 \\
        --attempts 50 --out runs/ppo-curve
    evofql train --learner ppo ... --resume     # the same command: continues a stopped run
    evofql evaluate runs/ppo-curve --episodes 20
"""

from __future__ import annotations

FQL_ONLY_FLAGS = {"init_qtable": "--init-qtable", "learning_rate": "--learning-rate",
                  "discount": "--discount", "exploration": "--exploration",
                  "patience": "--patience", "safety_distance": "--safety-distance"}
"""Flags of ``evofql train`` that a PPO run cannot honour (the FQL method's settings)."""


def run_ppo(args, train_config) -> int:
    """Run PPO on the environment of ``train_config`` (built from ``args`` by
    :func:`evofql.commands.train.config_from_args`); print what it achieved."""
    given = [flag for name, flag in FQL_ONLY_FLAGS.items() if getattr(args, name)]
    if given:
        raise ValueError(f"{', '.join(given)}: not for --learner ppo (FQL settings)")
    from evofql.commands.train import open_run, report_finished_run, run_attempts
    from evofql.learners.ppo_config import PPOConfig, PPOSettings
    from evofql.learners.ppo_run import PPOTrainingRun
    from evofql.sim.factory import backend_from_args
    from evofql.training.run import training_scenario

    config = PPOConfig.from_train_config(
        train_config, observation=args.ppo_observation,
        ppo=PPOSettings(reward_scale=args.ppo_reward_scale))
    scenario = training_scenario(train_config)
    backend = backend_from_args(args, scenario, camera_fov_deg=config.camera_fov_deg)
    training = open_run(lambda: PPOTrainingRun(config, args.out, resume=args.resume,
                                               backend=backend), backend)
    label = f"{scenario.name} {config.reward} ppo-{config.observation} {config.preset} " \
            f"seed {config.seed}"
    summary = run_attempts(training, label, args)
    if isinstance(summary, int):
        return summary
    report_finished_run(scenario, args.out, summary,
                        learned=f"{training.agent.num_updates} PPO updates",
                        files="ppo-model.zip")
    print(f"evaluate the final model greedily with: evofql evaluate {args.out}")
    return 0
