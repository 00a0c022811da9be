"""provenance.json: the config, the code version, LAMMPS, plugin and package versions."""

import hashlib
import json
import subprocess

import numpy

from floerheo import plugins, provenance


def _git(repo, *args):
    subprocess.run(["git", "-C", str(repo), *args], check=True, capture_output=True)


def test_record_holds_config_and_versions(test_cfg):
    rec = json.loads(json.dumps(provenance.record(test_cfg)))  # JSON-serialisable as written
    assert rec["config"] == json.loads(json.dumps(test_cfg))
    assert rec["packages"]["numpy"] == numpy.__version__
    assert all(rec["packages"][name] for name in ("lammps", "scipy", "snakemake", "MDAnalysis", "pandas"))
    # The wheel's LAMMPS: its release date (e.g. 20250722) is the start of its version (2025.7.22...).
    y, m, d = rec["lammps"]["wheel"].split(".")[:3]
    assert str(rec["lammps"]["release"]) == f"{y}{int(m):02d}{int(d):02d}"
    so = plugins.PLUGIN_DIR / "floerheoplugin.so"
    assert rec["plugin"]["sha256"] == hashlib.sha256(so.read_bytes()).hexdigest()
    assert rec["python"].count(".") == 2


def test_commit_and_dirty_tree(tmp_path, monkeypatch):
    repo = tmp_path / "checkout"
    repo.mkdir()
    _git(repo, "init", "-q")
    (repo / "tracked.py").write_text("x = 1\n")
    _git(repo, "add", "tracked.py")
    _git(repo, "-c", "user.name=t", "-c", "user.email=t@t", "commit", "-q", "-m", "first")
    monkeypatch.setattr(provenance, "REPO_ROOT", repo)
    clean = provenance.code_version()
    assert len(clean["commit"]) == 40 and clean["dirty"] is False
    (repo / "untracked.txt").write_text("results\n")  # untracked files do not count
    assert provenance.code_version()["dirty"] is False
    (repo / "tracked.py").write_text("x = 2\n")
    assert provenance.code_version() == {**clean, "dirty": True}


def test_outside_a_checkout_the_commit_is_unknown(tmp_path, monkeypatch):
    monkeypatch.setattr(provenance, "REPO_ROOT", tmp_path)
    monkeypatch.setenv("GIT_CEILING_DIRECTORIES", str(tmp_path.parent))  # git looks no higher up
    assert provenance.code_version()["commit"] is None and provenance.code_version()["dirty"] is None
