from floerheo import stages
from floerheo.granularisation import config, run

stages.log_to(snakemake.log[0])
cfg = config.validate(snakemake.config)
run.write_pack(cfg, snakemake.output.data, snakemake.output.floes, snakemake.output.bonds, snakemake.output.info)
