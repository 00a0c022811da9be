from pathlib import Path

from floerheo import config, stages

stages.log_to(snakemake.log.rule)
cfg = config.validate(snakemake.config)
stages.shear_run(cfg, stages.group_from_wildcards(snakemake.wildcards), snakemake.input.floes, snakemake.input.fsd,
                 snakemake.input.data, Path(snakemake.output[0]).parent, snakemake.log.lammps,
                 snakemake.resources.tasks, snakemake.resources.get("mpi", "mpiexec"))
