"""``evofql view-flow``: the estimated and the true flow of one step side by side, for a
scripted drive and for a replayed step of a run; the truth's densities are those of the
ground truth of that very step."""

import math

import matplotlib.pyplot as plt
import numpy as np
import pytest

from evofql.cli import main
from evofql.environment.navigation_env import NavigationEnv
from evofql.environment.rollout import attempt_seed
from evofql.evaluation.flow_snapshot import scripted_snapshot
from evofql.learners.fql.presets import preset_config
from evofql.learners.fql.run import TrainingRun
from evofql.perception.egomotion import RotationalFlow
from evofql.perception.groundtruth import CameraPose, ground_truth
from evofql.perception.pipeline import PerceptionSettings
from evofql.perception.regions import region_densities
from evofql.training.run_dir import RunDir

ACTIONS = [0, 1, 1]
"""a1, a2, a2: the last step is a turn, where the estimate and the truth differ most."""


def truth_by_hand(actions):
    """Drive ``actions`` in a fresh env as the rollout does; the frame before the last
    step, the ground truth of the last step and the yaw change over it."""
    env = NavigationEnv("curve")
    try:
        observation, info = env.reset(seed=attempt_seed(0, 1))
        for action in actions[:-1]:
            observation, _, _, _, info = env.step(action)
        backend = env.backend
        before = (backend.camera_depth(), backend.camera_segmentation(),
                  CameraPose(*backend.camera_pose()), info["yaw"], observation["image"])
        _, _, _, _, info = env.step(actions[-1])
        truth = ground_truth(before[0], before[1], before[2], CameraPose(*backend.camera_pose()),
                             textured_ids=backend.textured_geom_ids(), fov_deg=60.0,
                             depth_after=backend.camera_depth())
        yaw_change = math.remainder(info["yaw"] - before[3], 2 * math.pi)
    finally:
        env.close()
    return before[4], truth, yaw_change


@pytest.fixture(scope="module")
def by_hand():
    return truth_by_hand(ACTIONS)


def test_the_command_draws_estimate_and_truth_of_a_scripted_step(tmp_path, capsys, by_hand):
    _, truth, _ = by_hand
    assert main(["view-flow", "curve", "--actions", "a1,a2,a2", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    picture = plt.imread(tmp_path / "curve-flow.png")
    assert picture.shape[1] > 1.6 * picture.shape[0] and picture.std() > 0.05  # two panels
    printed = out.split("truth ")[1].split("\n")[0]
    expected = region_densities(np.where(truth.valid, truth.flow, 0.0), 3)
    assert [float(d) for d in printed.split()] == pytest.approx(expected, abs=1e-4)
    assert "rel EPE" in out and "regions" in out


@pytest.mark.parametrize("densities", ["total", "translational"])
def test_the_truth_panel_has_the_densities_of_the_steps_ground_truth(by_hand, densities):
    frame, truth, yaw_change = by_hand
    settings = PerceptionSettings(densities=densities)
    env = NavigationEnv("curve")
    try:
        snapshot = scripted_snapshot(env, ACTIONS, len(ACTIONS), settings)
    finally:
        env.close()
    assert np.array_equal(snapshot.frame, frame)  # drawn at the frame of step K - 1
    assert np.array_equal(snapshot.truth.valid, truth.valid)
    flow = np.where(truth.valid, truth.flow, 0.0)
    if densities == "translational":
        flow -= np.where(truth.valid, RotationalFlow((256, 256), fov_deg=60.0)(yaw_change), 0.0)
    assert np.allclose(snapshot.truth_densities, region_densities(flow, 3))
    # a turn to the left: the whole image moves right, and the estimate says so too
    assert np.all(snapshot.scores.true_mean_u > 0)
    assert snapshot.sign_agreement == (3, 3)


def test_a_bad_scripted_step_fails_in_one_line(tmp_path, capsys):
    assert main(["view-flow", "curve", "--actions", "a1,a2", "--step", "3",
                 "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--step 3" in err and "steps 1-2" in err
    assert main(["view-flow", "curve", "--actions", "a1,b2", "--out", str(tmp_path)]) == 2
    assert "'b2' is not an action" in capsys.readouterr().err


@pytest.fixture(scope="module")
def run_path(tmp_path_factory):
    """One 1.2 s attempt (12 steps) of the tuned preset."""
    config = preset_config("tuned", scenario="curve", num_attempts=1, seed=3, time_limit_s=1.2)
    path = tmp_path_factory.mktemp("run")
    TrainingRun(config, path).run()
    return path


def test_the_command_draws_a_replayed_step_of_a_run(run_path, tmp_path, capsys):
    assert main(["view-flow", "--run", str(run_path), "--attempt", "1", "--step", "7",
                 "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    picture = plt.imread(tmp_path / "attempt-0001-step-0007-flow.png")
    assert picture.shape[1] > 1.6 * picture.shape[0] and picture.std() > 0.05
    # with the run's own perception, the estimate is what the controller saw at step 7
    recorded = RunDir(run_path).read_trajectory(1)[6]["densities"]
    assert out.split("estimate ")[1].split(";")[0] == recorded
    assert "truth " in out


def test_a_run_step_with_another_flow_method(run_path, tmp_path, capsys):
    assert main(["view-flow", "--run", str(run_path), "--step", "7", "--flow", "classic",
                 "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    recorded = RunDir(run_path).read_trajectory(1)[6]["densities"]
    assert "flow" in out and out.split("estimate ")[1].split(";")[0] != recorded


def test_a_bad_run_step_fails_in_one_line(run_path, tmp_path, capsys):
    assert main(["view-flow", "--run", str(run_path), "--attempt", "1", "--step", "13",
                 "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "no step 13" in err and "steps 1-12" in err
    assert main(["view-flow", "--run", str(run_path), "--out", str(tmp_path)]) == 2
    assert "needs --step" in capsys.readouterr().err
    assert main(["view-flow", "--run", str(run_path), "--step", "2", "--fov", "90",
                 "--out", str(tmp_path)]) == 2
    assert "replayed with the run's own" in capsys.readouterr().err
