# Shared helpers: the validated configuration, the run groups and the paths.
import os

from floerheo import config as floerheo_config
from floerheo import stages as floerheo_stages

# Validation (and defaults from the JSON schema) before any job starts; a bad
# field stops the workflow here with its name, value and allowed range.
CFG = floerheo_config.validate(config)
RESULTS = f"results/{CFG['name']}"
GROUPS = floerheo_config.run_groups(CFG)
VERSIONS = sorted(set(CFG["sweep"]["version"]))
FLOE_SETS = sorted({g.floe_set for g in GROUPS})
ENV = "../envs/environment.yaml"


def mpi_launcher(tasks):
    """The `mpi` resource of a LAMMPS job of `tasks` ranks: None (no resource) for one rank,
    which needs no launcher (and the SLURM executor refuses MPI jobs of one task); inside a
    SLURM allocation srun with PMI-2 (tools/slurm/srun-pmi2), else MPICH's mpiexec."""
    if tasks == 1:
        return None
    if "SLURM_JOB_ID" in os.environ:
        return os.path.join(workflow.basedir, "tools", "slurm", "srun-pmi2")
    return "mpiexec"


GROUP = "alpha~{alpha}/beta~{beta}/p~{p}/version~{version}"
FLOE_SET = "alpha~{alpha}/beta~{beta}"
# Files one shear run writes (theta steps or target I are known from the config).
SHEAR_OUTPUTS = [f"{RESULTS}/shear/{GROUP}/{name}" for name in floerheo_stages.shear_output_names(CFG)]


def reduced_steps():
    return [f"{RESULTS}/reduced/{g.path}/steps.csv" for g in GROUPS]


def reduced_profiles():
    return [f"{RESULTS}/reduced/{g.path}/profiles.csv" for g in GROUPS]


FIGURES = ["mu_I.png", "phi_I.png", "tau_vs_gamma_dot.png", "velocity_profiles.png", "gamma_dot_vs_fsd.png"]


def final_outputs():
    out = [f"{RESULTS}/rheology.csv"]
    for version in VERSIONS:
        out += [f"{RESULTS}/version~{version}/mu_I_fit.json", f"{RESULTS}/version~{version}/phi_I_fit.json"]
        out += [f"{RESULTS}/version~{version}/{name}" for name in FIGURES]
    return out
