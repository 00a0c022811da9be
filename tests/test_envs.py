"""The conda environment lists the same packages and pins as the pip requirements."""

import importlib.metadata
import re

import yaml

from .conftest import REPO


def _pins(lines):
    out = {}
    for line in lines:
        line = line.split("#")[0].strip()
        if line:
            name, version = re.split(r"==", line)
            out[name.lower()] = version
    return out


def test_conda_env_matches_requirements():
    pip = _pins((REPO / "envs" / "requirements.txt").read_text().splitlines())
    env = yaml.safe_load((REPO / "envs" / "environment.yaml").read_text())
    conda_pip = [d for d in env["dependencies"] if isinstance(d, dict)][0]["pip"]
    # Besides the pins, the environment installs floerheo from the checkout (the rules' conda: env).
    assert "-e .." in conda_pip
    assert _pins([d for d in conda_pip if d != "-e .."]) == pip
    assert pip["lammps[mpi]"] == "2025.7.22.4.0"
    # The SLURM executor of profiles/slurm, for Snakemake 9 (the pin tests/test_slurm.py ran with).
    assert pip["snakemake-executor-plugin-slurm"] == "2.8.0"


def test_environment_has_the_pinned_versions():
    """What runs the tests is what envs/ pins (a stale environment: `make setup` reinstalls)."""
    pins = _pins((REPO / "envs" / "requirements.txt").read_text().splitlines())
    installed = {name: importlib.metadata.version(re.sub(r"\[.*\]", "", name)) for name in pins}
    assert installed == pins


def test_requirements_are_all_pinned():
    for line in (REPO / "envs" / "requirements.txt").read_text().splitlines():
        line = line.split("#")[0].strip()
        assert not line or "==" in line, line
