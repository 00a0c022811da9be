from pathlib import Path

from floerheo import stages
from floerheo.granularisation import config, reduce

stages.log_to(snakemake.log[0])
cfg = config.validate(snakemake.config)
reduce.reduce_run(cfg, float(snakemake.wildcards.tau), Path(snakemake.input.breaks).parent, snakemake.input.floes,
                  snakemake.input.bonds, snakemake.input.info, Path(snakemake.output.summary).parent)
