"""Shared fixtures: configurations and small LAMMPS runs reused by several tests."""

from __future__ import annotations

import subprocess
from pathlib import Path

import pytest
import yaml

from floerheo import config, lammps_run

REPO = Path(__file__).resolve().parent.parent
DECKS = Path(__file__).resolve().parent / "decks"


def run_lmp(deck: Path, cwd: Path, variables: dict | None = None, mpi_tasks: int = 1) -> str:
    """Run a test deck with the wheel's lmp; return its log text (fails the test on error)."""
    cmd = lammps_run.command(deck, {"inputs": str(lammps_run.INPUTS_DIR), **(variables or {})}, mpi_tasks)
    proc = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True)
    log = (cwd / "log.lammps").read_text() if (cwd / "log.lammps").exists() else ""
    assert proc.returncode == 0, f"lmp failed:\n{proc.stdout}\n{proc.stderr}\n{log[-3000:]}"
    return log


def lmp_refusal(cwd: Path, deck_text: str) -> str:
    """Run a deck that LAMMPS must refuse; return its log text (fails the test if it ran)."""
    deck = cwd / "refused.lmp"
    deck.write_text(deck_text)
    proc = subprocess.run(lammps_run.command(deck, {}), cwd=cwd, capture_output=True, text=True)
    assert proc.returncode != 0, f"lmp accepted:\n{deck_text}"
    return (cwd / "log.lammps").read_text()


@pytest.fixture(scope="session")
def test_cfg() -> dict:
    return config.load(REPO / ".test" / "config.yaml")


@pytest.fixture(scope="session")
def raw_default_cfg() -> dict:
    return yaml.safe_load((REPO / "config" / "config.yaml").read_text())


@pytest.fixture(scope="session")
def prepared_pack(tmp_path_factory, test_cfg):
    """Floe set and prepared pack of the test config (one LAMMPS preparation per session)."""
    from floerheo import prepare

    d = tmp_path_factory.mktemp("prepared")
    prepare.write_floe_set(test_cfg, 1.5, 10.0, d / "floes.csv", d / "fsd.json")
    prepare.prepare_pack(test_cfg, d / "floes.csv", d / "fsd.json", d / "prepared.data", d / "log.lammps")
    return d


def shear_run(tmp_path_factory, cfg, pack, version: str, name: str):
    """A wall shear run of ``cfg`` on the session's floe set (alpha 1.5, beta 10 m, 6 kPa) in a new folder."""
    from floerheo import shear

    d = tmp_path_factory.mktemp(name)
    group = config.RunGroup(1.5, 10.0, 6000.0, version)
    shear.run_shear(cfg, group, pack / "floes.csv", pack / "prepared.data", d, d / "log.lammps")
    return d


@pytest.fixture(scope="session")
def sheared_run(tmp_path_factory, test_cfg, prepared_pack):
    """A version-A shear run of the test config (3 theta steps)."""
    return shear_run(tmp_path_factory, test_cfg, prepared_pack, "A", "shear")


@pytest.fixture(scope="session")
def workflow_checkout(tmp_path_factory):
    """A copy of the workflow with one finished run of the .test config (results/test/), made
    once per session: test_workflow.py reruns and kills jobs in it and restores its results;
    the results API, notebook and report tests only read them."""
    from .test_workflow import make_checkout

    return make_checkout(tmp_path_factory.mktemp("workflow"))
