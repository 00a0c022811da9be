# SLURM: pip install snakemake-executor-plugin-slurm, then
#   snakemake --profile profiles/slurm --configfile config/herman2022.yaml
# One LAMMPS run per job; MPI ranks from resources.tasks (config run.mpi_tasks).
executor: slurm
jobs: 100
latency-wait: 60
rerun-incomplete: true
# As profiles/local: a rule script is an input compared by checksum, not by its time.
rerun-triggers: [mtime, params, input, software-env]
default-resources:
  slurm_partition: "compute"
  runtime: 60
  mem_mb_per_cpu: 2000
set-resources:
  shear:
    runtime: 2880
  prepare:
    runtime: 240
