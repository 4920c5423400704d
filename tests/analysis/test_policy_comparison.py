"""The comparison of greedy evaluations in docs/results.md: baselines beside learners."""

from evofql.analysis.policy_comparison import collect, comparison_section
from evofql.evaluation.episodes import write_summary
from evofql.experiments.jobs import PlanSettings
from evofql.experiments.reproduction import save_plan

PROVENANCE = {"evofql": "0.1.0", "git_commit": "abc123"}


def evaluation(policy, scenario, rate, *, provenance=PROVENANCE, collisions=None):
    return {"num_episodes": 20, "success_rate": rate,
            "collision_rate": 1 - rate if collisions is None else collisions,
            "timeout_rate": 0.0, "spl": rate / 2, "median_time_to_target_s": None,
            "mean_time_to_target_s": None, "seed": 0, "jitter_xy_m": 0.1,
            "jitter_yaw_deg": 10.0, "policy": policy, "scenario": scenario,
            **({"provenance": provenance} if provenance else {})}


def test_baselines_and_trained_runs_share_one_table(tmp_path):
    results = tmp_path / "results"
    write_summary(results / "baselines" / "braitenberg-curve",
                  evaluation("braitenberg", "curve", 1.0))
    write_summary(results / "baselines" / "braitenberg-maze",
                  evaluation("braitenberg", "maze", 0.0, collisions=0.65))
    write_summary(results / "baselines" / "forward-zigzag",
                  evaluation("forward", "heldout/zigzag.yaml", 0.0))
    write_summary(results / "ppo" / "old" / "evaluation",
                  evaluation("ppo-features-greedy", "curve", 0.5, provenance=None))
    reproduction = results / "tables"
    save_plan(PlanSettings(presets=("paper",), num_seeds=2), reproduction)
    for seed, rate in enumerate((1.0, 0.6)):
        write_summary(reproduction / f"runs/paper/curve/r1-evo/seed-{seed:02d}/evaluation",
                      evaluation("fql-greedy", "curve", rate))
    write_summary(reproduction / "runs/paper/curve/r1-noevo/seed-00/evaluation",
                  evaluation("fql-greedy", "curve", 0.1))  # not the main model: left out
    write_summary(reproduction / "runs/paper/transfer-curve-to-s-curve/r1-evo/seed-00/"
                  "evaluation", evaluation("fql-greedy", "s-curve", 0.1))  # nor a transfer
    found = collect([reproduction], [results / "baselines", results / "ppo"])
    lines = comparison_section(found)
    text = "\n".join(lines)
    assert "| policy | `curve` | `maze` | `zigzag` |" in text
    assert ("| `paper` R1 evo, after training (tables) | 80% [60%–100%] of 2 runs; "
            "collisions 20%; SPL 0.40 | – | – |") in text
    assert "| `braitenberg` (baselines) | 100%; collisions 0%; SPL 0.50 | 0%; collisions 65%; " \
           "SPL 0.00 | – |" in text
    assert "| `forward` (baselines) | – | – | 0%; collisions 100%; SPL 0.00 |" in text
    assert "Left out, made before evaluations recorded their provenance: " \
           "`ppo-features-greedy` (ppo)." in text
    assert "ppo-features-greedy` (ppo) |" not in text
    assert "Every evaluation: 20 episodes, seed 0, starts within 0.1 m and ±10°." in text
    assert "commit abc123" in text


def test_nothing_with_provenance_means_no_section(tmp_path):
    write_summary(tmp_path / "ppo" / "evaluation", evaluation("ppo", "curve", 1.0,
                                                             provenance=None))
    assert comparison_section(collect([], [tmp_path / "ppo"])) == []


def test_an_evaluation_with_the_disc_rule_is_a_row_of_its_own(tmp_path):
    reproduction = tmp_path / "tables"
    save_plan(PlanSettings(presets=("evofql",), num_seeds=1), reproduction)
    run = reproduction / "runs/evofql/maze/r1-evo/seed-00"
    write_summary(run / "evaluation", evaluation("fql-greedy", "maze", 0.9))
    write_summary(run / "evaluation-disc", {**evaluation("fql-greedy", "maze", 0.4),
                                            "success": "disc"})
    text = "\n".join(comparison_section(collect([reproduction], [])))
    assert "| `evofql` R1 evo, after training (tables) | 90%;" in text
    assert "| `evofql` R1 evo, after training (tables), target disc only | 40%;" in text
    assert "success only inside the target disc" in text  # the settings differ: said
