# SLURM: snakemake --profile profiles/slurm --configfile config/herman2022.yaml
# (the executor plugin is pinned in envs/requirements.txt). Every job is submitted with
# sbatch. A LAMMPS job of run.mpi_tasks > 1 ranks is an MPI job (`mpi` resource): SLURM
# allocates that many tasks and the rule starts the ranks with srun --mpi=pmi2
# (tools/slurm/srun-pmi2); a one-rank job, like every other job, runs in `srun -n1`.
# Tested on a single-node cluster: make test-slurm (tests/test_slurm.py).
executor: slurm
jobs: 100
latency-wait: 60
rerun-incomplete: true
# As profiles/local: a rule script is an input compared by checksum, not by its time.
rerun-triggers: [mtime, params, input, software-env]
default-resources:
  # Edit for your cluster: partition, and the account if it asks for one.
  slurm_partition: "compute"
  # slurm_account: "my-project"
  runtime: 60
  mem_mb_per_cpu: 2000
set-resources:
  shear_wall:
    runtime: 2880
  shear_lees_edwards:
    runtime: 2880
  prepare:
    runtime: 240
# A cluster without an accounting database (no sacct): add
#   slurm-status-command: squeue
# and keep finished jobs listed (slurm.conf MinJobAge of an hour or more).
