from pathlib import Path

from floerheo import config, stages

stages.log_to(snakemake.log[0])
cfg = config.validate(snakemake.config)
stages.reduce_group(cfg, stages.group_from_wildcards(snakemake.wildcards), Path(snakemake.input.shear[0]).parent,
                    snakemake.input.fsd, snakemake.output.steps, snakemake.output.profiles)
