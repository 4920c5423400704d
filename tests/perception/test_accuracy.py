"""Accuracy of the perception on a short recorded drive, scored against the depth-buffer
truth: a regression test of issue 10's targets, and a smoke run of ``bench perception``."""

import numpy as np
import pytest

from evofql.bench.perception import PipelineRow
from evofql.perception.accuracy import score_step, spearman, summarize
from evofql.perception.pipeline import PerceptionSettings
from evofql.perception.scripted_drive import WEAVE, drive_with_truth, steer

STEPS = 31
"""Frames of the recorded drive: three weaves of a1, a2, a1, a3, a1, a4 (two steps each of
the first four)."""


def mirrored(flow):
    """The flow of the left-right mirrored image."""
    return np.stack((-flow[0, :, ::-1], flow[1, :, ::-1]))


def swapped_sides(flow):
    """The flow with its left and right regions exchanged."""
    out, third = flow.copy(), flow.shape[2] // 3
    out[:, :, :third], out[:, :, -third:] = flow[:, :, -third:], flow[:, :, :third]
    return out


def passes(summary):
    """Issue 10's targets, loosened for a drive of 32 steps."""
    return (summary.sign_agreement >= 0.95 and summary.magnitude_correlation >= 0.9
            and summary.relative_epe <= 0.2 and summary.order_agreement >= 0.8)


@pytest.fixture(scope="module", params=["curve", "s-curve"])
def recorded(request):
    return list(drive_with_truth(request.param, STEPS))


def test_the_default_perception_meets_the_targets_and_a_broken_one_would_not(recorded):
    row = PipelineRow(PerceptionSettings(), 60.0)
    scores = {"as is": [], "mirrored": [], "sign flipped": [], "sides swapped": []}
    for step in recorded:
        flow, rotation = row(step)
        if step.truth is None:
            continue
        for name, seen in (("as is", flow), ("mirrored", mirrored(flow)),
                           ("sign flipped", -flow), ("sides swapped", swapped_sides(flow))):
            scores[name].append(score_step(seen, rotation, step.truth))
    assert len(scores["as is"]) == STEPS - 1
    assert passes(summarize(scores["as is"]))
    for broken in ("mirrored", "sign flipped", "sides swapped"):
        assert not passes(summarize(scores[broken])), broken


def test_the_drive_takes_every_action_and_a4_before_a_wall_ahead(recorded):
    assert {step.action for step in recorded} >= {0, 1, 2, 3}
    clear = np.full(16, 5.0)
    ahead = clear.copy()
    ahead[3] = 0.3
    left = clear.copy()
    left[1] = 0.3
    assert steer(ahead, 0) == 3
    assert steer(left, 0) == 2
    assert [steer(clear, k) for k in range(len(WEAVE))] == list(WEAVE)


def test_the_previous_pipeline_misses_them(recorded):
    row = PipelineRow(PerceptionSettings(flow_method="pyramid"), 60.0)
    scores = []
    for step in recorded:
        flow, rotation = row(step)
        if step.truth is not None:
            scores.append(score_step(flow, rotation, step.truth))
    assert not passes(summarize(scores))


def test_spearman_ranks():
    assert spearman([1, 2, 3, 4], [10, 20, 30, 45]) == pytest.approx(1.0)
    assert spearman([1, 2, 3, 4], [4, 3, 2, 1]) == pytest.approx(-1.0)
    assert spearman([1, 1, 2, 3], [1, 2, 3, 4]) == pytest.approx(np.corrcoef([1.5, 1.5, 3, 4],
                                                                             [1, 2, 3, 4])[0, 1])
    assert np.isnan(spearman([1, 1, 1], [1, 2, 3]))


def test_bench_perception_smoke(capsys, tmp_path):
    pytest.importorskip("cv2")
    from evofql.cli import main
    from evofql.report.speed_markdown import speed_markdown

    assert main(["bench", "perception", "--scenarios", "curve", "--steps", "4", "--json",
                 str(tmp_path / "perception.json")]) == 0
    page = speed_markdown(tmp_path)
    assert "**curve**" in page and "| ego, measured |" in page
    out = capsys.readouterr().out
    for row in ("classic HS", "pyramid", "ego, commanded", "ego, measured", "DIS", "Farneback",
                "truth"):
        assert row in out
