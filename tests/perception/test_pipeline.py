"""The perception pipeline, the plots and a smoke run of the flow bench."""

import numpy as np
import pytest

from evofql.bench.flow import synthetic_pair, texture
from evofql.perception import FlowPerception, PerceptionSettings, num_rules, region_densities


def test_first_frame_then_flow_of_a_pan():
    prev, curr, _ = synthetic_pair("shift", 6.0, size=256)
    perception = FlowPerception()
    first = perception(prev)
    assert not np.any(first.flow) and not np.any(first.densities)
    assert first.strengths[0] == 1.0 and first.strengths.shape == (8,)
    seen = perception(curr)
    assert seen.flow.shape == (2, 128, 128)
    assert seen.flow[0, 16:-16, 16:-16].mean() == pytest.approx(6.0, rel=0.1)
    assert seen.strengths.sum() == pytest.approx(1.0)
    perception.reset()
    assert not np.any(perception(curr).flow)


def test_zoom_makes_the_sides_denser_than_the_centre():
    prev, curr, truth = synthetic_pair("zoom", 1.04, size=256)
    perception = FlowPerception(PerceptionSettings(num_regions=5))
    perception(prev)
    densities = perception(curr).densities
    np.testing.assert_allclose(densities, region_densities(truth, 5), atol=0.08)
    assert densities[2] < 0.6 * min(densities[0], densities[4])
    assert perception.num_rules == num_rules(perception.settings) == 32


def test_warm_start_follows_a_steady_pan():
    rows, cols = np.mgrid[0:128, 0:128].astype(float)
    settings = PerceptionSettings(flow_method="pyramid", warm_start=True, pyramid_levels=1,
                                  num_iter=20, alpha=10)
    perception = FlowPerception(settings)
    for k in range(6):
        out = perception(texture(cols - 4.0 * k, rows))
    assert out.flow[0, 8:-8, 8:-8].mean() == pytest.approx(4.0, rel=0.1)


def test_plots_write_pngs(tmp_path):
    from evofql.visualisation.perception import plot_flow_overlay, plot_memberships
    _, curr, truth = synthetic_pair("rotation", 2.0, size=64)
    assert (
        plot_flow_overlay(curr, truth[:, ::2, ::2], np.array([1, 0.2, 0.9]), tmp_path / "f.png")
        .stat()
        .st_size
        > 1000
    )
    assert plot_memberships(tmp_path / "m.png").stat().st_size > 1000


def test_bench_flow_smoke(capsys, tmp_path):
    pytest.importorskip("pyoptflow")
    pytest.importorskip("cv2")
    from evofql.cli import main
    from evofql.report.speed_markdown import speed_markdown

    assert main(["bench", "flow", "--repeats", "1", "--size", "64", "--json",
                 str(tmp_path / "flow.json")]) == 0
    out = capsys.readouterr().out
    assert "pyoptflow" in out and "DIS" in out
    assert "The classic HS costs **" in speed_markdown(tmp_path)
