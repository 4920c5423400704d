"""Provenance: the commit is the one the process started with, not the checkout's later one."""

import subprocess

from evofql import provenance


def test_the_commit_is_read_once_per_process(monkeypatch):
    first = provenance.git_commit()

    def moved_on(*args, **kwargs):
        raise AssertionError("git asked again: a later commit would be recorded")

    monkeypatch.setattr(subprocess, "run", moved_on)
    assert provenance.git_commit() == first
    assert provenance.provenance()["git_commit"] == first
