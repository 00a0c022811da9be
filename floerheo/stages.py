"""One function per workflow stage, taking file paths: what the Snakemake scripts
(rules/scripts/) call, and what a user can call from Python without Snakemake.

The workflow hands each function only the part of the config its stage reads
(floerheo/dependencies.py); from Python, the whole validated config does as well."""

from __future__ import annotations

import contextlib
import json
import logging
from pathlib import Path

import pandas as pd

from . import config, figures, fit, prepare, provenance, results, shear_modes
from .lammps_run import write_atomically

log = logging.getLogger("floerheo")


def floes(cfg, alpha, beta_m, floes_csv, fsd_json):
    info = prepare.write_floe_set(cfg, float(alpha), float(beta_m), floes_csv, fsd_json)
    log.info("floe set alpha=%s beta=%s m: N_g=%d d_min=%.2f m d_max=%.1f m span=%.3f d_a=%.1f m (closed form %s m), "
             "placed at c=%.3f in %.1f s", alpha, beta_m, info["n_floes"], info["d_min_m"], info["d_max_m"],
             info["size_span"], info["d_a_sample_m"], info["d_a_closed_form_m"], info["concentration_initial"],
             info["placement_time_s"])


def prepare_pack(cfg, floes_csv, fsd_json, data_out, lammps_log, mpi_tasks=1, mpi="mpiexec"):
    prepare.prepare_pack(cfg, floes_csv, fsd_json, data_out, lammps_log, mpi_tasks, mpi)


def shear_output_names(cfg) -> list[str]:
    return shear_modes.of(cfg).output_names(cfg)


def shear_run(cfg, group, floes_csv, fsd_json, prepared_data, out_dir, lammps_log, mpi_tasks=1, mpi="mpiexec",
              checkpoint_s=None, driver=None):
    shear_modes.of(cfg).run(cfg, group, floes_csv, fsd_json, prepared_data, out_dir, lammps_log, mpi_tasks, mpi,
                            checkpoint_s, driver)


def reduce_group(cfg, group, shear_dir, fsd_json, steps_csv, profiles_csv):
    steps, profiles = shear_modes.reduce_group(cfg, group, shear_dir, fsd_json)
    write_atomically(steps_csv, steps.to_csv(index=False))
    write_atomically(profiles_csv, profiles.to_csv(index=False))


def collect(steps_csvs, profiles_csvs, rheology_csv, profiles_csv):
    write_atomically(rheology_csv, pd.concat([pd.read_csv(p) for p in steps_csvs]).to_csv(index=False))
    write_atomically(profiles_csv, pd.concat([pd.read_csv(p) for p in profiles_csvs]).to_csv(index=False))


def fit_version(cfg, d: pd.DataFrame, version: str) -> tuple[dict, dict]:
    """The mu(I) and phi(I) fits of one version's rows ``d`` with the config's fit section."""
    f = cfg["fit"]
    options = (f["include_unsteady"], f["include_quasi_static"], f["min_p_value"], f["law_shear_mode"])
    mu = fit.fit_mu_of_I(d, *options, floe_set_offsets=f["floe_set_offsets"])
    phi = fit.fit_phi_of_I(d, *options)
    for res in (mu, phi):
        res["version"] = version
    return mu, phi


def fits(cfg, rheology_csv, version, mu_json, phi_json):
    df = pd.read_csv(rheology_csv)
    mu, phi = fit_version(cfg, df[df.version == version], version)
    write_atomically(mu_json, json.dumps(mu, indent=2))
    write_atomically(phi_json, json.dumps(phi, indent=2))
    log.info("version %s: mu(I) %s (%d points; removed %s); phi(I) linear %s, tanh %s", version, mu["status"],
             mu["n_points"], mu["selection"]["removed"], phi["linear"]["status"], phi["tanh"]["status"])


def plot(tables: results.VersionResults, out: dict):
    """The figure set of one version (results.version_results loads what it draws)."""
    d, version = tables.rheology, tables.version
    figures.mu_of_I(d, tables.mu_fit, out["mu_I"], version)
    figures.phi_of_I(d, tables.phi_fit, out["phi_I"], version)
    figures.tau_vs_gamma_dot(d, out["tau"], version)
    figures.velocity_profiles(tables.profiles, out["profiles"], version, d)
    figures.gamma_dot_vs_fsd(d, out["fsd"], version)


def group_from_wildcards(wildcards) -> config.RunGroup:
    return config.RunGroup.from_wildcards(wildcards.alpha, wildcards.beta, wildcards.p, wildcards.version)


def write_provenance(cfg, provenance_json):
    write_atomically(provenance_json, json.dumps(provenance.record(cfg), indent=2))


def log_to(path):
    """Send floerheo's log messages of a rule to its log file."""
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    handler = logging.FileHandler(path, mode="w")
    handler.setFormatter(logging.Formatter("%(asctime)s %(levelname)s %(message)s"))
    log.addHandler(handler)
    log.setLevel(logging.INFO)


@contextlib.contextmanager
def logged(path):
    """Run a stage with its messages in the rule's log file, and its failure too: the
    exception (a LammpsError carries the LAMMPS error lines and diagnosis) with its traceback."""
    log_to(path)
    try:
        yield
    except BaseException:
        log.exception("the stage failed")
        raise
