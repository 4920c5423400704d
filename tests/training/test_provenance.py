"""Provenance: the commit is the one the process started with, not the checkout's later one."""

import subprocess

from evofql.training import provenance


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
