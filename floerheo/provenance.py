"""How a result was made: the validated config, the floerheo code (git commit, and
whether tracked files differed from it), LAMMPS, the plugin and the package versions.
Written as results/<name>/provenance.json by the workflow's last rule."""

from __future__ import annotations

import hashlib
import importlib.metadata
import platform
import subprocess
import sys
from pathlib import Path

from . import plugins
from .lammps_run import REPO_ROOT

# Distributions whose versions a result records (envs/requirements.txt pins them).
PACKAGES = ("floerheo", "lammps", "mpich", "numpy", "scipy", "pandas", "matplotlib", "MDAnalysis",
            "jsonschema", "PyYAML", "snakemake")


def _git(*args) -> str | None:
    try:
        proc = subprocess.run(["git", "-C", str(REPO_ROOT), *args], capture_output=True, text=True, timeout=30)
    except (OSError, subprocess.TimeoutExpired):
        return None
    return proc.stdout if proc.returncode == 0 else None


def code_version() -> dict:
    """The git commit of the floerheo checkout and whether its tracked files differ from it
    (untracked files are not counted); both null outside a git checkout."""
    commit = _git("rev-parse", "HEAD")
    status = _git("status", "--porcelain", "--untracked-files=no")
    return {"commit": commit.strip() if commit else None,
            "dirty": None if status is None else bool(status.strip()),
            "path": str(REPO_ROOT)}


def package_versions() -> dict:
    out = {}
    for name in PACKAGES:
        try:
            out[name] = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            out[name] = None
    return out


def lammps_version() -> dict:
    """LAMMPS of the wheel: its release date (``lammps.__version__``) and the wheel version."""
    import lammps

    return {"release": getattr(lammps, "__version__", None), "wheel": package_versions()["lammps"]}


def plugin_version() -> dict:
    """The LAMMPS plugin file the runs loaded, by content (sha256)."""
    path = Path(plugins.PLUGIN_DIR) / "floerheoplugin.so"
    digest = hashlib.sha256(path.read_bytes()).hexdigest() if path.is_file() else None
    return {"file": str(path), "sha256": digest}


def record(cfg: dict) -> dict:
    return {
        "config": cfg,
        "floerheo": code_version(),
        "lammps": lammps_version(),
        "plugin": plugin_version(),
        "packages": package_versions(),
        "python": sys.version.split()[0],
        "platform": platform.platform(),
    }
