import json
import os
import re
import shutil
import subprocess
import tempfile

import numpy as np
import pytest
from matplotlib.image import imread

from evofql.report.page import write_report
from evofql.training.provenance import provenance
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


NUM_VIDEOS = 3
"""Videos made in these tests: the tiny reproduction's 10 runs of one attempt each ask
for 10 (no run succeeds within 3 s, so each shows its last attempt only)."""
VIDEO = re.compile(r'<video controls muted loop preload="auto" width="480" '
                   r'src="(data:video/webm;base64,[A-Za-z0-9+/=]+)"></video>')


@pytest.fixture(scope="module")
def report_page(tiny_reproduction):
    out, _ = tiny_reproduction
    made = []
    page = write_report(out, max_videos=NUM_VIDEOS, workers=2, on_video=made.append)
    return page, made


def test_report_is_self_contained(tiny_reproduction, report_page):
    out, _ = tiny_reproduction
    page, _ = report_page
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
    text = write_report(out, max_videos=0).read_text()
    assert "<video" not in text and "Videos were not made (--no-videos)" in text
    # The copy's Table V runs start from Q-tables at the original's paths: not finished here.
    assert "1 of 8 finished runs differ in provenance from the reproduction" in text
    planned = json.loads((out / "plan.json").read_text())["provenance"]
    commit = planned["git_commit"] or "unknown"
    assert (f"1 run (runs/tuned/curve/r1-evo/seed-00): commit abc123 (reproduction: {commit}), "
            f"NumPy 1.0.0 (reproduction: {planned['numpy']})</li>" in text)


def test_report_embeds_a_video_of_the_best_run_of_the_first_cells(report_page):
    page, made = report_page
    text = page.read_text()
    keys = ["runs/r0/curve/r0-noevo/seed-00", "runs/tuned/curve/r1-noevo/seed-00",
            "runs/r0/curve/r0-evo/seed-00"]  # the first three cells of Table III
    # ``made`` is in the order the workers finished; the page, in table order.
    assert sorted((v.request.run.job.key, v.request.attempt, v.error) for v in made) == sorted(
        (key, 1, None) for key in keys)
    positions = [text.index(f"{key}, attempt 1 (last attempt)") for key in keys]
    assert positions == sorted(positions)
    assert len(VIDEO.findall(text)) == NUM_VIDEOS
    assert f"{10 - NUM_VIDEOS} more videos left out (--max-videos {NUM_VIDEOS})" in text
    for video in made:
        num_steps = int(video.request.row["num_steps"])  # 30 at most: every step drawn
        assert video.request.every == 1 and video.num_frames == num_steps + 1
        assert video.size_bytes == video.request.out.stat().st_size
        assert f"{video.num_frames} frames, {video.size_bytes / 1024:.0f} KB</figcaption>" in text


@needs_chromium
def test_report_renders_in_headless_chromium(report_page, tmp_path):
    page, _ = report_page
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


@needs_chromium
def test_the_report_videos_load_in_headless_chromium(report_page, tmp_path):
    """The report has no script; its videos' sources are put into a page with one that
    writes each video's readyState and size once its data has loaded."""
    page, _ = report_page
    sources = VIDEO.findall(page.read_text())
    videos = "".join(f'<video muted preload="auto" src="{s}"></video>' for s in sources)
    test_page = tmp_path / "videos.html"
    test_page.write_text(
        f'{videos}<p id="out">pending</p><script>'
        'const out = document.getElementById("out"); const seen = [];'
        'document.querySelectorAll("video").forEach((v, n) => {'
        'v.onloadeddata = () => { seen[n] = `${v.readyState}:${v.videoWidth}x${v.videoHeight}`;'
        'out.textContent = seen.join(" "); };'
        'v.onerror = () => { seen[n] = `error ${v.error.code}`;'
        'out.textContent = seen.join(" "); };'
        '});</script>')
    with tempfile.TemporaryDirectory() as profile:
        dom = _chromium("--virtual-time-budget=15000", "--dump-dom",
                        test_page.resolve().as_uri(), profile=profile).stdout
    shown = re.search(r'<p id="out">([^<]*)</p>', dom).group(1).split()
    assert len(shown) == len(sources) == NUM_VIDEOS
    for state in shown:
        ready, size = state.split(":")
        assert int(ready) >= 2 and size == "480x270"  # HAVE_CURRENT_DATA or more
