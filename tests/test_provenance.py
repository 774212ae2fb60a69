"""The run record of the report: commit, versions, machine, threads."""

import importlib.metadata

from ancf_fem.studies import provenance


def test_a_missing_distribution_is_recorded_as_none(monkeypatch):
    real = importlib.metadata.version

    def version(name):
        if name == "exudyn":
            raise importlib.metadata.PackageNotFoundError(name)
        return real(name)
    monkeypatch.setattr(importlib.metadata, "version", version)
    record = provenance.run_provenance(workers=3)
    assert record["versions"]["exudyn"] is None and record["workers"] == 3
    assert record["versions"]["numpy"] == real("numpy")


def test_outside_a_git_checkout_the_commit_is_none(monkeypatch):
    def no_git(*args, **kwargs):
        raise FileNotFoundError("git")
    monkeypatch.setattr(provenance.subprocess, "run", no_git)
    assert provenance.run_provenance()["commit"] is None
