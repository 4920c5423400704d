"""Provenance: the commit is the one the process started with, not the checkout's later one;
the libraries that compute a run's numbers are pinned, and other versions are named."""

import importlib.metadata
import json
import subprocess
from pathlib import Path

from evofql.commands.reproduce import warn_other_versions
from evofql.sim.gl import renderer_version
from evofql.training import provenance

REPOSITORY = Path(__file__).resolve().parents[2]


def test_the_commit_is_read_once_per_process(monkeypatch):
    first = provenance.git_commit()

    def moved_on(*args, **kwargs):
        raise AssertionError("git asked again: a later commit would be recorded")

    monkeypatch.setattr(subprocess, "run", moved_on)
    assert provenance.git_commit() == first
    assert provenance.provenance()["git_commit"] == first


def _git(repo, *args):
    subprocess.run(["git", "-C", str(repo), "-c", "user.name=evofql", "-c",
                    "user.email=evofql@example.org", *args], check=True, capture_output=True)


def test_only_the_package_s_own_files_make_a_checkout_dirty(tmp_path):
    package, results = tmp_path / "src" / "pkg", tmp_path / "results"
    package.mkdir(parents=True)
    results.mkdir()
    (package / "code.py").write_text("x = 1\n")
    (results / "table.csv").write_text("a\n")
    _git(tmp_path, "init", "-q")
    _git(tmp_path, "add", ".")
    _git(tmp_path, "commit", "-q", "-m", "first")
    commit = provenance.checkout_commit(package)
    assert commit is not None and len(commit) == 40
    (results / "table.csv").write_text("b\n")  # an export into results/: the code is the same
    (package / "new.py").write_text("")  # untracked files do not count, as before
    assert provenance.checkout_commit(package) == commit
    (package / "code.py").write_text("x = 2\n")
    assert provenance.checkout_commit(package) == commit + "-dirty"


def test_a_package_outside_any_checkout_has_no_commit(tmp_path):
    assert provenance.checkout_commit(tmp_path) is None


def test_setup_installs_the_versions_of_the_constraints_file():
    """``scripts/setup.sh`` pins the libraries that compute a run's numbers: this
    environment has the versions of ``constraints.txt``, and every library of the provenance
    is pinned there."""
    pinned = dict(line.split("==") for line in (REPOSITORY / "constraints.txt").read_text()
                  .splitlines() if line and not line.startswith("#"))
    assert set(provenance.LIBRARIES) <= set(pinned)
    assert {name: importlib.metadata.version(name) for name in pinned} == pinned
    assert "-c constraints.txt" in (REPOSITORY / "scripts" / "setup.sh").read_text()


def test_other_versions_name_each_library_that_differs():
    here = provenance.provenance()
    assert provenance.other_versions(here) == [] and provenance.other_versions(None) == []
    older = {**here, "mujoco": "4.0.1", "numba": None}  # None: unknown, not compared
    assert provenance.other_versions(older) == [f"mujoco 4.0.1 (here {here['mujoco']})"]


def test_resuming_under_other_versions_says_so(tmp_path, capsys):
    plan = tmp_path / "plan.json"
    plan.write_text(json.dumps({"provenance": {**provenance.provenance(), "numpy": "1.0.0"}}))
    warn_other_versions(plan)
    [line] = capsys.readouterr().err.splitlines()
    assert line.startswith(f"note: {tmp_path} was started with numpy 1.0.0 (here ")
    plan.write_text(json.dumps({"provenance": provenance.provenance()}))
    warn_other_versions(plan)
    warn_other_versions(tmp_path / "none.json")  # a new experiment: nothing to compare
    assert capsys.readouterr().err == ""


def test_the_renderer_is_recorded_and_compared():
    """The OpenGL that draws the frames is a system library no constraint pins: the
    provenance records it, and a run started under another is named."""
    here = provenance.provenance()
    assert here[provenance.RENDERER] == renderer_version()
    assert "llvmpipe" in here[provenance.RENDERER]  # the headless Mesa of scripts/setup.sh
    other = {**here, provenance.RENDERER: "4.5 Mesa 20.3.5; llvmpipe (LLVM 11.0.1, 256 bits)"}
    assert provenance.other_versions(other) == [
        f"renderer 4.5 Mesa 20.3.5; llvmpipe (LLVM 11.0.1, 256 bits) (here {here['renderer']})"]
    del other[provenance.RENDERER]  # recorded before the renderer was: not compared
    assert provenance.other_versions(other) == []
