from floerheo import stages
from floerheo.granularisation import config, reduce

stages.log_to(snakemake.log[0])
cfg = config.validate(snakemake.config)
reduce.collect_outputs(cfg, snakemake.input.summaries, snakemake.output.table, snakemake.output.figures)
