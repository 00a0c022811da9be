# Local runs: `snakemake --profile profiles/local`
cores: 2
# Snakemake's local executor does not count MPI tasks against --cores: a global
# limit on "tasks" keeps the LAMMPS ranks of concurrent jobs within the cores.
resources:
  - tasks=2
printshellcmds: true
keep-going: false
rerun-incomplete: true
