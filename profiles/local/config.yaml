# Local runs: `snakemake --profile profiles/local`
cores: 2
# Snakemake's local executor does not count MPI tasks against --cores: a global
# limit on "tasks" keeps the LAMMPS ranks of concurrent jobs within the cores.
resources:
  - tasks=2
printshellcmds: true
keep-going: false
# A job cut off (kill -9, power loss) leaves its outputs marked incomplete: rerun it.
rerun-incomplete: true
# A stage reruns when its params (config knobs), its input files (data, code, decks,
# plugin, rule script; compared by checksum, so a touch alone reruns nothing) or the
# set of its inputs change. Snakemake's "code" trigger is left out: for a rule
# script it compares modification times only, so touching a script would rerun
# every job of its rule; the script is an input of its rule instead.
rerun-triggers: [mtime, params, input, software-env]
