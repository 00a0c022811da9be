from pathlib import Path

from floerheo import stages
from floerheo.granularisation import config, run

stages.log_to(snakemake.log[0])
cfg = config.validate(snakemake.config)
run.run_wind(cfg, float(snakemake.wildcards.tau), snakemake.input.data, snakemake.input.floes,
             Path(snakemake.output.breaks).parent, snakemake.output.lammps_log, snakemake.resources.tasks,
             snakemake.resources.mpi)
