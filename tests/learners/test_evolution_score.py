"""The evolution's score across layouts (``evolution.score``): "relative", the closest
approach over the start's distance, off by default (the paper's closest approach in m)."""

import pytest

from evofql.learners.fql.config import TrainConfig
from evofql.learners.fql.presets import preset_config


def test_the_relative_score_makes_attempts_of_other_layouts_comparable(tmp_path):
    from evofql.control.evolution import EvolutionSettings, attempt_score
    from evofql.learners.fql.run import TrainingRun
    from evofql.training.run_dir import RunDir

    assert attempt_score("closest", 1.5, 6.0) == 1.5
    assert attempt_score("relative", 1.5, 6.0) == 0.25
    with pytest.raises(ValueError, match="evolution score must be one of closest, relative"):
        EvolutionSettings(score="best")
    assert "score" not in preset_config("paper").to_dict()["evolution"]  # as before it
    config = preset_config("tuned", scenario="curve", seed=3, num_attempts=3,
                           time_limit_s=1.0)
    config = TrainConfig.from_dict({**config.to_dict(), "evolution": {
        **config.to_dict()["evolution"], "score": "relative", "patience": 1}})
    run = TrainingRun(config, tmp_path / "run")
    run.run()
    rows = RunDir(tmp_path / "run").read_attempt_rows()
    archived = run.evolution.archive.best(3)
    assert all(0 <= entry.score <= 1.5 for entry in archived)
    best = min(rows, key=lambda r: r["min_target_distance_m"])
    assert archived[0].score < best["min_target_distance_m"]  # a share, not metres
