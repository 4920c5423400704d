import json
import os
import shutil
import subprocess
import tempfile

import numpy as np
import pytest
from matplotlib.image import imread

from evofql.provenance import provenance
from evofql.report.page import write_report
from evofql.training.run_dir import RunDir

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
CHROMIUM_FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
                  "--no-first-run", "--disable-background-networking",
                  "--disable-component-update", "--disable-sync"]

needs_chromium = pytest.mark.skipif(
    CHROMIUM is None and os.environ.get("CI") != "true",
    reason="chromium is not installed (scripts/setup.sh installs it); required in CI")


def _chromium(*args, profile):
    if CHROMIUM is None:
        pytest.fail("CI=true but chromium is missing: run scripts/setup.sh as root")
    return subprocess.run([CHROMIUM, *CHROMIUM_FLAGS, f"--user-data-dir={profile}", *args],
                          capture_output=True, text=True, timeout=120, check=True)


def test_report_is_self_contained(tiny_reproduction):
    out, _ = tiny_reproduction
    page = write_report(out)
    text = page.read_text()
    assert "Table III" in text and "Table IV" in text and "Table V" in text
    assert text.count("data:image/png;base64,") >= 8
    assert "http://" not in text and "https://" not in text and "<script" not in text
    assert (out / "report" / "flow-field.png").exists()
    versions = provenance()
    assert f"<th>NumPy</th><td>{versions['numpy']}</td>" in text
    assert f"<th>MuJoCo</th><td>{versions['mujoco']}</td>" in text
    assert f"<th>Python</th><td>{versions['python']}</td>" in text
    assert "All 10 finished runs were made with these versions." in text


def test_report_names_the_runs_made_with_other_versions(tiny_reproduction, tmp_path):
    out = tmp_path / "copy"
    shutil.copytree(tiny_reproduction[0], out, ignore=shutil.ignore_patterns("report"))
    run = RunDir(out / "runs/tuned/curve/r1-evo/seed-00")
    older = {**run.read_provenance(), "numpy": "1.0.0", "git_commit": "abc123"}
    run.write_config(run.read_settings(), older)
    text = write_report(out).read_text()
    # The copy's Table V runs start from Q-tables at the original's paths: not finished here.
    assert "1 of 8 finished runs differ in provenance from the reproduction" in text
    planned = json.loads((out / "plan.json").read_text())["provenance"]
    commit = planned["git_commit"] or "unknown"
    assert (f"1 run (runs/tuned/curve/r1-evo/seed-00): commit abc123 (reproduction: {commit}), "
            f"NumPy 1.0.0 (reproduction: {planned['numpy']})</li>" in text)


@needs_chromium
def test_report_renders_in_headless_chromium(tiny_reproduction, tmp_path):
    out, _ = tiny_reproduction
    page = write_report(out)
    url = page.resolve().as_uri()
    with tempfile.TemporaryDirectory() as profile:
        dom = _chromium("--dump-dom", url, profile=profile).stdout
    assert "Table III: attempts to reach a solution" in dom and "<table>" in dom
    assert "R1 evo" in dom
    shot = tmp_path / "report.png"
    with tempfile.TemporaryDirectory() as profile:
        _chromium(f"--screenshot={shot}", "--window-size=1280,2000", url, profile=profile)
    pixels = imread(shot)[..., :3]
    assert pixels.shape[:2] == (2000, 1280)
    assert float(np.var(pixels)) > 0.01  # not a blank page
    # The tables' grey borders and blue headers are in the top third, where they belong.
    top = pixels[:700]
    assert np.any(np.all(np.abs(top - [0.933, 0.933, 1.0]) < 0.02, axis=-1))
