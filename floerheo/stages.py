"""One function per workflow stage, taking file paths: what the Snakemake scripts
(rules/scripts/) call, and what a user can call from Python without Snakemake."""

from __future__ import annotations

import json
import logging
from pathlib import Path

import pandas as pd

from . import config, contact, figures, fit, lees_edwards, prepare, reduce, shear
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
    return lees_edwards.output_names(cfg) if cfg["shear_mode"] == "lees_edwards" else shear.output_names(cfg)


def shear_run(cfg, group, floes_csv, fsd_json, prepared_data, out_dir, lammps_log, mpi_tasks=1, mpi="mpiexec"):
    if cfg["shear_mode"] == "lees_edwards":
        lees_edwards.run_shear(cfg, group, floes_csv, fsd_json, prepared_data, out_dir, lammps_log, mpi_tasks, mpi)
    else:
        shear.run_shear(cfg, group, floes_csv, prepared_data, out_dir, lammps_log, mpi_tasks, mpi)


def reduce_group(cfg, group, shear_dir, fsd_json, steps_csv, profiles_csv):
    info = json.loads(Path(fsd_json).read_text())
    if cfg["shear_mode"] == "lees_edwards":
        steps, profiles = lees_edwards.reduce_run(shear_dir, info, cfg)
    else:
        steps, profiles = reduce.reduce_run(shear_dir, info, cfg, version=group.version)
    meta = {"shear_mode": cfg["shear_mode"], "alpha": group.alpha, "beta": group.beta_m,
            "pressure_target_Pa": group.pressure_Pa,
            "version": group.version, "n_floes": info["n_floes"],
            "d_a_closed_form_m": info["d_a_closed_form_m"], "d_a_truncated_m": info.get("d_a_truncated_m"),
            "d_a_sample_m": info["d_a_sample_m"],
            "size_span": info["size_span"], "stiffness_scale": contact.stiffness_scale(cfg, group.pressure_Pa),
            "stiffness_number": contact.stiffness_number(cfg, group.pressure_Pa),
            "dt_safety": cfg["numerics"]["dt_safety"]}
    for frame in (steps, profiles):
        for k, (name, value) in enumerate(meta.items()):
            frame.insert(k, name, value)
    write_atomically(steps_csv, steps.to_csv(index=False))
    write_atomically(profiles_csv, profiles.to_csv(index=False))


def collect(steps_csvs, profiles_csvs, rheology_csv, profiles_csv):
    write_atomically(rheology_csv, pd.concat([pd.read_csv(p) for p in steps_csvs]).to_csv(index=False))
    write_atomically(profiles_csv, pd.concat([pd.read_csv(p) for p in profiles_csvs]).to_csv(index=False))


def fits(cfg, rheology_csv, version, mu_json, phi_json):
    df = pd.read_csv(rheology_csv)
    d = df[df.version == version]
    mu = fit.fit_mu_of_I(d, cfg["fit"]["include_unsteady"], cfg["fit"]["include_quasi_static"])
    phi = fit.fit_phi_of_I(d, cfg["fit"]["include_unsteady"], cfg["fit"]["include_quasi_static"])
    for res in (mu, phi):
        res["version"] = version
    write_atomically(mu_json, json.dumps(mu, indent=2))
    write_atomically(phi_json, json.dumps(phi, indent=2))
    log.info("version %s: mu(I) %s (%d points; removed %s); phi(I) linear %s, tanh %s", version, mu["status"],
             mu["n_points"], mu["selection"]["removed"], phi["linear"]["status"], phi["tanh"]["status"])


def plot(rheology_csv, profiles_csv, mu_json, phi_json, version, out: dict):
    df = pd.read_csv(rheology_csv)
    d = df[df.version == version]
    prof = pd.read_csv(profiles_csv)
    prof = prof[prof.version == version]
    figures.mu_of_I(d, json.loads(Path(mu_json).read_text()), out["mu_I"], version)
    figures.phi_of_I(d, json.loads(Path(phi_json).read_text()), out["phi_I"], version)
    figures.tau_vs_gamma_dot(d, out["tau"], version)
    figures.velocity_profiles(prof, out["profiles"], version)
    figures.gamma_dot_vs_fsd(d, out["fsd"], version)


def group_from_wildcards(wildcards) -> config.RunGroup:
    return config.RunGroup.from_wildcards(wildcards.alpha, wildcards.beta, wildcards.p, wildcards.version)


def log_to(path):
    """Send floerheo's log messages of a rule to its log file."""
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    handler = logging.FileHandler(path, mode="w")
    handler.setFormatter(logging.Formatter("%(asctime)s %(levelname)s %(message)s"))
    log.addHandler(handler)
    log.setLevel(logging.INFO)
