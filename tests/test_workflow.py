"""The Snakemake workflow end to end on the smallest config, plus its dry runs and lint."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

from .conftest import REPO

SNAKEMAKE = str(Path(sys.executable).parent / "snakemake")
RHEOLOGY_COLUMNS = ["alpha", "beta", "pressure_target_Pa", "version", "theta_deg", "n_floes",
                    "d_a_closed_form_m", "d_a_truncated_m", "d_a_sample_m", "inertial_length_m",
                    "inertial_length_definition", "gamma_dot_per_s", "gamma_dot_se", "gamma_dot_layer_per_s",
                    "gamma_dot_layer_se", "shear_rate_per_s", "shear_rate_definition", "v_top_mean", "v_top_var",
                    "p_c_Pa", "tau_c_Pa", "mu", "mu_t", "inertial_number", "inertial_number_se",
                    "inertial_number_closed_form", "inertial_number_truncated", "inertial_number_sample",
                    "inertial_number_boundary_rate", "inertial_number_layer_rate", "phi", "sigma_22_over_p",
                    "quasi_static", "steady", "pressure_held", "phi_valid", "enough_floes", "usable",
                    "unusable_reason", "mu_se"]
FIGURES = ["mu_I.png", "phi_I.png", "tau_vs_gamma_dot.png", "velocity_profiles.png"]


def _snakemake(workdir, *args):
    cmd = [SNAKEMAKE, "-s", str(REPO / "Snakefile"), "--directory", str(workdir), *args]
    env = dict(os.environ, PATH=f"{Path(sys.executable).parent}:{os.environ['PATH']}")
    return subprocess.run(cmd, capture_output=True, text=True, env=env)


def _run_and_check_contract(tmp_path, config_file: str, name: str, n_rows: int):
    """Run a .test config through the local profile; check the output contract; return results dir and table."""
    proc = _snakemake(tmp_path, "--profile", str(REPO / "profiles" / "local"),
                      "--configfile", str(REPO / ".test" / config_file))
    assert proc.returncode == 0, proc.stdout[-4000:] + proc.stderr[-4000:]
    results = tmp_path / "results" / name
    df = pd.read_csv(results / "rheology.csv")
    assert set(RHEOLOGY_COLUMNS) <= set(df.columns)
    assert len(df) == n_rows
    for version in ("A", "B"):
        mu = json.loads((results / f"version~{version}" / "mu_I_fit.json").read_text())
        phi = json.loads((results / f"version~{version}" / "phi_I_fit.json").read_text())
        assert {"status", "n_points"} <= set(mu) and {"linear", "tanh"} <= set(phi)
        for figure in FIGURES:
            assert (results / f"version~{version}" / figure).stat().st_size > 10_000
    return results, df


@pytest.mark.workflow
def test_smallest_config_end_to_end(tmp_path):
    results, df = _run_and_check_contract(tmp_path, "config.yaml", "test", 2 * 3)  # versions A, B x 3 theta steps
    assert set(df.shear_mode) == {"wall"}
    # One LAMMPS log kept per LAMMPS run; version B ran the drag fix, version A did not.
    shear = results / "shear" / "alpha~1.5" / "beta~10" / "p~6000"
    assert "fix ocean_drag mobile floe/drag" in (shear / "version~B" / "log.lammps").read_text()
    assert "floe/drag" not in (shear / "version~A" / "log.lammps").read_text().split("read_data")[1]
    assert (results / "prepared" / "alpha~1.5" / "beta~10" / "log.lammps").exists()


@pytest.mark.workflow
def test_lees_edwards_mode_end_to_end(tmp_path):
    # versions A and B x 2 target inertial numbers
    results, df = _run_and_check_contract(tmp_path, "lees_edwards.yaml", "test_lees_edwards", 2 * 2)
    assert set(df.shear_mode) == {"lees_edwards"}
    log_b = (results / "shear" / "alpha~1.5" / "beta~10" / "p~6000" / "version~B" / "log.lammps").read_text()
    assert "floe/drag rho_w 1027.0 cdw 0.005 shear" in log_b  # ocean moving with the mean shear


def test_herman2022_dry_run_lists_252_run_groups(tmp_path):
    proc = _snakemake(tmp_path, "-n", "--configfile", str(REPO / "config" / "herman2022.yaml"))
    assert proc.returncode == 0, proc.stderr[-3000:]
    counts = {line.split()[0]: int(line.split()[1]) for line in proc.stdout.splitlines()
              if len(line.split()) == 2 and line.split()[1].isdigit()}
    assert counts["shear"] == 252 and counts["reduce"] == 252 and counts["floes"] == 42


def test_bad_config_stops_before_any_job(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text((REPO / ".test" / "config.yaml").read_text().replace("alpha: [1.5]", "alpha: [-1.5]"))
    proc = _snakemake(tmp_path, "--cores", "1", "--configfile", str(bad))
    assert proc.returncode != 0
    assert "sweep.alpha[0] = -1.5 is outside the allowed range (0, 3)" in proc.stdout + proc.stderr
    assert not (tmp_path / "results").exists()


def test_lint_is_clean(tmp_path):
    proc = _snakemake(REPO, "--lint")
    assert proc.returncode == 0 and "Congratulations" in proc.stdout + proc.stderr, proc.stdout + proc.stderr
